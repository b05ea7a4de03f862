//! Footprint-aware costs on the occupancy grid and a grid planner over them (`docs/ALGORITHM.md`,
//! "Navigation").
//!
//! - **Costs** ([`Costmap`]): the exact Euclidean distance of every cell to the nearest occupied
//!   cell (Felzenszwalb & Huttenlocher's two-pass transform), then, as Nav2's inflation layer
//!   does, lethal nearer than the footprint's inscribed radius, a soft band decreasing linearly
//!   from 1 at the inscribed radius to 0 at the circumscribed radius plus `d_s`, free beyond.
//!   Unknown cells are planned through (the reactive controller sees what the map has not), at
//!   an extra cost.
//! - **Planner** ([`Costmap::plan`]): A* over the 8-connected cells, a step costing its length
//!   times `1 + weight * cost`; the octile heuristic (admissible). A goal outside the window is
//!   reached through the window's edge: each edge cell links to the goal at the straight-line
//!   distance, so the plan leaves the window where the rest of the way is shortest. The path
//!   is then shortened by line of sight (a corner is cut where the straight segment crosses no
//!   cell costlier than the path it replaces).
//! - **Carrot** ([`carrot`]): the point `lookahead` metres along the path beyond the point of
//!   the path nearest the robot; the reactive controller steers to it.

use super::{CellState, OccupancyGrid};
use crate::error::{finite, positive, Error, Result};
use crate::footprint::Circle;
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// What the costs are made of: the footprint's radii and the planner's weights.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CostConfig {
    /// Lethal nearer than this to an occupied cell \[m\]: the footprint's inscribed radius.
    pub inscribed: f64,
    /// Soft cost out to this \[m\]: the circumscribed radius plus `d_s`; at least `inscribed`.
    pub band: f64,
    /// Weight of the soft cost in a step's cost (a step costs `length * (1 + weight * cost)`).
    pub weight: f64,
    /// Cost of an unknown cell, in the soft cost's units (0..=1).
    pub unknown: f64,
}

impl CostConfig {
    /// Checks every field. Errors name the field.
    pub fn validate(&self) -> Result<()> {
        positive("inscribed", self.inscribed)?;
        finite("band", self.band)?;
        if self.band < self.inscribed {
            return Err(Error::invalid(
                "band",
                format!(
                    "must be >= inscribed ({} m), got {} m",
                    self.inscribed, self.band
                ),
            ));
        }
        if !(self.weight.is_finite() && self.weight >= 0.0) {
            return Err(Error::invalid(
                "weight",
                format!("must be finite and >= 0, got {}", self.weight),
            ));
        }
        if !(0.0..=1.0).contains(&self.unknown) {
            return Err(Error::invalid(
                "unknown",
                format!("must be in [0, 1], got {}", self.unknown),
            ));
        }
        Ok(())
    }
}

/// A robot that does not turn (`[controller] rotation = false`): the costs are made exact for
/// its footprint held at `yaw` ([`Costmap::set_held_heading`]).
#[derive(Debug, Clone, PartialEq)]
pub struct HeldHeading {
    /// The footprint's circles, robot frame.
    pub circles: Vec<Circle>,
    /// The heading it keeps \[rad\].
    pub yaw: f64,
    /// `d_s` \[m\].
    pub safe_distance: f64,
}

/// A step's cost of a lethal cell (never entered).
const LETHAL: f64 = f64::INFINITY;

/// The costs of one snapshot of an [`OccupancyGrid`]'s window, and the planner's scratch.
#[derive(Debug, Clone)]
pub struct Costmap {
    config: CostConfig,
    /// Cells on a side, cell size \[m\], world position of the window's lower corner \[m\].
    n: usize,
    res: f64,
    corner: [f64; 2],
    /// Per cell (row-major, local): 0..=1, or `LETHAL`.
    cost: Vec<f64>,
    /// The footprint of a robot that does not turn, when set.
    held: Option<HeldHeading>,
    /// Scratch of the held footprint: each circle's offset \[cells\] and squared reach.
    held_offsets: Vec<([f64; 2], f64)>,
    // scratch
    states: Vec<CellState>,
    dist2: Vec<f64>,
    column: Vec<f64>,
    env_v: Vec<usize>,
    env_f: Vec<f64>,
    env_z: Vec<f64>,
    g: Vec<f64>,
    parent: Vec<u32>,
    closed: Vec<bool>,
    heap: BinaryHeap<Open>,
    /// Scratch: the found path's points before shortening.
    raw: Vec<[f64; 2]>,
}

