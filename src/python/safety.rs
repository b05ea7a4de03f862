//! Python binding of the safety layer (`fuzzyavoid._core.Safety`, `fuzzyavoid._core.Governor`):
//! argument conversion only.

use super::{
    a_footprint_req, a_range_max, a_range_min, bool_arg, int_arg, named_args, real_arg, triple,
    value_error, with_points, with_scan,
};
use crate::safety::{
    Governed, Governor, GovernorConfig, Interventions, MotionLimits, SafetyConfig,
};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The defaults of the settings (`GovernorConfig::DEFAULT`). The signatures below write them out
/// as numbers, so that Python shows them; these checks keep the two the same at compile time.
const D: GovernorConfig = GovernorConfig::DEFAULT;
const _: () = assert!(D.safe_distance == 0.2 && D.margin == 0.005 && D.latency == 0.0);
const _: () = assert!(D.limits.a_max == 0.5 && D.limits.dt == 0.1);
const _: () = assert!(D.limits.alpha_max == 1.0471975511965976);
const _: () = assert!(D.sectors == 36 && D.blind_time == 0.5);
const _: () = assert!(D.blind_half_angle == 1.0471975511965976);

named_args! {
    g_governor: bool_arg -> bool = "governor";
    g_window: bool_arg -> bool = "window";
    g_braking: bool_arg -> bool = "braking";
    g_safe_distance: real_arg -> f64 = "safe_distance";
    g_margin: real_arg -> f64 = "margin";
    g_a_max: real_arg -> f64 = "a_max";
    g_alpha_max: real_arg -> f64 = "alpha_max";
    g_dt: real_arg -> f64 = "dt";
    g_latency: real_arg -> f64 = "latency";
    g_sectors: int_arg -> i64 = "sectors";
    g_blind_time: real_arg -> f64 = "blind_time";
    g_blind_half_angle: real_arg -> f64 = "blind_half_angle";
    g_angle_min: real_arg -> f64 = "angle_min";
    g_angle_increment: real_arg -> f64 = "angle_increment";
}

#[allow(clippy::too_many_arguments)]
fn settings(
    safe_distance: f64,
    margin: f64,
    a_max: f64,
    alpha_max: f64,
    dt: f64,
    latency: f64,
    sectors: i64,
    blind_time: f64,
    blind_half_angle: f64,
) -> PyResult<GovernorConfig> {
    if sectors < 0 {
        return Err(PyValueError::new_err(format!(
            "sectors: must be in 4..=3600, got {sectors}"
        )));
    }
    let cfg = GovernorConfig {
        safe_distance,
        margin,
        limits: MotionLimits {
            a_max,
            alpha_max,
            dt,
        },
        latency,
        sectors: sectors as usize,
        blind_time,
        blind_half_angle,
    };
    cfg.validate().map_err(value_error)?;
    Ok(cfg)
}

/// Which safety stages a controller runs after its fuzzy command, and their settings (SI
/// units, radians). `Safety()` is the default (all on), `Safety.off()` the paper's command as
/// computed.
#[pyclass(
    name = "Safety",
    module = "fuzzyavoid._core",
    frozen,
    skip_from_py_object
)]
#[derive(Clone)]
pub struct PySafety {
    pub(crate) inner: SafetyConfig,
}

