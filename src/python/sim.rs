//! Python binding of the simulator (`fuzzyavoid._core.Simulator`): argument conversion only.

use super::nav::{grid_dict, nav_config, nav_dict, path_array};
use super::safety::{interventions_dict, PySafety};
use super::{
    a_footprint_req, a_params_req, a_safety, bool_arg, int_arg, memberships_dict, named_args, pair,
    real_arg, str_arg, triple, u64_arg, value_error, PyCommand, PyFootprint, PyParams,
};
use crate::nav::NavConfig;
use crate::scenario::CROWD_KEYS;
use crate::sim::{
    Behavior, Crowd, EpisodeConfig, EpisodeResult, LidarConfig, MotionConfig, Obstacle,
    ObstacleShape, Route, Simulation, World,
};
use crate::{Controller, Error};
use numpy::{PyArray1, PyArray2};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

named_args! {
    s_goal_tolerance: real_arg -> f64 = "goal_tolerance";
    s_max_time: real_arg -> f64 = "max_time";
    s_dt: real_arg -> f64 = "dt";
    s_a_max: real_arg -> f64 = "a_max";
    s_alpha_max: real_arg -> f64 = "alpha_max";
    s_beams: int_arg -> i64 = "beams";
    s_fov: real_arg -> f64 = "fov";
    s_range_max: real_arg -> f64 = "range_max";
    s_noise_std: real_arg -> f64 = "noise_std";
    s_seed: u64_arg -> u64 = "seed";
    s_stuck_window: real_arg -> f64 = "stuck_window";
    s_stuck_distance: real_arg -> f64 = "stuck_distance";
    s_dropout: real_arg -> f64 = "dropout";
    s_predict: bool_arg -> bool = "predict";
}

fn key<'py>(d: &Bound<'py, PyDict>, k: &str, at: &str) -> PyResult<Bound<'py, PyAny>> {
    d.get_item(k)?
        .ok_or_else(|| PyValueError::new_err(format!("{at}.{k}: missing")))
}

fn num(d: &Bound<'_, PyDict>, k: &str, at: &str) -> PyResult<f64> {
    key(d, k, at)?
        .extract::<f64>()
        .map_err(|_| PyTypeError::new_err(format!("{at}.{k}: expected a number")))
}

fn points(d: &Bound<'_, PyDict>, at: &str) -> PyResult<Vec<[f64; 2]>> {
    point_list(d, "points", at)
}

/// The list of (x, y) under key `k` of `d`; errors name `at.k`.
fn point_list(d: &Bound<'_, PyDict>, k: &str, at: &str) -> PyResult<Vec<[f64; 2]>> {
    let v = key(d, k, at)?;
    let mut out = Vec::new();
    for (i, p) in v
        .try_iter()
        .map_err(|_| PyTypeError::new_err(format!("{at}.{k}: expected a list of (x, y)")))?
        .enumerate()
    {
        out.push(pair(&p?, &format!("{at}.{k}[{i}]"))?);
    }
    Ok(out)
}

