//! Messages on stderr (stdout carries results only): plain lines, or with
//! `--log-format json` (or `FTMA_LOG_FORMAT=json`) one JSON object per line,
//! `{"ts": "<UTC RFC 3339>", "level": "info|warn|error|progress", "msg": "..."}`, for log
//! collectors on clusters. Progress then comes as `progress` lines, never refreshed in place.

pub mod clock;
mod messages;
mod progress_mode;

pub use messages::{bar, emit, end_bar, error, info, json, progress, set_json, warn};
pub use progress_mode::ProgressMode;
