//! Departure D12 `evade`: out of the way of a body that moves (`docs/ALGORITHM.md`, "D12").

use std::cell::Cell;

use crate::distance::hypot;
use crate::footprint::Circle;
use crate::safety::{MotionLimits, Mover};

/// A mover that would touch the robot within this \[s\] (both keeping their velocities) makes
/// the robot step out of its lane.
pub const EVADE_HORIZON: f64 = 2.0;
/// The robot steps this much \[m\] beyond the lane's edge.
pub const EVADE_MARGIN: f64 = 0.1;
/// A mover slower than this \[m/s\] is left to the scan and the governor.
const EVADE_MIN_SPEED: f64 = 0.1;

/// Departure D12: where to step (robot frame \[m\], a translation of the origin) so that no
/// mover walks into the robot: for the mover that would first come within `d_s` of a circle
/// of the footprint standing where it is within [`EVADE_HORIZON`] (the mover keeping its
/// velocity), the lane its disc sweeps (the disc's radius plus each circle's radius plus `d_s`
/// either side of its line) and the nearer way out of it, across the line, to
/// [`EVADE_MARGIN`] beyond the edge; `None` when no mover comes that near that soon. Ties go
/// to the side of `goal`.
pub(crate) fn evade_target(
    circles: &[Circle],
    movers: &[Mover],
    d_s: f64,
    goal: [f64; 2],
) -> Option<[f64; 2]> {
    let mut first: Option<(f64, [f64; 2])> = None;
    for m in movers {
        let w = m.velocity;
        let speed = w[0].hypot(w[1]);
        if speed < EVADE_MIN_SPEED {
            continue;
        }
        // the first contact of the mover's disc with a circle, within the horizon
        let t_c = circles
            .iter()
            .filter_map(|c| {
                let p = [m.center[0] - c.center[0], m.center[1] - c.center[1]];
                first_within(p, w, c.radius + m.radius + d_s)
            })
            .fold(f64::INFINITY, f64::min);
        if t_c > EVADE_HORIZON || first.is_some_and(|(t, _)| t <= t_c) {
            continue;
        }
        // the lane: across the relative motion, each circle must clear the disc's line
        let n = [-w[1] / speed, w[0] / speed];
        let (mut plus, mut minus) = (0.0f64, 0.0f64);
        for c in circles {
            let s = (c.center[0] - m.center[0]) * n[0] + (c.center[1] - m.center[1]) * n[1];
            let rr = c.radius + m.radius + d_s;
            plus = plus.max(rr - s);
            minus = minus.max(rr + s);
        }
        let toward_goal = goal[0] * n[0] + goal[1] * n[1] >= 0.0;
        let side = if plus < minus || (plus == minus && toward_goal) {
            plus + EVADE_MARGIN
        } else {
            -(minus + EVADE_MARGIN)
        };
        first = Some((t_c, [side * n[0], side * n[1]]));
    }
    first.map(|(_, target)| target)
}

/// The first time \[s\] (0 if already) at which a point at `d` \[m\] moving at `w` \[m/s\]
/// comes within `rr` \[m\] of the origin; `None` if it never does.
fn first_within(d: [f64; 2], w: [f64; 2], rr: f64) -> Option<f64> {
    let c0 = d[0] * d[0] + d[1] * d[1] - rr * rr;
    if c0 <= 0.0 {
        return Some(0.0);
    }
    let half_b = d[0] * w[0] + d[1] * w[1];
    let a = w[0] * w[0] + w[1] * w[1];
    let disc = half_b * half_b - a * c0;
    // (a > 0 here: half_b < 0)
    (half_b < 0.0 && disc >= 0.0).then(|| (-half_b - disc.sqrt()) / a)
}

/// The escape manoeuvres are followed this long \[s\] ([`plan_escape`]).
pub const ESCAPE_HORIZON: f64 = 3.0;
/// ... and then this long \[s\] more, the robot keeping its last velocity (the closest
/// approach of each mover, in closed form).
pub const ESCAPE_TAIL: f64 = 5.0;
/// ... at this time step \[s\].
const ESCAPE_STEP: f64 = 0.1;
/// Directions of the escape manoeuvres' acceleration, evenly spaced.
const ESCAPE_DIRECTIONS: usize = 36;
/// How long \[s\] an escape manoeuvre accelerates before it brakes to rest (infinite: to the
/// end of the horizon).
const ESCAPE_PUSH: [f64; 6] = [0.3, 0.6, 1.0, 1.5, 2.0, f64::INFINITY];

/// A robot slower than this \[m/s\] is at rest when a mover touches it (passive safety in
/// [`plan_escape`]).
pub const REST_SPEED: f64 = 0.05;

/// Turns of the heading \[rad\] an escape may make with its push, tried when every manoeuvre
/// with the heading held would touch a mover (a footprint that fits beside a person only
/// turned: the arm robot in a corridor), the smallest first.
const ESCAPE_TURNS: [f64; 4] = [
    std::f64::consts::FRAC_PI_4,
    -std::f64::consts::FRAC_PI_4,
    std::f64::consts::FRAC_PI_2,
    -std::f64::consts::FRAC_PI_2,
];
/// The turning manoeuvres' pushes \[s\] (fewer than [`ESCAPE_PUSH`]), along every
/// [`TURN_DIRECTION_STRIDE`]th of the directions: a coarser set, for the cost.
const TURN_PUSH: [f64; 3] = [0.6, 1.5, f64::INFINITY];
/// See [`TURN_PUSH`].
const TURN_DIRECTION_STRIDE: usize = 2;
/// A turn with less than this \[rad\] still to make is done.
const TURN_DONE: f64 = 0.01;

/// At most about this many of the scan's points make the walls ([`Walls`]; every few).
const WALL_POINTS: usize = 360;
/// Directions of the walls' table ([`Walls`]), evenly spaced.
const WALL_DIRECTIONS: usize = 72;

/// How far the footprint, heading held or turned by one of [`ESCAPE_TURNS`], may translate
/// along each of [`WALL_DIRECTIONS`] directions before it comes within `d_s` of a still point
/// of the scan (one that no mover holds): where the braking bound and the governor stop an
/// escape that runs at a wall. The manoeuvres are followed against it ([`Sweep`]): a swerve
/// that a wall cuts short ends beside the wall. Each direction's distance is found the first
/// time it is asked for.
pub(crate) struct Walls<'a> {
    circles: &'a [Circle],
    points: &'a [[f64; 2]],
    /// `d_s` \[m\], and how far \[m\] a translation is followed (farther counts as free).
    d_s: f64,
    reach: f64,
    /// Per heading (held, then [`ESCAPE_TURNS`]), once made.
    tables: [Option<WallTable>; 1 + ESCAPE_TURNS.len()],
    /// The braking bound the controller puts on each command, the base's limits and the
    /// latency \[s\] (`None`: off): the speed along a command's direction at most what stops
    /// within the free distance there ([`Walls::bounded`]).
    braking: Braking,
}

