//! Argument conversion: scalars, pairs and triples, point and range arrays (zero-copy where the
//! input allows), each error naming its argument (`docs/BAD_INPUT.md`).

use super::*;
use crate::scan::as_points;
use crate::scan::LaserScan;
use crate::Error;
use numpy::{PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::exceptions::{PyOverflowError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict};

pub(crate) fn value_error(e: Error) -> PyErr {
    PyValueError::new_err(e.to_string())
}

pub(super) fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "?".to_string())
}

/// A real number (int or float, not bool); errors name `name`.
pub(crate) fn real_arg(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<f64> {
    if obj.is_instance_of::<PyBool>() {
        return Err(PyTypeError::new_err(format!(
            "{name}: expected a real number, got bool"
        )));
    }
    obj.extract::<f64>().map_err(|_| {
        PyTypeError::new_err(format!(
            "{name}: expected a real number, got {}",
            type_name(obj)
        ))
    })
}

/// An integer (int or numpy integer, not bool or float); out of the i64 range is a ValueError.
pub(crate) fn int_arg(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<i64> {
    if obj.is_instance_of::<PyBool>() {
        return Err(PyTypeError::new_err(format!(
            "{name}: expected an integer, got bool"
        )));
    }
    obj.extract::<i64>().map_err(|e| {
        if e.is_instance_of::<PyOverflowError>(obj.py()) {
            PyValueError::new_err(format!("{name}: out of range, got {}", repr_of(obj)))
        } else {
            PyTypeError::new_err(format!(
                "{name}: expected an integer, got {}",
                type_name(obj)
            ))
        }
    })
}

/// An integer in 0..=2**64-1 (seeds); negative or too large is a ValueError.
pub(crate) fn u64_arg(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<u64> {
    if obj.is_instance_of::<PyBool>() {
        return Err(PyTypeError::new_err(format!(
            "{name}: expected an integer, got bool"
        )));
    }
    obj.extract::<u64>().map_err(|e| {
        if e.is_instance_of::<PyOverflowError>(obj.py()) {
            PyValueError::new_err(format!(
                "{name}: must be in 0..=2**64-1, got {}",
                repr_of(obj)
            ))
        } else {
            PyTypeError::new_err(format!(
                "{name}: expected an integer, got {}",
                type_name(obj)
            ))
        }
    })
}

/// `True` or `False` (numpy booleans too).
pub(crate) fn bool_arg(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<bool> {
    obj.extract::<bool>().map_err(|_| {
        PyTypeError::new_err(format!(
            "{name}: expected True or False, got {}",
            type_name(obj)
        ))
    })
}

/// A string.
pub(crate) fn str_arg(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<String> {
    obj.extract::<String>().map_err(|_| {
        PyTypeError::new_err(format!("{name}: expected a string, got {}", type_name(obj)))
    })
}

pub(super) fn repr_of(obj: &Bound<'_, PyAny>) -> String {
    obj.repr()
        .map(|r| r.to_string())
        .unwrap_or_else(|_| "?".to_string())
}

/// An arm index: an integer >= 0.
pub(super) fn index_arg(obj: &Bound<'_, PyAny>) -> PyResult<usize> {
    let i = int_arg(obj, "index")?;
    usize::try_from(i).map_err(|_| PyValueError::new_err(format!("index: must be >= 0, got {i}")))
}

/// One extraction function per argument name, for `#[pyo3(from_py_with = ...)]`.
macro_rules! named_args {
    ($($f:ident: $conv:ident -> $t:ty = $name:literal;)*) => {
        $(
            pub(crate) fn $f(obj: &Bound<'_, PyAny>) -> PyResult<$t> {
                $conv(obj, $name)
            }
        )*
    };
}
pub(crate) use named_args;

named_args! {
    a_side: str_arg -> String = "side";
    a_length: real_arg -> f64 = "length";
    a_radius: real_arg -> f64 = "radius";
    a_angle_deg: opt_real_arg -> Option<f64> = "angle_deg";
    a_angle: opt_real_arg -> Option<f64> = "angle";
    a_body_radius: real_arg -> f64 = "body_radius";
    a_safe_distance: real_arg -> f64 = "safe_distance";
    a_t_threshold: real_arg -> f64 = "t_threshold";
    a_r_threshold: real_arg -> f64 = "r_threshold";
    a_t_eta: real_arg -> f64 = "t_eta";
    a_r_eta: real_arg -> f64 = "r_eta";
    a_v_max: real_arg -> f64 = "v_max";
    a_omega_max: real_arg -> f64 = "omega_max";
    a_rotation: bool_arg -> bool = "rotation";
    a_directions: int_arg -> i64 = "directions";
    a_mode: str_arg -> String = "mode";
    a_travel_distance: opt_bool_arg -> Option<bool> = "travel_distance";
    a_gap_normal: opt_bool_arg -> Option<bool> = "gap_normal";
    a_fast_turn: opt_bool_arg -> Option<bool> = "fast_turn";
    a_rotation_check: opt_bool_arg -> Option<bool> = "rotation_check";
    a_gap_subgoal: opt_bool_arg -> Option<bool> = "gap_subgoal";
    a_target_horizon: opt_bool_arg -> Option<bool> = "target_horizon";
    a_commit: opt_bool_arg -> Option<bool> = "commit";
    a_close_gaps: opt_bool_arg -> Option<bool> = "close_gaps";
    a_dead_band: opt_bool_arg -> Option<bool> = "dead_band";
    a_just_in_time: opt_bool_arg -> Option<bool> = "just_in_time";
    a_range_median: opt_bool_arg -> Option<bool> = "range_median";
    a_evade: opt_bool_arg -> Option<bool> = "evade";
    a_turn_saturation: real_arg -> f64 = "turn_saturation";
    a_check_horizon: real_arg -> f64 = "check_horizon";
    a_commit_band: real_arg -> f64 = "commit_band";
    a_dead_band_angle: real_arg -> f64 = "dead_band_angle";
    a_full_circle: bool_arg -> bool = "full_circle";
    a_angle_min: real_arg -> f64 = "angle_min";
    a_angle_increment: real_arg -> f64 = "angle_increment";
    a_range_min: real_arg -> f64 = "range_min";
    a_range_max: real_arg -> f64 = "range_max";
    a_arm_angle: real_arg -> f64 = "angle";
    a_arm_angle_deg: real_arg -> f64 = "angle_deg";
    a_time: real_arg -> f64 = "time";
}

pub(super) fn opt_real_arg(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Option<f64>> {
    if obj.is_none() {
        Ok(None)
    } else {
        real_arg(obj, name).map(Some)
    }
}

pub(super) fn opt_bool_arg(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Option<bool>> {
    if obj.is_none() {
        Ok(None)
    } else {
        bool_arg(obj, name).map(Some)
    }
}

pub(super) fn a_footprint<'py>(obj: &Bound<'py, PyAny>) -> PyResult<PyRef<'py, PyFootprint>> {
    obj.extract::<PyRef<'py, PyFootprint>>().map_err(|_| {
        PyTypeError::new_err(format!(
            "footprint: expected a fuzzyavoid.Footprint, got {}",
            type_name(obj)
        ))
    })
}

pub(crate) fn a_params_req<'py>(obj: &Bound<'py, PyAny>) -> PyResult<PyRef<'py, PyParams>> {
    obj.extract::<PyRef<'py, PyParams>>().map_err(|_| {
        PyTypeError::new_err(format!(
            "params: expected a fuzzyavoid.Params, got {}",
            type_name(obj)
        ))
    })
}

