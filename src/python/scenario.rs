//! Python binding of the scenario parser (`fuzzyavoid._core.parse_scenario`): a TOML-shaped
//! Python dict in, the checked scenario out as a dict of plain values, which
//! `fuzzyavoid.Scenario` views. The parsing and every default are the crate's
//! (`crate::scenario`); this file converts values only.

use super::nav::nav_dict;
use super::safety::safety_dict;
use crate::scenario::{Robot, Scenario, ScenarioError, DEPARTURES, KINDS, TOP_KEYS};
use crate::sim::{Obstacle, ObstacleShape};
use crate::Side;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use toml::Value;

/// A scenario error as `ValueError(key, problem)`; `fuzzyavoid.ScenarioError` is made from it.
fn scenario_error(e: ScenarioError) -> PyErr {
    PyValueError::new_err((e.key, e.problem))
}

/// A Python value as TOML; `path` is the key path, for the error of a value TOML cannot hold.
fn to_toml(obj: &Bound<'_, PyAny>, path: &str) -> PyResult<Value> {
    let unsupported = |what: String| scenario_error(ScenarioError::new(path, what));
    if obj.is_instance_of::<PyBool>() {
        return Ok(Value::Boolean(obj.extract()?));
    }
    if obj.is_instance_of::<PyInt>() {
        return obj.extract::<i64>().map(Value::Integer).map_err(|_| {
            let rule = if path.ends_with("seed") {
                "in 0..2**63-1"
            } else {
                "a TOML integer (-2**63..2**63-1)"
            };
            unsupported(format!("must be {rule}, got {obj}"))
        });
    }
    if obj.is_instance_of::<PyFloat>() {
        return Ok(Value::Float(obj.extract()?));
    }
    if let Ok(s) = obj.cast::<PyString>() {
        return Ok(Value::String(s.extract::<String>()?));
    }
    if let Ok(d) = obj.cast::<PyDict>() {
        let mut t = toml::Table::new();
        for (k, v) in d.iter() {
            let Ok(k) = k.extract::<String>() else {
                return Err(unsupported("table keys must be strings".into()));
            };
            let p = if path.is_empty() {
                k.clone()
            } else {
                format!("{path}.{k}")
            };
            t.insert(k, to_toml(&v, &p)?);
        }
        return Ok(Value::Table(t));
    }
    if obj.is_instance_of::<PyList>() || obj.is_instance_of::<PyTuple>() {
        let mut a = Vec::new();
        for (i, v) in obj.try_iter()?.enumerate() {
            a.push(to_toml(&v?, &format!("{path}[{i}]"))?);
        }
        return Ok(Value::Array(a));
    }
    if obj.hasattr("isoformat")? {
        let iso: String = obj.call_method0("isoformat")?.extract()?;
        if let Ok(d) = iso.parse::<toml::value::Datetime>() {
            return Ok(Value::Datetime(d));
        }
    }
    // other numbers (NumPy scalars) by their value
    if let Ok(i) = obj.extract::<i64>() {
        return Ok(Value::Integer(i));
    }
    if let Ok(x) = obj.extract::<f64>() {
        return Ok(Value::Float(x));
    }
    let type_name = obj.get_type().name()?.to_string();
    Err(unsupported(format!("a {type_name} cannot be a TOML value")))
}

fn pair<'py>(py: Python<'py>, p: [f64; 2]) -> PyResult<Bound<'py, PyTuple>> {
    PyTuple::new(py, p)
}

/// One obstacle as the dict that `fuzzyavoid.scenario.Obstacle` is built from.
fn obstacle_dict<'py>(py: Python<'py>, o: &Obstacle) -> PyResult<Bound<'py, PyDict>> {
    let od = PyDict::new(py);
    od.set_item("name", &o.name)?;
    od.set_item("kind", o.shape.kind())?;
    match &o.shape {
        ObstacleShape::Circle { center, radius } => {
            od.set_item("center", pair(py, *center)?)?;
            od.set_item("radius", radius)?;
            if o.velocity != [0.0, 0.0] {
                od.set_item("velocity", pair(py, o.velocity)?)?;
            }
            if let Some(r) = &o.route {
                let pts: Vec<_> = r.waypoints().iter().map(|p| (p[0], p[1])).collect();
                od.set_item("waypoints", pts)?;
                od.set_item("speed", r.speed())?;
                od.set_item("loop", r.looped())?;
                od.set_item("behavior", o.behavior.as_str())?;
            }
        }
        ObstacleShape::Box {
            center,
            size,
            angle,
        } => {
            od.set_item("center", pair(py, *center)?)?;
            od.set_item("size", pair(py, *size)?)?;
            od.set_item("angle", angle)?;
        }
        ObstacleShape::Polygon { points } | ObstacleShape::Polyline { points } => {
            let pts: Vec<_> = points.iter().map(|p| (p[0], p[1])).collect();
            od.set_item("points", pts)?;
        }
        ObstacleShape::Segment { a, b } => {
            od.set_item("points", vec![(a[0], a[1]), (b[0], b[1])])?;
        }
    }
    Ok(od)
}