/// An open node of A*: `f = g + h`, the cell (`u32::MAX`: the goal outside the window).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Open {
    f: f64,
    cell: u32,
}

impl Eq for Open {}

impl Ord for Open {
    fn cmp(&self, other: &Self) -> Ordering {
        // a min-heap on f, ties to the lower cell index (deterministic)
        other
            .f
            .total_cmp(&self.f)
            .then_with(|| other.cell.cmp(&self.cell))
    }
}

impl PartialOrd for Open {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// The virtual node "the goal, outside the window".
const OUTSIDE: u32 = u32::MAX;

impl Costmap {
    /// An empty costmap for `config`. Errors: a bad field of `config` (named).
    pub fn new(config: CostConfig) -> Result<Self> {
        config.validate()?;
        Ok(Costmap {
            config,
            n: 0,
            res: 1.0,
            corner: [0.0; 2],
            cost: Vec::new(),
            held: None,
            held_offsets: Vec::new(),
            states: Vec::new(),
            dist2: Vec::new(),
            column: Vec::new(),
            env_v: Vec::new(),
            env_f: Vec::new(),
            env_z: Vec::new(),
            g: Vec::new(),
            parent: Vec::new(),
            closed: Vec::new(),
            heap: BinaryHeap::new(),
            raw: Vec::new(),
        })
    }

    /// The configuration.
    pub fn config(&self) -> &CostConfig {
        &self.config
    }

    /// Replace the configuration, from the next [`Costmap::update`] on (a footprint whose
    /// arms moved). Errors: as [`Costmap::new`] (nothing changed).
    pub fn set_config(&mut self, config: CostConfig) -> Result<()> {
        config.validate()?;
        self.config = config;
        Ok(())
    }

    /// The held footprint in force ([`Costmap::set_held_heading`]).
    pub fn held_heading(&self) -> Option<&HeldHeading> {
        self.held.as_ref()
    }

    /// For a robot that does not turn: from the next [`Costmap::update`] on, a cell is also
    /// lethal where the footprint, held at its heading, would come within `d_s` of an occupied
    /// cell (the inscribed rule assumes the robot can turn its narrow side to a gap). `None`:
    /// the inscribed rule alone.
    pub fn set_held_heading(&mut self, held: Option<HeldHeading>) {
        self.held = held;
    }

    /// The heading \[rad\] of the held footprint, from the next update on (nothing without
    /// one).
    pub fn set_held_yaw(&mut self, yaw: f64) {
        if let Some(h) = self.held.as_mut() {
            h.yaw = yaw;
        }
    }

    /// Recompute the costs from `grid`'s present window. No allocation once warm.
    pub fn update(&mut self, grid: &OccupancyGrid) {
        let n = grid.side_cells();
        self.n = n;
        self.res = grid.resolution();
        self.corner = grid.window().0;
        grid.states_into(&mut self.states);
        // squared distance [cells^2] to the nearest occupied cell, exact
        self.dist2.clear();
        self.dist2.extend(self.states.iter().map(|s| {
            if *s == CellState::Occupied {
                0.0
            } else {
                f64::INFINITY
            }
        }));
        self.transform();
        let (ins, band) = (self.config.inscribed, self.config.band);
        let res = self.res;
        self.cost.clear();
        for (d2, s) in self.dist2.iter().zip(&self.states) {
            let d = d2.sqrt() * res;
            let c = if d < ins {
                LETHAL
            } else if d < band {
                1.0 - (d - ins) / (band - ins)
            } else {
                0.0
            };
            let c = if *s == CellState::Unknown && c != LETHAL {
                c.max(self.config.unknown)
            } else {
                c
            };
            self.cost.push(c);
        }
        if self.held.is_some() {
            self.hold();
        }
    }

