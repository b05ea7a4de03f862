//! The rolling occupancy grid ([`OccupancyGrid`]; see the documentation of [`crate::nav`]).

use crate::error::{finite, Error, Result};
use crate::scan::{Beam, BeamTrig, LaserScan, MAX_ANGLE};

/// Smallest accepted [`GridConfig::resolution`] \[m\] (0.1 mm): it keeps every cell index of a
/// pose within [`MAX_COORDINATE`] exact in an `f64`.
pub const MIN_RESOLUTION: f64 = 1e-4;

/// Largest accepted window side in cells (`round(size / resolution)`): 4096 cells a side is
/// 16.8 M cells, 335 MB.
pub const MAX_SIDE_CELLS: usize = 4096;

/// Largest accepted `|x|`, `|y|` of a pose or a window centre \[m\] (1000 km).
pub const MAX_COORDINATE: f64 = 1e6;

/// Log-odds below which a cell reads [`CellState::Free`]: half of the default `miss`, so one
/// traversal makes a cell free and, unobserved, it reads unknown again after `decay * ln 2`.
pub const FREE_LOG_ODDS: f64 = -0.2;

/// Parameters of an [`OccupancyGrid`]. Defaults in parentheses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridConfig {
    /// Side of a cell \[m\], at least [`MIN_RESOLUTION`] (0.05).
    pub resolution: f64,
    /// Side of the square window \[m\], centred on the robot; rounded to whole cells, at least
    /// one and at most [`MAX_SIDE_CELLS`] (12.0).
    pub size: f64,
    /// Log-odds added to the cell of a return's endpoint, finite and > 0 (0.85).
    pub hit: f64,
    /// Log-odds added to a cell a ray crosses, finite and < 0 (-0.4).
    pub miss: f64,
    /// The range `[min, max]` a cell's log-odds is kept in, finite, `min < 0 < max`
    /// (\[-2.0, 3.5\]).
    pub clamp: [f64; 2],
    /// Log-odds at or above which a cell is occupied, in `(0, clamp[1]]` (0.85: one hit makes a
    /// cell occupied at the time of its scan; with a finite `decay` it then needs more hits to
    /// stay occupied).
    pub occupied: f64,
    /// Time constant \[s\] with which a cell's log-odds decays towards 0 while it is not
    /// observed (`l * exp(-dt / decay)`), > 0 (10.0); `f64::INFINITY`: no decay.
    pub decay: f64,
}

impl Default for GridConfig {
    fn default() -> Self {
        GridConfig::DEFAULT
    }
}

impl GridConfig {
    /// The defaults, as a constant.
    pub const DEFAULT: GridConfig = GridConfig {
        resolution: 0.05,
        size: 12.0,
        hit: 0.85,
        miss: -0.4,
        clamp: [-2.0, 3.5],
        occupied: 0.85,
        decay: 10.0,
    };

    /// Check every field; the error names the field.
    pub fn validate(&self) -> Result<()> {
        if !(self.resolution.is_finite() && self.resolution >= MIN_RESOLUTION) {
            return Err(Error::invalid(
                "resolution",
                format!(
                    "must be finite and >= {MIN_RESOLUTION} m, got {}",
                    self.resolution
                ),
            ));
        }
        if !(self.size.is_finite() && self.size > 0.0) {
            return Err(Error::invalid(
                "size",
                format!("must be finite and > 0, got {}", self.size),
            ));
        }
        let n = (self.size / self.resolution).round();
        if n < 1.0 {
            return Err(Error::invalid(
                "size",
                format!(
                    "must be at least one cell ({} m), got {}",
                    self.resolution, self.size
                ),
            ));
        }
        if n > MAX_SIDE_CELLS as f64 {
            return Err(Error::invalid(
                "size",
                format!(
                    "{n} cells a side at resolution {} m, at most {MAX_SIDE_CELLS}",
                    self.resolution
                ),
            ));
        }
        if !(self.hit.is_finite() && self.hit > 0.0) {
            return Err(Error::invalid(
                "hit",
                format!("must be finite and > 0, got {}", self.hit),
            ));
        }
        if !(self.miss.is_finite() && self.miss < 0.0) {
            return Err(Error::invalid(
                "miss",
                format!("must be finite and < 0, got {}", self.miss),
            ));
        }
        let [lo, hi] = self.clamp;
        if !(lo.is_finite() && hi.is_finite() && lo < 0.0 && hi > 0.0) {
            return Err(Error::invalid(
                "clamp",
                format!("must be finite [min, max] with min < 0 < max, got [{lo}, {hi}]"),
            ));
        }
        if !(self.occupied > 0.0 && self.occupied <= hi) {
            return Err(Error::invalid(
                "occupied",
                format!(
                    "must be in (0, clamp[1] = {hi}] (else no cell is ever occupied), got {}",
                    self.occupied
                ),
            ));
        }
        if self.decay.is_nan() || self.decay <= 0.0 {
            return Err(Error::invalid(
                "decay",
                format!("must be > 0 s (inf: no decay), got {}", self.decay),
            ));
        }
        Ok(())
    }

