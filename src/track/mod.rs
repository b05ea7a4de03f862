//! Tracking what moves (`docs/ALGORITHM.md`, "Tracking"): people and other movers seen in the
//! scan, with their velocity, in the odometry frame.
//!
//! One [`Tracker::update`] per scan:
//!
//! 1. **Clusters**: the scan's points cut at the edges of eq. 10 ([`crate::gaps::clusters`]),
//!    with the limit `max(cluster_break, break_beams * r * |angle_increment|)` at range `r`, so
//!    that the spacing of the beams far away does not split one body.
//! 2. **Measurements**: a cluster of at least `min_points` points no wider than `max_width` is a
//!    body seen from one side; its centre is the points' mean moved away from the sensor by
//!    `pi/4` of its half-width (the mean depth of a circle's near half sampled evenly across
//!    its width), in the odometry frame (the robot's `pose`). Wider clusters are walls,
//!    narrower than `min_width` fragments of a surface, and a cluster whose points are more
//!    than `grazing_beams` beam spacings apart is a wall seen at a grazing angle. A body
//!    cut in two by a nearer cluster in front of it is joined into one detection; a detection
//!    seen only in part ([`Detection::partial`]) is weighed as uncertain.
//! 3. **Association**: each track's predicted position is matched with the measurement of the
//!    smallest squared Mahalanobis distance under the gate (`gate`, chi-square with 2 degrees
//!    of freedom; 9.21 is 99 %), pairs taken greedily in order of distance (a global nearest
//!    neighbour).
//! 4. **Filters**: a constant-velocity Kalman filter per track (white acceleration
//!    `accel_std`, measurement `measurement_std`).
//! 5. **Births and deaths**: a measurement matched to no track and seen whole (each end of its
//!    cluster against something behind it or nothing within range; not beside a dropped beam,
//!    something nearer or the edge of the view) starts a tentative track; it is confirmed after `confirm_hits` hits in a row and dropped if missed before; a confirmed
//!    track is dropped after `max_missed` seconds without a hit.
//! 6. **Moving or static**: a confirmed track is moving when its speed is at least
//!    `moving_speed` and surely so (twice its standard deviation along its direction, or a mean
//!    speed of `moving_speed` over the last second of its filtered centres), and it has gone at
//!    least `moving_distance` from where it was first seen; it starts moving only after
//!    `confirm_hits` whole views in a row, each of which showed motion in the scans
//!    themselves ([`Detection::moved`], `motion.rs`: its points lie where a scan of
//!    `evidence_lag` before saw free space, or that scan's points near it where this one does).
//!    Anything else (a post, a table leg, a wall's end whose cluster changes as the robot
//!    passes) is kept as a static track.

mod kalman;
mod motion;

use crate::error::{finite, positive, Error, Result};
use crate::safety::Mover;
use crate::scan::{Beam, LaserScan};
use kalman::CvFilter;
use motion::History;

