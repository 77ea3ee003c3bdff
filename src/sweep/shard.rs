//! Which members this process runs: `--shard i/n`, or a scheduler's array index. Shard i of
//! n takes plan positions i, i+n, i+2n, ..., so the shards are disjoint and together are
//! exactly the plan.
//!
//! Index sources, in order (the first present wins; the source is logged):
//! - `--shard i/n`;
//! - SLURM: `SLURM_ARRAY_TASK_ID`, normalised as (id − `SLURM_ARRAY_TASK_MIN`) /
//!   `SLURM_ARRAY_TASK_STEP` (so `--array=1-8` and `--array=0-15:2` work); the count is
//!   `--shards`, else `SLURM_ARRAY_TASK_COUNT`, else from `SLURM_ARRAY_TASK_MAX`;
//!   (a `--shards`/`FTMA_SHARDS` that disagrees with a count the scheduler gives is refused);
//! - Kubernetes Indexed Jobs: `JOB_COMPLETION_INDEX` (0-based); the count is `--shards`
//!   (or `FTMA_SHARDS`, set it to the Job's `completions`);
//! - AWS Batch: `AWS_BATCH_JOB_ARRAY_INDEX` with `AWS_BATCH_JOB_ARRAY_SIZE`;
//! - Google Cloud Batch: `BATCH_TASK_INDEX` with `BATCH_TASK_COUNT`;
//! - SGE/UGE: `SGE_TASK_ID` (1-based) normalised by `SGE_TASK_FIRST` and `SGE_TASK_STEPSIZE`,
//!   count from `SGE_TASK_LAST`.
//!
//! Without any of these the process runs every member.

use crate::error::Error;

/// One shard of a plan.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
    /// Where the index came from, in words (for the log).
    pub source: String,
}

impl Shard {
    /// The whole plan.
    pub fn all() -> Self {
        Shard { index: 0, count: 1, source: "no shard given: all members".into() }
    }

    /// Whether plan position `position` belongs to this shard.
    pub fn takes(&self, position: usize) -> bool {
        position % self.count == self.index
    }

    /// The positions of a plan of `n` members this shard takes.
    pub fn positions(&self, n: usize) -> Vec<usize> {
        (self.index..n).step_by(self.count).collect()
    }
}

fn usage(m: String) -> Error {
    Error::Usage(m)
}

/// Parses `i/n`.
pub fn parse(s: &str) -> Result<(usize, usize), Error> {
    let err = || usage(format!("--shard '{s}': expected i/n with 0 <= i < n, e.g. 0/4"));
    let (i, n) = s.split_once('/').ok_or_else(err)?;
    let (i, n): (usize, usize) = (i.trim().parse().map_err(|_| err())?, n.trim().parse().map_err(|_| err())?);
    if n == 0 || i >= n {
        return Err(err());
    }
    Ok((i, n))
}