    /// Cells on a side of the window, `round(size / resolution)` (meaningful once
    /// [`GridConfig::validate`] passes).
    pub fn side_cells(&self) -> usize {
        (self.size / self.resolution).round() as usize
    }
}

/// What a cell of an [`OccupancyGrid`] says, from its log-odds `l` (decayed to the grid's
/// present time).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum CellState {
    /// Not enough evidence either way: `FREE_LOG_ODDS <= l < occupied`, or outside the window.
    Unknown,
    /// Seen free: `l <` [`FREE_LOG_ODDS`].
    Free,
    /// Seen occupied: `l >= occupied` ([`GridConfig::occupied`]).
    Occupied,
}

/// One cell: its log-odds and when it was last updated.
#[derive(Debug, Clone, Copy)]
struct Cell {
    /// Log-odds at time `t` (0: unknown).
    l: f64,
    /// Time of the last update \[s\].
    t: f64,
}

const UNKNOWN: Cell = Cell { l: 0.0, t: 0.0 };

/// A rolling log-odds occupancy grid centred on the robot (how it works: [`crate::nav`]).
///
/// Coordinates are in the odometry (world) frame \[m\]; times in seconds, non-decreasing from
/// scan to scan. Reads are of the log-odds decayed to the grid's present time: that of the last
/// scan (or of [`OccupancyGrid::advance_to`]). No allocation per scan once warm (the first scan
/// of a beam layout caches the beams' directions).
#[derive(Debug, Clone)]
pub struct OccupancyGrid {
    config: GridConfig,
    /// Cells on a side.
    n: usize,
    /// World cell index of the window's lower corner cell (local cell (0, 0)).
    origin: [i64; 2],
    /// Where local cell (0, 0) lives in the ring buffer: `origin mod n`.
    offset: [usize; 2],
    /// `n * n` cells, row-major by ring row (world cell `(I, J)` at `(J mod n) n + I mod n`).
    cells: Vec<Cell>,
    /// The scan that last updated each cell (a cell is updated once per scan).
    stamp: Vec<u32>,
    /// Number of the present scan.
    scan_id: u32,
    /// Present time \[s\] (`None` before the first scan).
    time: Option<f64>,
    /// `1 / decay` \[1/s\] (0: no decay).
    inv_decay: f64,
    /// Robot-frame `[cos, sin]` of each beam of the last scan layout.
    trig: BeamTrig,
}

impl OccupancyGrid {
    /// An empty grid (every cell unknown), its window centred on the origin. Errors: a bad field
    /// of `config` (named).
    pub fn new(config: GridConfig) -> Result<Self> {
        config.validate()?;
        let n = config.side_cells();
        let mut g = OccupancyGrid {
            config,
            n,
            origin: [0; 2],
            offset: [0; 2],
            cells: vec![UNKNOWN; n * n],
            stamp: vec![0; n * n],
            scan_id: 0,
            time: None,
            inv_decay: if config.decay == f64::INFINITY {
                0.0
            } else {
                1.0 / config.decay
            },
            trig: BeamTrig::default(),
        };
        g.origin = g.origin_for(0.0, 0.0);
        g.offset = g.offset_of(g.origin);
        Ok(g)
    }