/// The braking bound on each command: the base's limits and the latency \[s\] (`None`: off).
pub(crate) type Braking = Option<(MotionLimits, f64)>;

/// [`Walls`] for one heading.
struct WallTable {
    /// The footprint turned to the heading (the first `n`; unused for the heading held).
    shape: [Circle; TURNED_CIRCLES],
    n: usize,
    /// The free distance less `d_s` (at least 0) along each direction; NaN until asked for.
    free: [Cell<f64>; WALL_DIRECTIONS],
    /// At most the least of them: the footprint's clearance to the nearest point, less `d_s`
    /// (at least 0).
    least: f64,
}

impl<'a> Walls<'a> {
    /// No still point: nothing stops a manoeuvre.
    pub(crate) fn none() -> Self {
        Walls::new(&[], &[], (0.0, 0.0))
    }

    /// The walls of `points` for `circles`, `d_s` and `reach` \[m\]; no table made yet.
    fn new(circles: &'a [Circle], points: &'a [[f64; 2]], (d_s, reach): (f64, f64)) -> Self {
        Walls {
            circles,
            points,
            d_s,
            reach,
            tables: [const { None }; 1 + ESCAPE_TURNS.len()],
            braking: None,
        }
    }

    /// Direction `i`'s distance in table `t` of the footprint `shape`, found now if not yet.
    fn free(&self, (t, shape): (&WallTable, &[Circle]), i: usize) -> f64 {
        let cell = &t.free[i];
        let known = cell.get();
        if !known.is_nan() {
            return known;
        }
        let th = i as f64 * std::f64::consts::TAU / WALL_DIRECTIONS as f64;
        let f =
            (crate::safety::free_distance(shape, self.points, [th.cos(), th.sin()], self.reach)
                - self.d_s)
                .max(0.0);
        cell.set(f);
        f
    }

    /// The free distance of a table along `p`'s direction (`p` not zero): the least of the
    /// two table directions either side of it.
    fn along(&self, table: (&WallTable, &[Circle]), p: [f64; 2]) -> f64 {
        let spacing = std::f64::consts::TAU / WALL_DIRECTIONS as f64;
        // (a bin's estimate: the two neighbours' least is taken)
        let i = (crate::angle::atan2_fast(p[1], p[0]) / spacing).floor() as i64;
        let n = WALL_DIRECTIONS as i64;
        self.free(table, i.rem_euclid(n) as usize)
            .min(self.free(table, (i + 1).rem_euclid(n) as usize))
    }

    /// `u` \[m/s\] as the braking bound leaves it with the footprint translated by `p` \[m\]
    /// and turned by `phi` \[rad\]: scaled down to the speed that stops within the free
    /// distance along it (the table's, less how far `p` has gone that way), as
    /// [`MotionLimits::braking_speed`].
    fn bounded(&self, phi: f64, p: [f64; 2], u: [f64; 2]) -> [f64; 2] {
        let (Some((lim, latency)), Some(table)) = (self.braking, self.nearest(phi)) else {
            return u;
        };
        // (finite and small: a plain square root)
        let speed = (u[0] * u[0] + u[1] * u[1]).sqrt();
        if speed <= 0.0 {
            return u;
        }
        let gone = (p[0] * u[0] + p[1] * u[1]) / speed;
        if table.0.least - gone >= lim.stopping_distance(speed, latency) {
            return u; // it stops within the least free distance of any direction
        }
        let limit = lim.braking_speed(self.along(table, u) - gone, latency);
        if speed > limit {
            [u[0] * limit / speed, u[1] * limit / speed]
        } else {
            u
        }
    }

    /// The table for the heading held (`turned: false`) or for each turn too (a footprint of
    /// at most [`TURNED_CIRCLES`] circles).
    fn make(&mut self, turned: bool) {
        if self.points.is_empty() || (turned && self.circles.len() > TURNED_CIRCLES) {
            return;
        }
        let headings = if turned { 1..self.tables.len() } else { 0..1 };
        for k in headings {
            if self.tables[k].is_some() {
                continue;
            }
            let mut shape = [Circle {
                center: [0.0; 2],
                radius: 0.0,
            }; TURNED_CIRCLES];
            let n = if k == 0 { 0 } else { self.circles.len() };
            if k > 0 {
                turn_circles(&mut shape[..n], self.circles, ESCAPE_TURNS[k - 1]);
            }
            let footprint = if k == 0 { self.circles } else { &shape[..n] };
            let (clear, _) = nearest_point(footprint, self.points);
            self.tables[k] = Some(WallTable {
                shape,
                n,
                free: std::array::from_fn(|_| Cell::new(f64::NAN)),
                least: (clear - self.d_s).max(0.0),
            });
        }
    }

    /// The table nearest the heading turned by `phi` \[rad\], of those made (those of
    /// [`ESCAPE_TURNS`]: +-45 and +-90 deg; a turn's tables are made together), with its
    /// footprint.
    fn nearest(&self, phi: f64) -> Option<(&WallTable, &[Circle])> {
        // the nearest multiple of 45 deg, from -90 to 90, as an index of `tables`
        let k = (phi / std::f64::consts::FRAC_PI_4).round().clamp(-2.0, 2.0) as i64;
        let index = match k {
            1 => 1,
            -1 => 2,
            2 => 3,
            -2 => 4,
            _ => 0,
        };
        match (&self.tables[index], &self.tables[0]) {
            (Some(t), _) if index > 0 => Some((t, &t.shape[..t.n])),
            (_, Some(t)) => Some((t, self.circles)),
            _ => None,
        }
    }

    /// `p` (a translation \[m\]) brought back along its direction to where the table nearest
    /// `phi` stops it, and `v` \[m/s\] without its part out along it there (sliding along the
    /// wall).
    fn stop(&self, phi: f64, p: &mut [f64; 2], v: &mut [f64; 2]) {
        let Some(table) = self.nearest(phi) else {
            return;
        };
        let least = table.0.least;
        let r2 = p[0] * p[0] + p[1] * p[1];
        if r2 <= least * least {
            return;
        }
        let r = r2.sqrt();
        let limit = self.along(table, *p);
        if r <= limit {
            return;
        }
        let u = [p[0] / r, p[1] / r];
        *p = [u[0] * limit, u[1] * limit];
        let out = v[0] * u[0] + v[1] * u[1];
        if out > 0.0 {
            *v = [v[0] - out * u[0], v[1] - out * u[1]];
        }
    }
}