fn obstacle(i: usize, item: &Bound<'_, PyAny>) -> PyResult<Obstacle> {
    let at = format!("obstacles[{i}]");
    let d = item
        .cast::<PyDict>()
        .map_err(|_| PyTypeError::new_err(format!("{at}: expected a dict")))?;
    let name: String = match d.get_item("name")? {
        Some(n) => n
            .extract()
            .map_err(|_| PyTypeError::new_err(format!("{at}.name: expected a string")))?,
        None => format!("obstacle {}", i + 1),
    };
    let kind: String = key(d, "kind", &at)?
        .extract()
        .map_err(|_| PyTypeError::new_err(format!("{at}.kind: expected a string")))?;
    let named = |e: Error| PyValueError::new_err(format!("{at}.{e}"));
    if kind == "circle" && d.contains("waypoints")? {
        // a walker: its centre is the first waypoint
        let radius = num(d, "radius", &at)?;
        let pts = point_list(d, "waypoints", &at)?;
        let speed = num(d, "speed", &at)?;
        let looped = match d.get_item("loop")? {
            Some(v) => bool_arg(&v, &format!("{at}.loop"))?,
            None => false,
        };
        let route = Route::new(pts, speed, looped).map_err(named)?;
        return match d.get_item("behavior")? {
            None => Obstacle::walking(name, radius, route),
            Some(b) => {
                let b = str_arg(&b, &format!("{at}.behavior"))?;
                match Behavior::from_name(&b) {
                    Some(Behavior::Social) => Obstacle::social(name, radius, route),
                    Some(Behavior::Route) => Obstacle::walking(name, radius, route),
                    None => {
                        return Err(PyValueError::new_err(format!(
                            "{at}.behavior: must be \"route\" or \"social\", got \"{b}\""
                        )))
                    }
                }
            }
        }
        .map_err(named);
    }
    if d.contains("behavior")? {
        return Err(PyValueError::new_err(format!(
            "{at}.behavior: only with waypoints"
        )));
    }
    let shape = match kind.as_str() {
        "circle" => ObstacleShape::Circle {
            center: pair(&key(d, "center", &at)?, &format!("{at}.center"))?,
            radius: num(d, "radius", &at)?,
        },
        "box" => ObstacleShape::Box {
            center: pair(&key(d, "center", &at)?, &format!("{at}.center"))?,
            size: pair(&key(d, "size", &at)?, &format!("{at}.size"))?,
            angle: match d.get_item("angle")? {
                Some(_) => num(d, "angle", &at)?,
                None => 0.0,
            },
        },
        "polygon" => ObstacleShape::Polygon {
            points: points(d, &at)?,
        },
        "polyline" => ObstacleShape::Polyline {
            points: points(d, &at)?,
        },
        "segment" => {
            let p = points(d, &at)?;
            if p.len() != 2 {
                return Err(PyValueError::new_err(format!(
                    "{at}.points: a segment needs exactly 2 points, got {}",
                    p.len()
                )));
            }
            ObstacleShape::Segment { a: p[0], b: p[1] }
        }
        other => {
            return Err(PyValueError::new_err(format!(
                "{at}.kind: unknown kind {other:?} (circle, box, polygon, segment, polyline)"
            )))
        }
    };
    match d.get_item("velocity")? {
        Some(v) => {
            let vel = pair(&v, &format!("{at}.velocity"))?;
            match shape {
                ObstacleShape::Circle { center, radius } => {
                    Obstacle::moving(name, center, radius, vel).map_err(named)
                }
                _ => Err(PyValueError::new_err(format!(
                    "{at}.velocity: only circles can move"
                ))),
            }
        }
        None => Obstacle::new(name, shape).map_err(named),
    }
}

/// The `crowd` argument: a dict of the keys of `[crowd]` (`count`, `area`, `speed` required);
/// errors name `crowd.<key>`.
fn crowd_arg(obj: Option<&Bound<'_, PyAny>>) -> PyResult<Option<Crowd>> {
    let Some(obj) = obj.filter(|o| !o.is_none()) else {
        return Ok(None);
    };
    let d = obj
        .cast::<PyDict>()
        .map_err(|_| PyTypeError::new_err("crowd: expected a dict or None"))?;
    let mut c = Crowd::new(0, [0.0; 4], [0.0; 2]);
    for k in ["count", "area", "speed"] {
        key(d, k, "crowd")?;
    }
    for (k, v) in d.iter() {
        let k: String = k
            .extract()
            .map_err(|_| PyTypeError::new_err("crowd: keys must be str"))?;
        let name = format!("crowd.{k}");
        let count = |v: &Bound<'_, PyAny>| -> PyResult<usize> {
            let n = int_arg(v, &name)?;
            let check = if k == "count" {
                Crowd::check_count(n)
            } else {
                Crowd::check_waypoints(n)
            };
            check.map_err(|e| PyValueError::new_err(format!("crowd.{e}")))?;
            Ok(n as usize)
        };
        match k.as_str() {
            "count" => c.count = count(&v)?,
            "waypoints" => c.waypoints = count(&v)?,
            "area" => {
                c.area = v.extract::<[f64; 4]>().map_err(|_| {
                    PyTypeError::new_err(format!(
                        "{name}: expected (xmin, ymin, xmax, ymax) numbers"
                    ))
                })?
            }
            "speed" => c.speed = pair(&v, &name)?,
            "radius" => c.radius = real_arg(&v, &name)?,
            "seed" => c.seed = u64_arg(&v, &name)?,
            "loop" => c.looped = bool_arg(&v, &name)?,
            _ => {
                let mut ok = CROWD_KEYS.to_vec();
                ok.sort_unstable();
                return Err(PyValueError::new_err(format!(
                    "{name}: unknown key; allowed keys: {}",
                    ok.join(", ")
                )));
            }
        }
    }
    c.validate()
        .map_err(|e| PyValueError::new_err(format!("crowd.{e}")))?;
    Ok(Some(c))
}