    /// The configuration.
    pub fn config(&self) -> &GridConfig {
        &self.config
    }

    /// Side of a cell \[m\].
    pub fn resolution(&self) -> f64 {
        self.config.resolution
    }

    /// Cells on a side of the window.
    pub fn side_cells(&self) -> usize {
        self.n
    }

    /// The window's lower and upper corners \[m\], world frame: `(min, max)`; a point `p` is
    /// inside when `min <= p < max` in both coordinates (up to rounding at the edges).
    pub fn window(&self) -> ([f64; 2], [f64; 2]) {
        let res = self.config.resolution;
        let n = self.n as i64;
        (
            [self.origin[0] as f64 * res, self.origin[1] as f64 * res],
            [
                (self.origin[0] + n) as f64 * res,
                (self.origin[1] + n) as f64 * res,
            ],
        )
    }

    /// The grid's present time \[s\]: that of the last scan or [`OccupancyGrid::advance_to`]
    /// (`None` before either).
    pub fn time(&self) -> Option<f64> {
        self.time
    }

    /// The world cell index of the window's lower corner cell for a robot at `(x, y)`: the
    /// robot's cell is local cell `(n / 2, n / 2)`.
    fn origin_for(&self, x: f64, y: f64) -> [i64; 2] {
        let res = self.config.resolution;
        let half = (self.n / 2) as i64;
        [
            (x / res).floor() as i64 - half,
            (y / res).floor() as i64 - half,
        ]
    }

    fn offset_of(&self, origin: [i64; 2]) -> [usize; 2] {
        let n = self.n as i64;
        [
            origin[0].rem_euclid(n) as usize,
            origin[1].rem_euclid(n) as usize,
        ]
    }

    /// Ring-buffer index of local cell `(i, j)` (both `< n`).
    #[inline]
    fn index(&self, i: usize, j: usize) -> usize {
        ring_index(self.n, self.offset, i, j)
    }

    /// Local cell of world point `(x, y)`, `None` outside the window (or not finite).
    fn local(&self, x: f64, y: f64) -> Option<(usize, usize)> {
        let res = self.config.resolution;
        let n = self.n as f64;
        let u = (x / res).floor() - self.origin[0] as f64;
        let v = (y / res).floor() - self.origin[1] as f64;
        // (NaN fails both comparisons)
        if (0.0..n).contains(&u) && (0.0..n).contains(&v) {
            Some((u as usize, v as usize))
        } else {
            None
        }
    }

    /// The log-odds of a cell decayed to the present time.
    #[inline]
    fn value(&self, c: &Cell) -> f64 {
        match self.time {
            Some(now) if c.l != 0.0 && self.inv_decay > 0.0 && c.t < now => {
                c.l * (-(now - c.t) * self.inv_decay).exp()
            }
            _ => c.l,
        }
    }

    /// Move the window to stay centred on a robot at `(x, y)` \[m\], world frame, in whole
    /// cells: the cells that leave are dropped, those that enter are unknown (log-odds 0), the
    /// others keep their values. Costs O(cells that enter). Errors: `x` or `y` not finite or
    /// beyond [`MAX_COORDINATE`] (named).
    pub fn recenter(&mut self, x: f64, y: f64) -> Result<()> {
        check_coordinate("x", x)?;
        check_coordinate("y", y)?;
        self.move_to(x, y);
        Ok(())
    }