/// `out` becomes `circles` turned by `angle` \[rad\] about the origin (as many as `out` holds).
fn turn_circles(out: &mut [Circle], circles: &[Circle], angle: f64) {
    let (sn, cs) = angle.sin_cos();
    for (r, c) in out.iter_mut().zip(circles) {
        *r = Circle {
            center: [
                cs * c.center[0] - sn * c.center[1],
                sn * c.center[0] + cs * c.center[1],
            ],
            radius: c.radius,
        };
    }
}

/// The footprint's clearance \[m\] to the nearest of `points`, and the unit direction from the
/// circle's centre to it (`+inf` and zero with no point).
pub(crate) fn nearest_point(circles: &[Circle], points: &[[f64; 2]]) -> (f64, [f64; 2]) {
    let mut nearest = (f64::INFINITY, [0.0; 2]);
    for p in points {
        for c in circles {
            let d = [p[0] - c.center[0], p[1] - c.center[1]];
            let n = hypot(d[0], d[1]);
            if n > 0.0 && n - c.radius < nearest.0 {
                nearest = (n - c.radius, [d[0] / n, d[1] / n]);
            }
        }
    }
    nearest
}

/// The scan's points that no mover holds (its radius + [`crate::nav::MOVER_MAP_MARGIN`]),
/// every few of them, about [`WALL_POINTS`], into `still`: D12's walls.
fn still_points(points: &[[f64; 2]], movers: &[Mover], still: &mut Vec<[f64; 2]>) {
    still.clear();
    let stride = points.len().div_ceil(WALL_POINTS).max(1);
    still.extend(points.iter().step_by(stride).copied().filter(|&p| {
        !movers
            .iter()
            .any(|m| m.holds(p, crate::nav::MOVER_MAP_MARGIN))
    }));
}

/// How the base turns (D12's escape may turn the heading): its turn rate now \[rad/s\] and its
/// limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Turning {
    /// The base's turn rate now \[rad/s\].
    pub omega0: f64,
    /// Largest rotational acceleration \[rad/s^2\].
    pub alpha_max: f64,
    /// Largest turn rate \[rad/s\].
    pub omega_max: f64,
}

impl Turning {
    /// The turn rate \[rad/s\] to command with `rest` \[rad\] of a turn still to make: the
    /// fastest from which braking at `alpha_max` still stops there, at most `omega_max`.
    fn rate(&self, rest: f64) -> f64 {
        (2.0 * self.alpha_max * rest.abs())
            .sqrt()
            .min(self.omega_max)
            .copysign(rest)
    }
}

/// What a motion meets over [`ESCAPE_HORIZON`] and [`ESCAPE_TAIL`] ([`least_clearance`]).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Outlook {
    /// The least clearance \[m\] up to where the following stopped.
    least: f64,
    /// Where the clearance first fell below `touch`: (time \[s\], the robot's speed then
    /// \[m/s\]).
    touch: Option<(f64, f64)>,
}

impl Outlook {
    /// Whether the robot is at rest when a mover touches it, or no mover does (passive
    /// safety: [`REST_SPEED`]).
    fn passive(&self) -> bool {
        self.touch.is_none_or(|(_, speed)| speed <= REST_SPEED)
    }
}

/// At most this many circles are turned with the heading ([`Sweep`]; a longer footprint
/// escapes heading held).
const TURNED_CIRCLES: usize = 16;

/// The footprint along a motion, step by step ([`ESCAPE_STEP`]): where the origin is (robot
/// frame of the plan), its velocity, and the circles turned with the heading.
struct Sweep<'a> {
    circles: &'a [Circle],
    walls: &'a Walls<'a>,
    turned: [Circle; TURNED_CIRCLES],
    turn: Option<(f64, Turning)>,
    p: [f64; 2],
    v: [f64; 2],
    phi: f64,
    w: f64,
}

impl<'a> Sweep<'a> {
    /// At the origin with velocity `v0`, the heading held or turned by `turn` (from the base's
    /// turn rate, at its limits).
    fn new(
        circles: &'a [Circle],
        walls: &'a Walls<'a>,
        v0: [f64; 2],
        turn: Option<(f64, Turning)>,
    ) -> Self {
        let turn = turn.filter(|_| circles.len() <= TURNED_CIRCLES);
        let mut turned = [Circle {
            center: [0.0; 2],
            radius: 0.0,
        }; TURNED_CIRCLES];
        if turn.is_some() {
            turned[..circles.len()].copy_from_slice(circles);
        }
        Sweep {
            circles,
            walls,
            turned,
            turn,
            p: [0.0; 2],
            v: v0,
            phi: 0.0,
            w: turn.map_or(0.0, |(_, tu)| tu.omega0),
        }
    }

    /// One step on, the velocity becoming `v1` (the origin moves at the mean of the two), both
    /// stopped where a wall stops the footprint ([`Walls`]); the turn rate moves by at most
    /// `alpha_max` a second towards the fastest that still stops at the turn.
    fn advance(&mut self, v1: [f64; 2]) {
        let v = self.v;
        self.p = [
            self.p[0] + 0.5 * (v[0] + v1[0]) * ESCAPE_STEP,
            self.p[1] + 0.5 * (v[1] + v1[1]) * ESCAPE_STEP,
        ];
        self.v = v1;
        if let Some((target, tu)) = self.turn {
            let dw = tu.alpha_max * ESCAPE_STEP;
            let w1 = self.w + (tu.rate(target - self.phi) - self.w).clamp(-dw, dw);
            self.phi += 0.5 * (self.w + w1) * ESCAPE_STEP;
            self.w = w1;
            let n = self.circles.len();
            turn_circles(&mut self.turned[..n], self.circles, self.phi);
        }
        self.walls.stop(self.phi, &mut self.p, &mut self.v);
    }

    /// `u` \[m/s\] as the braking bound leaves it here ([`Walls::bounded`]).
    fn bounded(&self, u: [f64; 2]) -> [f64; 2] {
        self.walls.bounded(self.phi, self.p, u)
    }

    /// The footprint's circles now, about the origin (turned with the heading).
    fn shape(&self) -> &[Circle] {
        if self.turn.is_some() {
            &self.turned[..self.circles.len()]
        } else {
            self.circles
        }
    }
}