pub(crate) fn a_footprint_req<'py>(obj: &Bound<'py, PyAny>) -> PyResult<PyRef<'py, PyFootprint>> {
    a_footprint(obj)
}

pub(crate) fn a_safety<'py>(
    obj: &Bound<'py, PyAny>,
) -> PyResult<Option<PyRef<'py, safety::PySafety>>> {
    if obj.is_none() {
        return Ok(None);
    }
    obj.extract::<PyRef<'py, safety::PySafety>>()
        .map(Some)
        .map_err(|_| {
            PyTypeError::new_err(format!("safety: expected a Safety, got {}", type_name(obj)))
        })
}

/// An optional `(vx, vy, omega)` velocity argument named `velocity`.
pub(super) fn opt_velocity(obj: Option<&Bound<'_, PyAny>>) -> PyResult<Option<[f64; 3]>> {
    match obj {
        Some(v) if !v.is_none() => triple(v, "velocity").map(Some),
        _ => Ok(None),
    }
}

pub(super) fn a_params<'py>(obj: &Bound<'py, PyAny>) -> PyResult<Option<PyRef<'py, PyParams>>> {
    if obj.is_none() {
        Ok(None)
    } else {
        a_params_req(obj).map(Some)
    }
}

pub(super) fn a_arms<'py>(obj: &Bound<'py, PyAny>) -> PyResult<Option<Vec<PyRef<'py, PyArm>>>> {
    if obj.is_none() {
        return Ok(None);
    }
    let it = obj.try_iter().map_err(|_| {
        PyTypeError::new_err(format!(
            "arms: expected a list of fuzzyavoid.Arm, got {}",
            type_name(obj)
        ))
    })?;
    let mut out = Vec::new();
    for (i, item) in it.enumerate() {
        let item = item?;
        out.push(item.extract::<PyRef<'py, PyArm>>().map_err(|_| {
            PyTypeError::new_err(format!(
                "arms[{i}]: expected a fuzzyavoid.Arm, got {}",
                type_name(&item)
            ))
        })?);
    }
    Ok(Some(out))
}