#[pymethods]
impl PySafety {
    #[new]
    #[pyo3(signature = (*, governor=true, window=true, braking=true, margin=0.005, a_max=0.5,
                        alpha_max=1.0471975511965976, dt=0.1, latency=0.0, sectors=36,
                        blind_time=0.5, blind_half_angle=1.0471975511965976))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        #[pyo3(from_py_with = g_governor)] governor: bool,
        #[pyo3(from_py_with = g_window)] window: bool,
        #[pyo3(from_py_with = g_braking)] braking: bool,
        #[pyo3(from_py_with = g_margin)] margin: f64,
        #[pyo3(from_py_with = g_a_max)] a_max: f64,
        #[pyo3(from_py_with = g_alpha_max)] alpha_max: f64,
        #[pyo3(from_py_with = g_dt)] dt: f64,
        #[pyo3(from_py_with = g_latency)] latency: f64,
        #[pyo3(from_py_with = g_sectors)] sectors: i64,
        #[pyo3(from_py_with = g_blind_time)] blind_time: f64,
        #[pyo3(from_py_with = g_blind_half_angle)] blind_half_angle: f64,
    ) -> PyResult<Self> {
        let settings = settings(
            D.safe_distance,
            margin,
            a_max,
            alpha_max,
            dt,
            latency,
            sectors,
            blind_time,
            blind_half_angle,
        )?;
        Ok(PySafety {
            inner: SafetyConfig {
                governor,
                window,
                braking,
                settings,
            },
        })
    }

    /// Every stage off.
    #[staticmethod]
    fn off() -> Self {
        PySafety {
            inner: SafetyConfig::OFF,
        }
    }

    /// The settings as a dict.
    fn as_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        safety_dict(py, &self.inner)
    }

    fn __repr__(&self) -> String {
        let s = &self.inner;
        let t = |b: bool| if b { "True" } else { "False" };
        format!(
            "Safety(governor={}, window={}, braking={}, margin={}, latency={}, blind_time={})",
            t(s.governor),
            t(s.window),
            t(s.braking),
            s.settings.margin,
            s.settings.latency,
            s.settings.blind_time
        )
    }
}

pub(crate) fn interventions_dict<'py>(
    py: Python<'py>,
    s: &Interventions,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("cycles", s.cycles)?;
    d.set_item("intervened", s.intervened)?;
    d.set_item("blind", s.blind)?;
    d.set_item("stopped", s.stopped)?;
    d.set_item("reduction", s.reduction)?;
    d.set_item("min_scale", if s.cycles == 0 { 1.0 } else { s.min_scale })?;
    Ok(d)
}

fn governed_dict<'py>(py: Python<'py>, g: &Governed) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("vx", g.vx)?;
    d.set_item("vy", g.vy)?;
    d.set_item("omega", g.omega)?;
    d.set_item("scale", g.scale)?;
    d.set_item("intervention", g.intervention.as_str())?;
    d.set_item("clearance", g.clearance)?;
    Ok(d)
}

/// The last-line safety governor, usable on its own around any command (SI units, radians;
/// velocities `(vx, vy, omega)` in the robot frame).
#[pyclass(name = "Governor", module = "fuzzyavoid._core")]
pub struct PyGovernor {
    inner: Governor,
}