/// The tracker's settings. Lengths in metres, times in seconds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackerConfig {
    /// Consecutive points farther apart than this \[m\] begin a new cluster (at least;
    /// see `break_beams`). Default 0.2.
    pub cluster_break: f64,
    /// ... or farther apart than this many beam spacings at their range (`r * |increment|`).
    /// Default 3.
    pub break_beams: f64,
    /// A cluster needs at least this many points to be measured. Default 3.
    pub min_points: usize,
    /// A cluster wider than this \[m\] is a wall, not a body. Default 1.0.
    pub max_width: f64,
    /// A cluster narrower than this \[m\] is a fragment of a surface (a corner, an edge),
    /// not a body: a person's leg is about 0.1 m across. Default 0.08.
    pub min_width: f64,
    /// Gate on the squared Mahalanobis distance (chi-square, 2 degrees of freedom). Default
    /// 9.21 (99 %).
    pub gate: f64,
    /// Hits in a row that confirm a track. Default 3.
    pub confirm_hits: u32,
    /// A confirmed track is dropped after this long \[s\] without a hit. Default 0.5.
    pub max_missed: f64,
    /// Standard deviation of the white acceleration \[m/s^2\]. Default 0.5.
    pub accel_std: f64,
    /// Standard deviation of a measured centre \[m\]. Default 0.05.
    pub measurement_std: f64,
    /// Standard deviation of a new track's speed \[m/s\] (in each axis). Default 1.0.
    pub initial_speed_std: f64,
    /// A track moves when its speed is at least this \[m/s\] ... Default 0.3.
    pub moving_speed: f64,
    /// ... and it has gone at least this far \[m\] from where it was first seen. Default 0.3.
    pub moving_distance: f64,
    /// At most this many tracks at once (new measurements beyond it start none). Default 64.
    pub max_tracks: usize,
    /// Returns farther than this \[m\] from the sensor are not tracked. Default 8.
    pub max_range: f64,
    /// A cluster wider than this many beam spacings (`r * |increment|` at its mean range) per
    /// point is a surface seen at a grazing angle (a wall along the robot's way; a body facing
    /// the sensor spans about one spacing per point), not a body. Default 4.
    pub grazing_beams: f64,
    /// The scan a detection is compared with for evidence of motion is the newest at least
    /// this old \[s\]. Default 0.3.
    pub evidence_lag: f64,
    /// A point lies in what the other scan saw as free space when that scan's range toward it
    /// is longer by more than this \[m\]; a cluster's end beside a beam with nothing within
    /// range is the body's own when it lies this much within the range. Default 0.05.
    pub motion_threshold: f64,
}

/// The share of a detection's compared points that must lie in space the other scan saw free
/// for the detection to show motion.
pub const MOTION_FRACTION: f64 = 0.25;

impl Default for TrackerConfig {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl TrackerConfig {
    /// The defaults (as [`Default`]), usable in constants.
    pub const DEFAULT: TrackerConfig = TrackerConfig {
        cluster_break: 0.2,
        break_beams: 3.0,
        min_points: 3,
        max_width: 1.0,
        min_width: 0.08,
        gate: 9.21,
        confirm_hits: 3,
        max_missed: 0.5,
        accel_std: 0.5,
        measurement_std: 0.05,
        initial_speed_std: 1.0,
        moving_speed: 0.3,
        moving_distance: 0.3,
        max_tracks: 64,
        max_range: 8.0,
        grazing_beams: 4.0,
        evidence_lag: 0.3,
        motion_threshold: 0.05,
    };

    /// Checks every field; errors name it.
    pub fn validate(&self) -> Result<()> {
        positive("cluster_break", self.cluster_break)?;
        crate::error::non_negative("break_beams", self.break_beams)?;
        if self.min_points < 1 {
            return Err(Error::invalid("min_points", "must be >= 1, got 0"));
        }
        positive("max_width", self.max_width)?;
        crate::error::non_negative("min_width", self.min_width)?;
        if self.min_width >= self.max_width {
            return Err(Error::invalid(
                "min_width",
                format!(
                    "must be below max_width ({}), got {}",
                    self.max_width, self.min_width
                ),
            ));
        }
        positive("gate", self.gate)?;
        if self.confirm_hits < 1 {
            return Err(Error::invalid("confirm_hits", "must be >= 1, got 0"));
        }
        positive("max_missed", self.max_missed)?;
        positive("accel_std", self.accel_std)?;
        positive("measurement_std", self.measurement_std)?;
        positive("initial_speed_std", self.initial_speed_std)?;
        crate::error::non_negative("moving_speed", self.moving_speed)?;
        crate::error::non_negative("moving_distance", self.moving_distance)?;
        positive("max_range", self.max_range)?;
        positive("grazing_beams", self.grazing_beams)?;
        crate::error::non_negative("evidence_lag", self.evidence_lag)?;
        positive("motion_threshold", self.motion_threshold)?;
        if self.max_tracks < 1 {
            return Err(Error::invalid("max_tracks", "must be >= 1, got 0"));
        }
        Ok(())
    }
}

/// One tracked body, odometry frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Track {
    /// Unique for the tracker's life (never reused).
    pub id: u64,
    /// Centre \[m\].
    pub position: [f64; 2],
    /// Velocity \[m/s\].
    pub velocity: [f64; 2],
    /// Covariance of `(x, y, vx, vy)` \[m^2, m^2/s, m^2/s^2\].
    pub covariance: [[f64; 4]; 4],
    /// Radius \[m\]: half the width seen, smoothed.
    pub radius: f64,
    /// Confirmed (`confirm_hits` hits in a row); a tentative track may be noise.
    pub confirmed: bool,
    /// Confirmed and moving (see the module's rule 6); a static track is a still body.
    pub moving: bool,
    /// Hits so far.
    pub hits: u32,
    /// Time of the first hit \[s\].
    pub born: f64,
    /// Time of the last hit \[s\].
    pub last_seen: f64,
}

