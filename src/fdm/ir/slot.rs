//! A slot: the index of one per-instance `f32` of a model's state (the built-in properties
//! first, then the aircraft's properties, component states, constants and temporaries).

/// A slot index.
pub type Slot = u32;