    fn move_to(&mut self, x: f64, y: f64) {
        let new = self.origin_for(x, y);
        let n = self.n as i64;
        let d = [new[0] - self.origin[0], new[1] - self.origin[1]];
        if d == [0, 0] {
            return;
        }
        if d[0].abs() >= n || d[1].abs() >= n {
            self.cells.fill(UNKNOWN);
        } else {
            // the world columns and rows that enter: [old end, new end) moving up, [new start,
            // old start) moving down; in the ring, the columns (rows) of those that leave
            let enter = |old: i64, new: i64| {
                if new > old {
                    old + n..new + n
                } else {
                    new..old
                }
            };
            let nu = self.n;
            for col in enter(self.origin[0], new[0]) {
                let c = col.rem_euclid(n) as usize;
                for r in 0..nu {
                    self.cells[r * nu + c] = UNKNOWN;
                }
            }
            for row in enter(self.origin[1], new[1]) {
                let r = row.rem_euclid(n) as usize;
                self.cells[r * nu..(r + 1) * nu].fill(UNKNOWN);
            }
        }
        self.origin = new;
        self.offset = self.offset_of(new);
    }

    /// Move the present time to `time` \[s\] without a scan: later reads see the cells decayed
    /// to it. Errors (`time`): NaN or infinite, or before the present time.
    pub fn advance_to(&mut self, time: f64) -> Result<()> {
        self.check_time(time)?;
        self.time = Some(time);
        Ok(())
    }

    fn check_time(&self, time: f64) -> Result<()> {
        finite("time", time)?;
        if let Some(now) = self.time {
            if time < now {
                return Err(Error::invalid(
                    "time",
                    format!("goes backwards: {time} s, the present time is {now} s"),
                ));
            }
        }
        Ok(())
    }

    /// Update the grid from one scan taken at `time` \[s\] from the robot at `pose` (x \[m\],
    /// y \[m\], yaw \[rad\]; odometry/world frame).
    ///
    /// The window is first recentred on `(x, y)`. Beam k leaves the sensor's position (the
    /// scan's mount, robot frame) at the robot-frame angle `mount yaw + angle_min + k *
    /// angle_increment` and is read as REP 117 does ([`LaserScan::beam`]):
    ///
    /// - a return at `r` clears (`miss`) every cell its ray crosses before the endpoint and marks
    ///   the endpoint's cell (`hit`); `-inf` (an object too close to measure) is a return at
    ///   `max(range_min, TOO_CLOSE)` ([`crate::scan::TOO_CLOSE`]);
    /// - a clear beam (`+inf`, or beyond `range_max`) clears the cells up to `range_max`, or up
    ///   to the edge of the window when `range_max` is infinite;
    /// - an invalid beam (NaN, zero, below `range_min`) clears and marks nothing.
    ///
    /// Rays are clipped to the window; each cell is updated at most once per scan, an endpoint
    /// taking precedence over the rays that cross its cell. Errors: `pose` not finite (or `x`,
    /// `y` beyond [`MAX_COORDINATE`], yaw beyond [`MAX_ANGLE`]), a scan that fails
    /// [`LaserScan::validate`] (its field named) or whose mount is farther than
    /// [`MAX_COORDINATE`] from the robot (`mount`), `time` NaN or infinite or before the present
    /// time. On an error the grid is unchanged.
    pub fn insert_scan(&mut self, pose: [f64; 3], scan: &LaserScan, time: f64) -> Result<()> {
        check_pose(pose)?;
        scan.validate()?;
        if let Some(m) = scan.mount {
            if m[0].abs() > MAX_COORDINATE || m[1].abs() > MAX_COORDINATE {
                return Err(Error::invalid(
                    "mount",
                    format!(
                        "x and y must be within +-{MAX_COORDINATE:e} m, got ({}, {})",
                        m[0], m[1]
                    ),
                ));
            }
        }
        self.check_time(time)?;
        self.move_to(pose[0], pose[1]);
        let previous = self.time;
        self.time = Some(time);
        self.scan_id = self.scan_id.wrapping_add(1);
        if self.scan_id == 0 {
            self.stamp.fill(0);
            self.scan_id = 1;
        }
        let trig = self.trig.of(scan);

        let res = self.config.resolution;
        let n = self.n;
        let nf = n as f64;
        let (sy, cy) = pose[2].sin_cos();
        let (mx, my) = scan.mount.map_or((0.0, 0.0), |m| (m[0], m[1]));
        // the sensor in local cell units (cell (i, j) covers [i, i + 1) x [j, j + 1))
        let o = [
            (pose[0] + cy * mx - sy * my) / res - self.origin[0] as f64,
            (pose[1] + sy * mx + cy * my) / res - self.origin[1] as f64,
        ];
        // a length [cells] that leaves the window from the sensor in any direction
        let beyond = 2.0 * nf + (o[0] - 0.5 * nf).abs() + (o[1] - 0.5 * nf).abs();
        let reach = (scan.range_max / res).min(beyond);
        let (lo, hi) = (self.config.clamp[0], self.config.clamp[1]);
        let (hit, miss) = (self.config.hit, self.config.miss);
        let id = self.scan_id;
        let decay = Decay::new(self.inv_decay, previous, time);
        let offset = self.offset;
        let cells = &mut self.cells;
        let stamp = &mut self.stamp;
        let dir = |k: usize| {
            let [c, s] = trig[k];
            [cy * c - sy * s, sy * c + cy * s]
        };
        // the endpoints first, so that a ray crossing an endpoint's cell leaves it marked
        for (k, &r) in scan.ranges.iter().enumerate() {
            if let Beam::Return(r) = scan.beam(r) {
                let d = dir(k);
                let len = (r / res).min(beyond);
                let e = [o[0] + d[0] * len, o[1] + d[1] * len];
                let (u, v) = (e[0].floor(), e[1].floor());
                if (0.0..nf).contains(&u) && (0.0..nf).contains(&v) {
                    let idx = ring_index(n, offset, u as usize, v as usize);
                    if stamp[idx] != id {
                        stamp[idx] = id;
                        update(&mut cells[idx], &decay, hit, lo, hi);
                    }
                }
            }
        }
        for (k, &r) in scan.ranges.iter().enumerate() {
            let len = match scan.beam(r) {
                Beam::Return(r) => (r / res).min(beyond),
                Beam::Clear => reach,
                Beam::Invalid => continue,
            };
            let d = dir(k);
            let e = [o[0] + d[0] * len, o[1] + d[1] * len];
            traverse(o, e, n, |i, j| {
                let idx = ring_index(n, offset, i, j);
                if stamp[idx] != id {
                    stamp[idx] = id;
                    update(&mut cells[idx], &decay, miss, lo, hi);
                }
            });
        }
        Ok(())
    }