impl Track {
    /// Speed \[m/s\].
    pub fn speed(&self) -> f64 {
        self.velocity[0].hypot(self.velocity[1])
    }

    /// Where the track will be `dt` \[s\] after its last update at its present velocity.
    pub fn predicted(&self, dt: f64) -> [f64; 2] {
        [
            self.position[0] + self.velocity[0] * dt,
            self.position[1] + self.velocity[1] * dt,
        ]
    }

    /// The track as the safety governor keeps clear of it ([`Mover`], robot frame of a base at
    /// `pose` = (x, y, yaw) in the odometry frame): its centre and velocity turned into that
    /// frame, its disc grown by twice the position's standard deviation.
    pub fn mover(&self, pose: [f64; 3]) -> Mover {
        let [x, y, yaw] = pose;
        let (s, c) = yaw.sin_cos();
        let d = [self.position[0] - x, self.position[1] - y];
        let v = self.velocity;
        let var = self.covariance[0][0].max(self.covariance[1][1]);
        Mover {
            center: [c * d[0] + s * d[1], -s * d[0] + c * d[1]],
            velocity: [c * v[0] + s * v[1], -s * v[0] + c * v[1]],
            radius: self.radius + 2.0 * var.sqrt(),
        }
    }
}

/// A measurement: a cluster's centre and half-width, odometry frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Detection {
    /// Estimated centre of the body \[m\].
    pub center: [f64; 2],
    /// Half the cluster's width \[m\].
    pub radius: f64,
    /// Points in the cluster.
    pub points: usize,
    /// Seen only in part: an end of the cluster is hidden behind something nearer, at the
    /// edge of the field of view or of the range, or beside a dropped beam. Its centre and
    /// width are then uncertain: it is weighed as a measurement of standard deviation
    /// `max_width / 4` and does not change the track's radius.
    pub partial: bool,
    /// Shows motion: at least [`MOTION_FRACTION`] of its points compared with the scan of
    /// `evidence_lag` before (and of that scan's points near it compared with this one) lie in
    /// space the other scan saw free.
    pub moved: bool,
}

/// A cluster's summary, sensor frame.
#[derive(Debug, Clone, Copy)]
struct Blob {
    sum: [f64; 2],
    n: usize,
    first: [f64; 2],
    last: [f64; 2],
    width: f64,
    first_range: f64,
    last_range: f64,
    nearest: f64,
    partial: bool,
    /// Joined into a later blob (a body cut in two by a nearer one).
    merged: bool,
    /// Points too far apart for their range: a surface seen at a grazing angle.
    grazing: bool,
    /// Its points: one run `(start, len)` of the scan's points, or two for a joined body.
    parts: [(usize, usize); 2],
}

fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

#[derive(Debug, Clone)]
struct Entry {
    track: Track,
    filter: CvFilter,
    first: [f64; 2],
    hit_now: bool,
    /// Hits in a row seen whole.
    whole: u32,
    /// Whole views in a row that showed motion.
    evidence: u32,
    /// The filtered centre at most every [`TRAIL_SPACING`], newest last: (time, centre).
    trail: [(f64, [f64; 2]); TRAIL],
    trail_len: usize,
}

/// Samples of an entry's trail, and their least spacing \[s\].
const TRAIL: usize = 16;
const TRAIL_SPACING: f64 = 0.1;
/// Rule 6's other sureness: the mean velocity over at least this \[s\] of the trail.
const SURE_WINDOW: f64 = 1.0;

