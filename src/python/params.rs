//! `Params`: the controller's parameters.

use super::*;
use crate::params::{Mode, Params};
use crate::Error;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Controller parameters (paper sections 3.1, 3.2; the two modes: `docs/ALGORITHM.md`); radians
/// and SI units.
#[pyclass(
    name = "Params",
    module = "fuzzyavoid._core",
    frozen,
    skip_from_py_object
)]
#[derive(Clone)]
pub struct PyParams {
    pub(crate) inner: Params,
}

#[pymethods]
impl PyParams {
    /// Every field has the paper's default. The keyword-only switches `travel_distance` (D1),
    /// `gap_normal` (D2), `fast_turn` (D3) and `rotation_check` (D4) override the default
    /// mode's departures (`None`: the mode's choice; all are off in paper mode);
    /// `turn_saturation` \[rad\] and `check_horizon` \[s\] tune D3 and D4.
    #[new]
    #[pyo3(signature = (safe_distance=0.2, t_threshold=2.0, r_threshold=2.0, t_eta=0.2, r_eta=0.2,
                        v_max=0.5, omega_max=std::f64::consts::PI / 3.0, rotation=true,
                        directions=720, mode=String::from("default"), *, travel_distance=None, gap_normal=None,
                        fast_turn=None, rotation_check=None, gap_subgoal=None, target_horizon=None, commit=None, close_gaps=None, dead_band=None,
                        just_in_time=None, range_median=None, evade=None,
                        turn_saturation=std::f64::consts::PI / 3.0, check_horizon=0.5, commit_band=0.02,
                        dead_band_angle=std::f64::consts::PI / 12.0))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        #[pyo3(from_py_with = a_safe_distance)] safe_distance: f64,
        #[pyo3(from_py_with = a_t_threshold)] t_threshold: f64,
        #[pyo3(from_py_with = a_r_threshold)] r_threshold: f64,
        #[pyo3(from_py_with = a_t_eta)] t_eta: f64,
        #[pyo3(from_py_with = a_r_eta)] r_eta: f64,
        #[pyo3(from_py_with = a_v_max)] v_max: f64,
        #[pyo3(from_py_with = a_omega_max)] omega_max: f64,
        #[pyo3(from_py_with = a_rotation)] rotation: bool,
        #[pyo3(from_py_with = a_directions)] directions: i64,
        #[pyo3(from_py_with = a_mode)] mode: String,
        #[pyo3(from_py_with = a_travel_distance)] travel_distance: Option<bool>,
        #[pyo3(from_py_with = a_gap_normal)] gap_normal: Option<bool>,
        #[pyo3(from_py_with = a_fast_turn)] fast_turn: Option<bool>,
        #[pyo3(from_py_with = a_rotation_check)] rotation_check: Option<bool>,
        #[pyo3(from_py_with = a_gap_subgoal)] gap_subgoal: Option<bool>,
        #[pyo3(from_py_with = a_target_horizon)] target_horizon: Option<bool>,
        #[pyo3(from_py_with = a_commit)] commit: Option<bool>,
        #[pyo3(from_py_with = a_close_gaps)] close_gaps: Option<bool>,
        #[pyo3(from_py_with = a_dead_band)] dead_band: Option<bool>,
        #[pyo3(from_py_with = a_just_in_time)] just_in_time: Option<bool>,
        #[pyo3(from_py_with = a_range_median)] range_median: Option<bool>,
        #[pyo3(from_py_with = a_evade)] evade: Option<bool>,
        #[pyo3(from_py_with = a_turn_saturation)] turn_saturation: f64,
        #[pyo3(from_py_with = a_check_horizon)] check_horizon: f64,
        #[pyo3(from_py_with = a_commit_band)] commit_band: f64,
        #[pyo3(from_py_with = a_dead_band_angle)] dead_band_angle: f64,
    ) -> PyResult<Self> {
        let mode: Mode = mode.parse().map_err(value_error)?;
        let Ok(n_dirs) = usize::try_from(directions) else {
            return Err(PyValueError::new_err(format!(
                "directions: must be a multiple of 4 >= 8, got {directions}"
            )));
        };
        let mut p = Params {
            safe_distance,
            t_threshold,
            r_threshold,
            t_eta,
            r_eta,
            v_max,
            omega_max,
            rotation,
            directions: n_dirs,
            mode,
            turn_saturation,
            check_horizon,
            commit_band,
            dead_band: dead_band_angle,
            ..Params::default()
        };
        let d = &mut p.departures;
        for (slot, v) in [
            (&mut d.travel_distance, travel_distance),
            (&mut d.gap_normal, gap_normal),
            (&mut d.fast_turn, fast_turn),
            (&mut d.rotation_check, rotation_check),
            (&mut d.gap_subgoal, gap_subgoal),
            (&mut d.target_horizon, target_horizon),
            (&mut d.commit, commit),
            (&mut d.close_gaps, close_gaps),
            (&mut d.dead_band, dead_band),
            (&mut d.just_in_time, just_in_time),
            (&mut d.range_median, range_median),
            (&mut d.evade, evade),
        ] {
            if let Some(v) = v {
                *slot = v;
            }
        }
        // the Rust field `dead_band` is the keyword `dead_band_angle` here (`dead_band` is D9's
        // switch)
        p.validate().map_err(|e| match e.argument() {
            "dead_band" => value_error(Error::invalid(
                "dead_band_angle",
                e.to_string().trim_start_matches("dead_band: "),
            )),
            _ => value_error(e),
        })?;
        Ok(PyParams { inner: p })
    }

    /// `d_s` \[m\].
    #[getter]
    fn safe_distance(&self) -> f64 {
        self.inner.safe_distance
    }
    /// `t_l_th` \[m\].
    #[getter]
    fn t_threshold(&self) -> f64 {
        self.inner.t_threshold
    }
    /// `r_l_th` \[m\].
    #[getter]
    fn r_threshold(&self) -> f64 {
        self.inner.r_threshold
    }
    /// `t_eta`.
    #[getter]
    fn t_eta(&self) -> f64 {
        self.inner.t_eta
    }
    /// `r_eta`.
    #[getter]
    fn r_eta(&self) -> f64 {
        self.inner.r_eta
    }
    /// Maximum speed \[m/s\].
    #[getter]
    fn v_max(&self) -> f64 {
        self.inner.v_max
    }
    /// Maximum turn rate \[rad/s\].
    #[getter]
    fn omega_max(&self) -> f64 {
        self.inner.omega_max
    }
    /// Rotational control on.
    #[getter]
    fn rotation(&self) -> bool {
        self.inner.rotation
    }
    /// Number of direction bins N.
    #[getter]
    fn directions(&self) -> usize {
        self.inner.directions
    }
    /// `"default"` or `"paper"`.
    #[getter]
    fn mode(&self) -> &'static str {
        self.inner.mode.as_str()
    }
    /// Departure switches in force (all false in paper mode).
    #[getter]
    fn departures<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = self.inner.active_departures();
        let out = PyDict::new(py);
        for (name, on) in d.switches() {
            out.set_item(name, on)?;
        }
        Ok(out)
    }
    fn __repr__(&self) -> String {
        let p = &self.inner;
        format!(
            "Params(safe_distance={}, t_threshold={}, r_threshold={}, t_eta={}, r_eta={}, v_max={}, omega_max={}, rotation={}, directions={}, mode={:?})",
            p.safe_distance, p.t_threshold, p.r_threshold, p.t_eta, p.r_eta, p.v_max, p.omega_max,
            if p.rotation { "True" } else { "False" }, p.directions, p.mode.as_str()
        )
    }
}