    /// The lethal cells of a footprint held at one heading: each circle's centre, at a cell's
    /// centre plus the rotated offset, must keep its radius plus `d_s` from every occupied
    /// cell (looked up in the distance transform; a centre outside the window counts as free).
    fn hold(&mut self) {
        let Some(h) = &self.held else { return };
        let (n, res) = (self.n, self.res);
        let (s, c) = h.yaw.sin_cos();
        let mut offsets = std::mem::take(&mut self.held_offsets);
        offsets.clear();
        offsets.extend(h.circles.iter().map(|ci| {
            let o = [
                c * ci.center[0] - s * ci.center[1],
                s * ci.center[0] + c * ci.center[1],
            ];
            let r = (ci.radius + h.safe_distance) / res;
            ([o[0] / res, o[1] / res], r * r)
        }));
        // cells farther than the footprint's reach plus d_s from everything cannot be lethal
        let reach = offsets
            .iter()
            .map(|(o, r2)| o[0].hypot(o[1]) + r2.sqrt())
            .fold(0.0, f64::max);
        for k in 0..n * n {
            if self.cost[k] == LETHAL || self.dist2[k] >= reach * reach {
                continue;
            }
            let (i, j) = ((k % n) as f64, (k / n) as f64);
            let hit = offsets.iter().any(|(o, r2)| {
                let (qi, qj) = ((i + o[0]).round(), (j + o[1]).round());
                if qi < 0.0 || qj < 0.0 || qi >= n as f64 || qj >= n as f64 {
                    return false;
                }
                self.dist2[qj as usize * n + qi as usize] < *r2
            });
            if hit {
                self.cost[k] = LETHAL;
            }
        }
        self.held_offsets = offsets;
    }

    /// The 2-D squared Euclidean distance transform of `dist2` in place: along each column,
    /// then each row (Felzenszwalb & Huttenlocher 2012).
    fn transform(&mut self) {
        let n = self.n;
        let mut line = std::mem::take(&mut self.column);
        line.resize(n, 0.0);
        // columns (fixed i, varying j)
        for i in 0..n {
            for j in 0..n {
                line[j] = self.dist2[j * n + i];
            }
            self.transform_line(&mut line);
            for j in 0..n {
                self.dist2[j * n + i] = line[j];
            }
        }
        // rows
        for j in 0..n {
            line.copy_from_slice(&self.dist2[j * n..(j + 1) * n]);
            self.transform_line(&mut line);
            self.dist2[j * n..(j + 1) * n].copy_from_slice(&line);
        }
        self.column = line;
    }

    /// The 1-D transform `d(q) = min_p (q - p)^2 + f(p)` of `f` in place (lower envelope of
    /// parabolas; infinite values are no parabola).
    fn transform_line(&mut self, f: &mut [f64]) {
        let n = f.len();
        let (v, vf, z) = (&mut self.env_v, &mut self.env_f, &mut self.env_z);
        v.clear();
        vf.clear();
        z.clear();
        for q in 0..n {
            if f[q] == f64::INFINITY {
                continue;
            }
            let qf = q as f64;
            loop {
                let (Some(&p), Some(&fp), Some(&zl)) = (v.last(), vf.last(), z.last()) else {
                    v.push(q);
                    vf.push(f[q]);
                    z.push(f64::NEG_INFINITY);
                    break;
                };
                let pf = p as f64;
                let s = ((f[q] + qf * qf) - (fp + pf * pf)) / (2.0 * (qf - pf));
                if s <= zl {
                    v.pop();
                    vf.pop();
                    z.pop();
                } else {
                    v.push(q);
                    vf.push(f[q]);
                    z.push(s);
                    break;
                }
            }
        }
        if v.is_empty() {
            return; // nothing occupied on this line: all stays infinite
        }
        let mut k = 0;
        for (q, out) in f.iter_mut().enumerate() {
            let qf = q as f64;
            while k + 1 < z.len() && z[k + 1] < qf {
                k += 1;
            }
            let d = qf - v[k] as f64;
            *out = d * d + vf[k];
        }
    }