    /// The log-odds of the cell holding world point `(x, y)` \[m\], decayed to the present
    /// time (0: unknown); `None` outside the window.
    pub fn log_odds(&self, x: f64, y: f64) -> Option<f64> {
        self.local(x, y)
            .map(|(i, j)| self.value(&self.cells[self.index(i, j)]))
    }

    /// Whether the cell holding world point `(x, y)` \[m\] is occupied (log-odds at least
    /// [`GridConfig::occupied`]); `false` outside the window.
    pub fn is_occupied(&self, x: f64, y: f64) -> bool {
        self.state(x, y) == CellState::Occupied
    }

    /// What the cell holding world point `(x, y)` \[m\] says; [`CellState::Unknown`] outside
    /// the window.
    pub fn state(&self, x: f64, y: f64) -> CellState {
        match self.log_odds(x, y) {
            Some(l) if l >= self.config.occupied => CellState::Occupied,
            Some(l) if l < FREE_LOG_ODDS => CellState::Free,
            _ => CellState::Unknown,
        }
    }

    /// The state of every cell of the window, row by row from the lower corner (local cell
    /// `(i, j)` at `j * side_cells() + i`; its centre at `window().0 + (i + 0.5, j + 0.5) *
    /// resolution()`), written to `out` (cleared first). No allocation once `out` has room.
    pub fn states_into(&self, out: &mut Vec<CellState>) {
        out.clear();
        let occ = self.config.occupied;
        for j in 0..self.n {
            for i in 0..self.n {
                let l = self.value(&self.cells[self.index(i, j)]);
                out.push(if l >= occ {
                    CellState::Occupied
                } else if l < FREE_LOG_ODDS {
                    CellState::Free
                } else {
                    CellState::Unknown
                });
            }
        }
    }

