//! `Arm` and `Footprint`.

use super::*;
use crate::footprint::{Arm, Circle, Footprint, Side};
use numpy::{PyArray1, PyArray2, PyReadonlyArray1};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;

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

pub(super) fn map_angles<'py>(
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

    /// As `with_arm_angle`, the angle in degrees.
    fn with_arm_angle_deg(
        &self,
        #[pyo3(from_py_with = index_arg)] index: usize,
        #[pyo3(from_py_with = a_arm_angle_deg)] angle_deg: f64,
    ) -> PyResult<Self> {
        crate::error::finite("angle_deg", angle_deg).map_err(value_error)?;
        self.with_arm_angle(index, angle_deg.to_radians())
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
