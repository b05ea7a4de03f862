//! The Python binding (`fuzzyavoid._core`). It converts arguments and errors and holds no
//! algorithm: every computation is a call into the crate.
//!
//! Point arrays: a C-contiguous float64 (M, 2) array is read in place (zero-copy). Any other
//! real-valued array-like (float32, integers, Fortran order, strided views, lists) is converted
//! once with `numpy.ascontiguousarray(x, dtype=float64)`; complex, boolean, string or object
//! input is a `TypeError`, a wrong shape a `ValueError`. Nothing is ever reinterpreted.
//! A masked array is a `TypeError` (its mask would be ignored); an empty array is accepted only
//! as `(0, 2)` (or the `(0,)` of an empty list).
//!
//! Scalar arguments are read by the `*_arg` helpers below, so that a wrong type or an integer
//! out of range is a `TypeError` / `ValueError` whose message starts with the argument's name
//! (never a bare `OverflowError`). `docs/BAD_INPUT.md` lists every case.

mod safety;
mod sim;

use crate::controller::Memberships;
use crate::footprint::{Arm, Circle, Footprint, Side};
use crate::params::{Mode, Params};
use crate::scan::{as_points, LaserScan};
use crate::{Command, Controller, Error};
use numpy::{PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::exceptions::{PyOverflowError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyList};

pub(crate) fn value_error(e: Error) -> PyErr {
    PyValueError::new_err(e.to_string())
}

fn type_name(obj: &Bound<'_, PyAny>) -> String {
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

fn repr_of(obj: &Bound<'_, PyAny>) -> String {
    obj.repr()
        .map(|r| r.to_string())
        .unwrap_or_else(|_| "?".to_string())
}

/// An arm index: an integer >= 0.
fn index_arg(obj: &Bound<'_, PyAny>) -> PyResult<usize> {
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
}

fn opt_real_arg(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Option<f64>> {
    if obj.is_none() {
        Ok(None)
    } else {
        real_arg(obj, name).map(Some)
    }
}

fn opt_bool_arg(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Option<bool>> {
    if obj.is_none() {
        Ok(None)
    } else {
        bool_arg(obj, name).map(Some)
    }
}

fn a_footprint<'py>(obj: &Bound<'py, PyAny>) -> PyResult<PyRef<'py, PyFootprint>> {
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
fn opt_velocity(obj: Option<&Bound<'_, PyAny>>) -> PyResult<Option<[f64; 3]>> {
    match obj {
        Some(v) if !v.is_none() => triple(v, "velocity").map(Some),
        _ => Ok(None),
    }
}

fn a_params<'py>(obj: &Bound<'py, PyAny>) -> PyResult<Option<PyRef<'py, PyParams>>> {
    if obj.is_none() {
        Ok(None)
    } else {
        a_params_req(obj).map(Some)
    }
}

fn a_arms<'py>(obj: &Bound<'py, PyAny>) -> PyResult<Option<Vec<PyRef<'py, PyArm>>>> {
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
fn reject_masked(py: Python<'_>, obj: &Bound<'_, PyAny>, name: &str) -> PyResult<()> {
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

fn shape_error(name: &str, want: &str, shape: &[usize]) -> PyErr {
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
fn np_empty_points(py: Python<'_>) -> PyResult<Bound<'_, PyAny>> {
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

/// One moving part of the footprint (paper section 2; `docs/ALGORITHM.md`, "Readings of the
/// paper").
#[pyclass(name = "Arm", module = "fuzzyavoid._core", frozen, skip_from_py_object)]
#[derive(Clone)]
pub struct PyArm {
    pub(crate) inner: Arm,
}

#[pymethods]
impl PyArm {
    /// `Arm(side, axis, length, radius, angle_deg=None, *, angle=None)`: give the joint angle
    /// in degrees (`angle_deg`) or radians (`angle`), not both; 0 when neither is given.
    #[new]
    #[pyo3(signature = (side, axis, length, radius, angle_deg=None, *, angle=None))]
    fn new(
        #[pyo3(from_py_with = a_side)] side: String,
        axis: &Bound<'_, PyAny>,
        #[pyo3(from_py_with = a_length)] length: f64,
        #[pyo3(from_py_with = a_radius)] radius: f64,
        #[pyo3(from_py_with = a_angle_deg)] angle_deg: Option<f64>,
        #[pyo3(from_py_with = a_angle)] angle: Option<f64>,
    ) -> PyResult<Self> {
        let side: Side = side.parse().map_err(value_error)?;
        let axis = pair(axis, "axis")?;
        let angle = match (angle_deg, angle) {
            (Some(_), Some(_)) => {
                return Err(PyValueError::new_err(
                    "angle: give angle_deg or angle, not both",
                ))
            }
            (Some(d), None) => d.to_radians(),
            (None, Some(a)) => a,
            (None, None) => 0.0,
        };
        let inner = Arm {
            side,
            axis,
            length,
            radius,
            angle,
        };
        inner.validate().map_err(value_error)?;
        Ok(PyArm { inner })
    }

    /// `"left"` or `"right"`.
    #[getter]
    fn side(&self) -> &'static str {
        match self.inner.side {
            Side::Left => "left",
            Side::Right => "right",
        }
    }
    /// Joint axis (x, y) in the robot frame \[m\].
    #[getter]
    fn axis(&self) -> (f64, f64) {
        (self.inner.axis[0], self.inner.axis[1])
    }
    /// Distance from the axis to the arm circle's centre \[m\].
    #[getter]
    fn length(&self) -> f64 {
        self.inner.length
    }
    /// Arm circle radius \[m\].
    #[getter]
    fn radius(&self) -> f64 {
        self.inner.radius
    }
    /// Joint angle \[rad\].
    #[getter]
    fn angle(&self) -> f64 {
        self.inner.angle
    }
    /// Joint angle \[deg\].
    #[getter]
    fn angle_deg(&self) -> f64 {
        self.inner.angle.to_degrees()
    }
    /// The arm circle (x, y, r).
    fn circle(&self) -> (f64, f64, f64) {
        let c = self.inner.circle();
        (c.center[0], c.center[1], c.radius)
    }
    fn __repr__(&self) -> String {
        format!(
            "Arm(side={:?}, axis=({}, {}), length={}, radius={}, angle_deg={})",
            self.side(),
            self.inner.axis[0],
            self.inner.axis[1],
            self.inner.length,
            self.inner.radius,
            self.angle_deg()
        )
    }
}

/// A multi-circle footprint (paper section 2). Immutable; `with_arm_angle` returns a new one.
#[pyclass(
    name = "Footprint",
    module = "fuzzyavoid._core",
    frozen,
    skip_from_py_object
)]
#[derive(Clone)]
pub struct PyFootprint {
    pub(crate) inner: Footprint,
}

fn map_angles<'py>(
    py: Python<'py>,
    phi: &Bound<'py, PyAny>,
    f: impl Fn(f64) -> f64,
) -> PyResult<Bound<'py, PyAny>> {
    if let Ok(x) = phi.extract::<f64>() {
        return Ok(f(x).into_pyobject(py)?.into_any());
    }
    let arr = as_f64_array(py, phi, "phi")?;
    let flat = arr.call_method1("ravel", ())?;
    let v = flat.extract::<PyReadonlyArray1<'py, f64>>()?;
    let out: Vec<f64> = v.as_array().iter().map(|&x| f(x)).collect();
    let shape = arr.getattr("shape")?;
    PyArray1::from_vec(py, out)
        .into_any()
        .call_method1("reshape", (shape,))
}

