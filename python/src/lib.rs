//! ftma for Python (the extension module `ftma._ftma`): the batched flight-dynamics
//! executor ([`fleet`]: `ftma.Fleet`), the maneuvering task stepped one decision at a time
//! for the Gymnasium environments ([`maneuver`]: `ftma._ftma.Maneuver`), and trained
//! policies from ftma checkpoints ([`policy`]: `ftma.Policy`). Errors are Python exceptions
//! naming the property, file or value ([`errors`]); a refused call changes nothing. A forked
//! child runs its parallel work on worker threads of its own ([`pool`]).

mod arrays;
mod errors;
mod fleet;
mod maneuver;
mod policy;
mod pool;

use pyo3::prelude::*;

/// The extension module `ftma._ftma`.
#[pymodule]
fn _ftma(m: &Bound<'_, PyModule>) -> PyResult<()> {
    pool::init();
    m.add_class::<fleet::Fleet>()?;
    m.add_class::<maneuver::Maneuver>()?;
    m.add_class::<policy::Policy>()?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("INSTANCE_LIMIT", ftma::backend::step_env::INSTANCE_LIMIT)?;
    Ok(())
}
