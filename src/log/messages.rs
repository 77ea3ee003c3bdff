//! The messages themselves: one per line on stderr, as text or as JSON lines, and the progress
//! line refreshed in place.

use std::sync::atomic::{AtomicBool, Ordering};

static JSON: AtomicBool = AtomicBool::new(false);
/// Whether a progress line refreshed in place is open (no newline after it yet).
static BAR_OPEN: AtomicBool = AtomicBool::new(false);

/// Switches JSON lines on or off (set once by the binary from `--log-format`).
pub fn set_json(on: bool) {
    JSON.store(on, Ordering::Relaxed);
}

/// Whether messages are JSON lines.
pub fn json() -> bool {
    JSON.load(Ordering::Relaxed)
}

/// Writes one message at `level` (in text, on a line of its own: an open progress line is
/// ended first; errors read `error: ...`).
pub fn emit(level: &str, msg: &str) {
    if json() {
        let line = serde_json::json!({"ts": super::clock::utc_now(), "level": level, "msg": msg});
        eprintln!("{line}");
    } else {
        end_bar();
        if level == "error" {
            eprintln!("error: {msg}");
        } else {
            eprintln!("{msg}");
        }
    }
}

/// Rewrites the progress line in place (a terminal's progress bar; JSON logs use
/// [`progress`] instead).
pub fn bar(line: &str) {
    eprint!("\r{line}\x1b[K");
    BAR_OPEN.store(true, Ordering::Relaxed);
}

/// Ends an open progress line with a newline (nothing when none is open).
pub fn end_bar() {
    if BAR_OPEN.swap(false, Ordering::Relaxed) {
        eprintln!();
    }
}

/// An informational message.
pub fn info(msg: impl AsRef<str>) {
    emit("info", msg.as_ref());
}

/// A warning (the run goes on).
pub fn warn(msg: impl AsRef<str>) {
    emit("warn", msg.as_ref());
}

/// An error that ends the command.
pub fn error(msg: impl AsRef<str>) {
    emit("error", msg.as_ref());
}

/// A progress line.
pub fn progress(msg: impl AsRef<str>) {
    emit("progress", msg.as_ref());
}
