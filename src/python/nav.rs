//! `Navigator`: the navigation layer and a controller together, for use without the simulator
//! (a ROS node): scan, pose (odometry), goal and time in, command out. Also the conversions of
//! a navigator's map and path that the `Simulator` shares.

use super::controller::PyCommand;
use super::safety::PySafety;
use super::*;
use crate::nav::{CellState, NavConfig, Navigator};
use crate::Controller;
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict};

/// The navigation layer around a controller (`docs/ALGORITHM.md`, "Navigation"): a rolling
/// map from the scans, a path planned on it, the controller steered to a carrot on the path,
/// recovery when progress stops. Poses, goals and the path are in the odometry (world) frame.
#[pyclass(name = "Navigator", module = "fuzzyavoid._core")]
pub struct PyNavigator {
    controller: Controller,
    nav: Navigator,
}

#[pymethods]
impl PyNavigator {
    /// `Navigator(footprint, params=Params(), safety=Safety(), navigation=None)`;
    /// `navigation` a dict of the `[navigation]` keys (`resolution`, `size`, `replan_period`,
    /// `lookahead`, `inflation`, `recovery`, `squeeze`), the defaults when `None`.
    #[new]
    #[pyo3(signature = (footprint, params=None, safety=None, navigation=None))]
    fn new(
        #[pyo3(from_py_with = a_footprint)] footprint: PyRef<'_, PyFootprint>,
        #[pyo3(from_py_with = a_params)] params: Option<PyRef<'_, PyParams>>,
        #[pyo3(from_py_with = a_safety)] safety: Option<PyRef<'_, PySafety>>,
        navigation: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let config = nav_config(navigation)?.unwrap_or(NavConfig::DEFAULT);
        let p = params.map(|p| p.inner).unwrap_or_default();
        let s = safety.map(|s| s.inner).unwrap_or_default();
        let controller =
            Controller::with_safety(footprint.inner.clone(), p, s).map_err(value_error)?;
        let nav = Navigator::for_controller(&controller, config)
            .map_err(|e| PyValueError::new_err(format!("navigation.{e}")))?;
        Ok(PyNavigator { controller, nav })
    }

    /// One cycle: the scan (ROS `sensor_msgs/LaserScan` fields, robot frame; `mount` the
    /// sensor pose in the robot frame) taken at `pose` (x, y [m], yaw [rad], odometry frame)
    /// at `time` [s] (non-decreasing); `goal` (x, y) in the odometry frame; `velocity` the
    /// base's odometry (vx, vy [m/s], omega [rad/s]) in the robot frame, `None`: the last
    /// command. Returns the command (robot frame).
    #[pyo3(signature = (ranges, angle_min, angle_increment, pose, goal, time, range_min=0.0,
                        range_max=f64::INFINITY, mount=None, velocity=None))]
    #[allow(clippy::too_many_arguments)]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        ranges: &Bound<'py, PyAny>,
        #[pyo3(from_py_with = a_angle_min)] angle_min: f64,
        #[pyo3(from_py_with = a_angle_increment)] angle_increment: f64,
        pose: &Bound<'py, PyAny>,
        goal: &Bound<'py, PyAny>,
        #[pyo3(from_py_with = a_time)] time: f64,
        #[pyo3(from_py_with = a_range_min)] range_min: f64,
        #[pyo3(from_py_with = a_range_max)] range_max: f64,
        mount: Option<&Bound<'py, PyAny>>,
        velocity: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<PyCommand> {
        let pose = triple(pose, "pose")?;
        let goal = pair(goal, "goal")?;
        let mount = mount.map(|m| triple(m, "mount")).transpose()?;
        let velocity = opt_velocity(velocity)?;
        let (ctrl, nav) = (&mut self.controller, &mut self.nav);
        let fields = [angle_min, angle_increment, range_min, range_max];
        with_scan(py, ranges, fields, mount, |scan| {
            nav.step(ctrl, pose, scan, time, goal, velocity)
                .map(PyCommand::from)
                .map_err(value_error)
        })
    }

    /// Bodies that move (as `Controller.set_movers`: an (M, 5) array-like of x, y [m],
    /// vx, vy [m/s], radius [m], robot frame of the next scan's pose), from the next cycle on:
    /// for its controller's safety governor and D12, and the map leaves out their returns.
    fn set_movers(&mut self, py: Python<'_>, movers: &Bound<'_, PyAny>) -> PyResult<()> {
        let m = super::movers_arg(py, movers)?;
        self.nav.set_movers(&m).map_err(value_error)?;
        self.controller.set_movers(&m).map_err(value_error)
    }

    /// The current path (odometry frame [m], shape (N, 2)); empty before the first plan or
    /// when none was found.
    fn path<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        path_array(py, &self.nav)
    }

    /// The point the controller was steered to in the last cycle (odometry frame [m]); `None`
    /// before the first.
    #[getter]
    fn carrot(&self) -> Option<(f64, f64)> {
        self.nav.carrot().map(|c| (c[0], c[1]))
    }

    /// "following", "backing_off", "unreachable" or "stuck" (the last two until a new goal).
    #[getter]
    fn state(&self) -> &'static str {
        self.nav.state().as_str()
    }

    /// Recoveries so far.
    #[getter]
    fn recoveries(&self) -> u32 {
        self.nav.recoveries()
    }

    /// The safe distance `d_s` [m] the controller's fuzzy rules keep now: the configured one,
    /// or `squeeze * d_s` after every other recovery until the robot has left the place (the
    /// safety layer keeps the configured one throughout).
    #[getter]
    fn rules_safe_distance(&self) -> f64 {
        self.controller.rules_safe_distance()
    }

    /// Move arm `index` of the footprint to `angle` [rad] (as `Controller.set_arm_angle`): the
    /// controller and the map's costs (its lethal radius, half the narrowest width plus `d_s`)
    /// follow it, the path is planned again at the next step. Errors: a bad index or angle, a
    /// footprint the map's window cannot hold (nothing changed).
    fn set_arm_angle(
        &mut self,
        #[pyo3(from_py_with = index_arg)] index: usize,
        #[pyo3(from_py_with = a_arm_angle)] angle: f64,
    ) -> PyResult<()> {
        self.nav
            .set_arm_angle(&mut self.controller, index, angle)
            .map_err(|e| {
                if e.argument() == "size" {
                    PyValueError::new_err(format!("navigation.{e}"))
                } else {
                    value_error(e)
                }
            })
    }

    /// The footprint in use (with its arms where they are now).
    #[getter]
    fn footprint(&self) -> PyFootprint {
        PyFootprint {
            inner: self.controller.footprint().clone(),
        }
    }

    /// The map, as `Simulator.navigation_grid()`.
    fn grid<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        grid_dict(py, &self.nav)
    }

    /// Forget the map, the plan, the recoveries and the controller's state.
    fn reset(&mut self) -> PyResult<()> {
        self.controller.reset();
        self.controller
            .set_rules_safe_distance(None)
            .map_err(value_error)?;
        self.nav.reset().map_err(value_error)
    }
}