/// Reject a `numpy.ma.MaskedArray` (its mask would be silently ignored). Only called for
/// objects that are not exactly `numpy.ndarray`, so the zero-copy path pays nothing.
pub(super) fn reject_masked(py: Python<'_>, obj: &Bound<'_, PyAny>, name: &str) -> PyResult<()> {
    if obj.hasattr("mask")? {
        let ma = py.import("numpy.ma")?;
        if ma.getattr("isMaskedArray")?.call1((obj,))?.is_truthy()? {
            return Err(PyTypeError::new_err(format!(
                "{name}: masked arrays are not accepted (the mask would be ignored); pass \
                 .filled(numpy.nan) for ranges or drop the masked rows of points"
            )));
        }
    }
    Ok(())
}

/// Convert an array-like to a C-contiguous float64 ndarray of the same shape (0-d stays 0-d),
/// without a copy when it already is one. Errors name `name`.
pub(crate) fn as_f64_array<'py>(
    py: Python<'py>,
    obj: &Bound<'py, PyAny>,
    name: &str,
) -> PyResult<Bound<'py, PyAny>> {
    let np = py.import("numpy")?;
    reject_masked(py, obj, name)?;
    let arr = np
        .getattr("asarray")?
        .call1((obj,))
        .map_err(|e| PyTypeError::new_err(format!("{name}: cannot be read as an array ({e})")))?;
    let kind: String = arr.getattr("dtype")?.getattr("kind")?.extract()?;
    if !matches!(kind.as_str(), "f" | "i" | "u") {
        let dt: String = arr.getattr("dtype")?.str()?.extract()?;
        return Err(PyTypeError::new_err(format!(
            "{name}: must hold real numbers (float or int), got dtype {dt}"
        )));
    }
    let kw = PyDict::new(py);
    kw.set_item("dtype", np.getattr("float64")?)?;
    kw.set_item("order", "C")?;
    np.getattr("asarray")?.call((arr,), Some(&kw))
}

/// Movers as an (M, 5) array-like of `x, y, vx, vy, radius` (robot frame; m, m/s); an empty
/// list is none. Errors name `movers`; the crate checks the values.
pub(crate) fn movers_arg(
    py: Python<'_>,
    obj: &Bound<'_, PyAny>,
) -> PyResult<Vec<crate::safety::Mover>> {
    let arr = as_f64_array(py, obj, "movers")?;
    let shape: Vec<usize> = arr.getattr("shape")?.extract()?;
    let empty = shape.iter().product::<usize>() == 0;
    if empty {
        return Ok(Vec::new());
    }
    if shape.len() != 2 || shape[1] != 5 {
        return Err(shape_error(
            "movers",
            "an (M, 5) array of x, y, vx, vy, radius",
            &shape,
        ));
    }
    let rows: Vec<Vec<f64>> = arr.call_method0("tolist")?.extract()?;
    Ok(rows
        .into_iter()
        .map(|r| crate::safety::Mover {
            center: [r[0], r[1]],
            velocity: [r[2], r[3]],
            radius: r[4],
        })
        .collect())
}

pub(super) fn shape_error(name: &str, want: &str, shape: &[usize]) -> PyErr {
    let dims: Vec<String> = shape.iter().map(|d| d.to_string()).collect();
    let shape = match dims.len() {
        1 => format!("({},)", dims[0]),
        _ => format!("({})", dims.join(", ")),
    };
    PyValueError::new_err(format!("{name}: expected {want}, got shape {shape}"))
}