/// The scenario as the dict that `fuzzyavoid.Scenario` is built from (SI units, radians).
fn view<'py>(py: Python<'py>, s: &Scenario) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("name", &s.name)?;
    d.set_item("description", &s.description)?;
    let robot = PyDict::new(py);
    match &s.robot {
        Robot::Circles(c) => {
            let circles: Vec<_> = c
                .iter()
                .map(|c| (c.center[0], c.center[1], c.radius))
                .collect();
            robot.set_item("circles", circles)?;
        }
        Robot::Arms {
            body_radius,
            body_center,
            arms,
        } => {
            robot.set_item("body_radius", body_radius)?;
            robot.set_item("body_center", pair(py, *body_center)?)?;
            let list = PyList::empty(py);
            for a in arms {
                let ad = PyDict::new(py);
                let side = if a.side == Side::Left {
                    "left"
                } else {
                    "right"
                };
                ad.set_item("side", side)?;
                ad.set_item("axis", pair(py, a.axis)?)?;
                ad.set_item("length", a.length)?;
                ad.set_item("radius", a.radius)?;
                ad.set_item("angle", a.angle)?;
                list.append(ad)?;
            }
            robot.set_item("arms", list)?;
        }
    }
    d.set_item("robot", robot)?;
    let p = &s.params;
    let c = PyDict::new(py);
    c.set_item("safe_distance", p.safe_distance)?;
    c.set_item("t_threshold", p.t_threshold)?;
    c.set_item("r_threshold", p.r_threshold)?;
    c.set_item("t_eta", p.t_eta)?;
    c.set_item("r_eta", p.r_eta)?;
    c.set_item("v_max", p.v_max)?;
    c.set_item("omega_max", p.omega_max)?;
    c.set_item("rotation", p.rotation)?;
    c.set_item("directions", p.directions)?;
    c.set_item("mode", p.mode.as_str())?;
    c.set_item("departures", s.departures.clone())?;
    c.set_item("predict", s.predict)?;
    d.set_item("controller", c)?;
    let m = PyDict::new(py);
    m.set_item("a_max", s.motion.a_max)?;
    m.set_item("alpha_max", s.motion.alpha_max)?;
    m.set_item("dt", s.motion.dt)?;
    d.set_item("motion", m)?;
    let l = &s.sensor;
    let sen = PyDict::new(py);
    sen.set_item("beams", l.beams)?;
    sen.set_item("fov", l.fov)?;
    sen.set_item("range_max", l.range_max)?;
    sen.set_item("noise_std", l.noise_std)?;
    sen.set_item("seed", l.seed)?;
    sen.set_item("dropout", l.dropout)?;
    sen.set_item("blackout", l.blackout.map(|b| (b[0], b[1])))?;
    d.set_item("sensor", sen)?;
    let saf = safety_dict(py, &s.safety)?;
    for k in ["a_max", "alpha_max", "dt"] {
        saf.del_item(k)?; // the base's limits are [motion]'s
    }
    d.set_item("safety", saf)?;
    let nav = nav_dict(py, &s.navigation)?;
    nav.set_item("planner", s.planner.map(|p| p.as_str()))?;
    d.set_item("navigation", nav)?;
    let obstacles = PyList::empty(py);
    for o in &s.obstacles {
        obstacles.append(obstacle_dict(py, o)?)?;
    }
    d.set_item("obstacles", obstacles)?;
    let crowd = match &s.crowd {
        None => None,
        Some(c) => {
            let cd = PyDict::new(py);
            cd.set_item("count", c.count)?;
            cd.set_item("area", PyTuple::new(py, c.area)?)?;
            cd.set_item("speed", pair(py, c.speed)?)?;
            cd.set_item("radius", c.radius)?;
            cd.set_item("seed", c.seed)?;
            cd.set_item("waypoints", c.waypoints)?;
            cd.set_item("loop", c.looped)?;
            Some(cd)
        }
    };
    d.set_item("crowd", crowd)?;
    let walkers = PyList::empty(py);
    for o in s.crowd_walkers().map_err(scenario_error)? {
        walkers.append(obstacle_dict(py, &o)?)?;
    }
    d.set_item("crowd_walkers", walkers)?;
    d.set_item("start", (s.start[0], s.start[1], s.start[2]))?;
    let e = &s.episode;
    d.set_item("goal", (e.goal[0], e.goal[1]))?;
    d.set_item("tolerance", e.goal_tolerance)?;
    let w: Vec<_> = s.waypoints.iter().map(|p| (p[0], p[1])).collect();
    d.set_item("waypoints", w)?;
    d.set_item("max_time", e.max_time)?;
    d.set_item("stuck_window", e.stuck_window)?;
    d.set_item("stuck_distance", e.stuck_distance)?;
    Ok(d)
}

/// Parse and check a scenario given as a TOML-shaped dict; `ValueError((key, problem))` on
/// the first problem.
#[pyfunction]
#[pyo3(signature = (data, source = "<dict>"))]
fn parse_scenario<'py>(
    py: Python<'py>,
    data: &Bound<'py, PyAny>,
    source: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let Value::Table(t) = to_toml(data, "")? else {
        let type_name = data.get_type().name()?.to_string();
        return Err(scenario_error(ScenarioError::new(
            "scenario",
            format!("expected a table, got {type_name}"),
        )));
    };
    let s = Scenario::from_table(&t, source).map_err(scenario_error)?;
    view(py, &s)
}

pub(super) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(parse_scenario, m)?)?;
    m.add("SCENARIO_TOP_KEYS", PyTuple::new(m.py(), TOP_KEYS)?)?;
    let kinds = PyDict::new(m.py());
    for (kind, keys) in KINDS {
        kinds.set_item(kind, PyTuple::new(m.py(), keys)?)?;
    }
    m.add("SCENARIO_KIND_KEYS", kinds)?;
    m.add("SCENARIO_DEPARTURES", PyTuple::new(m.py(), DEPARTURES)?)?;
    Ok(())
}
