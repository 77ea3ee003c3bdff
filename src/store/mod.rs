//! Files a run leaves behind, below everything that knows what a run is: atomic writes
//! ([`atomic`]), JSON lines appended to an open file or written whole ([`jsonl`]), advisory file locks that die with their process ([`lock`]) and TensorBoard
//! event files of (tag, step, value) scalars ([`tensorboard`]).

pub mod atomic;
pub mod jsonl;
pub mod lock;
pub mod tensorboard;

pub use atomic::{write_atomic, write_bytes_atomic, write_json};
pub use jsonl::{append_jsonl, write_jsonl};