impl Entry {
    /// Records the filtered centre at `time` in the trail.
    fn remember(&mut self, time: f64) {
        let p = [self.filter.x[0], self.filter.x[1]];
        if self.trail_len > 0 && time - self.trail[self.trail_len - 1].0 < TRAIL_SPACING {
            return;
        }
        if self.trail_len == TRAIL {
            self.trail.copy_within(1.., 0);
            self.trail_len -= 1;
        }
        self.trail[self.trail_len] = (time, p);
        self.trail_len += 1;
    }

    /// The mean speed \[m/s\] over the newest stretch of the trail at least
    /// [`SURE_WINDOW`] long (0 when the trail is shorter).
    fn mean_speed(&self) -> f64 {
        if self.trail_len < 2 {
            return 0.0;
        }
        let (t1, p1) = self.trail[self.trail_len - 1];
        for k in (0..self.trail_len - 1).rev() {
            let (t0, p0) = self.trail[k];
            if t1 - t0 >= SURE_WINDOW {
                return dist(p0, p1) / (t1 - t0);
            }
        }
        0.0
    }
}

/// The multi-target tracker: scans and odometry in, [`Track`]s out.
///
/// ```
/// use fuzzyavoid::track::{Tracker, TrackerConfig};
/// use fuzzyavoid::LaserScan;
/// let mut tracker = Tracker::new(TrackerConfig::default())?;
/// // a post of radius 0.1 m, 2 m ahead, seen by a 1440-beam scan from a robot that stands still
/// let n = 1440;
/// let inc = std::f64::consts::TAU / n as f64;
/// let ranges: Vec<f64> = (0..n)
///     .map(|k| {
///         let a = -std::f64::consts::PI + k as f64 * inc;
///         let c = a.cos();
///         // the ray meets the circle where r^2 - 4 r cos(a) + 2^2 - 0.1^2 = 0
///         let disc = 16.0 * c * c - 4.0 * (4.0 - 0.01);
///         if disc < 0.0 || c <= 0.0 { f64::INFINITY } else { (4.0 * c - disc.sqrt()) / 2.0 }
///     })
///     .collect();
/// let scan = LaserScan::new(&ranges, -std::f64::consts::PI, inc);
/// for k in 0..5 {
///     tracker.update(&scan, [0.0, 0.0, 0.0], k as f64 * 0.1)?;
/// }
/// let post = tracker.tracks().iter().find(|t| t.confirmed).expect("a confirmed track");
/// assert!((post.position[0] - 2.0).abs() < 0.05 && !post.moving);
/// # Ok::<(), fuzzyavoid::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct Tracker {
    config: TrackerConfig,
    entries: Vec<Entry>,
    tracks: Vec<Track>,
    detections: Vec<Detection>,
    next_id: u64,
    last_time: Option<f64>,
    points: Vec<[f64; 2]>,
    beams: Vec<(usize, f64)>,
    clusters: Vec<(usize, usize)>,
    blobs: Vec<Blob>,
    odom: Vec<[f64; 2]>,
    history: History,
    pairs: Vec<(f64, usize, usize)>,
    used: Vec<bool>,
}

impl Tracker {
    /// A tracker with `config` (checked; errors name the field).
    pub fn new(config: TrackerConfig) -> Result<Self> {
        config.validate()?;
        Ok(Tracker {
            config,
            entries: Vec::new(),
            tracks: Vec::new(),
            detections: Vec::new(),
            next_id: 0,
            last_time: None,
            points: Vec::new(),
            beams: Vec::new(),
            clusters: Vec::new(),
            blobs: Vec::new(),
            odom: Vec::new(),
            history: History::default(),
            pairs: Vec::new(),
            used: Vec::new(),
        })
    }

    /// The settings.
    pub fn config(&self) -> &TrackerConfig {
        &self.config
    }

    /// Every track (tentative and confirmed) after the last update, oldest first.
    pub fn tracks(&self) -> &[Track] {
        &self.tracks
    }

    /// The last update's measurements (for pictures and debugging).
    pub fn detections(&self) -> &[Detection] {
        &self.detections
    }

    /// Forget every track (ids go on from where they were).
    pub fn reset(&mut self) {
        self.entries.clear();
        self.tracks.clear();
        self.detections.clear();
        self.history.clear();
        self.last_time = None;
    }

