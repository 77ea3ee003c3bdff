//! The register generator: rewrites the slot-addressed module (every access `g(s)`/`put(s, v)`
//! on the state buffer) so that each slot known at generation time is a private variable
//! `r<s>`, loaded once at the start of a dispatch and stored once at its end, and only where
//! the liveness of the walk says it must be:
//!
//! - loaded: the slots an entry point reads before it surely writes them (the carried
//!   state), and the slots it stores without surely writing them;
//! - stored: with [`Keep::All`] every slot it may write (so the host reads the whole state,
//!   as after the slot generator); with [`Keep::Only`] the slots any entry point reads before
//!   writing (the state of the next dispatch) and the slots the host reads.
//!
//! Per-frame temporaries are never loaded or stored; constant slots are read as literals. Delay lines (indexed by a cursor at run
//! time) stay in the state buffer. A slot access the rewriter cannot resolve anywhere else is
//! an error, so no access falls back to memory unseen. [`Figures`] count what is left.

mod figures;
mod items;
mod liveness;
mod rewrite;
mod tokens;

pub use figures::Figures;

use rewrite::Rewriter;
use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write;

/// Which slots a dispatch stores back to the state buffer.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub enum Keep {
    /// Every slot it may write: the host may read any slot afterwards.
    #[default]
    All,
    /// The carried state and these slots (the ones the host reads).
    Only(BTreeSet<u32>),
}

/// What the rewrite needs to know besides the module.
#[derive(Debug, Clone)]
pub struct Options {
    pub n_slots: u32,
    /// Slots kept in the state buffer (delay lines).
    pub memory: BTreeSet<u32>,
    pub keep: Keep,
    /// The model's constant slots (internal literals, never written) and their WGSL
    /// literals: read as the literal, never loaded.
    pub constants: BTreeMap<u32, String>,
    /// Frames per `frames_main` dispatch the figures assume.
    pub frames_per_dispatch: u32,
}

/// The entry points' names, in rollout.wgsl.
pub const ENTRIES: &[&str] = &["frames_main", "ops_main", "reset_main", "compact_main", "compact_args_main", "rollout_main"];

/// The slot module `source` rewritten to registers, and both generators' figures.
pub fn rewrite(source: &str, o: &Options) -> Result<(String, Figures), String> {
    let t = tokens::tokenize(source);
    let m = items::parse(&t)?;
    let mut rw = Rewriter::new(&m, true, &o.memory, &o.constants, o.n_slots);
    // The state buffer's own accessors, for the delay lines and dynamic sites.
    rw.generic("g")?;
    rw.generic("put")?;
    for e in ENTRIES {
        if m.function(e).is_some() {
            rw.generic(e)?;
        }
    }
    // The carried state: what any entry point reads before writing it.
    let mut carried = BTreeSet::new();
    for e in ENTRIES {
        if let Some(s) = rw.summary(e) {
            carried.extend(s.read_first.iter().copied());
        }
    }
    let mut state_fns = String::new();
    let mut frames_sets = (0usize, 0usize);
    for e in ENTRIES {
        let Some(s) = rw.summary(e).cloned() else { continue };
        let stores: BTreeSet<u32> = match &o.keep {
            Keep::All => s.may_write.clone(),
            Keep::Only(host) => s.may_write.iter().copied().filter(|x| carried.contains(x) || host.contains(x)).collect(),
        };
        let mut loads: BTreeSet<u32> = s.read_first.clone();
        loads.extend(stores.difference(&s.must_write).copied());
        if *e == "frames_main" {
            frames_sets = (loads.len(), stores.len());
        }
        let _ = writeln!(state_fns, "fn state_load__{e}() {{");
        for x in &loads {
            let _ = writeln!(state_fns, "    r{x} = X[{x}u * P.n + lane];");
        }
        let _ = writeln!(state_fns, "}}\n\nfn state_store__{e}() {{");
        for x in &stores {
            let _ = writeln!(state_fns, "    X[{x}u * P.n + lane] = r{x};");
        }
        state_fns.push_str("}\n\n");
    }
    let mut out = String::new();
    for item in &m.items {
        if let items::Item::Other(text) = item {
            out.push_str(text);
        }
    }
    out.push_str("\n\n// ---- the lane's slots as private variables (codegen registers) ----\n");
    for s in &rw.used {
        let _ = writeln!(out, "var<private> r{s}: f32;");
    }
    out.push('\n');
    for (_, text, _) in &rw.done {
        out.push_str(text);
        out.push('\n');
    }
    out.push_str(&state_fns);
    let frame = rw.summary("run_frame").cloned().unwrap_or_default();
    let mut count = Rewriter::new(&m, false, &o.memory, &o.constants, o.n_slots);
    let slots_frame = if m.function("run_frame").is_some() {
        count.generic("run_frame")?;
        count.summary("run_frame").cloned().unwrap_or_default()
    } else {
        Default::default()
    };
    let figures = Figures::new(&frame, frames_sets, rw.used.len(), &out, &slots_frame, source, o.frames_per_dispatch);
    Ok((out, figures))
}
