//! `ftma sweep plan|run|collect|status`.

use crate::backend::BackendChoice;
use crate::cli::{ShardArgs, SweepCommand};
use crate::error::Error;
use crate::sweep::batch::groups;
use crate::sweep::plan::{display, member_json, Plan};
use crate::sweep::runner::{self, RunOptions};
use crate::sweep::shard::{self, Shard};
use crate::sweep::{collect, spec::Method};
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

/// Exit code of a sweep stopped by a signal after saving its state (BSD's EX_TEMPFAIL: run
/// it again to continue).
pub const EXIT_INTERRUPTED: u8 = 75;

/// How a sweep command ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    Done,
    /// Stopped by a signal; state saved (exit 75).
    Interrupted,
}

fn shard_of(a: &ShardArgs) -> Result<Shard, Error> {
    shard::detect(a.shard.as_deref(), a.shards, &|k| std::env::var(k).ok())
}

/// Runs a `ftma sweep` subcommand.
pub fn run(what: &SweepCommand) -> Result<(String, Status), Error> {
    match what {
        SweepCommand::Plan(a) => plan(&Plan::load(&a.spec)?, &shard_of(&a.shard)?, a.json).map(|t| (t, Status::Done)),
        SweepCommand::Run(a) => {
            // The plan (every member's config) is checked before anything runs.
            let plan = Plan::load(&a.spec)?;
            let sh = shard_of(&a.shard)?;
            let budget = a.time_budget.as_deref().map(crate::sweep::time_budget::parse).transpose()?;
            let stop = Arc::new(AtomicBool::new(false));
            // Set by a signal only: the time budget stops the run too, but a scheduler's
            // signal after it still gets the orderly stop, not the second signal's exit.
            let signalled = Arc::new(AtomicBool::new(false));
            super::signals::register(&stop, &signalled)?;
            if !a.quiet {
                crate::log::info(format!("shard {}/{} from {}", sh.index, sh.count, sh.source));
            }
            if let Some(b) = budget {
                crate::sweep::time_budget::arm(b, stop.clone());
            }
            let backend = crate::backend::from_flags(
                Some(backend_of(&plan, a.device.backend)?),
                BackendChoice::Auto,
                a.device.adapter.name.as_deref(),
                !a.quiet,
            )?;
            let opts = RunOptions {
                shard: sh,
                checkpoint_every: a.checkpoint_every,
                max_batch: a.max_batch.unwrap_or(0),
                quiet: a.quiet,
                progress: !a.quiet && a.progress.shows(),
                tensorboard: a.tensorboard,
                stop,
                backend,
            };
            let report = crate::host::thread_pool(a.threads)?.install(|| runner::run(&plan, &a.out, &opts))?;
            let status = if report.interrupted { Status::Interrupted } else { Status::Done };
            let collected = if report.interrupted { None } else { Some(collect::collect(&a.out, None)?) };
            if a.json {
                return Ok((super::json_line(&report)?, status));
            }
            let mut text = format!(
                "shard {}: {} member(s): {} completed now, {} already complete, {} resumed from saved state; {} batch(es) in {:.1} s",
                report.shard, report.in_shard, report.completed, report.skipped, report.resumed, report.batches, report.wall_s
            );
            if report.locked > 0 {
                text.push_str(&format!("; {} member(s) skipped: another runner holds them", report.locked));
            }
            if report.interrupted {
                text.push_str(&format!(
                    "\ninterrupted: state of {} in-progress member(s) saved; rerun the same command to continue",
                    report.saved
                ));
            }
            if let Some((done, planned, path)) = collected {
                text.push_str(&format!("\n{} of {} planned member(s) complete; {}", done, planned, path.display()));
            }
            Ok((text, status))
        }
        SweepCommand::Collect(a) => {
            let (done, planned, path) = collect::collect(&a.dir, a.out.as_deref())?;
            Ok((format!("{done} of {planned} member(s) complete; wrote {}", path.display()), Status::Done))
        }
        SweepCommand::Status(a) => {
            let s = crate::sweep::status::status(&a.dir)?;
            let text = if a.json { super::json_line(&s)? } else { crate::sweep::status::describe(&s) };
            Ok((text, Status::Done))
        }
    }
}

/// The backend a sweep runs on: `--backend`, else the members' `backend` key (which must then
/// be the same for every member: one process drives one executor).
fn backend_of(plan: &Plan, flag: Option<BackendChoice>) -> Result<BackendChoice, Error> {
    if let Some(b) = flag {
        return Ok(b);
    }
    let mut named: Vec<BackendChoice> = plan.members.iter().map(|m| m.cfg.backend).collect();
    named.sort_by_key(|b| *b as u8);
    named.dedup();
    match named[..] {
        [] => Ok(BackendChoice::Auto),
        [one] => Ok(one),
        _ => Err(Error::Config(format!(
            "{}: members name different backends ({}); one sweep process runs on one: pass --backend",
            plan.spec_path.display(),
            named.iter().map(|b| b.name()).collect::<Vec<_>>().join(", ")
        ))),
    }
}

/// `ftma sweep plan`: the member list and count.
fn plan(p: &Plan, sh: &Shard, json: bool) -> Result<String, Error> {
    let mine: Vec<_> = p.members.iter().filter(|m| sh.takes(m.position)).collect();
    if json {
        return Ok(mine.iter().map(|m| member_json(m).to_string()).collect::<Vec<_>>().join("\n"));
    }
    let points = p.members.iter().map(|m| m.point).max().map_or(0, |x| x + 1);
    let method = match p.spec.method {
        Method::Grid => "grid".to_string(),
        Method::Random => format!("random, {} sample(s)", p.spec.samples),
    };
    let mut lines = vec![format!(
        "sweep {} ({method}) on {}: {points} point(s) × {} repeat(s) = {} member(s){}",
        p.spec_path.display(),
        p.base_name,
        p.spec.repeats,
        p.members.len(),
        if p.duplicates > 0 { format!(" ({} repeated random point(s) dropped)", p.duplicates) } else { String::new() }
    )];
    let groups = groups(p.members.iter());
    lines.push(format!("{} batch group(s) of compatible members (one population batch each)", groups.len()));
    if sh.count > 1 {
        lines.push(format!("shard {}/{} ({}): {} member(s)", sh.index, sh.count, sh.source, mine.len()));
    }
    let mut table = vec![["position", "id", "seed"].iter().map(|s| s.to_string()).chain(p.keys.iter().cloned()).collect::<Vec<_>>()];
    for m in &mine {
        let mut row = vec![m.position.to_string(), m.id.clone(), m.seed.to_string()];
        row.extend(p.keys.iter().map(|k| m.overrides.get(k).map(display).unwrap_or_default()));
        table.push(row);
    }
    let widths: Vec<usize> = (0..table[0].len()).map(|c| table.iter().map(|r| r[c].chars().count()).max().unwrap_or(0)).collect();
    for r in &table {
        lines.push(r.iter().zip(&widths).map(|(c, w)| format!("{c:<w$}")).collect::<Vec<_>>().join("  ").trim_end().to_string());
    }
    lines.push(format!("{} member(s)", mine.len()));
    Ok(lines.join("\n"))
}