    /// One scan taken at `time` \[s\] from the robot at `pose` (x, y, yaw in the odometry frame
    /// \[m, rad\]): predict, measure, associate, update, and return the tracks. Errors, named:
    /// the scan's fields (as [`LaserScan::validate`]), a non-finite `pose` or `time`, a `time`
    /// earlier than the last update's.
    pub fn update(&mut self, scan: &LaserScan, pose: [f64; 3], time: f64) -> Result<&[Track]> {
        scan.validate()?;
        for v in pose {
            finite("pose", v)?;
        }
        finite("time", time)?;
        if let Some(t0) = self.last_time {
            if time < t0 {
                return Err(Error::invalid(
                    "time",
                    format!("must not go back: {time} after {t0}"),
                ));
            }
        }
        let dt = self.last_time.map_or(0.0, |t0| time - t0);
        self.last_time = Some(time);
        if dt > self.config.max_missed {
            // scans this far apart cannot be associated: every track starts anew
            self.entries.clear();
        }
        let cfg = self.config;
        for e in &mut self.entries {
            e.filter.predict(dt, cfg.accel_std);
            if !e.hit_now {
                e.whole = 0;
            }
            e.hit_now = false;
        }
        let keep = 2.0 * cfg.evidence_lag + cfg.max_missed;
        self.history.push(scan, pose, time, cfg.max_range, keep);
        self.measure(scan, pose);
        self.associate(time);
        self.births(time);
        // deaths: a tentative track missed once, a confirmed one missed for `max_missed`
        self.entries.retain(|e| {
            e.hit_now || (e.track.confirmed && time - e.track.last_seen <= cfg.max_missed)
        });
        self.tracks.clear();
        for e in &mut self.entries {
            e.track.position = [e.filter.x[0], e.filter.x[1]];
            e.track.velocity = [e.filter.x[2], e.filter.x[3]];
            for (i, row) in e.track.covariance.iter_mut().enumerate() {
                for (j, v) in row.iter_mut().enumerate() {
                    *v = e.filter.p[(i, j)];
                }
            }
            // to start moving a track needs `confirm_hits` whole views in a row; a moving track
            // half hidden for a while stays moving as long as rule 6 holds
            e.remember(time);
            e.track.moving = e.track.confirmed
                && (e.track.moving
                    || (e.whole >= cfg.confirm_hits && e.evidence >= cfg.confirm_hits))
                && moving(&cfg, &e.filter, e.first, e.mean_speed());
            self.tracks.push(e.track);
        }
        Ok(&self.tracks)
    }