    /// The centres \[m\] (world frame) of the occupied cells of the window, row by row from the
    /// lower corner, written to `out` (cleared first). No allocation once `out` has room.
    pub fn occupied_cells(&self, out: &mut Vec<[f64; 2]>) {
        out.clear();
        let res = self.config.resolution;
        let occ = self.config.occupied;
        for j in 0..self.n {
            for i in 0..self.n {
                let c = &self.cells[self.index(i, j)];
                // (decay only brings a value nearer 0)
                if c.l >= occ && self.value(c) >= occ {
                    out.push([
                        ((self.origin[0] + i as i64) as f64 + 0.5) * res,
                        ((self.origin[1] + j as i64) as f64 + 0.5) * res,
                    ]);
                }
            }
        }
    }

    /// Set every cell whose centre lies within `radius` \[m\] of world point `(x, y)` \[m\] to
    /// unknown (log-odds 0); `radius = +inf` clears the whole window. Errors: `x` or `y` not
    /// finite, `radius` NaN or negative (named).
    pub fn clear_around(&mut self, x: f64, y: f64, radius: f64) -> Result<()> {
        finite("x", x)?;
        finite("y", y)?;
        if radius.is_nan() || radius < 0.0 {
            return Err(Error::invalid(
                "radius",
                format!("must be >= 0 m (may be inf), got {radius}"),
            ));
        }
        let res = self.config.resolution;
        let nf = self.n as f64;
        // the local cells whose centres can be within reach, clipped to the window
        let span = |c: f64, origin: i64| {
            let u = c / res - origin as f64 - 0.5;
            let a = (u - radius / res).ceil().max(0.0);
            let b = (u + radius / res).floor().min(nf - 1.0);
            (a, b)
        };
        let (i0, i1) = span(x, self.origin[0]);
        let (j0, j1) = span(y, self.origin[1]);
        if i0 > i1 || j0 > j1 {
            return Ok(());
        }
        let r2 = radius * radius;
        for j in j0 as usize..=j1 as usize {
            let cy = ((self.origin[1] + j as i64) as f64 + 0.5) * res - y;
            for i in i0 as usize..=i1 as usize {
                let cx = ((self.origin[0] + i as i64) as f64 + 0.5) * res - x;
                if cx * cx + cy * cy <= r2 {
                    let idx = self.index(i, j);
                    self.cells[idx] = UNKNOWN;
                }
            }
        }
        Ok(())
    }
}

/// Ring-buffer index of local cell `(i, j)` of an `n`-cell window whose local (0, 0) lives at
/// `offset`.
#[inline]
fn ring_index(n: usize, offset: [usize; 2], i: usize, j: usize) -> usize {
    let mut c = i + offset[0];
    if c >= n {
        c -= n;
    }
    let mut r = j + offset[1];
    if r >= n {
        r -= n;
    }
    r * n + c
}

/// The decay of one scan's updates: to `now` \[s\], with the factor from the previous scan's
/// time computed once (most cells were last updated then).
struct Decay {
    now: f64,
    /// `1 / decay` \[1/s\] (0: none).
    inv: f64,
    /// The previous scan's time \[s\] (NaN: none) ...
    previous: f64,
    /// ... and `exp(-(now - previous) / decay)`.
    factor: f64,
}

impl Decay {
    fn new(inv: f64, previous: Option<f64>, now: f64) -> Self {
        let previous = previous.unwrap_or(f64::NAN);
        Decay {
            now,
            inv,
            previous,
            factor: (-(now - previous) * inv).exp(),
        }
    }

    /// `exp(-(now - t) / decay)`, `t < now`.
    #[inline]
    fn since(&self, t: f64) -> f64 {
        if t == self.previous {
            self.factor
        } else {
            (-(self.now - t) * self.inv).exp()
        }
    }
}