/// What the footprint (translated; heading held, or turned by `turn` as the base can) meets of
/// the movers' discs (each keeping its velocity) at the steps of [`ESCAPE_HORIZON`], along a
/// motion whose velocity starts at `v0` and becomes `next(t, v)` at the step that ends at `t`:
/// the least clearance, and where it first falls below `touch`; it stops there, or once it
/// falls below `floor`.
#[allow(clippy::too_many_arguments)]
fn least_clearance(
    circles: &[Circle],
    walls: &Walls,
    movers: &[Mover],
    v0: [f64; 2],
    mut next: impl FnMut(f64, &Sweep) -> [f64; 2],
    (floor, touch): (f64, f64),
    turn: Option<(f64, Turning)>,
) -> Outlook {
    let mut sweep = Sweep::new(circles, walls, v0, turn);
    let mut least = f64::INFINITY;
    let steps = (ESCAPE_HORIZON / ESCAPE_STEP).round() as usize;
    for k in 1..=steps {
        let t = k as f64 * ESCAPE_STEP;
        let v1 = next(t, &sweep);
        sweep.advance(v1);
        let (p, v) = (sweep.p, sweep.v);
        for m in movers {
            let mc = [
                m.center[0] + m.velocity[0] * t,
                m.center[1] + m.velocity[1] * t,
            ];
            for c in sweep.shape() {
                // (finite and small: a plain square root)
                let (dx, dy) = (p[0] + c.center[0] - mc[0], p[1] + c.center[1] - mc[1]);
                least = least.min((dx * dx + dy * dy).sqrt() - c.radius - m.radius);
            }
        }
        if least < touch {
            // (finite and small: a plain square root)
            let speed = (v[0] * v[0] + v[1] * v[1]).sqrt();
            return Outlook {
                least,
                touch: Some((t, speed)),
            };
        }
        if least < floor {
            return Outlook { least, touch: None };
        }
    }
    // beyond the horizon, the robot keeping its last velocity (at rest after braking) for
    // ESCAPE_TAIL more: the closest approach of each mover (one walking faster than the
    // robot flees catches it up later)
    let t_end = steps as f64 * ESCAPE_STEP;
    let mut first = f64::INFINITY;
    let (p, v) = (sweep.p, sweep.v);
    for m in movers {
        let w = [v[0] - m.velocity[0], v[1] - m.velocity[1]];
        let w2 = w[0] * w[0] + w[1] * w[1];
        if w2 <= 0.0 {
            continue;
        }
        let mc = [
            m.center[0] + m.velocity[0] * t_end,
            m.center[1] + m.velocity[1] * t_end,
        ];
        for c in sweep.shape() {
            let d = [p[0] + c.center[0] - mc[0], p[1] + c.center[1] - mc[1]];
            let half_b = d[0] * w[0] + d[1] * w[1];
            let s = (-half_b / w2).clamp(0.0, ESCAPE_TAIL);
            let (dx, dy) = (d[0] + w[0] * s, d[1] + w[1] * s);
            // (finite and small: a plain square root)
            least = least.min((dx * dx + dy * dy).sqrt() - c.radius - m.radius);
            if touch.is_finite() {
                let rr = c.radius + m.radius + touch;
                first = first.min(first_within(d, w, rr).unwrap_or(f64::INFINITY));
            }
        }
    }
    let touch = (first <= ESCAPE_TAIL).then(|| (t_end + first, (v[0] * v[0] + v[1] * v[1]).sqrt()));
    Outlook { least, touch }
}

/// An escape manoeuvre of D12 (`docs/ALGORITHM.md`, "D12"): accelerate at `a_max` along
/// `dir` for `push` seconds more (speed at most `v_max`), then brake to rest and stay; the
/// heading held, or turned by `turn` as fast as the base can and then held.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Escape {
    /// Unit direction of the acceleration, robot frame of the cycle it was planned in.
    pub dir: [f64; 2],
    /// Acceleration still to come \[s\] (0: braking to rest).
    pub push: f64,
    /// The turn of the heading still to make \[rad\] (0: heading held).
    pub turn: f64,
}

impl Escape {
    /// The velocity to command \[m/s\] from the base's `v0`, `dv` \[m/s\] the most the
    /// velocity may change in one cycle (`a_max * dt`): while pushing, the window's step
    /// `v0 + dv dir`, brought back to `v_max` where it would pass it (a push across a velocity
    /// at or near `v_max` turns the velocity towards `dir`), as [`least_clearance`] follows
    /// it; then rest. (The step itself, not a target beyond it: the braking bound then bounds
    /// the velocity the base will have, along its own direction.)
    pub fn command(&self, v0: [f64; 2], v_max: f64, dv: f64) -> [f64; 2] {
        if self.push <= 0.0 {
            return [0.0, 0.0];
        }
        toward(v0, self.dir, v_max, dv)
    }

    /// The turn rate to command \[rad/s\] for the base `turning` ([`Turning`]): the fastest
    /// that can still stop at the turn (0 with the heading held; the dynamic window steps
    /// towards it).
    pub(crate) fn turn_rate(&self, turning: &Turning) -> f64 {
        turning.rate(self.turn)
    }

    /// The same manoeuvre one cycle of `dt` \[s\] on, turned into the frame of a base that
    /// turned by `turn` \[rad\] in it (and that much less of its own turn still to make; done
    /// within [`TURN_DONE`] or once passed).
    pub fn advanced(&self, dt: f64, turn: f64) -> Escape {
        let (s, c) = turn.sin_cos();
        let rest = self.turn - turn;
        Escape {
            dir: [
                c * self.dir[0] + s * self.dir[1],
                -s * self.dir[0] + c * self.dir[1],
            ],
            push: (self.push - dt).max(0.0),
            turn: if self.turn == 0.0 || rest.abs() < TURN_DONE || rest * self.turn < 0.0 {
                0.0
            } else {
                rest
            },
        }
    }

    /// What it meets of the movers, starting from `v0` (and, turning, from the base's turn
    /// rate: [`least_clearance`]).
    #[allow(clippy::too_many_arguments)]
    fn outlook(
        &self,
        circles: &[Circle],
        walls: &Walls,
        movers: &[Mover],
        v0: [f64; 2],
        (a_max, v_max): (f64, f64),
        bounds: (f64, f64),
        turning: Option<Turning>,
    ) -> Outlook {
        let dv = a_max * ESCAPE_STEP;
        let dir = self.dir;
        let push = self.push;
        let turn = turning.filter(|_| self.turn != 0.0).map(|t| (self.turn, t));
        least_clearance(
            circles,
            walls,
            movers,
            v0,
            |t, s| {
                // the command, under the braking bound, and the window's step towards it
                let v = s.v;
                if t <= push + 1e-9 {
                    step_towards(v, s.bounded(toward(v, dir, v_max, dv)), dv)
                } else {
                    step_towards(v, [0.0, 0.0], dv)
                }
            },
            bounds,
            turn,
        )
    }
}

/// A push's step from `v0` along `d`: `v0 + dv d`, brought back to `v_max`
/// ([`Escape::command`]).
fn toward(v0: [f64; 2], d: [f64; 2], v_max: f64, dv: f64) -> [f64; 2] {
    let w = [v0[0] + dv * d[0], v0[1] + dv * d[1]];
    let n2 = w[0] * w[0] + w[1] * w[1];
    if n2 > v_max * v_max {
        let k = v_max / n2.sqrt();
        [w[0] * k, w[1] * k]
    } else {
        w
    }
}