/// Borrow an (M, 2) point array (zero-copy for C-contiguous float64) and run `f` on it.
/// `(0, 2)` and the `(0,)` of an empty list are no points; any other shape is an error.
pub(crate) fn with_points<'py, R>(
    py: Python<'py>,
    points: &Bound<'py, PyAny>,
    f: impl FnOnce(&[[f64; 2]]) -> PyResult<R>,
) -> PyResult<R> {
    let exact = points.is_exact_instance_of::<PyArray2<f64>>();
    let fast = if exact {
        points.extract::<PyReadonlyArray2<'py, f64>>().ok()
    } else {
        None
    };
    let owned;
    let arr = match fast {
        Some(a) if a.is_c_contiguous() => a,
        _ => {
            let conv = as_f64_array(py, points, "points")?;
            let shape: Vec<usize> = conv.getattr("shape")?.extract()?;
            if shape == [0] {
                return f(&[]);
            }
            if shape.len() != 2 {
                return Err(shape_error("points", "an (M, 2) array", &shape));
            }
            owned = conv.extract::<PyReadonlyArray2<'py, f64>>()?;
            owned
        }
    };
    let shape = arr.shape();
    if shape[1] != 2 {
        return Err(shape_error("points", "an (M, 2) array", shape));
    }
    let flat = arr
        .as_slice()
        .map_err(|e| PyValueError::new_err(format!("points: {e}")))?;
    f(as_points(flat).map_err(value_error)?)
}

/// An empty (0, 2) float64 array.
pub(super) fn np_empty_points(py: Python<'_>) -> PyResult<Bound<'_, PyAny>> {
    Ok(PyArray2::<f64>::zeros(py, [0, 2], false).into_any())
}

/// Borrow a 1-D range array (zero-copy for C-contiguous float64).
pub(crate) fn with_ranges<'py, R>(
    py: Python<'py>,
    ranges: &Bound<'py, PyAny>,
    f: impl FnOnce(&[f64]) -> PyResult<R>,
) -> PyResult<R> {
    let exact = ranges.is_exact_instance_of::<PyArray1<f64>>();
    let fast = if exact {
        ranges.extract::<PyReadonlyArray1<'py, f64>>().ok()
    } else {
        None
    };
    let owned;
    let arr = match fast {
        Some(a) if a.is_c_contiguous() => a,
        _ => {
            let conv = as_f64_array(py, ranges, "ranges")?;
            let shape: Vec<usize> = conv.getattr("shape")?.extract()?;
            if shape.len() != 1 {
                return Err(shape_error("ranges", "a 1-D array", &shape));
            }
            owned = conv.extract::<PyReadonlyArray1<'py, f64>>()?;
            owned
        }
    };
    let s = arr
        .as_slice()
        .map_err(|e| PyValueError::new_err(format!("ranges: {e}")))?;
    f(s)
}

/// Borrow a 1-D range array as [`with_ranges`] does and hand `body` the `LaserScan` of it with
/// `fields` = `[angle_min, angle_increment, range_min, range_max]` and `mount`.
pub(crate) fn with_scan<'py, R>(
    py: Python<'py>,
    ranges: &Bound<'py, PyAny>,
    fields: [f64; 4],
    mount: Option<[f64; 3]>,
    body: impl FnOnce(&LaserScan<'_>) -> PyResult<R>,
) -> PyResult<R> {
    let [angle_min, angle_increment, range_min, range_max] = fields;
    with_ranges(py, ranges, |r| {
        body(&LaserScan {
            ranges: r,
            angle_min,
            angle_increment,
            range_min,
            range_max,
            mount,
        })
    })
}

/// Extract a pair of finite-or-not floats from a tuple, list or array; errors name `name`.
pub(crate) fn pair(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<[f64; 2]> {
    if let Ok((a, b)) = obj.extract::<(f64, f64)>() {
        return Ok([a, b]);
    }
    if let Ok(v) = obj.extract::<[f64; 2]>() {
        return Ok(v);
    }
    if let Ok(a) = obj.extract::<PyReadonlyArray1<'_, f64>>() {
        if a.len() == 2 {
            let v = a.as_array();
            return Ok([v[0], v[1]]);
        }
    }
    let what = if name == "blackout" {
        "(t_start, t_end)"
    } else {
        "(x, y)"
    };
    Err(PyTypeError::new_err(format!(
        "{name}: expected a pair {what} of numbers"
    )))
}

/// Extract a triple: a pose (x, y, yaw), or a velocity (vx, vy, omega) for `velocity` and
/// `command`.
pub(crate) fn triple(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<[f64; 3]> {
    if let Ok((a, b, c)) = obj.extract::<(f64, f64, f64)>() {
        return Ok([a, b, c]);
    }
    if let Ok(v) = obj.extract::<[f64; 3]>() {
        return Ok(v);
    }
    let what = if name == "velocity" || name == "command" {
        "(vx, vy, omega)"
    } else {
        "(x, y, yaw)"
    };
    Err(PyTypeError::new_err(format!(
        "{name}: expected a triple {what} of numbers"
    )))
}