    /// Cut the scan into clusters and turn the body-sized ones into detections.
    fn measure(&mut self, scan: &LaserScan, pose: [f64; 3]) {
        let cfg = self.config;
        let (mx, my, myaw) = scan.mount.map_or((0.0, 0.0, 0.0), |[x, y, a]| (x, y, a));
        self.points.clear();
        self.beams.clear();
        for (k, &r) in scan.ranges.iter().enumerate() {
            if let Beam::Return(r) = scan.beam(r).within(cfg.max_range) {
                let (s, c) = (myaw + scan.angle_min + k as f64 * scan.angle_increment).sin_cos();
                self.points.push([mx + r * c, my + r * s]);
                self.beams.push((k, r));
            }
        }
        let inc = scan.angle_increment.abs();
        let limit = |a: [f64; 2], b: [f64; 2]| {
            let r = (a[0] - mx)
                .hypot(a[1] - my)
                .max((b[0] - mx).hypot(b[1] - my));
            cfg.cluster_break.max(cfg.break_beams * r * inc)
        };
        let cyclic = scan.is_full_circle();
        crate::gaps::clusters(&self.points, cyclic, limit, &mut self.clusters);
        let (s, c) = pose[2].sin_cos();
        let to_odom = |p: [f64; 2]| [pose[0] + c * p[0] - s * p[1], pose[1] + s * p[0] + c * p[1]];
        let n = scan.ranges.len();
        // whether the beam beside a cluster's end beam `k` (of range `r`), one step `dir` on,
        // shows the end as the body's own: a return behind it, or nothing within a range
        // the body's end is well short of
        let end_seen = |k: usize, r: f64, dir: isize| -> bool {
            let next = k as isize + dir;
            let next = if (0..n as isize).contains(&next) {
                next as usize
            } else if cyclic {
                next.rem_euclid(n as isize) as usize
            } else {
                return false; // the edge of the field of view
            };
            match scan.beam(scan.ranges[next]).within(cfg.max_range) {
                Beam::Return(rn) => rn > r,
                Beam::Clear => r < scan.range_max.min(cfg.max_range) - cfg.motion_threshold,
                Beam::Invalid => false,
            }
        };
        // per cluster: its points' sum, count, ends, width and nearest range
        self.blobs.clear();
        let m = self.points.len();
        let dir = if scan.angle_increment > 0.0 { 1 } else { -1 };
        for &(start, len) in &self.clusters {
            let at = |k: usize| self.points[(start + k) % m];
            let (first, last) = (at(0), at(len - 1));
            let mut sum = [0.0, 0.0];
            let mut width2: f64 = 0.0;
            for k in 0..len {
                let p = at(k);
                sum[0] += p[0];
                sum[1] += p[1];
                let d1 = (p[0] - first[0]).powi(2) + (p[1] - first[1]).powi(2);
                let d2 = (p[0] - last[0]).powi(2) + (p[1] - last[1]).powi(2);
                width2 = width2.max(d1).max(d2);
            }
            let (kf, rf) = self.beams[start];
            let (kl, rl) = self.beams[(start + len - 1) % m];
            let (near, range_sum) = (0..len)
                .map(|k| self.beams[(start + k) % m].1)
                .fold((f64::INFINITY, 0.0), |(a, s), r| (a.min(r), s + r));
            let spacing = cfg.grazing_beams * (range_sum / len as f64) * inc;
            let grazing = len > 1 && width2.sqrt() > (len - 1) as f64 * spacing;
            self.blobs.push(Blob {
                sum,
                n: len,
                first,
                last,
                width: width2.sqrt(),
                first_range: rf,
                last_range: rl,
                nearest: near,
                partial: !(end_seen(kf, rf, -dir) && end_seen(kl, rl, dir)),
                merged: false,
                grazing,
                parts: [(start, len), (0, 0)],
            });
        }
        // a body cut in two by something nearer in front of it (a post, another person): the
        // pieces on either side of the nearer cluster are one detection, seen in part
        let nb = self.blobs.len();
        for i in 0..nb.saturating_sub(2) {
            let (a, o, b) = (self.blobs[i], self.blobs[i + 1], self.blobs[i + 2]);
            if a.merged
                || o.nearest + cfg.cluster_break > a.last_range.min(b.first_range)
                || dist(a.first, b.last) > cfg.max_width
            {
                continue;
            }
            let joined = Blob {
                sum: [a.sum[0] + b.sum[0], a.sum[1] + b.sum[1]],
                n: a.n + b.n,
                first: a.first,
                last: b.last,
                width: a.width.max(b.width).max(dist(a.first, b.last)),
                first_range: a.first_range,
                last_range: b.last_range,
                nearest: a.nearest.min(b.nearest),
                partial: true,
                merged: false,
                grazing: a.grazing || b.grazing,
                parts: [a.parts[0], b.parts[0]],
            };
            self.blobs[i].merged = true;
            self.blobs[i + 2] = joined;
        }
        self.detections.clear();
        for blob in &self.blobs {
            if blob.merged
                || blob.grazing
                || blob.n < cfg.min_points
                || blob.width > cfg.max_width
                || blob.width < cfg.min_width
            {
                continue;
            }
            let mean = [blob.sum[0] / blob.n as f64, blob.sum[1] / blob.n as f64];
            let radius = 0.5 * blob.width;
            let u = [mean[0] - mx, mean[1] - my];
            let d = u[0].hypot(u[1]);
            let centre = if d > 0.0 {
                let push = std::f64::consts::FRAC_PI_4 * radius / d;
                [mean[0] + push * u[0], mean[1] + push * u[1]]
            } else {
                mean
            };
            self.odom.clear();
            for &(start, len) in &blob.parts {
                self.odom
                    .extend((0..len).map(|k| to_odom(self.points[(start + k) % m])));
            }
            let center = to_odom(centre);
            let e = self.history.evidence(
                &self.odom,
                center,
                radius,
                0.5 * cfg.max_width,
                cfg.evidence_lag,
                cfg.motion_threshold,
            );
            self.detections.push(Detection {
                center,
                radius,
                points: blob.n,
                partial: blob.partial,
                moved: e.counted >= cfg.min_points
                    && e.free as f64 >= MOTION_FRACTION * e.counted as f64,
            });
        }
    }

