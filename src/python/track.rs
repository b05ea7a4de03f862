//! Python binding of the tracker (`fuzzyavoid._core.Tracker`, `fuzzyavoid._core.Track`):
//! argument conversion only.

use super::{
    a_range_max, a_range_min, int_arg, named_args, real_arg, triple, value_error, with_scan,
};
use crate::track::{Track, Tracker, TrackerConfig};
use numpy::PyArray2;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The defaults (`TrackerConfig::DEFAULT`), written out as numbers in the signature below so
/// that Python shows them; these checks keep the two the same at compile time.
const D: TrackerConfig = TrackerConfig::DEFAULT;
const _: () = assert!(D.cluster_break == 0.2 && D.break_beams == 3.0 && D.min_points == 3);
const _: () = assert!(D.max_width == 1.0 && D.gate == 9.21 && D.confirm_hits == 3);
const _: () = assert!(D.min_width == 0.08);
const _: () = assert!(D.max_missed == 0.5 && D.accel_std == 0.5 && D.measurement_std == 0.05);
const _: () = assert!(D.initial_speed_std == 1.0 && D.moving_speed == 0.3);
const _: () = assert!(D.moving_distance == 0.3 && D.max_tracks == 64 && D.max_range == 8.0);
const _: () = assert!(D.grazing_beams == 4.0 && D.evidence_lag == 0.3);
const _: () = assert!(D.motion_threshold == 0.05);

named_args! {
    t_cluster_break: real_arg -> f64 = "cluster_break";
    t_break_beams: real_arg -> f64 = "break_beams";
    t_min_points: int_arg -> i64 = "min_points";
    t_max_width: real_arg -> f64 = "max_width";
    t_min_width: real_arg -> f64 = "min_width";
    t_gate: real_arg -> f64 = "gate";
    t_confirm_hits: int_arg -> i64 = "confirm_hits";
    t_max_missed: real_arg -> f64 = "max_missed";
    t_accel_std: real_arg -> f64 = "accel_std";
    t_measurement_std: real_arg -> f64 = "measurement_std";
    t_initial_speed_std: real_arg -> f64 = "initial_speed_std";
    t_moving_speed: real_arg -> f64 = "moving_speed";
    t_moving_distance: real_arg -> f64 = "moving_distance";
    t_max_tracks: int_arg -> i64 = "max_tracks";
    t_max_range: real_arg -> f64 = "max_range";
    t_grazing_beams: real_arg -> f64 = "grazing_beams";
    t_evidence_lag: real_arg -> f64 = "evidence_lag";
    t_motion_threshold: real_arg -> f64 = "motion_threshold";
    t_angle_min: real_arg -> f64 = "angle_min";
    t_angle_increment: real_arg -> f64 = "angle_increment";
    t_time: real_arg -> f64 = "time";
}

/// A count argument: at least 1 (the tracker's own check names the field for 0).
fn count(name: &str, v: i64, least: i64) -> PyResult<usize> {
    if v < least || v > u32::MAX as i64 {
        return Err(PyValueError::new_err(format!(
            "{name}: must be in {least}..={}, got {v}",
            u32::MAX
        )));
    }
    Ok(v as usize)
}

/// One tracked body, odometry frame (SI units).
#[pyclass(
    name = "Track",
    module = "fuzzyavoid._core",
    frozen,
    skip_from_py_object
)]
#[derive(Clone)]
pub struct PyTrack {
    inner: Track,
}