    /// Make every cell whose centre lies within `radius` \[m\] of world point `centre` lethal
    /// until the next [`Costmap::update`] (a keep-out disc). Parts outside the window are
    /// ignored; non-finite input does nothing.
    pub fn block(&mut self, centre: [f64; 2], radius: f64) {
        if !(centre[0].is_finite() && centre[1].is_finite() && radius.is_finite()) || self.n == 0 {
            return;
        }
        let n = self.n as f64;
        let span = |c: f64, corner: f64| {
            let u = (c - corner) / self.res - 0.5;
            let a = (u - radius / self.res).ceil().clamp(0.0, n);
            let b = (u + radius / self.res).floor().clamp(-1.0, n - 1.0);
            (a as i64, b as i64)
        };
        let (i0, i1) = span(centre[0], self.corner[0]);
        let (j0, j1) = span(centre[1], self.corner[1]);
        let r2 = radius * radius;
        for j in j0..=j1 {
            for i in i0..=i1 {
                let k = j as usize * self.n + i as usize;
                let p = self.centre(k);
                if (p[0] - centre[0]).powi(2) + (p[1] - centre[1]).powi(2) <= r2 {
                    self.cost[k] = LETHAL;
                }
            }
        }
    }

    /// Distance \[m\] from the cell holding `(x, y)` to the nearest occupied cell (`+inf`
    /// without one, `None` outside the window), as of the last [`Costmap::update`].
    pub fn clearance_at(&self, x: f64, y: f64) -> Option<f64> {
        self.cell_of([x, y])
            .map(|k| self.dist2[k].sqrt() * self.res)
    }

    /// Cells on a side of the last window.
    pub fn side_cells(&self) -> usize {
        self.n
    }

    /// The cost of the cell holding world point `(x, y)` \[m\]: 0..=1, `+inf` for a lethal cell,
    /// `None` outside the window.
    pub fn cost_at(&self, x: f64, y: f64) -> Option<f64> {
        self.cell_of([x, y]).map(|k| self.cost[k])
    }

    fn cell_of(&self, p: [f64; 2]) -> Option<usize> {
        let u = ((p[0] - self.corner[0]) / self.res).floor();
        let v = ((p[1] - self.corner[1]) / self.res).floor();
        let n = self.n as f64;
        if (0.0..n).contains(&u) && (0.0..n).contains(&v) {
            Some(v as usize * self.n + u as usize)
        } else {
            None
        }
    }

    fn centre(&self, k: usize) -> [f64; 2] {
        cell_centre(self.corner, self.res, self.n, k)
    }