/// `v` moved towards `target` by at most `dv` (the dynamic window's step).
fn step_towards(v: [f64; 2], target: [f64; 2], dv: f64) -> [f64; 2] {
    let d = [target[0] - v[0], target[1] - v[1]];
    // (finite and small: a plain square root)
    let n = (d[0] * d[0] + d[1] * d[1]).sqrt();
    if n <= dv {
        target
    } else {
        [v[0] + d[0] * dv / n, v[1] + d[1] * dv / n]
    }
}

/// Departure D12, its escape (`docs/ALGORITHM.md`, "D12"): when the translation `u` \[m/s\]
/// (robot frame), reached from the base's velocity `v0` at `a_max` \[m/s^2\] and then held,
/// would bring a circle of the footprint within `d_s` of a mover's disc (each mover keeping
/// its velocity) within [`ESCAPE_HORIZON`], the manoeuvre to make instead: `current` (the one
/// under way) while it still keeps `d_s`; else, of braking to rest and of the manoeuvres that
/// accelerate in one of [`ESCAPE_DIRECTIONS`] directions for [`ESCAPE_PUSH`] and then brake
/// ([`Escape`]), the one that keeps the most clearance, counted up to `2 d_s` (beyond that,
/// the one that turns the least from `u`'s way), or `u` itself (`None`) when none keeps more.
/// With `turning` (the base's turn rate and limits), when every manoeuvre with the heading
/// held would touch a mover, a coarser set of them turning the heading by one of
/// [`ESCAPE_TURNS`] too (a footprint that fits beside a person only turned), kept only if
/// they do better.
/// Every manoeuvre is followed against the walls of `points` (the scan's, robot frame \[m\]:
/// every few that no mover holds, made into `still` once a mover is in the way): it stops
/// where they stop the footprint and slides along them ([`Walls`]), its speed under the
/// braking bound there when `braking` = `(limits, latency)` says the controller bounds it.
/// Passive safety: when that motion would touch a mover while the robot still moves, and one
/// cycle more of it would leave braking too late to be at rest by the touch, braking to rest
/// now, if that is in time.
#[allow(clippy::too_many_arguments)]
pub(crate) fn plan_escape(
    circles: &[Circle],
    movers: &[Mover],
    (points, still, braking): (&[[f64; 2]], &mut Vec<[f64; 2]>, Braking),
    d_s: f64,
    v0: [f64; 2],
    u: [f64; 2],
    a_max: f64,
    v_max: f64,
    turning: Option<Turning>,
    current: Option<Escape>,
) -> Option<Escape> {
    let dv = a_max * ESCAPE_STEP;
    let all = (f64::NEG_INFINITY, f64::NEG_INFINITY);
    // `u` for `hold` seconds, then braking to rest
    let held_for = |walls: &Walls, hold: f64, floor: f64, touch: f64| {
        least_clearance(
            circles,
            walls,
            movers,
            v0,
            |t, s| {
                let target = if t <= hold + 1e-9 {
                    s.bounded(u)
                } else {
                    [0.0, 0.0]
                };
                step_towards(s.v, target, dv)
            },
            (floor, touch),
            None,
        )
    };
    // (the walls only once a mover is in the way)
    if held_for(&Walls::none(), f64::INFINITY, all.0, all.1).least >= d_s {
        return None;
    }
    let reach = v_max.max(hypot(v0[0], v0[1])) * ESCAPE_HORIZON + d_s;
    still_points(points, movers, still);
    let mut walls = Walls::new(circles, still, (d_s, reach));
    walls.braking = braking;
    walls.make(false);
    let held = held_for(&walls, f64::INFINITY, all.0, all.1).least;
    if held >= d_s {
        return None;
    }
    let limits = (a_max, v_max);
    if let Some(e) = current {
        if e.turn != 0.0 {
            walls.make(true);
        }
        if e.outlook(circles, &walls, movers, v0, limits, (d_s, all.1), turning)
            .least
            >= d_s
        {
            return Some(e);
        }
    }
    // the direction the window would step in towards `u` (the goal's way)
    let want = {
        let d = [u[0] - v0[0], u[1] - v0[1]];
        let n = hypot(d[0], d[1]);
        if n > 0.0 {
            [d[0] / n, d[1] / n]
        } else {
            [0.0, 0.0]
        }
    };
    let cap = 2.0 * d_s;
    let mut best: Option<(f64, f64, Escape)> = None; // (capped clearance, tie score, escape)
                                                     // `e` made the best when it beats it; whether it keeps the capped clearance
    let consider = |walls: &Walls, best: &mut Option<(f64, f64, Escape)>, e: Escape, tie: f64| {
        let floor = best.map_or(f64::NEG_INFINITY, |(c, _, _)| c.min(cap));
        let c = e
            .outlook(circles, walls, movers, v0, limits, (floor, all.1), turning)
            .least
            .min(cap);
        let better = match *best {
            None => true,
            Some((bc, bt, _)) => c > bc || (c == bc && tie > bt),
        };
        if better {
            *best = Some((c, tie, e));
        }
        c >= cap
    };
    // the directions nearest `want` first (in order of the tie score: the first to keep the
    // capped clearance wins, and the search ends there), with the heading held, then (when
    // the base may turn and each of those touches a mover) each turn, the smallest first,
    // ranked below them on ties; braking to rest last
    let n = ESCAPE_DIRECTIONS as i64;
    let spacing = std::f64::consts::TAU / ESCAPE_DIRECTIONS as f64;
    let a0 = want[1].atan2(want[0]);
    let i0 = (a0 / spacing).round() as i64;
    let f = a0 / spacing - i0 as f64;
    let turns = if turning.is_some() {
        &ESCAPE_TURNS[..]
    } else {
        &[]
    };
    let mut done = false;
    'search: for (r, &turn) in std::iter::once(&0.0).chain(turns).enumerate() {
        if r == 1 && best.is_some_and(|(c, _, _)| c >= 0.0) {
            break; // a manoeuvre with the heading held keeps off every mover: no turn
        }
        if r == 1 {
            walls.make(true);
        }
        // held: 0; turns: -3 rank - 1 (below braking's -2), rank 1 for the smallest turn
        let below = if r == 0 {
            0.0
        } else {
            -3.0 * r.div_ceil(2) as f64 - 1.0
        };
        let (stride, pushes) = if r == 0 {
            (1, &ESCAPE_PUSH[..])
        } else {
            (TURN_DIRECTION_STRIDE, &TURN_PUSH[..])
        };
        for k in (0..=n / 2).step_by(stride) {
            let pair = if f >= 0.0 {
                [i0 + k, i0 - k]
            } else {
                [i0 - k, i0 + k]
            };
            for (j, &i) in pair.iter().enumerate() {
                if (k == 0 || 2 * k == n) && j == 1 {
                    continue;
                }
                let th = i.rem_euclid(n) as f64 * spacing;
                let dir = [th.cos(), th.sin()];
                let tie = dir[0] * want[0] + dir[1] * want[1] + below;
                for &push in pushes {
                    if consider(&walls, &mut best, Escape { dir, push, turn }, tie) {
                        done = true;
                        break 'search;
                    }
                }
            }
        }
    }
    let rest = Escape {
        dir: want,
        push: 0.0,
        turn: 0.0,
    };
    if !done {
        consider(&walls, &mut best, rest, -2.0);
    }
    let choice = best.and_then(|(c, _, e)| (c > held).then_some(e));
    if choice == Some(rest) {
        return choice;
    }
    // passive safety: the choice stands while braking after one cycle more of it is still in
    // time (or it touches no mover while moving)
    let look = |e: Escape| e.outlook(circles, &walls, movers, v0, limits, (all.0, 0.0), turning);
    let in_time = match choice {
        Some(e) => {
            look(e).passive()
                || look(Escape {
                    push: e.push.min(ESCAPE_STEP),
                    ..e
                })
                .passive()
        }
        None => {
            held_for(&walls, f64::INFINITY, all.0, 0.0).passive()
                || held_for(&walls, ESCAPE_STEP, all.0, 0.0).passive()
        }
    };
    if !in_time && look(rest).passive() {
        Some(rest)
    } else {
        choice
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_1_SQRT_2;

    fn jackal() -> Vec<Circle> {
        vec![
            Circle::new([0.127, 0.0], 0.25).unwrap(),
            Circle::new([-0.127, 0.0], 0.25).unwrap(),
        ]
    }

    /// [`plan_escape`] with d_s 0.1 m, a_max 0.5 m/s^2, v_max 1 m/s, heading held.
    fn plan(
        circles: &[Circle],
        movers: &[Mover],
        v0: [f64; 2],
        u: [f64; 2],
        current: Option<Escape>,
    ) -> Option<Escape> {
        plan_escape(
            circles,
            movers,
            (&[], &mut Vec::new(), None),
            0.1,
            v0,
            u,
            0.5,
            1.0,
            None,
            current,
        )
    }

    fn person(center: [f64; 2], velocity: [f64; 2]) -> Mover {
        Mover {
            center,
            velocity,
            radius: 0.3,
        }
    }

    #[test]
    fn a_person_walking_at_the_robot_is_left_by_the_nearer_side() {
        // 0.1 m to the left of the robot's line, 1 m/s at it: out to the right, 0.1 m beyond
        // the lane's edge (0.25 + 0.3 + d_s = 0.65 m from the person's line)
        let t = evade_target(
            &jackal(),
            &[person([2.5, 0.1], [-1.0, 0.0])],
            0.1,
            [5.0, 0.0],
        )
        .expect("a target");
        assert!(t[0].abs() < 1e-12 && (t[1] + 0.65).abs() < 1e-12, "{t:?}");
        // mirrored: to the left
        let t = evade_target(
            &jackal(),
            &[person([2.5, -0.1], [-1.0, 0.0])],
            0.1,
            [5.0, 0.0],
        )
        .unwrap();
        assert!((t[1] - 0.65).abs() < 1e-12, "{t:?}");
        // already within d_s: the same way out
        let t = evade_target(
            &jackal(),
            &[person([0.9, 0.1], [-1.0, 0.0])],
            0.1,
            [5.0, 0.0],
        )
        .unwrap();
        assert!((t[1] + 0.65).abs() < 1e-12, "{t:?}");
    }

    #[test]
    fn no_step_for_a_person_passing_wide_slow_far_or_walking_away() {
        let none = |m: Mover| evade_target(&jackal(), &[m], 0.1, [5.0, 0.0]);
        // its lane clears the robot: 1.5 m to the side
        assert_eq!(none(person([2.5, 1.5], [-1.0, 0.0])), None);
        // slower than 0.1 m/s
        assert_eq!(none(person([1.2, 0.0], [-0.05, 0.0])), None);
        // contact after the 2 s horizon (5 m away at 1 m/s)
        assert_eq!(none(person([5.8, 0.0], [-1.0, 0.0])), None);
        // walking away
        assert_eq!(none(person([1.5, 0.0], [1.0, 0.0])), None);
    }

    #[test]
    fn the_first_contact_decides_and_a_tie_goes_to_the_goals_side() {
        // a person crossing from the right reaches the robot first; one far ahead later
        let first = person([0.0, -1.2], [0.0, 1.0]);
        let later = person([3.0, 0.0], [-1.0, 0.0]);
        let t = evade_target(&jackal(), &[later, first], 0.1, [5.0, 0.0]).unwrap();
        // across the crossing person's line (x = 0): both circles must clear it, the nearer
        // way is either (symmetric footprint), and the goal is ahead (+x)
        assert!(t[1].abs() < 1e-12 && (t[0] - (0.127 + 0.65 + EVADE_MARGIN)).abs() < 1e-12);
        let back = evade_target(&jackal(), &[first], 0.1, [-5.0, 0.0]).unwrap();
        assert!(back[0] < 0.0, "{back:?}");
    }

    #[test]
    fn no_escape_while_the_command_keeps_clear() {
        // a person walking away ahead, and one passing 3 m to the side: the command stands
        let movers = [
            person([2.0, 0.0], [1.0, 0.0]),
            person([1.0, 3.0], [1.0, 0.0]),
        ];
        let e = plan(&jackal(), &movers, [1.0, 0.0], [1.0, 0.0], None);
        assert_eq!(e, None);
    }

    #[test]
    fn a_person_crossing_fast_is_escaped_with_the_robots_momentum() {
        // the robot at 1 m/s, a person 1.1 m ahead and 2.5 m to the right crossing at
        // 1.5 m/s: braking at once (1 m) or holding the command meets the person; the escape
        // keeps clear of them, and more than either
        let circles = jackal();
        let m = [person([1.1, -2.5], [0.0, 1.5])];
        let (v0, u) = ([1.0, 0.0], [1.0, 0.0]);
        let limits = (0.5, 1.0);
        let e = plan(&circles, &m, v0, u, None).expect("an escape");
        let all = (f64::NEG_INFINITY, f64::NEG_INFINITY);
        let kept = e
            .outlook(&circles, &Walls::none(), &m, v0, limits, all, None)
            .least;
        let brake = Escape {
            dir: [1.0, 0.0],
            push: 0.0,
            turn: 0.0,
        }
        .outlook(&circles, &Walls::none(), &m, v0, limits, all, None)
        .least;
        let held = least_clearance(
            &circles,
            &Walls::none(),
            &m,
            v0,
            |_, s| step_towards(s.v, u, 0.5 * ESCAPE_STEP),
            all,
            None,
        )
        .least;
        assert!(brake < 0.0 && held < 0.0, "{brake} {held}");
        assert!(kept > 0.0 && kept > brake && kept > held, "{e:?}: {kept}");
        // the command: at v_max; the base already at v_max, the velocity turns one window
        // step (0.05 m/s) towards the escape's direction
        let w = e.command(v0, 1.0, 0.05);
        assert!((w[0].hypot(w[1]) - 1.0).abs() < 1e-12, "{w:?}");
        let step = [v0[0] + 0.05 * e.dir[0], v0[1] + 0.05 * e.dir[1]];
        let cross = w[0] * step[1] - w[1] * step[0];
        assert!(
            cross.abs() < 1e-12 && w[0] * step[0] + w[1] * step[1] > 0.0,
            "{w:?}"
        );
    }

    #[test]
    fn a_push_across_a_velocity_at_v_max_turns_it() {
        let side = Escape {
            dir: [0.0, 1.0],
            push: 1.0,
            turn: 0.0,
        };
        // at v_max, straight ahead: the step across, back to v_max (not the velocity held)
        let w = side.command([1.0, 0.0], 1.0, 0.05);
        let k = 1.0 / 1.0f64.hypot(0.05);
        assert!(
            (w[0] - k).abs() < 1e-12 && (w[1] - 0.05 * k).abs() < 1e-12,
            "{w:?}"
        );
        // below v_max: the step along the direction
        let w = side.command([0.5, 0.0], 1.0, 0.05);
        assert!(
            (w[0] - 0.5).abs() < 1e-12 && (w[1] - 0.05).abs() < 1e-12,
            "{w:?}"
        );
        // braking to rest
        let rest = Escape { push: 0.0, ..side };
        assert_eq!(rest.command([1.0, 0.0], 1.0, 0.05), [0.0, 0.0]);
    }

    #[test]
    fn the_escape_under_way_is_kept_while_it_keeps_clear_and_ends_at_rest() {
        let circles = jackal();
        let m = [person([1.1, -2.5], [0.0, 1.5])];
        let e = plan(&circles, &m, [1.0, 0.0], [1.0, 0.0], None).unwrap();
        // an escape under way that still keeps d_s is kept as it is
        let other = Escape {
            dir: [0.0, 1.0],
            push: 0.2,
            turn: 0.0,
        };
        let far = [person([1.1, -20.0], [0.0, 1.5])];
        assert_eq!(plan(&circles, &m, [1.0, 0.0], [1.0, 0.0], Some(e)), Some(e));
        // (with nothing near, no escape at all)
        assert_eq!(
            plan(&circles, &far, [1.0, 0.0], [1.0, 0.0], Some(other)),
            None
        );
        // a cycle on: the push shrinks, the direction turns with the base; at the end, rest
        let a = e.advanced(0.1, 0.0);
        assert!((a.push - (e.push - 0.1).max(0.0)).abs() < 1e-12 && a.dir == e.dir);
        let turned = other.advanced(0.1, std::f64::consts::FRAC_PI_2);
        assert!((turned.dir[0] - 1.0).abs() < 1e-12 && turned.dir[1].abs() < 1e-12);
        assert_eq!(turned.push, 0.1);
        let done = turned.advanced(0.3, 0.0);
        assert_eq!(done.push, 0.0);
        assert_eq!(done.command([0.4, 0.2], 1.0, 0.05), [0.0, 0.0]);
    }

    #[test]
    fn with_no_way_past_a_mover_the_robot_is_at_rest_when_it_arrives() {
        // a cart 1 m in radius, 2.5 m behind, pushed at 2 m/s along the robot's line, the
        // robot at 0.2 m/s heading for the goal ahead: no manoeuvre gets out of its way
        let circles = jackal();
        let (u, dv) = ([1.0, 0.0], 0.5 * ESCAPE_STEP);
        let (mut cart, mut v, mut current) = ([-2.5, 0.0], [0.2, 0.0], None);
        let mut fastest = 0.0f64;
        let touch = 'run: {
            for _ in 0..50 {
                let m = [Mover {
                    center: cart,
                    velocity: [2.0, 0.0],
                    radius: 1.0,
                }];
                current = plan(&circles, &m, v, u, current);
                let cmd = current.map_or(u, |e| e.command(v, 1.0, dv));
                let v1 = step_towards(v, cmd, dv);
                // the cart, in the frame of the robot moved on
                cart[0] += (2.0 - 0.5 * (v[0] + v1[0])) * ESCAPE_STEP;
                cart[1] -= 0.5 * (v[1] + v1[1]) * ESCAPE_STEP;
                v = v1;
                current = current.map(|e| e.advanced(ESCAPE_STEP, 0.0));
                fastest = fastest.max(v[0].hypot(v[1]));
                let gap = circles
                    .iter()
                    .map(|c| hypot(cart[0] - c.center[0], cart[1] - c.center[1]) - c.radius)
                    .fold(f64::INFINITY, f64::min)
                    - 1.0;
                if gap < 0.0 {
                    break 'run Some(v);
                }
            }
            None
        };
        let v = touch.expect("the cart arrives");
        // it kept going while braking could wait (faster than it started), and was at rest
        // when the cart arrived
        assert!(fastest > 0.2, "{fastest}");
        assert!(v[0].hypot(v[1]) <= REST_SPEED, "{v:?}");
    }

    #[test]
    fn a_mover_that_catches_the_robot_up_after_the_horizon_is_counted() {
        // the robot at v_max along +x, a person 3.5 m behind at 1.5 m/s the same way: clear
        // for the 3 s followed step by step (1.5 m gained), touching 2.65 s after them
        let circles = jackal();
        let run_on = Escape {
            dir: [1.0, 0.0],
            push: f64::INFINITY,
            turn: 0.0,
        };
        let look = |e: Escape, m: &[Mover]| {
            e.outlook(
                &circles,
                &Walls::none(),
                m,
                [1.0, 0.0],
                (0.5, 1.0),
                (f64::NEG_INFINITY, 0.0),
                None,
            )
        };
        let m = [person([-3.5, 0.0], [1.5, 0.0])];
        let o = look(run_on, &m);
        let (t, speed) = o.touch.expect("the person catches up");
        // the back circle 1.873 m from the person at 3 s, 0.55 m at the touch, 0.5 m/s closing
        assert!(
            (t - 5.646).abs() < 0.01 && (speed - 1.0).abs() < 1e-9,
            "{o:?}"
        );
        // braking to rest is no better: the person walks into the robot at rest, sooner
        let rest = look(
            Escape {
                push: 0.0,
                ..run_on
            },
            &m,
        );
        assert!(
            rest.touch.is_some_and(|(t_r, v)| t_r < t && v == 0.0),
            "{rest:?}"
        );
        // a person walking slower than the robot never does
        let o = look(run_on, &[person([-3.5, 0.0], [0.8, 0.0])]);
        assert_eq!(o.touch, None, "{o:?}");
    }

    #[test]
    fn a_robot_that_fits_beside_a_person_only_turned_turns() {
        // the arm robot (body 0.35 m, arms at 45 deg: 1.35 m wide, 0.78 m long) at 1 m/s,
        // a person 3 m ahead, 0.2 m to the left, walking at it at 1 m/s: heading held, no
        // manoeuvre keeps 2 d_s; turned, the arms come along the way and it keeps more
        let arm = |y: f64| Circle::new([0.25 * FRAC_1_SQRT_2, y], 0.25).unwrap();
        let circles = vec![
            Circle::new([0.0, 0.0], 0.35).unwrap(),
            arm(0.25 + 0.25 * FRAC_1_SQRT_2),
            arm(-0.25 - 0.25 * FRAC_1_SQRT_2),
        ];
        let m = [person([3.0, 0.2], [-1.0, 0.0])];
        let (v0, u) = ([1.0, 0.0], [1.0, 0.0]);
        let turning = Turning {
            omega0: 0.0,
            alpha_max: 60f64.to_radians(),
            omega_max: 60f64.to_radians(),
        };
        let all = (f64::NEG_INFINITY, f64::NEG_INFINITY);
        let held = plan(&circles, &m, v0, u, None).unwrap();
        let turned = plan_escape(
            &circles,
            &m,
            (&[], &mut Vec::new(), None),
            0.1,
            v0,
            u,
            0.5,
            1.0,
            Some(turning),
            None,
        )
        .unwrap();
        let least = |e: Escape| {
            e.outlook(
                &circles,
                &Walls::none(),
                &m,
                v0,
                (0.5, 1.0),
                all,
                Some(turning),
            )
            .least
        };
        assert_eq!(held.turn, 0.0);
        assert!(least(held) < 0.2, "{held:?}: {}", least(held));
        assert!(turned.turn != 0.0, "{turned:?}");
        assert!(
            least(turned) > least(held) + 0.05,
            "{} {}",
            least(turned),
            least(held)
        );
        // its first command turns towards it, as fast as the base may start
        let w = turned.turn_rate(&turning);
        assert!(w * turned.turn > 0.0 && w.abs() <= turning.omega_max, "{w}");
        // a cycle on, the turn made is that much less still to make; past it, done
        let a = turned.advanced(0.1, 0.1 * turned.turn.signum());
        assert!((a.turn - (turned.turn - 0.1 * turned.turn.signum())).abs() < 1e-12);
        assert_eq!(turned.advanced(0.1, 2.0 * turned.turn).turn, 0.0);
    }

    #[test]
    fn a_wall_stops_a_swerve_so_the_escape_takes_the_open_side() {
        // a Jackal-like robot at 1 m/s, a wall 0.7 m to its right, a person 4 m ahead and
        // 0.1 m to the left walking at it: the nearer way out of the person's lane is to the
        // right, where the wall stops the robot still in the lane; followed against the wall,
        // the escape goes left
        let circles = jackal();
        let wall: Vec<[f64; 2]> = (0..=90).map(|i| [-3.0 + 0.1 * i as f64, -0.7]).collect();
        let m = [person([4.0, 0.1], [-1.0, 0.0])];
        let (v0, u) = ([1.0, 0.0], [1.0, 0.0]);
        let blind = plan(&circles, &m, v0, u, None).expect("an escape");
        let lim = MotionLimits {
            a_max: 0.5,
            ..MotionLimits::default()
        };
        let braking = Some((lim, 0.2));
        let seen = plan_escape(
            &circles,
            &m,
            (&wall, &mut Vec::new(), braking),
            0.1,
            v0,
            u,
            0.5,
            1.0,
            None,
            None,
        )
        .expect("an escape");
        assert!(blind.dir[1] < 0.0, "{blind:?}");
        assert!(seen.dir[1] > 0.0, "{seen:?}");
        // followed against the wall, the blind one comes nearer the person
        let mut walls = Walls::new(&circles, &wall, (0.1, 3.1));
        walls.braking = braking;
        walls.make(false);
        let all = (f64::NEG_INFINITY, f64::NEG_INFINITY);
        let least = |e: Escape| {
            e.outlook(&circles, &walls, &m, v0, (0.5, 1.0), all, None)
                .least
        };
        assert!(
            least(seen) > least(blind),
            "{} {}",
            least(seen),
            least(blind)
        );
        assert!(least(seen) >= 0.0, "{}", least(seen));
    }

    #[test]
    fn the_walls_stop_a_translation_and_bound_its_speed() {
        // one circle r 0.25, a wall 1 m to its right: free 0.75 m, less d_s 0.65 m
        let c = [Circle::new([0.0, 0.0], 0.25).unwrap()];
        let wall: Vec<[f64; 2]> = (0..=40).map(|i| [-2.0 + 0.1 * i as f64, -1.0]).collect();
        let mut walls = Walls::new(&c, &wall, (0.1, 3.0));
        walls.make(false);
        let (mut p, mut v) = ([0.0, -0.9], [0.3, -0.5]);
        walls.stop(0.0, &mut p, &mut v);
        assert!((p[1] + 0.65).abs() < 0.01 && p[0] == 0.0, "{p:?}");
        // the part of the velocity into the wall is gone: it slides along
        assert!((v[0] - 0.3).abs() < 1e-12 && v[1].abs() < 1e-12, "{v:?}");
        // along the wall nothing stops it
        let (mut p, mut v) = ([1.5, 0.0], [1.0, 0.0]);
        walls.stop(0.0, &mut p, &mut v);
        assert_eq!((p, v), ([1.5, 0.0], [1.0, 0.0]));
        // the braking bound: off, the speed stands; on, 0.65 m at 0.5 m/s^2 and no latency
        // stop from sqrt(2 * 0.5 * 0.65) m/s, less 0.25 m gone that way
        assert_eq!(walls.bounded(0.0, [0.0; 2], [0.0, -1.0]), [0.0, -1.0]);
        walls.braking = Some((
            MotionLimits {
                a_max: 0.5,
                ..MotionLimits::default()
            },
            0.0,
        ));
        let b = walls.bounded(0.0, [0.0, -0.25], [0.0, -1.0]);
        assert!((b[1] + (2.0f64 * 0.5 * 0.4).sqrt()).abs() < 0.02, "{b:?}");
        assert_eq!(walls.bounded(0.0, [0.0; 2], [1.0, 0.0]), [1.0, 0.0]);
    }
}