#[pymethods]
impl PyTrack {
    /// Unique for the tracker's life.
    #[getter]
    fn id(&self) -> u64 {
        self.inner.id
    }
    /// Centre (x, y) [m].
    #[getter]
    fn position(&self) -> (f64, f64) {
        (self.inner.position[0], self.inner.position[1])
    }
    /// Velocity (vx, vy) [m/s].
    #[getter]
    fn velocity(&self) -> (f64, f64) {
        (self.inner.velocity[0], self.inner.velocity[1])
    }
    /// Speed [m/s].
    #[getter]
    fn speed(&self) -> f64 {
        self.inner.speed()
    }
    /// Covariance of (x, y, vx, vy), a (4, 4) array [m^2, m^2/s, m^2/s^2].
    #[getter]
    fn covariance<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let rows: Vec<Vec<f64>> = self.inner.covariance.iter().map(|r| r.to_vec()).collect();
        PyArray2::from_vec2(py, &rows).map_err(|e| PyValueError::new_err(e.to_string()))
    }
    /// Radius [m]: half the width seen, smoothed.
    #[getter]
    fn radius(&self) -> f64 {
        self.inner.radius
    }
    /// Confirmed (enough hits in a row).
    #[getter]
    fn confirmed(&self) -> bool {
        self.inner.confirmed
    }
    /// Confirmed and moving.
    #[getter]
    fn moving(&self) -> bool {
        self.inner.moving
    }
    /// Hits so far.
    #[getter]
    fn hits(&self) -> u32 {
        self.inner.hits
    }
    /// Time of the first hit [s].
    #[getter]
    fn born(&self) -> f64 {
        self.inner.born
    }
    /// Time of the last hit [s].
    #[getter]
    fn last_seen(&self) -> f64 {
        self.inner.last_seen
    }
    /// Where the track will be `dt` seconds on at its present velocity, (x, y) [m].
    fn predicted(&self, dt: f64) -> (f64, f64) {
        let p = self.inner.predicted(dt);
        (p[0], p[1])
    }
    /// The track as the safety governor keeps clear of it, in the robot frame of a base at
    /// `pose` (x, y, yaw) [m, rad], odometry frame: (x, y, vx, vy, radius) [m, m/s], the disc
    /// grown by twice the position's standard deviation (a row of `set_movers`).
    fn mover(&self, pose: &Bound<'_, PyAny>) -> PyResult<(f64, f64, f64, f64, f64)> {
        let m = self.inner.mover(triple(pose, "pose")?);
        Ok((
            m.center[0],
            m.center[1],
            m.velocity[0],
            m.velocity[1],
            m.radius,
        ))
    }
    fn __repr__(&self) -> String {
        let t = &self.inner;
        format!(
            "Track(id={}, position=({:.3}, {:.3}), velocity=({:.3}, {:.3}), radius={:.3}, \
             confirmed={}, moving={})",
            t.id,
            t.position[0],
            t.position[1],
            t.velocity[0],
            t.velocity[1],
            t.radius,
            if t.confirmed { "True" } else { "False" },
            if t.moving { "True" } else { "False" },
        )
    }
}

/// The multi-target tracker: scans and odometry in, tracks out (`docs/ALGORITHM.md`,
/// "Tracking"; lengths in metres, times in seconds).
#[pyclass(name = "Tracker", module = "fuzzyavoid._core")]
pub struct PyTracker {
    inner: Tracker,
}