    /// A path (world frame \[m\], from `start` to `goal`, corners cut by line of sight) that
    /// keeps the footprint out of lethal cells, written to `path` (cleared first); `Ok(false)`
    /// when the map proves no such path within the window (a goal outside the window is
    /// reached through its edge; the last point is then the goal itself). A start in a lethal
    /// cell is planned from as it is (the robot must be able to leave it). Errors: a
    /// non-finite `start` or `goal`, a `start` outside the window, no [`Costmap::update`] yet.
    /// No allocation once warm (but for `path` growing).
    pub fn plan(
        &mut self,
        start: [f64; 2],
        goal: [f64; 2],
        path: &mut Vec<[f64; 2]>,
    ) -> Result<bool> {
        path.clear();
        for (name, p) in [("start", start), ("goal", goal)] {
            if !(p[0].is_finite() && p[1].is_finite()) {
                return Err(Error::invalid(
                    name,
                    format!("must be finite, got ({}, {})", p[0], p[1]),
                ));
            }
        }
        if self.n == 0 {
            return Err(Error::invalid(
                "costmap",
                "has no window yet: call update first",
            ));
        }
        let Some(s) = self.cell_of(start) else {
            return Err(Error::invalid(
                "start",
                format!("({}, {}) is outside the map's window", start[0], start[1]),
            ));
        };
        let goal_cell = self.cell_of(goal);
        if let Some(gc) = goal_cell {
            if self.cost[gc] == LETHAL {
                return Ok(false);
            }
        }
        let n = self.n;
        let cells = n * n;
        self.g.clear();
        self.g.resize(cells, f64::INFINITY);
        self.parent.clear();
        self.parent.resize(cells, u32::MAX);
        self.closed.clear();
        self.closed.resize(cells, false);
        self.heap.clear();
        let res = self.res;
        let w = self.config.weight;
        // octile distance in metres between cell centres (admissible: every step costs at
        // least its length), or the straight line to a goal outside the window
        let h = |k: usize, centre: [f64; 2]| -> f64 {
            match goal_cell {
                Some(gc) => {
                    let (di, dj) = (
                        (k % n).abs_diff(gc % n) as f64,
                        (k / n).abs_diff(gc / n) as f64,
                    );
                    let (a, b) = if di > dj { (di, dj) } else { (dj, di) };
                    (a - b + b * std::f64::consts::SQRT_2) * res
                }
                None => ((centre[0] - goal[0]).powi(2) + (centre[1] - goal[1]).powi(2)).sqrt(),
            }
        };
        // a lethal cell is passable (at the full soft cost) within the inscribed radius of the
        // start: the robot is already there, and must be able to leave
        let escape2 = self.config.inscribed * self.config.inscribed;
        let cost = &self.cost;
        let corner = self.corner;
        let passable = |m: usize| -> Option<f64> {
            let c = cost[m];
            if c != LETHAL {
                return Some(c);
            }
            let p = cell_centre(corner, res, n, m);
            let d2 = (p[0] - start[0]).powi(2) + (p[1] - start[1]).powi(2);
            (d2 <= escape2).then_some(1.0)
        };
        self.g[s] = 0.0;
        self.heap.push(Open {
            f: h(s, self.centre(s)),
            cell: s as u32,
        });
        let mut outside_g = f64::INFINITY;
        let mut outside_parent = u32::MAX;
        let mut found = false;
        while let Some(Open { cell, .. }) = self.heap.pop() {
            if cell == OUTSIDE {
                found = true;
                break;
            }
            let k = cell as usize;
            if self.closed[k] {
                continue;
            }
            self.closed[k] = true;
            if Some(k) == goal_cell {
                found = true;
                break;
            }
            let (i, j) = (k % n, k / n);
            let gk = self.g[k];
            if goal_cell.is_none() && (i == 0 || j == 0 || i == n - 1 || j == n - 1) {
                let c = self.centre(k);
                let d = ((c[0] - goal[0]).powi(2) + (c[1] - goal[1]).powi(2)).sqrt();
                if gk + d < outside_g {
                    outside_g = gk + d;
                    outside_parent = k as u32;
                    self.heap.push(Open {
                        f: outside_g,
                        cell: OUTSIDE,
                    });
                }
            }
            for (di, dj) in [
                (1i64, 0i64),
                (-1, 0),
                (0, 1),
                (0, -1),
                (1, 1),
                (1, -1),
                (-1, 1),
                (-1, -1),
            ] {
                let (ni, nj) = (i as i64 + di, j as i64 + dj);
                if ni < 0 || nj < 0 || ni >= n as i64 || nj >= n as i64 {
                    continue;
                }
                let m = nj as usize * n + ni as usize;
                if self.closed[m] {
                    continue;
                }
                let Some(cm) = passable(m) else {
                    continue;
                };
                // a diagonal step may not cut the corner of a lethal cell
                if di != 0
                    && dj != 0
                    && (passable(j * n + ni as usize).is_none()
                        || passable(nj as usize * n + i).is_none())
                {
                    continue;
                }
                let len = if di != 0 && dj != 0 {
                    res * std::f64::consts::SQRT_2
                } else {
                    res
                };
                let step = len * (1.0 + w * 0.5 * (self.cost[k].min(1.0) + cm));
                let gm = gk + step;
                if gm < self.g[m] {
                    self.g[m] = gm;
                    self.parent[m] = k as u32;
                    self.heap.push(Open {
                        f: gm + h(m, self.centre(m)),
                        cell: m as u32,
                    });
                }
            }
        }
        if !found {
            return Ok(false);
        }
        // the cells back from the goal (or from the edge cell the goal was reached through)
        let mut k = match goal_cell {
            Some(gc) => gc,
            None => outside_parent as usize,
        };
        // the cells' centres, start and goal exact
        let mut pts = std::mem::take(&mut self.raw);
        pts.clear();
        if goal_cell.is_none() {
            pts.push(goal);
        }
        loop {
            pts.push(self.centre(k));
            if k == s {
                break;
            }
            k = self.parent[k] as usize;
        }
        pts.reverse();
        pts[0] = start;
        if goal_cell.is_some() {
            *pts.last_mut().expect("a path has a cell") = goal;
        }
        self.shortcut(&pts, path);
        self.raw = pts;
        Ok(true)
    }

