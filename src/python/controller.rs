//! `Command` and `Controller`.

use super::*;
use crate::controller::Memberships;
use crate::scan::as_points;
use crate::{Command, Controller};
use numpy::{PyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

/// The command of one cycle (`docs/ALGORITHM.md`, "Command and explain()"): robot frame, SI
/// units.
#[pyclass(
    name = "Command",
    module = "fuzzyavoid._core",
    frozen,
    get_all,
    skip_from_py_object
)]
#[derive(Clone)]
pub struct PyCommand {
    /// Forward velocity \[m/s\].
    pub vx: f64,
    /// Leftward velocity \[m/s\].
    pub vy: f64,
    /// Turn rate \[rad/s\].
    pub omega: f64,
    /// Travel direction phi_out \[rad\].
    pub heading: f64,
    /// Speed v_out \[m/s\].
    pub speed: f64,
    /// Rotation phi_ori \[rad\].
    pub turn: f64,
    /// Whether the gate was open.
    pub gate_open: bool,
    /// Number of movable gaps.
    pub gaps: usize,
    /// The braking bound on the speed along the chosen direction \[m/s\] (inf: none).
    pub speed_limit: f64,
    /// The fraction of the command the governor kept, in \[0, 1\].
    pub scale: f64,
    /// What the governor did: "none", "blind", "scaled" or "stopped".
    pub intervention: &'static str,
    /// The footprint's clearance to the nearest scan point \[m\] (inf when not computed).
    pub clearance: f64,
    /// Whether D12's escape replaced the translation (a moving body would have been met).
    pub escaping: bool,
}

impl From<Command> for PyCommand {
    fn from(c: Command) -> Self {
        PyCommand {
            vx: c.vx,
            vy: c.vy,
            omega: c.omega,
            heading: c.heading,
            speed: c.speed,
            turn: c.turn,
            gate_open: c.gate_open,
            gaps: c.gaps,
            speed_limit: c.safety.speed_limit,
            scale: c.safety.scale,
            intervention: c.safety.intervention.as_str(),
            clearance: c.safety.clearance,
            escaping: c.safety.escaping,
        }
    }
}

#[pymethods]
impl PyCommand {
    /// The fields as a dict.
    fn as_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("vx", self.vx)?;
        d.set_item("vy", self.vy)?;
        d.set_item("omega", self.omega)?;
        d.set_item("heading", self.heading)?;
        d.set_item("speed", self.speed)?;
        d.set_item("turn", self.turn)?;
        d.set_item("gate_open", self.gate_open)?;
        d.set_item("gaps", self.gaps)?;
        d.set_item("speed_limit", self.speed_limit)?;
        d.set_item("scale", self.scale)?;
        d.set_item("intervention", self.intervention)?;
        d.set_item("clearance", self.clearance)?;
        d.set_item("escaping", self.escaping)?;
        Ok(d)
    }
    fn __repr__(&self) -> String {
        format!(
            "Command(vx={:.4}, vy={:.4}, omega={:.4}, heading={:.4}, speed={:.4}, turn={:.4}, gate_open={}, gaps={})",
            self.vx, self.vy, self.omega, self.heading, self.speed, self.turn,
            if self.gate_open { "True" } else { "False" }, self.gaps
        )
    }
}

pub(crate) fn memberships_dict<'py>(
    py: Python<'py>,
    phi: &[f64],
    m: &Memberships,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("phi", PyArray1::from_slice(py, phi))?;
    for (k, v) in [
        ("t_mu_O", &m.t_mu_o),
        ("t_mu_G", &m.t_mu_g),
        ("t_mu_mix", &m.t_mu_mix),
        ("r_mu_M", &m.r_mu_m),
        ("r_mu_E", &m.r_mu_e),
        ("r_mu_O", &m.r_mu_o),
        ("r_mu_G", &m.r_mu_g),
        ("r_mu_mix", &m.r_mu_mix),
        ("w_E", &m.w_e),
    ] {
        d.set_item(k, PyArray1::from_slice(py, v))?;
    }
    d.set_item("waypoint", m.waypoint.map(|w| (w[0], w[1])))?;
    Ok(d)
}

