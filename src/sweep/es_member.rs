//! An evolution-strategy sweep member: one search trained alone, its search saved and
//! resumed exactly.

use crate::error::Error;
use crate::store::{write_atomic, write_json};
use crate::sweep::finish::finish_member;
use crate::sweep::member::{member_dir, write_member_meta, Metrics};
use crate::sweep::options::{BatchOutcome, RunOptions};
use crate::sweep::plan::{member_json, Member};
use crate::sweep::state::{save_es_state, Learner, State};
use crate::train::es::{EsSnapshot, Resume, SearchSnapshot};
use crate::train::meta;
use crate::train::setup::Setup;
use std::collections::BTreeMap;
use std::path::Path;
use std::sync::atomic::Ordering;

/// An evolution-strategy member (`learning.algorithm = "es"`): one search trained alone by
/// [`crate::train::es::train`] on the run's backend, then evaluated as any member. Its search
/// is saved every `checkpoint_every` generations, after the last and when stopped, and a
/// rerun continues it from there, ending with the results an uninterrupted run gives.
pub(crate) fn run_es_member(
    out: &Path,
    m: &Member,
    saved: Option<State>,
    group: usize,
    setups: &mut BTreeMap<(usize, u64), Setup>,
    opts: &RunOptions,
) -> Result<BatchOutcome, Error> {
    let t0 = std::time::Instant::now();
    let dir = member_dir(out, &m.id);
    std::fs::create_dir_all(dir.join("trajectories")).map_err(|e| Error::io(&dir, e))?;
    write_atomic(&dir.join("config.toml"), &crate::train::meta::config_toml(&m.cfg)?)?;
    write_json(&dir.join("member.json"), &member_json(m))?;
    write_member_meta(&dir, m, &opts.backend, saved.as_ref().map(|s| s.trials_done).filter(|&g| g > 0))?;
    // The wall time of earlier segments (s), so a resumed member's covers them all.
    let prior_wall = saved.as_ref().map_or(0.0, |s| s.wall_s);
    let (resume, prior_jsonl, prior_csv) = match saved {
        Some(State { net, trials_done, learner: Learner::Es { search, start_rng }, rows, jsonl, csv, .. }) => {
            let snapshot = EsSnapshot { generations: trials_done, searches: vec![SearchSnapshot { net, state: search }], start_rng };
            (Some(Resume { snapshot, rows: rows.into_iter().map(|r| vec![r]).collect() }), jsonl, csv)
        }
        _ => (None, vec![], vec![]),
    };
    let mut writer = Metrics::create(&dir, &prior_jsonl, &prior_csv, opts.tensorboard)?;
    let mut cfg = m.cfg.clone();
    cfg.agents = 1;
    let setup = setups.get_mut(&(group, m.seed)).expect("setup made for each seed");
    let mut rollout = opts.backend.rollout();
    let mut write_error = None;
    let (agents, rows) = crate::train::es::train(setup, &cfg, !opts.progress, rollout.as_mut(), resume, |gen, rows, snap| {
        let stop = opts.stop.load(Ordering::SeqCst);
        let periodic = opts.checkpoint_every > 0 && ((gen + 1).is_multiple_of(opts.checkpoint_every) || gen + 1 == cfg.trials);
        let written = writer.write(rows).and_then(|_| {
            if stop || periodic {
                save_es_state(&dir, m, snap, prior_wall + t0.elapsed().as_secs_f64())
            } else {
                Ok(())
            }
        });
        if let Err(e) = written {
            write_error.get_or_insert(e);
        }
        write_error.is_none() && !stop
    })?;
    if let Some(e) = write_error {
        return Err(e);
    }
    drop(writer);
    if rows.len() < cfg.trials {
        meta::finish(&dir, "interrupted", prior_wall + t0.elapsed().as_secs_f64())?;
        if !opts.quiet {
            crate::log::warn(format!(
                "stopped after generation {} of {}: search of member {} saved; rerun to continue",
                rows.len(),
                cfg.trials,
                m.id
            ));
        }
        return Ok(BatchOutcome::Stopped { finished: 0, saved: 1 });
    }
    let train_s = prior_wall + t0.elapsed().as_secs_f64();
    finish_member(setup, m, &agents[0], &rows, &dir, train_s, std::time::Instant::now(), rollout.as_mut(), opts)?;
    Ok(BatchOutcome::Done)
}