    /// Line-of-sight shortening of the points of a cell path into `path`.
    fn shortcut(&self, pts: &[[f64; 2]], path: &mut Vec<[f64; 2]>) {
        // from each kept point, the farthest point in line of sight: the straight segment may
        // cross no cell costlier than the costliest of the stretch it replaces (never a lethal
        // one)
        let cost = |p: &[f64; 2]| self.cost_at(p[0], p[1]).unwrap_or(0.0).min(1.0);
        path.push(pts[0]);
        let mut a = 0;
        while a + 1 < pts.len() {
            let mut b = a + 1;
            let mut worst = cost(&pts[a]).max(cost(&pts[b]));
            while b + 1 < pts.len() {
                let w = worst.max(cost(&pts[b + 1]));
                if !self.segment_ok(pts[a], pts[b + 1], w) {
                    break;
                }
                b += 1;
                worst = w;
            }
            path.push(pts[b]);
            a = b;
        }
    }

    /// Whether the segment from `a` to `b` \[m\] crosses no cell costlier than `limit`
    /// (samples every quarter cell; outside the window counts as allowed; a lethal cell is
    /// allowed only with `limit = +inf`).
    pub fn segment_ok(&self, a: [f64; 2], b: [f64; 2], limit: f64) -> bool {
        let len = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
        let steps = ((len / (0.25 * self.res)).ceil() as usize).max(1);
        (0..=steps).all(|t| {
            let f = t as f64 / steps as f64;
            let p = [a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])];
            self.cost_at(p[0], p[1]).is_none_or(|c| c <= limit + 1e-12)
        })
    }
}

/// The centre \[m\] of cell `k` (row-major, `n` a side) of a window with lower corner `corner`
/// and cells of `res`.
fn cell_centre(corner: [f64; 2], res: f64, n: usize, k: usize) -> [f64; 2] {
    [
        corner[0] + ((k % n) as f64 + 0.5) * res,
        corner[1] + ((k / n) as f64 + 0.5) * res,
    ]
}

/// How much costlier \[soft-cost units\] than the path it stands for the carrot's straight
/// segment may run ([`carrot_in_sight`]): 0.1, about 2 cm of clearance in a band of 0.23 m.
pub const CARROT_COST_SLACK: f64 = 0.1;

/// The carrot in line of sight: the point up to `lookahead` metres \[m\] along `path` (as
/// [`carrot`]) farthest along whose straight segment from `position` crosses no cell of
/// `costs` costlier than the path it cuts (the costliest cell of the path from its point
/// nearest `position` to the carrot, or of `position` itself, plus [`CARROT_COST_SLACK`]), and
/// never a lethal one. A corner of the path is then not cut through an obstacle's lethal zone,
/// and a robot beside a narrow passage is steered onto the path's line through it before it
/// is sent along it: the controller heads straight for the carrot. Steps back one cell at a
/// time, never nearer than one cell; from a lethal cell (as after a push) any carrot is in
/// sight. `None` for an empty path.
pub fn carrot_in_sight(
    path: &[[f64; 2]],
    position: [f64; 2],
    lookahead: f64,
    costs: &Costmap,
) -> Option<[f64; 2]> {
    carrot_in_sight_with(path, position, lookahead, costs, &mut Vec::new())
}

/// [`carrot_in_sight`] with its scratch (the navigator's, so that a cycle allocates nothing).
pub(crate) fn carrot_in_sight_with(
    path: &[[f64; 2]],
    position: [f64; 2],
    lookahead: f64,
    costs: &Costmap,
    limits: &mut Vec<f64>,
) -> Option<[f64; 2]> {
    let step = costs.res.max(1e-3);
    let n = (lookahead.max(0.0) / step).ceil().max(1.0) as usize;
    let first = *path.first()?;
    if path.len() == 1 {
        return Some(first);
    }
    let nearest = nearest_on(path, position);
    let along = |k: usize| point_along(path, nearest, (k as f64 * step).min(lookahead));
    let here = costs.cost_at(position[0], position[1]).unwrap_or(0.0);
    if here == LETHAL {
        return Some(along(n));
    }
    // the costliest cell of the path up to each candidate (clipped below lethal)
    let mut worst = here.min(1.0);
    limits.clear();
    limits.extend((1..=n).map(|k| {
        let p = along(k);
        worst = worst.max(costs.cost_at(p[0], p[1]).unwrap_or(0.0).min(1.0));
        (worst + CARROT_COST_SLACK).min(1.0)
    }));
    let mut k = n;
    loop {
        let p = along(k);
        if k <= 1 || costs.segment_ok(position, p, limits[k - 1]) {
            return Some(p);
        }
        k -= 1;
    }
}