/// The reactive controller (paper section 3; `docs/ALGORITHM.md`).
#[pyclass(name = "Controller", module = "fuzzyavoid._core")]
pub struct PyController {
    pub(crate) inner: Controller,
}

#[pymethods]
impl PyController {
    /// `Controller(footprint, params=Params(), safety=Safety())`.
    #[new]
    #[pyo3(signature = (footprint, params=None, safety=None))]
    fn new(
        #[pyo3(from_py_with = a_footprint)] footprint: PyRef<'_, PyFootprint>,
        #[pyo3(from_py_with = a_params)] params: Option<PyRef<'_, PyParams>>,
        #[pyo3(from_py_with = a_safety)] safety: Option<PyRef<'_, safety::PySafety>>,
    ) -> PyResult<Self> {
        let p = params.map(|p| p.inner).unwrap_or_default();
        let s = safety.map(|s| s.inner).unwrap_or_default();
        Ok(PyController {
            inner: Controller::with_safety(footprint.inner.clone(), p, s).map_err(value_error)?,
        })
    }

    /// The safety stages in force.
    fn safety(&self) -> safety::PySafety {
        safety::PySafety {
            inner: *self.inner.safety(),
        }
    }

    /// How often and how much the governor intervened since the controller was made or reset
    /// (dict: cycles, intervened, blind, stopped, reduction, min_scale).
    fn interventions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        safety::interventions_dict(py, &self.inner.interventions())
    }

    /// One cycle: `points` an (M, 2) array of obstacle points (robot frame), `goal` (x, y) in
    /// the robot frame; `full_circle` says whether the points cover 360 degrees.
    #[pyo3(signature = (points, goal, full_circle=true, velocity=None))]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        points: &Bound<'py, PyAny>,
        goal: &Bound<'py, PyAny>,
        #[pyo3(from_py_with = a_full_circle)] full_circle: bool,
        velocity: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<PyCommand> {
        let goal = pair(goal, "goal")?;
        let velocity = opt_velocity(velocity)?;
        let ctrl = &mut self.inner;
        with_points(py, points, |pts| {
            ctrl.step_points_moving(pts, goal, full_circle, velocity)
                .map(PyCommand::from)
                .map_err(value_error)
        })
    }

    /// One cycle on a LaserScan-style polar scan (ROS `sensor_msgs/LaserScan` fields);
    /// `mount` is the sensor pose (x, y, yaw) in the robot frame.
    #[pyo3(signature = (ranges, angle_min, angle_increment, goal, range_min=0.0, range_max=f64::INFINITY, mount=None, velocity=None))]
    #[allow(clippy::too_many_arguments)]
    fn step_scan<'py>(
        &mut self,
        py: Python<'py>,
        ranges: &Bound<'py, PyAny>,
        #[pyo3(from_py_with = a_angle_min)] angle_min: f64,
        #[pyo3(from_py_with = a_angle_increment)] angle_increment: f64,
        goal: &Bound<'py, PyAny>,
        #[pyo3(from_py_with = a_range_min)] range_min: f64,
        #[pyo3(from_py_with = a_range_max)] range_max: f64,
        mount: Option<&Bound<'py, PyAny>>,
        velocity: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<PyCommand> {
        let goal = pair(goal, "goal")?;
        let mount = mount.map(|m| triple(m, "mount")).transpose()?;
        let velocity = opt_velocity(velocity)?;
        let ctrl = &mut self.inner;
        let fields = [angle_min, angle_increment, range_min, range_max];
        with_scan(py, ranges, fields, mount, |scan| {
            ctrl.step_scan_moving(scan, goal, velocity)
                .map(PyCommand::from)
                .map_err(value_error)
        })
    }

    /// Run one cycle like `step` and return every membership function of it (dict of 1-D
    /// arrays on the grid: phi, t_mu_O, t_mu_G, t_mu_mix, r_mu_M, r_mu_E, r_mu_O, r_mu_G,
    /// r_mu_mix, w_E) plus `"command"` and `"safety"` (what the safety layer did this cycle:
    /// speed_limit, scale, intervention, clearance, escaping; and `"interventions"`, the counts
    /// so far).
    #[pyo3(signature = (points, goal, full_circle=true, velocity=None))]
    fn explain<'py>(
        &mut self,
        py: Python<'py>,
        points: &Bound<'py, PyAny>,
        goal: &Bound<'py, PyAny>,
        #[pyo3(from_py_with = a_full_circle)] full_circle: bool,
        velocity: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let cmd = self.step(py, points, goal, full_circle, velocity)?;
        let d = memberships_dict(py, self.inner.grid().phis(), self.inner.memberships())?;
        let sd = PyDict::new(py);
        sd.set_item("speed_limit", cmd.speed_limit)?;
        sd.set_item("scale", cmd.scale)?;
        sd.set_item("intervention", cmd.intervention)?;
        sd.set_item("clearance", cmd.clearance)?;
        sd.set_item("escaping", cmd.escaping)?;
        sd.set_item(
            "interventions",
            safety::interventions_dict(py, &self.inner.interventions())?,
        )?;
        d.set_item("command", cmd)?;
        d.set_item("safety", sd)?;
        Ok(d)
    }

    /// Many cycles in one call: `points[i]` (an (M_i, 2) array) with `goals[i]` (x, y), in
    /// order, on this controller (its memory carries from one cycle to the next). The arrays are
    /// borrowed without a copy where they are C-contiguous float64, and the GIL is released
    /// while the cycles run. Returns the list of commands.
    #[pyo3(signature = (points, goals, full_circle=true))]
    fn step_many<'py>(
        &mut self,
        py: Python<'py>,
        points: &Bound<'py, PyAny>,
        goals: &Bound<'py, PyAny>,
        #[pyo3(from_py_with = a_full_circle)] full_circle: bool,
    ) -> PyResult<Vec<PyCommand>> {
        let mut arrays = Vec::new();
        for (i, item) in points.try_iter()?.enumerate() {
            let item = item?;
            // fast path: a C-contiguous float64 (M, 2) array is borrowed as it is
            if let Ok(a) = item.extract::<PyReadonlyArray2<'py, f64>>() {
                if a.is_c_contiguous() && a.shape()[1] == 2 {
                    arrays.push(a);
                    continue;
                }
            }
            let conv = as_f64_array(py, &item, "points")?;
            let ndim: usize = conv.getattr("ndim")?.extract()?;
            let size: usize = conv.getattr("size")?.extract()?;
            let conv = if size == 0 {
                np_empty_points(py)?
            } else if ndim != 2 {
                let shape = conv.getattr("shape")?.repr()?;
                return Err(PyValueError::new_err(format!(
                    "points[{i}]: expected an (M, 2) array, got shape {shape}"
                )));
            } else {
                conv
            };
            let arr = conv.extract::<PyReadonlyArray2<'py, f64>>()?;
            if arr.shape()[1] != 2 {
                return Err(PyValueError::new_err(format!(
                    "points[{i}]: expected an (M, 2) array, got shape ({}, {})",
                    arr.shape()[0],
                    arr.shape()[1]
                )));
            }
            arrays.push(arr);
        }
        let mut goal_list = Vec::with_capacity(arrays.len());
        for g in goals.try_iter()? {
            goal_list.push(pair(&g?, "goals")?);
        }
        if goal_list.len() != arrays.len() {
            return Err(PyValueError::new_err(format!(
                "goals: {} goals for {} point arrays",
                goal_list.len(),
                arrays.len()
            )));
        }
        let mut slices = Vec::with_capacity(arrays.len());
        for a in &arrays {
            let flat = a
                .as_slice()
                .map_err(|e| PyValueError::new_err(format!("points: {e}")))?;
            slices.push(as_points(flat).map_err(value_error)?);
        }
        let ctrl = &mut self.inner;
        let out: Vec<crate::Result<Command>> = py.detach(|| {
            slices
                .iter()
                .zip(&goal_list)
                .map(|(pts, &g)| ctrl.step_points(pts, g, full_circle))
                .collect()
        });
        out.into_iter()
            .map(|r| r.map(PyCommand::from).map_err(value_error))
            .collect()
    }

    /// The membership functions of the last cycle (same keys as `explain`, without "command").
    fn memberships<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        memberships_dict(py, self.inner.grid().phis(), self.inner.memberships())
    }

    /// The movable gaps of the last cycle as a list of dicts (a, b, width, center, direction).
    fn movable_gaps<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let out = PyList::empty(py);
        for g in self.inner.movable_gaps() {
            let d = PyDict::new(py);
            d.set_item("a", (g.a[0], g.a[1]))?;
            d.set_item("b", (g.b[0], g.b[1]))?;
            d.set_item("width", g.width)?;
            d.set_item("center", (g.center[0], g.center[1]))?;
            d.set_item("direction", g.direction)?;
            out.append(d)?;
        }
        Ok(out)
    }

    /// Bodies that move for the safety governor (as `Governor.set_movers`: an (M, 5)
    /// array-like of x, y [m], vx, vy [m/s], radius [m], robot frame), from the next cycle on.
    fn set_movers(&mut self, py: Python<'_>, movers: &Bound<'_, PyAny>) -> PyResult<()> {
        let m = super::movers_arg(py, movers)?;
        self.inner.set_movers(&m).map_err(value_error)
    }

    /// Forget the default mode's memory of past cycles (the kept heading).
    fn reset(&mut self) {
        self.inner.reset()
    }

    /// Replace the footprint (cheap: for arms that move while driving).
    fn set_footprint(
        &mut self,
        #[pyo3(from_py_with = a_footprint)] footprint: PyRef<'_, PyFootprint>,
    ) -> PyResult<()> {
        self.inner
            .set_footprint(&footprint.inner)
            .map_err(value_error)
    }

    /// Move arm `index` of the current footprint to `angle` \[rad\].
    fn set_arm_angle(
        &mut self,
        #[pyo3(from_py_with = index_arg)] index: usize,
        #[pyo3(from_py_with = a_arm_angle)] angle: f64,
    ) -> PyResult<()> {
        self.inner.set_arm_angle(index, angle).map_err(value_error)
    }

    /// As `set_arm_angle`, the angle in degrees.
    fn set_arm_angle_deg(
        &mut self,
        #[pyo3(from_py_with = index_arg)] index: usize,
        #[pyo3(from_py_with = a_arm_angle_deg)] angle_deg: f64,
    ) -> PyResult<()> {
        crate::error::finite("angle_deg", angle_deg).map_err(value_error)?;
        self.set_arm_angle(index, angle_deg.to_radians())
    }

    /// Have the fuzzy rules keep `safe_distance` [m] (at most the configured `d_s`; `None`:
    /// the configured one again) while the safety layer keeps the configured one: for a
    /// navigator of one's own that squeezes through a passage narrower than `w + 2 d_s`.
    #[pyo3(signature = (safe_distance))]
    fn set_rules_safe_distance(&mut self, safe_distance: Option<f64>) -> PyResult<()> {
        self.inner
            .set_rules_safe_distance(safe_distance)
            .map_err(value_error)
    }

    /// The safe distance `d_s` [m] the fuzzy rules keep (see `set_rules_safe_distance`).
    #[getter]
    fn rules_safe_distance(&self) -> f64 {
        self.inner.rules_safe_distance()
    }

    /// The footprint in use.
    #[getter]
    fn footprint(&self) -> PyFootprint {
        PyFootprint {
            inner: self.inner.footprint().clone(),
        }
    }

    /// The parameters.
    #[getter]
    fn params(&self) -> PyParams {
        PyParams {
            inner: *self.inner.params(),
        }
    }

    /// The direction grid phi_k \[rad\].
    #[getter]
    fn phi<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.inner.grid().phis())
    }

    /// Grid values of the footprint: dict with w_min, w_max, phi_star, contour_max and the
    /// arrays contour (l_R) and width (w_R).
    fn footprint_tables<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let t = self.inner.tables();
        let d = PyDict::new(py);
        d.set_item("w_min", t.w_min)?;
        d.set_item("w_max", t.w_max)?;
        d.set_item("phi_star", t.phi_star)?;
        d.set_item("contour_max", t.contour_max)?;
        d.set_item("contour", PyArray1::from_slice(py, &t.contour))?;
        d.set_item("width", PyArray1::from_slice(py, &t.width))?;
        Ok(d)
    }
}