fn result_dict<'py>(py: Python<'py>, r: &EpisodeResult) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("outcome", r.outcome.as_str())?;
    d.set_item("reached", r.reached)?;
    d.set_item("collided", r.collided)?;
    d.set_item("stuck", r.stuck)?;
    d.set_item("time", r.time)?;
    d.set_item("path_length", r.path_length)?;
    d.set_item("min_clearance", r.min_clearance)?;
    let c = PyDict::new(py);
    for (name, v) in &r.clearance {
        c.set_item(name, *v)?;
    }
    d.set_item("clearance", c)?;
    d.set_item("total_rotation_deg", r.total_rotation_deg)?;
    d.set_item("max_abs_yaw_deg", r.max_abs_yaw_deg)?;
    d.set_item("cycles", r.cycles)?;
    d.set_item("interventions", interventions_dict(py, &r.interventions)?)?;
    d.set_item("min_speed_limit", r.min_speed_limit)?;
    d.set_item("recoveries", r.recoveries)?;
    let carrots = if r.carrots.is_empty() {
        PyArray2::<f64>::zeros(py, [0, 2], false)
    } else {
        let rows: Vec<Vec<f64>> = r.carrots.iter().map(|c| c.to_vec()).collect();
        PyArray2::from_vec2(py, &rows).expect("rows have 2 columns")
    };
    d.set_item("carrots", carrots)?;
    let rows: Vec<Vec<f64>> = r
        .trajectory
        .iter()
        .map(|s| vec![s.t, s.x, s.y, s.yaw, s.vx, s.vy, s.omega])
        .collect();
    let traj = if rows.is_empty() {
        PyArray2::<f64>::zeros(py, [0, 7], false)
    } else {
        PyArray2::from_vec2(py, &rows).expect("rows have 7 columns")
    };
    d.set_item("trajectory", traj)?;
    let walkers = PyDict::new(py);
    for (name, track) in &r.walkers {
        let rows: Vec<Vec<f64>> = track.iter().map(|p| p.to_vec()).collect();
        let a = if rows.is_empty() {
            PyArray2::<f64>::zeros(py, [0, 2], false)
        } else {
            PyArray2::from_vec2(py, &rows).expect("rows have 2 columns")
        };
        walkers.set_item(name, a)?;
    }
    d.set_item("walkers", walkers)?;
    Ok(d)
}

/// An episode of the 2D kinematic simulator (`docs/ALGORITHM.md`, "Simulator"): world of
/// obstacles, full-circle lidar, omnidirectional kinematics with acceleration limits, endings
/// goal / collision / stuck / timeout. `run()` releases the GIL.
#[pyclass(name = "Simulator", module = "fuzzyavoid._core")]
pub struct PySimulator {
    inner: Simulation,
}

