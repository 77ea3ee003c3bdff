//! The static figures of a generated frame, for `ftma bench fdm --json` and the README:
//! state-buffer loads and stores per frame per instance (the frame's own accesses plus the
//! dispatch's loads and stores spread over its frames), private variables and lines, for
//! the register generator and, counted on the same module, the slot generator.

use super::liveness::Summary;

/// Static figures of one module (sites counted once per branch, callees per call).
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct Figures {
    /// The register generator: loads and stores of the state buffer per frame.
    pub state_loads_per_frame: f64,
    pub state_stores_per_frame: f64,
    /// Of those, the frame's own (delay lines) and the dispatch's (per dispatch).
    pub frame_loads: u64,
    pub frame_stores: u64,
    pub dispatch_loads: usize,
    pub dispatch_stores: usize,
    pub frames_per_dispatch: u32,
    pub private_variables: usize,
    pub lines: usize,
    /// The slot generator on the same model: loads and stores per frame, lines.
    pub slots_state_loads_per_frame: u64,
    pub slots_state_stores_per_frame: u64,
    pub slots_lines: usize,
}

impl Figures {
    pub fn new(
        frame: &Summary,
        dispatch: (usize, usize),
        private_variables: usize,
        source: &str,
        slots_frame: &Summary,
        slots_source: &str,
        frames_per_dispatch: u32,
    ) -> Self {
        let f = frames_per_dispatch.max(1) as f64;
        Figures {
            state_loads_per_frame: frame.loads as f64 + dispatch.0 as f64 / f,
            state_stores_per_frame: frame.stores as f64 + dispatch.1 as f64 / f,
            frame_loads: frame.loads,
            frame_stores: frame.stores,
            dispatch_loads: dispatch.0,
            dispatch_stores: dispatch.1,
            frames_per_dispatch,
            private_variables,
            lines: source.lines().count(),
            slots_state_loads_per_frame: slots_frame.loads,
            slots_state_stores_per_frame: slots_frame.stores,
            slots_lines: slots_source.lines().count(),
        }
    }
}