#[pymethods]
impl PyFootprint {
    /// A footprint from circles `[(x, y, r), ...]` in the robot frame; the first is the body.
    #[staticmethod]
    fn circles(circles: &Bound<'_, PyAny>) -> PyResult<Self> {
        let mut v = Vec::new();
        for (i, item) in circles
            .try_iter()
            .map_err(|_| PyTypeError::new_err("circles: expected a list of (x, y, r)"))?
            .enumerate()
        {
            let item = item?;
            let [x, y, r] = match item.extract::<(f64, f64, f64)>() {
                Ok((x, y, r)) => [x, y, r],
                Err(_) => item.extract::<[f64; 3]>().map_err(|_| {
                    PyTypeError::new_err(format!("circles[{i}]: expected (x, y, r) numbers"))
                })?,
            };
            v.push(Circle {
                center: [x, y],
                radius: r,
            });
        }
        Ok(PyFootprint {
            inner: Footprint::from_circles(v).map_err(value_error)?,
        })
    }

    /// A body circle of `body_radius` (at `body_center`) plus `arms`.
    #[staticmethod]
    #[pyo3(signature = (body_radius, arms=None, body_center=None))]
    fn with_arms(
        #[pyo3(from_py_with = a_body_radius)] body_radius: f64,
        #[pyo3(from_py_with = a_arms)] arms: Option<Vec<PyRef<'_, PyArm>>>,
        body_center: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let arms: Vec<Arm> = arms.unwrap_or_default().iter().map(|a| a.inner).collect();
        let c = match body_center {
            Some(b) => pair(b, "body_center")?,
            None => [0.0, 0.0],
        };
        Ok(PyFootprint {
            inner: Footprint::with_arms_at(c, body_radius, &arms).map_err(value_error)?,
        })
    }