#[pymethods]
impl PySimulator {
    /// See the module documentation of `fuzzyavoid.sim` for the obstacle dicts.
    #[new]
    #[pyo3(signature = (footprint, params, obstacles, start, goal, *, goal_tolerance=0.1,
                        max_time=120.0, dt=0.1, a_max=0.5, alpha_max=std::f64::consts::PI / 3.0,
                        beams=1440, fov=std::f64::consts::TAU, range_max=4.0, noise_std=0.0,
                        seed=0, stuck_window=10.0, stuck_distance=0.05, dropout=0.0,
                        blackout=None, safety=None, navigation=None, waypoints=None,
                        predict=false, crowd=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        #[pyo3(from_py_with = a_footprint_req)] footprint: PyRef<'_, PyFootprint>,
        #[pyo3(from_py_with = a_params_req)] params: PyRef<'_, PyParams>,
        obstacles: &Bound<'_, PyAny>,
        start: &Bound<'_, PyAny>,
        goal: &Bound<'_, PyAny>,
        #[pyo3(from_py_with = s_goal_tolerance)] goal_tolerance: f64,
        #[pyo3(from_py_with = s_max_time)] max_time: f64,
        #[pyo3(from_py_with = s_dt)] dt: f64,
        #[pyo3(from_py_with = s_a_max)] a_max: f64,
        #[pyo3(from_py_with = s_alpha_max)] alpha_max: f64,
        #[pyo3(from_py_with = s_beams)] beams: i64,
        #[pyo3(from_py_with = s_fov)] fov: f64,
        #[pyo3(from_py_with = s_range_max)] range_max: f64,
        #[pyo3(from_py_with = s_noise_std)] noise_std: f64,
        #[pyo3(from_py_with = s_seed)] seed: u64,
        #[pyo3(from_py_with = s_stuck_window)] stuck_window: f64,
        #[pyo3(from_py_with = s_stuck_distance)] stuck_distance: f64,
        #[pyo3(from_py_with = s_dropout)] dropout: f64,
        blackout: Option<&Bound<'_, PyAny>>,
        #[pyo3(from_py_with = a_safety)] safety: Option<PyRef<'_, PySafety>>,
        navigation: Option<&Bound<'_, PyAny>>,
        waypoints: Option<&Bound<'_, PyAny>>,
        #[pyo3(from_py_with = s_predict)] predict: bool,
        crowd: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let navigation = nav_config(navigation)?;
        let mut route = Vec::new();
        if let Some(w) = waypoints.filter(|w| !w.is_none()) {
            let items = w.try_iter().map_err(|_| {
                PyTypeError::new_err("waypoints: expected a sequence of (x, y) or None")
            })?;
            for (i, p) in items.enumerate() {
                route.push(pair(&p?, &format!("waypoints[{i}]"))?);
            }
        }
        let blackout = match blackout {
            Some(b) if !b.is_none() => Some(pair(b, "blackout")?),
            _ => None,
        };
        let list = obstacles
            .cast::<PyList>()
            .map_err(|_| PyTypeError::new_err("obstacles: expected a list of dicts"))?;
        let mut obs = Vec::with_capacity(list.len());
        for (i, item) in list.iter().enumerate() {
            obs.push(obstacle(i, &item)?);
        }
        if beams < 1 {
            return Err(PyValueError::new_err(format!(
                "beams: must be >= 1, got {beams}"
            )));
        }
        let start = triple(start, "start")?;
        let goal = pair(goal, "goal")?;
        let fp = footprint.inner.clone();
        if let Some(c) = crowd_arg(crowd)? {
            let walkers = c
                .spawn(&obs, &fp, start, goal)
                .map_err(|e| PyValueError::new_err(format!("crowd.{e}")))?;
            obs.extend(walkers);
        }
        let world = World::new(obs).map_err(value_error)?;
        let safety = safety.map(|s| s.inner).unwrap_or_default();
        let ctrl =
            Controller::with_safety(fp.clone(), params.inner, safety).map_err(value_error)?;
        let lidar = LidarConfig {
            beams: beams as usize,
            fov,
            range_max,
            noise_std,
            seed,
            dropout,
            blackout,
        };
        let motion = MotionConfig {
            a_max,
            alpha_max,
            dt,
        };
        let episode = EpisodeConfig {
            goal,
            goal_tolerance,
            max_time,
            stuck_window,
            stuck_distance,
        };
        let mut inner =
            Simulation::new(fp, ctrl, world, start, lidar, motion, episode).map_err(value_error)?;
        inner
            .set_navigation(navigation)
            .map_err(|e| PyValueError::new_err(format!("navigation.{e}")))?;
        inner.set_waypoints(route).map_err(value_error)?;
        inner.set_prediction(predict);
        Ok(PySimulator { inner })
    }

    /// Run the episode to its end (GIL released) and return the result dict.
    fn run<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let sim = &mut self.inner;
        let r = py.detach(move || sim.run());
        result_dict(py, &r)
    }

    /// One control cycle; returns the outcome ("running" while the episode goes on).
    fn step(&mut self) -> &'static str {
        self.inner.step().as_str()
    }

    /// The result so far (same keys as `run`).
    fn result<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        result_dict(py, &self.inner.result())
    }

    /// Robot pose (x, y, yaw) in the world frame.
    #[getter]
    fn pose(&self) -> (f64, f64, f64) {
        let p = self.inner.pose();
        (p[0], p[1], p[2])
    }

    /// Simulated time \[s\].
    #[getter]
    fn time(&self) -> f64 {
        self.inner.time()
    }

    /// "running", "reached", "collided", "stuck", "timeout" or "unreachable".
    #[getter]
    fn outcome(&self) -> &'static str {
        self.inner.outcome().as_str()
    }

    /// The command of the last cycle.
    #[getter]
    fn last_command(&self) -> PyCommand {
        self.inner.last_command().into()
    }

    /// Ranges of the last scan.
    fn scan<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.inner.last_scan())
    }

    /// Beam angles of the scan (robot frame).
    fn scan_angles<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let (a0, inc) = self.inner.scan_angles();
        let n = self.inner.last_scan().len();
        let v: Vec<f64> = (0..n).map(|k| a0 + inc * k as f64).collect();
        PyArray1::from_vec(py, v)
    }

    /// The navigator's current path (world frame \[m\], shape (N, 2)); `None` when the
    /// navigation layer is off, an empty array before the first plan or when none was found.
    fn navigation_path<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray2<f64>>> {
        Some(path_array(py, self.inner.navigator()?))
    }

    /// What the navigator is doing: "following", "backing_off", "unreachable" or "stuck";
    /// `None` when the navigation layer is off.
    #[getter]
    fn navigation_state(&self) -> Option<&'static str> {
        Some(self.inner.navigator()?.state().as_str())
    }

    /// How many of the waypoints have been passed.
    #[getter]
    fn waypoints_passed(&self) -> usize {
        self.inner.waypoints_passed()
    }

    /// The goal the navigator handed to the controller in the last cycle (world frame \[m\]);
    /// `None` when the navigation layer is off or before the first cycle.
    #[getter]
    fn navigation_carrot(&self) -> Option<(f64, f64)> {
        let c = self.inner.navigator()?.carrot()?;
        Some((c[0], c[1]))
    }

    /// The navigator's map: a dict with `states` (int8, shape (n, n), row j = y, column i = x:
    /// -1 unknown, 0 free, 100 occupied, as ROS `nav_msgs/OccupancyGrid`), `origin` (the
    /// window's lower corner, world frame \[m\]) and `resolution` \[m\]; `None` when the
    /// navigation layer is off.
    fn navigation_grid<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        self.inner
            .navigator()
            .map(|nav| grid_dict(py, nav))
            .transpose()
    }

    /// The social walkers where they are now: name -> (x, y) \[m\], world frame.
    fn walkers<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let w = self.inner.world();
        let d = PyDict::new(py);
        for (i, p) in w.walkers() {
            d.set_item(&w.obstacles()[i].name, (p[0], p[1]))?;
        }
        Ok(d)
    }

    /// The membership functions of the last cycle (as `Controller.memberships()`).
    fn memberships<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let c = self.inner.controller();
        memberships_dict(py, c.grid().phis(), c.memberships())
    }
}