    /// Gated global nearest neighbour: the pairs under the gate, taken in order of distance.
    fn associate(&mut self, time: f64) {
        let cfg = self.config;
        let r_full = cfg.measurement_std * cfg.measurement_std;
        let r_partial = r_full + (0.25 * cfg.max_width).powi(2);
        let var = |d: &Detection| if d.partial { r_partial } else { r_full };
        self.pairs.clear();
        for (i, e) in self.entries.iter().enumerate() {
            // |y|^2 / trace(S) bounds y' S^-1 y from below: most pairs end here
            for (j, d) in self.detections.iter().enumerate() {
                let r = var(d);
                let trace = e.filter.p[(0, 0)] + e.filter.p[(1, 1)] + 2.0 * r;
                let y2 =
                    (d.center[0] - e.filter.x[0]).powi(2) + (d.center[1] - e.filter.x[1]).powi(2);
                if y2 > cfg.gate * trace {
                    continue;
                }
                if let Some(d2) = e.filter.distance2(d.center, r) {
                    if d2 <= cfg.gate {
                        self.pairs.push((d2, i, j));
                    }
                }
            }
        }
        self.pairs
            .sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
        self.used.clear();
        self.used.resize(self.detections.len(), false);
        for &(_, i, j) in &self.pairs {
            let e = &mut self.entries[i];
            if e.hit_now || self.used[j] {
                continue;
            }
            let d = self.detections[j];
            self.used[j] = true;
            e.hit_now = true;
            e.whole = if d.partial { 0 } else { e.whole + 1 };
            if !d.partial {
                e.evidence = if d.moved { e.evidence + 1 } else { 0 };
            }
            e.filter.update(d.center, var(&d));
            let t = &mut e.track;
            t.hits += 1;
            t.last_seen = time;
            if !d.partial {
                t.radius = 0.7 * t.radius + 0.3 * d.radius;
            }
            if t.hits >= cfg.confirm_hits {
                t.confirmed = true;
            }
        }
    }

    /// A tentative track for each detection matched to none.
    fn births(&mut self, time: f64) {
        let cfg = self.config;
        for (j, d) in self.detections.iter().enumerate() {
            // a body seen only in part (at the edge of the view or the range, behind another)
            // starts no track: its centre would be wrong and its speed with it
            if self.used[j] || d.partial || self.entries.len() >= cfg.max_tracks {
                continue;
            }
            let filter = CvFilter::new(d.center, cfg.measurement_std, cfg.initial_speed_std);
            self.entries.push(Entry {
                track: Track {
                    id: self.next_id,
                    position: d.center,
                    velocity: [0.0, 0.0],
                    covariance: [[0.0; 4]; 4],
                    radius: d.radius,
                    confirmed: cfg.confirm_hits <= 1,
                    moving: false,
                    hits: 1,
                    born: time,
                    last_seen: time,
                },
                filter,
                first: d.center,
                hit_now: true,
                whole: 1,
                evidence: u32::from(d.moved),
                trail: [(time, d.center); TRAIL],
                trail_len: 1,
            });
            self.next_id += 1;
        }
    }
}

/// Rule 6 of the module: fast enough, surely, and gone far enough from where it was first seen.
fn moving(cfg: &TrackerConfig, f: &CvFilter, first: [f64; 2], mean_speed: f64) -> bool {
    let v = [f.x[2], f.x[3]];
    let speed = v[0].hypot(v[1]);
    if speed < cfg.moving_speed || speed <= 0.0 {
        return false;
    }
    let u = [v[0] / speed, v[1] / speed];
    let sure = speed * speed >= 4.0 * f.speed_variance_along(u) || mean_speed >= cfg.moving_speed;
    let gone = (f.x[0] - first[0]).hypot(f.x[1] - first[1]) >= cfg.moving_distance;
    sure && gone
}

#[cfg(test)]
mod tests;
