//! `ftma.Policy`: a trained agent from an ftma checkpoint (`agentNNN.safetensors` with its
//! `.json` sidecar), acting on observations from Python: its Q-values and its greedy action
//! (first on ties, as ftma's executors choose), for evaluation, plotting or distillation.

use crate::arrays::{finite_rows, matrix};
use crate::errors::py_err;
use ftma::agent::network::QNet;
use ftma::agent::policy::greedy;
use ftma::config::TrainConfig;
use ftma::task::observation::N;
use ftma::train::checkpoint::load_trained;
use ftma::train::setup::tableau_of;
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use std::path::PathBuf;

/// A trained agent's network and the configuration it was trained under.
#[pyclass(module = "ftma._ftma")]
pub struct Policy {
    net: QNet,
    cfg: TrainConfig,
    agent: usize,
    trials: usize,
    path: PathBuf,
}

impl Policy {
    /// The rows of `obs` (`(n, 16)`, or one `(16,)` observation as one row).
    fn rows(&self, obs: &Bound<'_, PyAny>) -> PyResult<(usize, Vec<f32>)> {
        let ndim: usize = obs.getattr("ndim").and_then(|d| d.extract()).unwrap_or(0);
        let obs = if ndim == 1 { obs.call_method1("reshape", (1, N))? } else { obs.clone() };
        let n = obs.getattr("shape").and_then(|s| s.get_item(0)).and_then(|d| d.extract::<usize>()).unwrap_or(0);
        Ok((n, finite_rows("obs", &obs, n, N)?))
    }
}

#[pymethods]
impl Policy {
    /// Loads the agent at `checkpoint` (an `agentNNN.safetensors` written by `ftma train`,
    /// its `.json` sidecar beside it), checking its checksum and that the weights belong to
    /// the sidecar's configuration and tableau.
    #[staticmethod]
    fn load(py: Python<'_>, checkpoint: PathBuf) -> PyResult<Self> {
        let t = py.allow_threads(|| load_trained(&checkpoint)).map_err(py_err)?;
        t.check_tableau(&checkpoint, tableau_of(&t.config).len()).map_err(py_err)?;
        Ok(Policy { net: t.net, cfg: t.config, agent: t.agent, trials: t.trials, path: checkpoint })
    }

    /// The Q-values of observations `obs` (scaled, as the environments return them: an
    /// `(n, 16)` array, or one `(16,)` observation), `(n, actions)` float32.
    fn q<'py>(&self, py: Python<'py>, obs: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray2<f32>>> {
        let (n, x) = self.rows(obs)?;
        let q: Vec<f32> = py.allow_threads(|| x.chunks_exact(N).flat_map(|r| self.net.forward(r).q).collect());
        matrix(py, q, n, self.net.outputs)
    }

    /// The greedy action of each observation (the first largest Q-value), int64 `(n,)`.
    fn act<'py>(&self, py: Python<'py>, obs: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray1<i64>>> {
        let (_, x) = self.rows(obs)?;
        let a: Vec<i64> = py.allow_threads(|| x.chunks_exact(N).map(|r| greedy(&self.net.forward(r).q) as i64).collect());
        Ok(PyArray1::from_vec(py, a))
    }

    /// The configuration the agent was trained under, as TOML (give it to the environments
    /// as `config_toml` to fly the agent's task).
    #[getter]
    fn config_toml(&self) -> PyResult<String> {
        self.cfg.to_toml().map_err(py_err)
    }

    /// The aircraft it was trained on.
    #[getter]
    fn aircraft(&self) -> String {
        self.cfg.aircraft.name.clone()
    }

    /// Its number of actions (the tableau's).
    #[getter]
    fn n_actions(&self) -> usize {
        self.net.outputs
    }

    /// Its hidden nodes.
    #[getter]
    fn hidden(&self) -> usize {
        self.net.hidden
    }

    /// Its index in its run.
    #[getter]
    fn agent(&self) -> usize {
        self.agent
    }

    /// Trials it was trained for.
    #[getter]
    fn trials(&self) -> usize {
        self.trials
    }

    /// The observation's variables it was trained on.
    #[getter]
    fn inputs(&self) -> Vec<String> {
        self.cfg.observation.inputs.clone()
    }

    fn __repr__(&self) -> String {
        format!(
            "Policy({:?}, agent={}, trials={}, aircraft={:?})",
            self.path.display().to_string(),
            self.agent,
            self.trials,
            self.cfg.aircraft.name
        )
    }
}