/// Add `delta` to a cell, after decaying it from its last update, and clamp it to `[lo, hi]`.
#[inline]
fn update(c: &mut Cell, decay: &Decay, delta: f64, lo: f64, hi: f64) {
    let mut l = c.l;
    if l != 0.0 && decay.inv > 0.0 && c.t < decay.now {
        l *= decay.since(c.t);
    }
    c.l = (l + delta).clamp(lo, hi);
    c.t = decay.now;
}

fn check_coordinate(name: &str, v: f64) -> Result<()> {
    finite(name, v)?;
    if v.abs() > MAX_COORDINATE {
        return Err(Error::invalid(
            name,
            format!("must be within +-{MAX_COORDINATE:e} m, got {v}"),
        ));
    }
    Ok(())
}

fn check_pose(pose: [f64; 3]) -> Result<()> {
    for v in pose {
        finite("pose", v)?;
    }
    if pose[0].abs() > MAX_COORDINATE || pose[1].abs() > MAX_COORDINATE {
        return Err(Error::invalid(
            "pose",
            format!(
                "x and y must be within +-{MAX_COORDINATE:e} m, got ({}, {})",
                pose[0], pose[1]
            ),
        ));
    }
    if pose[2].abs() > MAX_ANGLE {
        return Err(Error::invalid(
            "pose",
            format!("yaw must be within +-{MAX_ANGLE:e} rad, got {}", pose[2]),
        ));
    }
    Ok(())
}

/// Call `visit(i, j)` for every cell of an `n x n` window (local cell units: cell `(i, j)`
/// covers `[i, i + 1) x [j, j + 1)`) that the segment from `a` to `b` (finite) crosses, in
/// order from `a`, each once; the segment is first clipped to the window `[0, n]^2` (nothing
/// when it misses it). Amanatides & Woo's traversal (1987), with the number of steps fixed by
/// the end cell so that it always ends there; consecutive cells share a side. Where the segment
/// passes exactly through a cell corner, one of the two cells beside it is visited too.
fn traverse(a: [f64; 2], b: [f64; 2], n: usize, mut visit: impl FnMut(usize, usize)) {
    let nf = n as f64;
    let d = [b[0] - a[0], b[1] - a[1]];
    // Liang-Barsky clipping to [0, n]^2
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-d[0], a[0]),
        (d[0], nf - a[0]),
        (-d[1], a[1]),
        (d[1], nf - a[1]),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                if r > t1 {
                    return;
                }
                t0 = t0.max(r);
            } else {
                if r < t0 {
                    return;
                }
                t1 = t1.min(r);
            }
        }
    }
    if t0 > t1 {
        return;
    }
    let s = if t0 == 0.0 {
        a
    } else {
        [a[0] + t0 * d[0], a[1] + t0 * d[1]]
    };
    let e = if t1 == 1.0 {
        b
    } else {
        [a[0] + t1 * d[0], a[1] + t1 * d[1]]
    };
    let cell = |x: f64| x.floor().clamp(0.0, nf - 1.0) as i64;
    let (mut i, mut j) = (cell(s[0]), cell(s[1]));
    let (ie, je) = (cell(e[0]), cell(e[1]));
    let si = if ie >= i { 1 } else { -1 };
    let sj = if je >= j { 1 } else { -1 };
    // the parameter t (along a -> b) of the next column / row boundary, and between two
    let axis = |p: f64, dp: f64, c: i64, step: i64| {
        if dp == 0.0 {
            (f64::INFINITY, f64::INFINITY)
        } else {
            let edge = if step > 0 { c + 1 } else { c } as f64;
            ((edge - p) / dp, 1.0 / dp.abs())
        }
    };
    let (mut tx, dtx) = axis(a[0], d[0], i, si);
    let (mut ty, dty) = axis(a[1], d[1], j, sj);
    visit(i as usize, j as usize);
    for _ in 0..(ie - i).abs() + (je - j).abs() {
        if j == je || (i != ie && tx < ty) {
            i += si;
            tx += dtx;
        } else {
            j += sj;
            ty += dty;
        }
        visit(i as usize, j as usize);
    }
}

#[cfg(test)]
mod tests;