/// A navigator's path as an (N, 2) array.
pub(super) fn path_array<'py>(py: Python<'py>, nav: &Navigator) -> Bound<'py, PyArray2<f64>> {
    let path = nav.path();
    if path.is_empty() {
        return PyArray2::<f64>::zeros(py, [0, 2], false);
    }
    let rows: Vec<Vec<f64>> = path.iter().map(|p| p.to_vec()).collect();
    PyArray2::from_vec2(py, &rows).expect("rows have 2 columns")
}

/// A navigator's map: `states` (int8 (n, n), row j = y, column i = x: -1 unknown, 0 free,
/// 100 occupied, as ROS `nav_msgs/OccupancyGrid`), `origin` (the window's lower corner [m])
/// and `resolution` [m].
pub(super) fn grid_dict<'py>(py: Python<'py>, nav: &Navigator) -> PyResult<Bound<'py, PyDict>> {
    let grid = nav.grid();
    let mut states = Vec::new();
    grid.states_into(&mut states);
    let n = grid.side_cells();
    let values: Vec<i8> = states
        .iter()
        .map(|s| match s {
            CellState::Unknown => -1,
            CellState::Free => 0,
            CellState::Occupied => 100,
        })
        .collect();
    let d = PyDict::new(py);
    d.set_item("states", PyArray1::from_vec(py, values).reshape([n, n])?)?;
    let (lo, _) = grid.window();
    d.set_item("origin", (lo[0], lo[1]))?;
    d.set_item("resolution", grid.resolution())?;
    Ok(d)
}

/// `navigation`: `None` (off) or a dict of `NavConfig` fields (`resolution`, `size`,
/// `replan_period`, `lookahead`, `inflation`, `recovery`, `squeeze`; each optional, `inflation` may be
/// `None`: the controller's `d_s`). An unknown key or a wrong type is an error naming it.
pub(super) fn nav_config(obj: Option<&Bound<'_, PyAny>>) -> PyResult<Option<NavConfig>> {
    let Some(obj) = obj.filter(|o| !o.is_none()) else {
        return Ok(None);
    };
    let d = obj
        .cast::<PyDict>()
        .map_err(|_| PyTypeError::new_err("navigation: expected a dict or None"))?;
    let mut c = NavConfig::DEFAULT;
    for (k, v) in d.iter() {
        let key: String = k
            .extract()
            .map_err(|_| PyTypeError::new_err("navigation: keys must be str"))?;
        let name = format!("navigation.{key}");
        match key.as_str() {
            "resolution" => c.resolution = real_arg(&v, &name)?,
            "size" => c.size = real_arg(&v, &name)?,
            "replan_period" => c.replan_period = real_arg(&v, &name)?,
            "lookahead" => c.lookahead = real_arg(&v, &name)?,
            "inflation" => {
                c.inflation = if v.is_none() {
                    None
                } else {
                    Some(real_arg(&v, &name)?)
                }
            }
            "recovery" => {
                c.recovery = v
                    .cast::<PyBool>()
                    .map_err(|_| PyTypeError::new_err(format!("{name}: expected a bool")))?
                    .is_true()
            }
            "squeeze" => c.squeeze = real_arg(&v, &name)?,
            _ => {
                return Err(PyValueError::new_err(format!(
                    "navigation.{key}: unknown key; allowed keys: inflation, lookahead, \
                     recovery, replan_period, resolution, size, squeeze"
                )))
            }
        }
    }
    c.validate()
        .map_err(|e| PyValueError::new_err(format!("navigation.{e}")))?;
    Ok(Some(c))
}

/// The navigation settings as a dict (the keys of `[navigation]` but `planner`).
pub(super) fn nav_dict<'py>(py: Python<'py>, c: &NavConfig) -> PyResult<Bound<'py, PyDict>> {
    let nav = PyDict::new(py);
    nav.set_item("resolution", c.resolution)?;
    nav.set_item("size", c.size)?;
    nav.set_item("replan_period", c.replan_period)?;
    nav.set_item("lookahead", c.lookahead)?;
    nav.set_item("inflation", c.inflation)?;
    nav.set_item("recovery", c.recovery)?;
    nav.set_item("squeeze", c.squeeze)?;
    Ok(nav)
}
