//! Running a plan (or one shard of it): members whose configs can share a batch
//! (`batch::can_share`: compatible task, same trial count) are packed into one population
//! batch ([`crate::sweep::batch`]), so one rollout flies many of them; each member then gets
//! its own evaluation, summary, metrics and checkpoint in its directory
//! ([`crate::sweep::finish`], [`crate::sweep::member`]).
//!
//! Nothing is lost: metrics are flushed every trial; the in-progress members' state (network,
//! GA ages, random generator, trial count) is saved every `checkpoint_every` trials and when
//! a stop is asked for (SIGTERM/SIGINT/SIGUSR1 in `ftma sweep run`; [`crate::sweep::state`]); `result.json` is
//! written last, atomically. A rerun skips finished members and continues the others from
//! their saved state, truncating their metrics to it, so it ends with the results an
//! uninterrupted run gives.
//!
//! Runners share a directory safely: each member is locked (an OS advisory lock on
//! `locks/<id>.lock`, [`crate::sweep::member::lock_member`]) from before its state is read
//! until its batch ends; a runner skips a member another runner holds (and says so), so two
//! runners on one directory split the members or the second finds nothing to do. The lock
//! dies with its process: a killed runner blocks no rerun.

use crate::error::Error;
use crate::store::lock::FileLock;
use crate::store::write_atomic;
use crate::sweep::batch::{groups, make_setup, run_batch};
use crate::sweep::member::{adopt_legacy_dir, completion, is_complete, lock_member, lock_path, member_dir, set_aside, Completion};
use crate::sweep::options::BatchOutcome;
pub use crate::sweep::options::RunOptions;
use crate::sweep::plan::{Member, Plan};
use crate::sweep::state::{load_state, State};
use crate::train::setup::Setup;
use std::collections::BTreeMap;
use std::path::Path;
use std::sync::atomic::Ordering;

/// What a run did.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RunReport {
    pub planned: usize,
    pub shard: String,
    pub in_shard: usize,
    /// Already complete before this run.
    pub skipped: usize,
    /// Continued from saved state.
    pub resumed: usize,
    /// Skipped: another runner holds them (it trains them).
    pub locked: usize,
    /// Completed by this run.
    pub completed: usize,
    pub batches: usize,
    /// Stopped early (a signal): the in-progress members' state was saved.
    pub interrupted: bool,
    pub saved: usize,
    pub wall_s: f64,
}