/// Detects the shard from `--shard`, `--shards` and the environment (`env` looks a variable
/// up; pass `|k| std::env::var(k).ok()` for the real one).
pub fn detect(explicit: Option<&str>, shards: Option<usize>, env: &dyn Fn(&str) -> Option<String>) -> Result<Shard, Error> {
    if let Some(s) = explicit {
        let (index, count) = parse(s)?;
        return Ok(Shard { index, count, source: format!("--shard {s}") });
    }
    if shards == Some(0) {
        return Err(usage("--shards must be at least 1".into()));
    }
    // Read as i64, computed in i128: no arithmetic on the variables can overflow.
    let int = |k: &str| -> Result<Option<i128>, Error> {
        match env(k) {
            None => Ok(None),
            Some(v) if v.trim().is_empty() || v.trim() == "undefined" => Ok(None),
            Some(v) => v.trim().parse::<i64>().map(|x| Some(x as i128)).map_err(|_| usage(format!("{k}='{v}' is not an integer"))),
        }
    };
    let finish = |index: i128, count: Option<i128>, what: String| -> Result<Shard, Error> {
        let count = match (shards, count) {
            // A stale --shards/FTMA_SHARDS must not silently override the scheduler's count
            // (half the members would go unrun, or be run twice).
            (Some(n), Some(c)) if n as i128 != c => {
                return Err(usage(format!(
                    "{what}: --shards (or FTMA_SHARDS) says {n} shards but the scheduler says {c}; unset FTMA_SHARDS or drop --shards, or make them agree"
                )))
            }
            (Some(n), _) => n as i128,
            (None, Some(n)) => n,
            (None, None) => return Err(usage(format!("{what}: the number of shards is unknown; pass --shards N (or set FTMA_SHARDS)"))),
        };
        if count < 1 || index < 0 || index >= count {
            return Err(usage(format!("{what}: shard index {index} is outside 0..{count}")));
        }
        let (Ok(index), Ok(count)) = (usize::try_from(index), usize::try_from(count)) else {
            return Err(usage(format!("{what}: {count} shards are more than this machine can count")));
        };
        Ok(Shard { index, count, source: what })
    };
    if let Some(id) = int("SLURM_ARRAY_TASK_ID")? {
        let min = int("SLURM_ARRAY_TASK_MIN")?.unwrap_or(0);
        let step = int("SLURM_ARRAY_TASK_STEP")?.unwrap_or(1).max(1);
        let what = format!("SLURM_ARRAY_TASK_ID={id} (MIN {min}, STEP {step})");
        if id < min || (id - min) % step != 0 {
            return Err(usage(format!("{what}: the id is not MIN + k × STEP")));
        }
        let count = match (int("SLURM_ARRAY_TASK_COUNT")?, int("SLURM_ARRAY_TASK_MAX")?) {
            (Some(c), _) => Some(c),
            (None, Some(max)) => Some((max - min) / step + 1),
            (None, None) => None,
        };
        return finish((id - min) / step, count, what);
    }
    if let Some(i) = int("JOB_COMPLETION_INDEX")? {
        return finish(i, None, format!("JOB_COMPLETION_INDEX={i}"));
    }
    if let Some(i) = int("AWS_BATCH_JOB_ARRAY_INDEX")? {
        return finish(i, int("AWS_BATCH_JOB_ARRAY_SIZE")?, format!("AWS_BATCH_JOB_ARRAY_INDEX={i}"));
    }
    if let Some(i) = int("BATCH_TASK_INDEX")? {
        return finish(i, int("BATCH_TASK_COUNT")?, format!("BATCH_TASK_INDEX={i}"));
    }
    if let Some(id) = int("SGE_TASK_ID")? {
        let first = int("SGE_TASK_FIRST")?.unwrap_or(1);
        let step = int("SGE_TASK_STEPSIZE")?.unwrap_or(1).max(1);
        let what = format!("SGE_TASK_ID={id} (FIRST {first}, STEPSIZE {step})");
        if id < first || (id - first) % step != 0 {
            return Err(usage(format!("{what}: the id is not FIRST + k × STEPSIZE")));
        }
        let count = int("SGE_TASK_LAST")?.map(|last| (last - first) / step + 1);
        return finish((id - first) / step, count, what);
    }
    if let Some(n) = shards {
        if n > 1 {
            return Err(usage(format!("--shards {n} but no shard index: pass --shard i/{n} or run under a scheduler array")));
        }
    }
    Ok(Shard::all())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slurm_normalises_min_and_step() {
        let env = |k: &str| match k {
            "SLURM_ARRAY_TASK_ID" => Some("5".to_string()),
            "SLURM_ARRAY_TASK_MIN" => Some("1".to_string()),
            "SLURM_ARRAY_TASK_STEP" => Some("2".to_string()),
            "SLURM_ARRAY_TASK_MAX" => Some("7".to_string()),
            _ => None,
        };
        let s = detect(None, None, &env).unwrap();
        assert_eq!((s.index, s.count), (2, 4));
    }

    #[test]
    fn a_shard_count_that_disagrees_with_the_scheduler_is_refused() {
        let env = |k: &str| match k {
            "SLURM_ARRAY_TASK_ID" => Some("3".to_string()),
            "SLURM_ARRAY_TASK_COUNT" => Some("8".to_string()),
            _ => None,
        };
        let e = detect(None, Some(4), &env).unwrap_err().to_string();
        assert!(e.contains("says 4 shards but the scheduler says 8"), "{e}");
        assert_eq!(detect(None, Some(8), &env).unwrap().count, 8);
        let aws = |k: &str| match k {
            "AWS_BATCH_JOB_ARRAY_INDEX" => Some("1".to_string()),
            "AWS_BATCH_JOB_ARRAY_SIZE" => Some("2".to_string()),
            _ => None,
        };
        assert!(detect(None, Some(3), &aws).is_err());
        // Where the scheduler gives no count (Kubernetes), --shards is the count.
        let k8s = |k: &str| (k == "JOB_COMPLETION_INDEX").then(|| "2".to_string());
        assert_eq!(detect(None, Some(3), &k8s).unwrap().count, 3);
    }
}
