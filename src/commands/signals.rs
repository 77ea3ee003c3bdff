//! The orderly stop of long commands (`ftma train`, `ftma sweep run`): the first SIGTERM,
//! SIGINT or SIGUSR1 (a scheduler's warning signal) asks for a stop, which the command honours
//! at its next safe point (work saved, exit 75); a second ends the process at once (exit 1).

use crate::error::Error;
use std::sync::atomic::AtomicBool;
use std::sync::{Arc, LazyLock};

/// `ftma train`'s stop request, set by the signals (see [`train_stop`]).
static TRAIN_STOP: LazyLock<Arc<AtomicBool>> = LazyLock::new(|| Arc::new(AtomicBool::new(false)));

/// Registers the signals for `ftma train` and returns its stop request (set by the first).
pub fn train_stop() -> Result<&'static AtomicBool, Error> {
    register(&TRAIN_STOP, &Arc::new(AtomicBool::new(false)))?;
    Ok(&TRAIN_STOP)
}

/// Registers the signals: each sets `signalled` and `stop`; one arriving while `signalled`
/// is set exits the process with status 1.
pub fn register(stop: &Arc<AtomicBool>, signalled: &Arc<AtomicBool>) -> Result<(), Error> {
    for sig in [signal_hook::consts::SIGTERM, signal_hook::consts::SIGINT, signal_hook::consts::SIGUSR1] {
        let fail = |e| Error::io("signal handler", e);
        signal_hook::flag::register_conditional_shutdown(sig, 1, signalled.clone()).map_err(fail)?;
        signal_hook::flag::register(sig, signalled.clone()).map_err(fail)?;
        signal_hook::flag::register(sig, stop.clone()).map_err(fail)?;
    }
    Ok(())
}
