//! Files a run leaves behind, below everything that knows what a run is: atomic writes
//! ([`atomic`]) and TensorBoard event files of (tag, step, value) scalars ([`tensorboard`]).

pub mod atomic;
pub mod tensorboard;

pub use atomic::{write_atomic, write_json};