/// Runs the shard's members of `plan` into `out`.
pub fn run(plan: &Plan, out: &Path, opts: &RunOptions) -> Result<RunReport, Error> {
    let started = std::time::Instant::now();
    let say = |s: String| {
        if !opts.quiet {
            crate::log::info(s);
        }
    };
    std::fs::create_dir_all(out.join("members")).map_err(|e| Error::io(out.join("members"), e))?;
    let spec_copy = out.join("sweep.toml");
    if let Ok(old) = std::fs::read_to_string(&spec_copy) {
        if old != plan.spec_text {
            say(format!(
                "note: {} differs from {}; members are matched by id, finished ones are kept",
                spec_copy.display(),
                plan.spec_path.display()
            ));
        }
    }
    write_atomic(&spec_copy, &plan.spec_text)?;
    write_atomic(&out.join("members.jsonl"), &plan.jsonl())?;
    let mine: Vec<&Member> = plan.members.iter().filter(|m| opts.shard.takes(m.position)).collect();
    let mut report = RunReport {
        planned: plan.members.len(),
        shard: format!("{}/{} ({})", opts.shard.index, opts.shard.count, opts.shard.source),
        in_shard: mine.len(),
        skipped: 0,
        resumed: 0,
        locked: 0,
        completed: 0,
        batches: 0,
        interrupted: false,
        saved: 0,
        wall_s: 0.0,
    };
    say(format!("ftma sweep: {} member(s) planned; shard {} takes {}", plan.members.len(), report.shard, mine.len()));
    // Pending members with their saved state.
    let mut pending: Vec<(&Member, Option<State>)> = vec![];
    // Each pending member's lock, held until its batch ends.
    let mut locks: Vec<Option<FileLock>> = vec![];
    for m in mine {
        let dir = member_dir(out, &m.id);
        if is_complete(&dir) {
            report.skipped += 1;
            continue;
        }
        let Some(lock) = lock_member(out, &m.id)? else {
            report.locked += 1;
            say(format!("member {}: another runner holds {}; skipped", m.id, lock_path(out, &m.id).display()));
            continue;
        };
        if adopt_legacy_dir(out, &m.id)? {
            say(format!("member {}: adopted its directory of an earlier version (a 10-digit id)", m.id));
        }
        if let Completion::Unreadable(why) = completion(&dir) {
            let aside = set_aside(&dir)?;
            crate::log::warn(format!(
                "member {}: {} cannot be read ({why}); its directory is kept as {} and the member is trained again",
                m.id,
                dir.join("result.json").display(),
                aside.display()
            ));
        }
        // Another runner may have finished it between the check and the lock.
        if is_complete(&dir) {
            report.skipped += 1;
            continue;
        }
        let st = load_state(&dir, m, opts.quiet);
        if st.is_some() {
            report.resumed += 1;
        }
        pending.push((m, st));
        locks.push(Some(lock));
    }
    if report.skipped > 0 {
        say(format!("{} member(s) already complete, skipped", report.skipped));
    }
    if report.locked > 0 {
        say(format!("{} member(s) held by another runner, skipped", report.locked));
    }
    // Batches: compatible members at the same trial, at most max_batch each.
    let by_pos: BTreeMap<usize, usize> = pending.iter().enumerate().map(|(k, (m, _))| (m.position, k)).collect();
    let mut batches: Vec<(usize, Vec<usize>)> = vec![];
    for (g, group) in groups(pending.iter().map(|(m, _)| *m)).into_iter().enumerate() {
        let mut by_trial: BTreeMap<usize, Vec<usize>> = BTreeMap::new();
        for pos in group {
            let k = by_pos[&pos];
            by_trial.entry(pending[k].1.as_ref().map_or(0, |s| s.trials_done)).or_default().push(k);
        }
        for ks in by_trial.into_values() {
            let size = if opts.max_batch == 0 { ks.len() } else { opts.max_batch };
            for c in ks.chunks(size.max(1)) {
                batches.push((g, c.to_vec()));
            }
        }
    }
    let total = batches.len();
    let mut setups: BTreeMap<(usize, u64), Setup> = BTreeMap::new();
    let mut models = BTreeMap::new();
    let mut slots: Vec<Option<(&Member, Option<State>)>> = pending.into_iter().map(Some).collect();
    for (bi, (g, ks)) in batches.into_iter().enumerate() {
        if opts.stop.load(Ordering::SeqCst) {
            report.interrupted = true;
            break;
        }
        let taken: Vec<(&Member, Option<State>)> = ks.iter().map(|&k| slots[k].take().expect("each member is in one batch")).collect();
        let members: Vec<&Member> = taken.iter().map(|(m, _)| *m).collect();
        let mut states: Vec<Option<State>> = taken.into_iter().map(|(_, s)| s).collect();
        for m in &members {
            if let std::collections::btree_map::Entry::Vacant(e) = setups.entry((g, m.seed)) {
                e.insert(make_setup(&m.cfg, &mut models)?);
            }
        }
        let first = states[0].as_ref().map_or(0, |s| s.trials_done);
        let trials = members[0].cfg.trials;
        say(format!(
            "batch {}/{}: {} member(s) packed, trials {}..{} on {}",
            bi + 1,
            total,
            members.len(),
            first,
            trials,
            members[0].cfg.aircraft.name
        ));
        let outcome = run_batch(out, &members, &mut states, g, &mut setups, opts, first, trials)?;
        for &k in &ks {
            locks[k] = None;
        }
        report.batches += 1;
        match outcome {
            BatchOutcome::Done => report.completed += members.len(),
            BatchOutcome::Stopped { finished, saved } => {
                report.interrupted = true;
                report.completed += finished;
                report.saved += saved;
                break;
            }
        }
    }
    report.wall_s = started.elapsed().as_secs_f64();
    Ok(report)
}