#[pymethods]
impl PyGovernor {
    #[new]
    #[pyo3(signature = (footprint, *, safe_distance=0.2, margin=0.005, a_max=0.5,
                        alpha_max=1.0471975511965976, dt=0.1, latency=0.0, sectors=36,
                        blind_time=0.5, blind_half_angle=1.0471975511965976))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        #[pyo3(from_py_with = a_footprint_req)] footprint: PyRef<'_, super::PyFootprint>,
        #[pyo3(from_py_with = g_safe_distance)] safe_distance: f64,
        #[pyo3(from_py_with = g_margin)] margin: f64,
        #[pyo3(from_py_with = g_a_max)] a_max: f64,
        #[pyo3(from_py_with = g_alpha_max)] alpha_max: f64,
        #[pyo3(from_py_with = g_dt)] dt: f64,
        #[pyo3(from_py_with = g_latency)] latency: f64,
        #[pyo3(from_py_with = g_sectors)] sectors: i64,
        #[pyo3(from_py_with = g_blind_time)] blind_time: f64,
        #[pyo3(from_py_with = g_blind_half_angle)] blind_half_angle: f64,
    ) -> PyResult<Self> {
        let cfg = settings(
            safe_distance,
            margin,
            a_max,
            alpha_max,
            dt,
            latency,
            sectors,
            blind_time,
            blind_half_angle,
        )?;
        Ok(PyGovernor {
            inner: Governor::new(&footprint.inner, cfg).map_err(value_error)?,
        })
    }

    /// Govern `command` (vx, vy, omega) against obstacle `points` ((M, 2), robot frame);
    /// `velocity` is the base's present velocity (None: the last governed command). Returns a
    /// dict: vx, vy, omega, scale, intervention, clearance.
    #[pyo3(signature = (points, command, velocity=None))]
    fn govern<'py>(
        &mut self,
        py: Python<'py>,
        points: &Bound<'py, PyAny>,
        command: &Bound<'py, PyAny>,
        velocity: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let command = triple(command, "command")?;
        let velocity = velocity.map(|v| triple(v, "velocity")).transpose()?;
        let gov = &mut self.inner;
        let g = with_points(py, points, |pts| {
            gov.govern_points(pts, command, velocity)
                .map_err(value_error)
        })?;
        governed_dict(py, &g)
    }

    /// Govern `command` against a LaserScan-style polar scan (REP 117 meanings of NaN and
    /// +-inf; see `Controller.step_scan`).
    #[pyo3(signature = (ranges, angle_min, angle_increment, command, velocity=None,
                        range_min=0.0, range_max=f64::INFINITY, mount=None))]
    #[allow(clippy::too_many_arguments)]
    fn govern_scan<'py>(
        &mut self,
        py: Python<'py>,
        ranges: &Bound<'py, PyAny>,
        #[pyo3(from_py_with = g_angle_min)] angle_min: f64,
        #[pyo3(from_py_with = g_angle_increment)] angle_increment: f64,
        command: &Bound<'py, PyAny>,
        velocity: Option<&Bound<'py, PyAny>>,
        #[pyo3(from_py_with = a_range_min)] range_min: f64,
        #[pyo3(from_py_with = a_range_max)] range_max: f64,
        mount: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let command = triple(command, "command")?;
        let velocity = velocity.map(|v| triple(v, "velocity")).transpose()?;
        let mount = mount.map(|m| triple(m, "mount")).transpose()?;
        let gov = &mut self.inner;
        let fields = [angle_min, angle_increment, range_min, range_max];
        let g = with_scan(py, ranges, fields, mount, |scan| {
            gov.govern_scan(scan, command, velocity)
                .map_err(value_error)
        })?;
        governed_dict(py, &g)
    }

    /// How often and how much it intervened: cycles, intervened, blind, stopped, reduction
    /// (sum of 1 - scale), min_scale.
    fn interventions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        interventions_dict(py, &self.inner.stats())
    }

    /// Bodies that move (tracked people), an (M, 5) array-like of x, y [m], vx, vy [m/s]
    /// (over the ground, robot frame of this cycle) and radius [m]: each is kept clear of
    /// where it will be at each moment of the stopping trajectory, from the next command on,
    /// until set again (an empty list: none). ValueError `movers` for a non-finite value or a
    /// negative radius, a wrong shape; TypeError for what is not numbers.
    fn set_movers(&mut self, py: Python<'_>, movers: &Bound<'_, PyAny>) -> PyResult<()> {
        let m = super::movers_arg(py, movers)?;
        self.inner.set_movers(&m).map_err(value_error)
    }

    /// Forget blind times, the last command and the statistics.
    fn reset(&mut self) {
        self.inner.reset();
    }
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PySafety>()?;
    m.add_class::<PyGovernor>()?;
    Ok(())
}

/// The safety settings as a dict: the switches, the governor's settings, the base's limits.
pub(super) fn safety_dict<'py>(py: Python<'py>, s: &SafetyConfig) -> PyResult<Bound<'py, PyDict>> {
    let g = &s.settings;
    let d = PyDict::new(py);
    d.set_item("governor", s.governor)?;
    d.set_item("window", s.window)?;
    d.set_item("braking", s.braking)?;
    d.set_item("margin", g.margin)?;
    d.set_item("a_max", g.limits.a_max)?;
    d.set_item("alpha_max", g.limits.alpha_max)?;
    d.set_item("dt", g.limits.dt)?;
    d.set_item("latency", g.latency)?;
    d.set_item("sectors", g.sectors)?;
    d.set_item("blind_time", g.blind_time)?;
    d.set_item("blind_half_angle", g.blind_half_angle)?;
    Ok(d)
}