#[pymethods]
impl PyTracker {
    #[new]
    #[pyo3(signature = (*, cluster_break=0.2, break_beams=3.0, min_points=3, max_width=1.0, min_width=0.08,
                        gate=9.21, confirm_hits=3, max_missed=0.5, accel_std=0.5,
                        measurement_std=0.05, initial_speed_std=1.0, moving_speed=0.3,
                        moving_distance=0.3, max_tracks=64, max_range=8.0, grazing_beams=4.0,
                        evidence_lag=0.3, motion_threshold=0.05))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        #[pyo3(from_py_with = t_cluster_break)] cluster_break: f64,
        #[pyo3(from_py_with = t_break_beams)] break_beams: f64,
        #[pyo3(from_py_with = t_min_points)] min_points: i64,
        #[pyo3(from_py_with = t_max_width)] max_width: f64,
        #[pyo3(from_py_with = t_min_width)] min_width: f64,
        #[pyo3(from_py_with = t_gate)] gate: f64,
        #[pyo3(from_py_with = t_confirm_hits)] confirm_hits: i64,
        #[pyo3(from_py_with = t_max_missed)] max_missed: f64,
        #[pyo3(from_py_with = t_accel_std)] accel_std: f64,
        #[pyo3(from_py_with = t_measurement_std)] measurement_std: f64,
        #[pyo3(from_py_with = t_initial_speed_std)] initial_speed_std: f64,
        #[pyo3(from_py_with = t_moving_speed)] moving_speed: f64,
        #[pyo3(from_py_with = t_moving_distance)] moving_distance: f64,
        #[pyo3(from_py_with = t_max_tracks)] max_tracks: i64,
        #[pyo3(from_py_with = t_max_range)] max_range: f64,
        #[pyo3(from_py_with = t_grazing_beams)] grazing_beams: f64,
        #[pyo3(from_py_with = t_evidence_lag)] evidence_lag: f64,
        #[pyo3(from_py_with = t_motion_threshold)] motion_threshold: f64,
    ) -> PyResult<Self> {
        let config = TrackerConfig {
            cluster_break,
            break_beams,
            min_points: count("min_points", min_points, 1)?,
            max_width,
            min_width,
            gate,
            confirm_hits: count("confirm_hits", confirm_hits, 1)? as u32,
            max_missed,
            accel_std,
            measurement_std,
            initial_speed_std,
            moving_speed,
            moving_distance,
            max_tracks: count("max_tracks", max_tracks, 1)?,
            max_range,
            grazing_beams,
            evidence_lag,
            motion_threshold,
        };
        Ok(PyTracker {
            inner: Tracker::new(config).map_err(value_error)?,
        })
    }

    /// One scan (ROS `sensor_msgs/LaserScan` fields, REP 117 meanings of NaN and +-inf) taken
    /// at `time` [s] from the robot at `pose` (x, y, yaw in the odometry frame [m, rad]);
    /// `mount` is the sensor's pose in the robot frame. Returns every track (a list of
    /// `Track`, oldest first). ValueError, named: the scan's fields, a non-finite pose or
    /// time, a time earlier than the last update's.
    #[pyo3(signature = (ranges, angle_min, angle_increment, pose, time, range_min=0.0,
                        range_max=f64::INFINITY, mount=None))]
    #[allow(clippy::too_many_arguments)]
    fn update<'py>(
        &mut self,
        py: Python<'py>,
        ranges: &Bound<'py, PyAny>,
        #[pyo3(from_py_with = t_angle_min)] angle_min: f64,
        #[pyo3(from_py_with = t_angle_increment)] angle_increment: f64,
        pose: &Bound<'py, PyAny>,
        #[pyo3(from_py_with = t_time)] time: f64,
        #[pyo3(from_py_with = a_range_min)] range_min: f64,
        #[pyo3(from_py_with = a_range_max)] range_max: f64,
        mount: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Vec<PyTrack>> {
        let pose = triple(pose, "pose")?;
        let mount = mount.map(|m| triple(m, "mount")).transpose()?;
        let tracker = &mut self.inner;
        let fields = [angle_min, angle_increment, range_min, range_max];
        with_scan(py, ranges, fields, mount, |scan| {
            tracker
                .update(scan, pose, time)
                .map(|ts| ts.iter().map(|&inner| PyTrack { inner }).collect())
                .map_err(value_error)
        })
    }

    /// Every track after the last update (a list of `Track`).
    #[getter]
    fn tracks(&self) -> Vec<PyTrack> {
        self.inner
            .tracks()
            .iter()
            .map(|&inner| PyTrack { inner })
            .collect()
    }

    /// The last update's measurements: a list of dicts with center (x, y) [m], radius [m],
    /// points, partial (seen only in part) and moved (showed motion against an earlier scan).
    #[getter]
    fn detections<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        self.inner
            .detections()
            .iter()
            .map(|d| {
                let dict = PyDict::new(py);
                dict.set_item("center", (d.center[0], d.center[1]))?;
                dict.set_item("radius", d.radius)?;
                dict.set_item("points", d.points)?;
                dict.set_item("partial", d.partial)?;
                dict.set_item("moved", d.moved)?;
                Ok(dict)
            })
            .collect()
    }

    /// Forget every track (ids go on from where they were).
    fn reset(&mut self) {
        self.inner.reset();
    }
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyTrack>()?;
    m.add_class::<PyTracker>()?;
    Ok(())
}