/// Where the path goes on from `target` (a point of `path` seen from `position`, the carrot):
/// the farthest point up to `lookahead` \[m\] along `path` reached by following it from
/// `target` while its bearing from `position` stays within `max_turn` \[rad\] of the
/// target's; the rotational part faces it, so that a straight passage just beyond the carrot is
/// turned for before the robot is in it. `target` itself when the path bends at once.
pub fn facing_point(
    path: &[[f64; 2]],
    position: [f64; 2],
    target: [f64; 2],
    lookahead: f64,
    max_turn: f64,
) -> [f64; 2] {
    if path.len() < 2 {
        return target;
    }
    let bearing = |p: [f64; 2]| (p[1] - position[1]).atan2(p[0] - position[0]);
    let dist = |p: [f64; 2]| ((p[0] - position[0]).powi(2) + (p[1] - position[1]).powi(2)).sqrt();
    let (b0, d0) = (bearing(target), dist(target));
    let nearest = nearest_on(path, position);
    let step = 0.05;
    let n = (lookahead.max(0.0) / step).ceil() as usize;
    let mut best = target;
    let mut started = false;
    for k in 1..=n {
        let p = point_along(path, nearest, (k as f64 * step).min(lookahead));
        if !started {
            started = dist(p) >= d0 - 1e-9;
            if !started {
                continue;
            }
        }
        if crate::angle::wrap(bearing(p) - b0).abs() > max_turn {
            break;
        }
        best = p;
    }
    best
}

/// The carrot: the point `lookahead` metres \[m\] along `path` beyond the point of the path
/// nearest `position` (the path's end when it is shorter). `None` for an empty path.
pub fn carrot(path: &[[f64; 2]], position: [f64; 2], lookahead: f64) -> Option<[f64; 2]> {
    let first = *path.first()?;
    if path.len() == 1 {
        return Some(first);
    }
    Some(point_along(path, nearest_on(path, position), lookahead))
}

/// The point `lookahead` metres \[m\] along `path` (at least two points) beyond the point at
/// fraction `t` of segment `i` (the path's end when it is shorter).
fn point_along(path: &[[f64; 2]], (mut i, t): (usize, f64), lookahead: f64) -> [f64; 2] {
    let seg_len = |i: usize| {
        let (a, b) = (path[i], path[i + 1]);
        ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt()
    };
    let mut left = lookahead.max(0.0) + t * seg_len(i);
    loop {
        let l = seg_len(i);
        if left <= l || i + 2 == path.len() {
            let f = if l > 0.0 { (left / l).min(1.0) } else { 1.0 };
            let (a, b) = (path[i], path[i + 1]);
            return [a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])];
        }
        left -= l;
        i += 1;
    }
}

/// The length \[m\] of `path` beyond the point of it nearest `position`: how far the robot
/// still has to go along it (0 for a path of fewer than two points).
pub fn remaining_length(path: &[[f64; 2]], position: [f64; 2]) -> f64 {
    if path.len() < 2 {
        return 0.0;
    }
    let (i, t) = nearest_on(path, position);
    let len = |w: &[[f64; 2]]| ((w[1][0] - w[0][0]).powi(2) + (w[1][1] - w[0][1]).powi(2)).sqrt();
    (1.0 - t) * len(&path[i..i + 2]) + path[i + 1..].windows(2).map(len).sum::<f64>()
}

/// The point of the polyline `path` (at least two points) nearest `position`: its segment and
/// the fraction along it.
fn nearest_on(path: &[[f64; 2]], position: [f64; 2]) -> (usize, f64) {
    let mut best = (f64::INFINITY, 0usize, 0.0f64);
    for (i, w) in path.windows(2).enumerate() {
        let (a, b) = (w[0], w[1]);
        let d = [b[0] - a[0], b[1] - a[1]];
        let l2 = d[0] * d[0] + d[1] * d[1];
        let t = if l2 > 0.0 {
            (((position[0] - a[0]) * d[0] + (position[1] - a[1]) * d[1]) / l2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let q = [a[0] + t * d[0], a[1] + t * d[1]];
        let e = (q[0] - position[0]).powi(2) + (q[1] - position[1]).powi(2);
        if e < best.0 {
            best = (e, i, t);
        }
    }
    (best.1, best.2)
}