    /// Width `w_R(phi)` (eq. 2) for travel direction `phi` \[rad\]; a float or an array.
    fn width<'py>(&self, py: Python<'py>, phi: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        map_angles(py, phi, |x| self.inner.width(x))
    }

    /// Contour `l_R(phi)` (eq. 1) along direction `phi` \[rad\]; a float or an array.
    fn contour<'py>(
        &self,
        py: Python<'py>,
        phi: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        map_angles(py, phi, |x| self.inner.contour(x))
    }

    /// Minimum of `w_R` over all directions \[m\].
    fn min_width(&self) -> f64 {
        self.inner.min_width()
    }

    /// Maximum of `w_R` over all directions \[m\].
    fn max_width(&self) -> f64 {
        self.inner.max_width()
    }

    /// `phi_star`: the narrowest travel direction \[rad\] in [-pi/2, pi/2) (0.1 degree grid).
    fn narrowest_direction(&self) -> f64 {
        self.inner.narrowest_direction()
    }

    /// Largest distance from the robot origin to the footprint \[m\].
    fn reach(&self) -> f64 {
        self.inner.reach()
    }

    /// The circles as a (K, 3) array of x, y, r.
    fn circle_array<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let rows: Vec<Vec<f64>> = self
            .inner
            .circles()
            .iter()
            .map(|c| vec![c.center[0], c.center[1], c.radius])
            .collect();
        PyArray2::from_vec2(py, &rows).expect("rows have equal length")
    }

    /// The arms (empty for a footprint built from circles).
    #[getter]
    fn arms(&self) -> Vec<PyArm> {
        self.inner
            .arms()
            .iter()
            .map(|a| PyArm { inner: *a })
            .collect()
    }

    /// A copy with arm `index` at joint angle `angle` \[rad\].
    fn with_arm_angle(
        &self,
        #[pyo3(from_py_with = index_arg)] index: usize,
        #[pyo3(from_py_with = a_arm_angle)] angle: f64,
    ) -> PyResult<Self> {
        let mut fp = self.inner.clone();
        fp.set_arm_angle(index, angle).map_err(value_error)?;
        Ok(PyFootprint { inner: fp })
    }

    fn __len__(&self) -> usize {
        self.inner.circles().len()
    }

    fn __repr__(&self) -> String {
        let cs: Vec<String> = self
            .inner
            .circles()
            .iter()
            .map(|c| format!("({:.4}, {:.4}, {:.4})", c.center[0], c.center[1], c.radius))
            .collect();
        format!("Footprint.circles([{}])", cs.join(", "))
    }
}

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
                        just_in_time=None,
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
        out.set_item("travel_distance", d.travel_distance)?;
        out.set_item("gap_normal", d.gap_normal)?;
        out.set_item("fast_turn", d.fast_turn)?;
        out.set_item("rotation_check", d.rotation_check)?;
        out.set_item("gap_subgoal", d.gap_subgoal)?;
        out.set_item("target_horizon", d.target_horizon)?;
        out.set_item("commit", d.commit)?;
        out.set_item("close_gaps", d.close_gaps)?;
        out.set_item("dead_band", d.dead_band)?;
        out.set_item("just_in_time", d.just_in_time)?;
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
        with_ranges(py, ranges, |r| {
            let scan = LaserScan {
                ranges: r,
                angle_min,
                angle_increment,
                range_min,
                range_max,
                mount,
            };
            ctrl.step_scan_moving(&scan, goal, velocity)
                .map(PyCommand::from)
                .map_err(value_error)
        })
    }

    /// Run one cycle like `step` and return every membership function of it (dict of 1-D
    /// arrays on the grid: phi, t_mu_O, t_mu_G, t_mu_mix, r_mu_M, r_mu_E, r_mu_O, r_mu_G,
    /// r_mu_mix, w_E) plus `"command"` and `"safety"` (what the safety layer did this cycle:
    /// speed_limit, scale, intervention, clearance; and `"interventions"`, the counts so far).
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

/// The native module `fuzzyavoid._core`.
#[pymodule]
#[pyo3(name = "_core")]
fn core_module(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyArm>()?;
    m.add_class::<PyFootprint>()?;
    m.add_class::<PyParams>()?;
    m.add_class::<PyCommand>()?;
    m.add_class::<PyController>()?;
    safety::register(m)?;
    sim::register(m)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