/// Where a walker on a route is at time `t` [s]: `waypoints` (at least 2 (x, y) [m]) walked at
/// `speed` [m/s], round again when `looped` (the simulator's `Route::position`, for pictures).
/// ValueError naming waypoints or speed.
#[pyfunction]
#[pyo3(signature = (waypoints, speed, looped, t))]
fn route_position(
    waypoints: Vec<(f64, f64)>,
    speed: f64,
    looped: bool,
    t: f64,
) -> PyResult<(f64, f64)> {
    let pts = waypoints.into_iter().map(|(x, y)| [x, y]).collect();
    let r = Route::new(pts, speed, looped).map_err(value_error)?;
    let p = r.position(t);
    Ok((p[0], p[1]))
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PySimulator>()?;
    m.add_function(wrap_pyfunction!(route_position, m)?)?;
    // the navigation layer's defaults, read by the scenario format (one place for them)
    m.add(
        "NAVIGATION_DEFAULTS",
        nav_dict(m.py(), &NavConfig::DEFAULT)?,
    )?;
    // and the crowd's
    let c = Crowd::new(1, [0.0; 4], [1.0; 2]);
    let crowd = PyDict::new(m.py());
    crowd.set_item("radius", c.radius)?;
    crowd.set_item("seed", c.seed)?;
    crowd.set_item("waypoints", c.waypoints)?;
    crowd.set_item("loop", c.looped)?;
    m.add("CROWD_DEFAULTS", crowd)?;
    Ok(())
}
