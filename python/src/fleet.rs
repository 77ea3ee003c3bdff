//! `ftma.Fleet`: `n` instances of one JSBSim-format aircraft flown together on the CPU
//! executor, read and written by JSBSim property name with JSBSim's meanings (a bare indexed
//! name is index 0; `name[*]` is every index), numpy arrays in and out, the GIL released
//! while flying, whole states snapshot and restored (a reset without a re-trim). A refused
//! call changes nothing.

use crate::arrays::{finite_values, matrix};
use crate::errors::py_err;
use crate::pool;
use ftma::cli::{AircraftIc, TrimChoice};
use ftma::fdm::cpu::{Batch, Mode, DT};
use ftma::fdm::ir::Slot;
use ftma::fdm::props::b;
use numpy::{PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::exceptions::{PyKeyError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;

/// `n` instances of one aircraft, flown together (`ftma.Fleet`).
#[pyclass(module = "ftma._ftma")]
pub struct Fleet {
    batch: Batch,
    ic: AircraftIc,
}

impl Fleet {
    /// Every instance at `state`, instance `i` numbered `i` (its random numbers' key).
    fn fill(batch: &mut Batch, state: &[f32]) {
        for i in 0..batch.n {
            batch.set_lane_state(i, state);
            batch.set(b::INSTANCE, i, i as f32);
        }
    }

    /// The single readable slot of `prop`.
    fn readable(&self, prop: &str) -> PyResult<Slot> {
        self.batch.model.slot(prop).ok_or_else(|| PyKeyError::new_err(format!("unknown property: {prop}")))
    }

    /// `values` as `n` finite float32 numbers for `prop` (see [`finite_values`]).
    fn values(&self, prop: &str, values: &Bound<'_, PyAny>) -> PyResult<Vec<f32>> {
        Ok(finite_values(prop, values, self.batch.n)?.into_iter().map(|x| x as f32).collect())
    }
}

#[pymethods]
impl Fleet {
    /// `Fleet(aircraft, n, jsbsim_root=None, backend="cpu")`: `n` instances of `aircraft` (a
    /// name under the JSBSim root, default `$JSBSIM_ROOT` or the jsbsim package's, or a path
    /// to an aircraft XML file), each started untrimmed at 8,000 ft / Mach 0.6 with its
    /// engines running (call `trim` for a trimmed start).
    #[new]
    #[pyo3(signature = (aircraft, n, jsbsim_root=None, backend="cpu"))]
    fn new(py: Python<'_>, aircraft: String, n: usize, jsbsim_root: Option<PathBuf>, backend: &str) -> PyResult<Self> {
        if backend != "cpu" {
            return Err(PyValueError::new_err(format!("backend {backend:?}: this build has the CPU executor only (\"cpu\")")));
        }
        if n == 0 {
            return Err(PyValueError::new_err("n must be at least 1"));
        }
        let ic = AircraftIc { jsbsim_root, ..AircraftIc::level(aircraft, 8000.0, 0.6) };
        let batch = py
            .allow_threads(|| {
                pool::run(|| -> Result<Batch, ftma::Error> {
                    let (one, _) = ftma::commands::aircraft_start::start(&ic, TrimChoice::None)?;
                    let mut batch = Batch::new(one.model.clone(), n);
                    Self::fill(&mut batch, &one.lane_state(0));
                    Ok(batch)
                })
            })?
            .map_err(py_err)?;
        Ok(Fleet { batch, ic })
    }

    /// Trims one instance at `altitude_ft` (ft) and `mach` (or `vc_kts`, calibrated kt), on a
    /// flight path of `gamma_deg` (deg, default 0), with `init_props` ({name: value}, set
    /// before the trim), `mode` "full" (default), "longitudinal" or "none" (the start, engines
    /// running, untrimmed), and puts every instance in that state. Returns the trim's result
    /// (α, controls, thrust, residuals) as a dict; raises RuntimeError if it does not
    /// converge (the fleet is then unchanged).
    #[pyo3(signature = (altitude_ft=8000.0, mach=None, vc_kts=None, gamma_deg=0.0, mode="full", init_props=None))]
    #[allow(clippy::too_many_arguments)]
    fn trim<'py>(
        &mut self,
        py: Python<'py>,
        altitude_ft: f32,
        mach: Option<f32>,
        vc_kts: Option<f32>,
        gamma_deg: f32,
        mode: &str,
        init_props: Option<std::collections::BTreeMap<String, f64>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let choice = match mode {
            "full" => TrimChoice::Full,
            "longitudinal" => TrimChoice::Longitudinal,
            "none" => TrimChoice::None,
            other => return Err(PyValueError::new_err(format!("mode {other:?}: expected \"full\", \"longitudinal\" or \"none\""))),
        };
        if mach.is_some() && vc_kts.is_some() {
            return Err(PyValueError::new_err("give mach or vc_kts, not both"));
        }
        let ic = AircraftIc {
            altitude_ft,
            mach: if vc_kts.is_some() { None } else { Some(mach.unwrap_or(0.6)) },
            vc_kts,
            gamma_deg,
            init_prop: init_props.unwrap_or_default().into_iter().map(|(k, v)| format!("{k}={v}")).collect(),
            ..self.ic.clone()
        };
        let n = self.batch.n;
        let (batch, result) = py
            .allow_threads(|| {
                pool::run(|| -> Result<_, ftma::Error> {
                    let (one, result) = ftma::commands::aircraft_start::start(&ic, choice)?;
                    let mut batch = Batch::new(one.model.clone(), n);
                    Self::fill(&mut batch, &one.lane_state(0));
                    Ok((batch, result))
                })
            })?
            .map_err(py_err)?;
        self.batch = batch;
        let d = PyDict::new(py);
        if let Some(r) = result {
            d.set_item("mode", r.mode)?;
            d.set_item("alpha_deg", r.alpha_deg)?;
            d.set_item("beta_deg", r.beta_deg)?;
            d.set_item("theta_deg", r.theta_deg)?;
            d.set_item("phi_deg", r.phi_deg)?;
            d.set_item("throttle_cmd", r.throttle_cmd)?;
            d.set_item("throttle_pos", r.throttle_pos)?;
            d.set_item("elevator_cmd", r.elevator_cmd)?;
            d.set_item("pitch_trim_cmd", r.pitch_trim_cmd)?;
            d.set_item("aileron_cmd", r.aileron_cmd)?;
            d.set_item("rudder_cmd", r.rudder_cmd)?;
            d.set_item("thrust_lbs", r.thrust_lbs)?;
            d.set_item("weight_lbs", r.weight_lbs)?;
            d.set_item("residuals", r.residuals)?;
            d.set_item("iterations", r.iterations)?;
        }
        Ok(d)
    }

    /// The value of JSBSim property `prop` for every instance, as a float64 array of length
    /// `n` (the executor's float32 values, exactly).
    fn get<'py>(&self, py: Python<'py>, prop: &str) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let s = self.readable(prop)?;
        let v: Vec<f64> = (0..self.batch.n).map(|i| self.batch.get(s, i) as f64).collect();
        Ok(PyArray1::from_vec(py, v))
    }

    /// Sets JSBSim property `prop` (a bare indexed name is index 0, `name[*]` every index) to
    /// `values`: a number for every instance, or a float array of length `n`. Non-finite
    /// values, a wrong length or dtype, or an unknown or read-only property raise, and the
    /// fleet is unchanged.
    fn set(&mut self, prop: &str, values: &Bound<'_, PyAny>) -> PyResult<()> {
        let slots = ftma::fdm::inputs::writable_slots(&self.batch.model, prop).map_err(py_err)?;
        let v = self.values(prop, values)?;
        for s in slots {
            for (i, &x) in v.iter().enumerate() {
                self.batch.set(s, i, x);
            }
        }
        Ok(())
    }

    /// Flies every instance `frames` frames (of 1/120 s) ahead, without the GIL.
    #[pyo3(signature = (frames=1))]
    fn step(&mut self, py: Python<'_>, frames: usize) -> PyResult<()> {
        let batch = &mut self.batch;
        py.allow_threads(|| pool::run(|| batch.run(frames, Mode::RUN)))
    }

    /// Every instance's whole state (every slot, the executor's float32 values) as an
    /// `(n, slots)` float32 array: a copy, for `restore`.
    fn snapshot<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f32>>> {
        let flat: Vec<f32> = (0..self.batch.n).flat_map(|i| self.batch.lane_state(i)).collect();
        matrix(py, flat, self.batch.n, self.batch.model.n_slots())
    }

    /// Puts the instances back in the state of `snapshot` (from `snapshot()` of a fleet of
    /// the same aircraft and size): all of them, or those where the boolean array `mask` (of
    /// length `n`) is true. A snapshot of another shape or dtype, or a bad mask, raises and
    /// changes nothing.
    #[pyo3(signature = (snapshot, mask=None))]
    fn restore(&mut self, snapshot: &Bound<'_, PyAny>, mask: Option<&Bound<'_, PyAny>>) -> PyResult<()> {
        let (n, slots) = (self.batch.n, self.batch.model.n_slots());
        let snap: PyReadonlyArray2<'_, f32> =
            snapshot.extract().map_err(|_| PyTypeError::new_err("snapshot: expected the float32 (n, slots) array snapshot() returns"))?;
        let a = snap.as_array();
        if a.shape() != [n, slots] {
            return Err(PyValueError::new_err(format!("snapshot: shape {:?}, this fleet's is [{n}, {slots}]", a.shape())));
        }
        let keep: Vec<bool> = match mask {
            None => vec![true; n],
            Some(m) => {
                let m: PyReadonlyArray1<'_, bool> = m.extract().map_err(|_| PyTypeError::new_err("mask: expected a 1-D boolean array"))?;
                let m = m.as_array().to_vec();
                if m.len() != n {
                    return Err(PyValueError::new_err(format!("mask: {} values for a fleet of {n}", m.len())));
                }
                m
            }
        };
        for (i, _) in keep.iter().enumerate().filter(|(_, &k)| k) {
            let row: Vec<f32> = a.row(i).to_vec();
            self.batch.set_lane_state(i, &row);
        }
        Ok(())
    }

    /// The instances whose state is no longer finite.
    fn diverged(&self) -> Vec<usize> {
        self.batch.diverged()
    }

    /// Every public property's name, in slot order.
    fn properties(&self) -> Vec<String> {
        self.batch.model.slots.iter().filter(|s| s.public).map(|s| s.name.clone()).collect()
    }

    /// The number of instances.
    #[getter]
    fn n(&self) -> usize {
        self.batch.n
    }

    /// The frame's time step (s): 1/120.
    #[getter]
    fn dt(&self) -> f64 {
        DT as f64
    }

    fn __len__(&self) -> usize {
        self.batch.n
    }

    fn __repr__(&self) -> String {
        format!("Fleet({:?}, n={})", self.ic.aircraft, self.batch.n)
    }
}
