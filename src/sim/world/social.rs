//! Social walkers (`[[obstacles]] behavior = "social"`): circles moved by the social force
//! model of Helbing & Molnár (1995, "Social force model for pedestrian dynamics", Phys. Rev. E
//! 51, 4282) in the circular form of Helbing, Farkas & Vicsek (2000, "Simulating dynamical
//! features of escape panic", Nature 407, 487), as pedestrian simulators for robot navigation
//! use it. A social walker's place is state of the [`World`], advanced by
//! [`World::step_walkers`] once a cycle; between two steps the queries of the world (the
//! lidar, the collision check, the clearances) see it move on the straight line from the one
//! place to the next.

use super::*;

/// How a walking circle follows its waypoints (`[[obstacles]] behavior`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Behavior {
    /// Along its [`Route`] at its speed, blind to everything: its place is a function of time
    /// ([`Route::position`]).
    #[default]
    Route,
    /// Toward each waypoint in turn at the route's speed as its preferred speed, moved by the
    /// social force model: it keeps clear of the other walkers, the robot and the static
    /// obstacles, and goes round what stands in its way.
    Social,
}

impl Behavior {
    /// The names of the behaviours, as a scenario file writes them.
    pub const NAMES: [&'static str; 2] = ["route", "social"];

    /// `"route"` or `"social"`.
    pub fn as_str(&self) -> &'static str {
        match self {
            Behavior::Route => "route",
            Behavior::Social => "social",
        }
    }

    /// The behaviour of a name of [`Behavior::NAMES`].
    pub fn from_name(name: &str) -> Option<Behavior> {
        match name {
            "route" => Some(Behavior::Route),
            "social" => Some(Behavior::Social),
            _ => None,
        }
    }
}

/// Relaxation time `tau` of the driving force \[s\]: the walker's velocity relaxes to its
/// preferred velocity with this time constant (Helbing & Molnár 1995: 0.5 s).
pub const RELAXATION: f64 = 0.5;
/// Strength `A` \[m/s^2\] of the repulsion `A exp((r_ij - d_ij) / B)` between a walker and
/// another walker or a circle of the robot's footprint (`r_ij` the sum of the radii, `d_ij`
/// the distance of the centres): 2 m/s^2, the strength per unit mass of pedestrian simulators
/// in the form of Helbing, Farkas & Vicsek (2000).
pub const PEOPLE_STRENGTH: f64 = 2.0;
/// Range `B` of that repulsion \[m\]: Helbing & Molnár's (1995) `sigma` = 0.3 m.
pub const PEOPLE_RANGE: f64 = 0.3;
/// Potential `U0` \[m^2/s^2\] of a static obstacle, whose repulsion is
/// `(U0 / R) exp(-d / R)` at a distance `d` from the walker's centre to the obstacle's nearest
/// point: Helbing & Molnár's (1995) 10 m^2/s^2 (14 m/s^2 on a person of radius 0.25 m that
/// touches the wall: stronger and shorter than the repulsion between people).
pub const WALL_POTENTIAL: f64 = 10.0;
/// Range `R` of the repulsion of a static obstacle \[m\] (Helbing & Molnár 1995: 0.2 m).
pub const WALL_RANGE: f64 = 0.2;
/// The top speed of a walker, as a multiple of its preferred speed (Helbing & Molnár 1995).
pub const MAX_SPEED_FACTOR: f64 = 1.3;
/// A walker whose centre comes this near its waypoint \[m\] heads for the next one.
pub const REACHED: f64 = 0.3;
/// Weight of the repulsion of what is behind a walker, outside its field of view of
/// +-100 deg (Helbing & Molnár 1995: `c` = 0.5, `2 phi` = 200 deg).
pub const BEHIND_WEIGHT: f64 = 0.5;
/// Strength \[m/s^2\] of the evasion: the project's, not Helbing & Molnár's. Their repulsion
/// points along the line between two centres, so a walker heading straight at a body that
/// stands stops in front of it for good, and two walkers meeting head on at walking speed
/// come within reach of each other's repulsion too late to step aside. The evasion looks
/// ahead: when a walker at its preferred velocity and another body holding its velocity
/// would come within [`EVASION_MARGIN`] of touching in the next [`HORIZON`] (and before the
/// walker reaches its waypoint), the walker steps aside, away from where the other would be at the closest
/// approach (to its right when that is dead ahead), the more the sooner; in the spirit of
/// the collision prediction of Zanlungo, Ikeda & Kanda (2011, "Social force model with
/// explicit collision prediction", EPL 93, 68005).
pub const EVASION: f64 = 1.0;
/// How far ahead the evasion looks \[s\] (Helbing & Molnár's 1995 `Delta t` of 2 s).
pub const HORIZON: f64 = 2.0;
/// A predicted gap below this \[m\] calls for the evasion.
pub const EVASION_MARGIN: f64 = 0.2;

/// The gap \[m\] a walker's own step keeps from the robot's footprint (now and at the end of
/// the step): people do not brush against a robot, and the collision check between two cycles
/// (where the walker and the robot each move in a straight line) never finds one that only
/// touched it.
pub const ROBOT_GAP: f64 = 0.05;

/// cos(100 deg): the edge of the field of view.
const VIEW_EDGE_COS: f64 = -0.173_648_177_666_930_3;
/// Repulsion of people beyond this gap \[m\] is left out (below 1e-4 m/s^2).
const PEOPLE_CUTOFF: f64 = 3.0;
/// Repulsion of static obstacles farther than this from the centre \[m\] is left out (below
/// 3e-3 m/s^2).
const WALL_CUTOFF: f64 = 2.0;
/// Passes of the push out of overlaps after each part of a step.
const PUSH_PASSES: usize = 4;

/// Where a social walker moves within one step: from `from` at `t0` to `to` at `t1` in a
/// straight line (offsets from its place at time 0), staying at `to` after.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Track {
    t0: f64,
    t1: f64,
    from: [f64; 2],
    to: [f64; 2],
}

impl Track {
    /// At its place of time 0, not moving.
    pub(super) const STILL: Track = Track {
        t0: 0.0,
        t1: 0.0,
        from: [0.0, 0.0],
        to: [0.0, 0.0],
    };

    /// The offset at time `t`.
    pub(super) fn at(&self, t: f64) -> [f64; 2] {
        if t >= self.t1 || self.t1 <= self.t0 {
            return self.to;
        }
        if t <= self.t0 {
            return self.from;
        }
        let f = (t - self.t0) / (self.t1 - self.t0);
        [
            self.from[0] + f * (self.to[0] - self.from[0]),
            self.from[1] + f * (self.to[1] - self.from[1]),
        ]
    }

    /// The speed of the step \[m/s\] (0 when not moving).
    pub(super) fn speed(&self) -> f64 {
        if self.t1 > self.t0 {
            hypot(self.to[0] - self.from[0], self.to[1] - self.from[1]) / (self.t1 - self.t0)
        } else {
            0.0
        }
    }
}

/// One social walker's state.
#[derive(Debug, Clone)]
pub(super) struct Walker {
    /// Its body in [`World::bodies`] (and its obstacle).
    body: usize,
    radius: f64,
    /// Preferred speed \[m/s\].
    speed: f64,
    waypoints: Vec<[f64; 2]>,
    looped: bool,
    /// The waypoint it heads for.
    next: usize,
    /// At the end of a route without loop: it stays at the last waypoint.
    done: bool,
    /// Centre and velocity, world frame.
    pos: [f64; 2],
    vel: [f64; 2],
}

impl Walker {
    /// The waypoint to head for from where it is, passing those within [`REACHED`]; and
    /// whether it is the last one of a route without loop (where the walker comes to rest).
    fn target(&mut self) -> ([f64; 2], bool) {
        let n = self.waypoints.len();
        for _ in 0..n {
            let w = self.waypoints[self.next];
            if self.done || hypot(w[0] - self.pos[0], w[1] - self.pos[1]) > REACHED {
                break;
            }
            if self.next + 1 < n {
                self.next += 1;
            } else if self.looped {
                self.next = 0;
            } else {
                self.done = true;
            }
        }
        let last = !self.looped && self.next + 1 == n;
        (self.waypoints[self.next], last)
    }
}

/// Buffers of [`World::step_walkers`], reused from step to step.
#[derive(Debug, Clone, Default)]
pub(super) struct Scratch {
    /// Each walker's target and whether it is the last of its route.
    targets: Vec<([f64; 2], bool)>,
    /// The robot's footprint circles, world frame: (centre, radius).
    robot: Vec<([f64; 2], f64)>,
    /// The robot's footprint circles now and where its velocity takes them by the end of the
    /// step: what a walker keeps out of.
    keep_out: Vec<([f64; 2], f64)>,
}

#[inline]
fn sub(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

impl Body {
    /// The point of this (static) body nearest to `p`; `None` when `p` lies inside or on it.
    fn nearest(&self, p: [f64; 2]) -> Option<[f64; 2]> {
        let q = match &self.kind {
            Kind::Circle { center, radius } => {
                let w = sub(p, *center);
                let d = hypot(w[0], w[1]);
                if d <= *radius {
                    return None;
                }
                [center[0] + w[0] * radius / d, center[1] + w[1] * radius / d]
            }
            Kind::Concave { outline } if geometry::point_in_polygon(p, outline) => return None,
            _ => {
                let (q, inside) = geometry::project_point(&self.shape, &self.iso, p);
                if inside {
                    return None;
                }
                q
            }
        };
        (q != p).then_some(q)
    }
}

impl World {
    /// The walkers of the obstacles whose behaviour is [`Behavior::Social`]; each must start
    /// clear of the static obstacles. Errors name `obstacles[i].waypoints`.
    pub(super) fn add_walkers(&mut self, obstacles: &[Obstacle]) -> Result<()> {
        for (i, o) in obstacles.iter().enumerate() {
            let (Some(route), ObstacleShape::Circle { center, radius }) = (&o.route, &o.shape)
            else {
                continue;
            };
            if o.behavior != Behavior::Social {
                continue;
            }
            let mut still = self.bodies.iter().enumerate().filter(|(_, b)| b.still());
            if let Some((k, _)) = still.find(|(_, b)| b.distance(*center, 0.0) < *radius) {
                return Err(Error::invalid(
                    format!("obstacles[{i}].waypoints"),
                    format!(
                        "a social walker must start clear of the static obstacles: its first \
                         waypoint is within its radius of obstacle {k} ({:?})",
                        obstacles[k].name
                    ),
                ));
            }
            self.walkers.push(Walker {
                body: i,
                radius: *radius,
                speed: route.speed(),
                waypoints: route.waypoints().to_vec(),
                looped: route.looped(),
                next: 1,
                done: false,
                pos: *center,
                vel: [0.0, 0.0],
            });
        }
        Ok(())
    }

    /// The social walkers where they are now: (obstacle index, centre), in obstacle order.
    pub fn walkers(&self) -> impl Iterator<Item = (usize, [f64; 2])> + '_ {
        self.walkers.iter().map(|w| (w.body, w.pos))
    }

    /// The social walkers at time `t`: (obstacle index, centre); on the straight line of the
    /// last step for a `t` within it, else where the step began or ended.
    pub fn walkers_at(&self, t: f64) -> impl Iterator<Item = (usize, [f64; 2])> + '_ {
        self.walkers.iter().map(move |w| {
            let d = self.bodies[w.body].offset(t);
            let s = w.waypoints[0];
            (w.body, [s[0] + d[0], s[1] + d[1]])
        })
    }

    /// Whether the world has a social walker.
    pub fn has_walkers(&self) -> bool {
        !self.walkers.is_empty()
    }

    /// Advance every social walker from time `t` over `dt` \[s\], seeing the others, the other
    /// moving circles and the robot (the circles of `footprint` at `pose`, moving at
    /// `velocity` = (vx, vy, omega), world frame \[m/s, rad/s\]) where they are at `t`. The social force model
    /// (Helbing & Molnár 1995): a driving term toward the waypoint at the preferred speed with
    /// the relaxation time [`RELAXATION`], the repulsion of the other moving circles and of the
    /// robot's circles ([`PEOPLE_STRENGTH`], [`PEOPLE_RANGE`]), of the nearest point of each
    /// static obstacle ([`WALL_POTENTIAL`], [`WALL_RANGE`]), and the [`EVASION`]; integrated by
    /// semi-implicit Euler (the velocity first, capped at [`MAX_SPEED_FACTOR`] times the
    /// preferred speed, then the place with the new velocity). A walker is never moved into a
    /// static obstacle, nor within [`ROBOT_GAP`] of a footprint circle, now or where the
    /// robot's velocity takes it by `t + dt` (a person gets out of the way of a robot coming
    /// at it, as far as it can): its
    /// step is cut into parts of at most half its radius, each pushed out of what it overlaps
    /// along the normal of the nearest point; a
    /// part that cannot be cleared so ends the step at the last clear place (its velocity is
    /// then what it did move). Deterministic; no allocation once warm. Between `t` and
    /// `t + dt` the world's queries see each walker on the straight line of its step.
    pub fn step_walkers(
        &mut self,
        t: f64,
        dt: f64,
        footprint: &Footprint,
        pose: [f64; 3],
        velocity: [f64; 3],
    ) {
        if self.walkers.is_empty() || dt.is_nan() || dt <= 0.0 {
            return;
        }
        let mut sc = std::mem::take(&mut self.social);
        let (s, c) = pose[2].sin_cos();
        sc.robot.clear();
        sc.robot.extend(
            footprint
                .circles()
                .iter()
                .map(|ci| (to_world(pose, s, c, ci.center), ci.radius)),
        );
        let next = [
            pose[0] + velocity[0] * dt,
            pose[1] + velocity[1] * dt,
            pose[2] + velocity[2] * dt,
        ];
        let (sn, cn) = next[2].sin_cos();
        sc.keep_out.clear();
        sc.keep_out.extend_from_slice(&sc.robot);
        sc.keep_out.extend(
            footprint
                .circles()
                .iter()
                .map(|ci| (to_world(next, sn, cn, ci.center), ci.radius)),
        );
        sc.targets.clear();
        sc.targets
            .extend(self.walkers.iter_mut().map(Walker::target));
        let reach = footprint
            .circles()
            .iter()
            .map(|ci| hypot(ci.center[0], ci.center[1]) + ci.radius)
            .fold(0.0, f64::max);
        let robot = ([pose[0], pose[1]], reach, [velocity[0], velocity[1]]);
        // the velocities, all from the places at t
        for k in 0..self.walkers.len() {
            let a = self.walker_acceleration(k, sc.targets[k], t, &sc.robot, robot);
            let w = &mut self.walkers[k];
            let mut v = [w.vel[0] + a[0] * dt, w.vel[1] + a[1] * dt];
            let top = MAX_SPEED_FACTOR * w.speed;
            let norm = hypot(v[0], v[1]);
            if norm > top {
                v = [v[0] * top / norm, v[1] * top / norm];
            }
            w.vel = v;
        }
        // the places, each cleared of the static obstacles and the robot
        for k in 0..self.walkers.len() {
            let (from, v, r) = {
                let w = &self.walkers[k];
                (w.pos, w.vel, w.radius)
            };
            let to = self.settle(from, [v[0] * dt, v[1] * dt], r, &sc.keep_out);
            let w = &mut self.walkers[k];
            let moved = [(to[0] - from[0]) / dt, (to[1] - from[1]) / dt];
            let top = MAX_SPEED_FACTOR * w.speed;
            let norm = hypot(moved[0], moved[1]);
            w.vel = if norm > top {
                [moved[0] * top / norm, moved[1] * top / norm]
            } else {
                moved
            };
            w.pos = to;
            let start = w.waypoints[0];
            let body = &mut self.bodies[w.body];
            body.track = Some(Track {
                t0: t,
                t1: t + dt,
                from: sub(from, start),
                to: sub(to, start),
            });
        }
        self.social = sc;
    }

    /// The acceleration of walker `k` at time `t` \[m/s^2\] by the social force model
    /// (Helbing & Molnár 1995, eq. 1-6; the circular repulsion of Helbing, Farkas & Vicsek
    /// 2000): the driving term `(v0 e - v) / tau` toward `target` at the preferred speed `v0`
    /// (on the `last` leg of a route without loop at most `d / tau`, so that the walker comes
    /// to rest on its last waypoint); the repulsion `A exp((r_ij - d_ij) / B) n_ij` of each
    /// other moving circle and of each footprint circle of the robot (weighted by
    /// [`BEHIND_WEIGHT`] outside the field of view); `(U0 / R) exp(-d / R) n` from the nearest
    /// point of each static obstacle; and the [`EVASION`] of each of them (the robot as the
    /// disc round its footprint, `robot.1` its reach, `robot.2` its velocity).
    fn walker_acceleration(
        &self,
        k: usize,
        target: ([f64; 2], bool),
        t: f64,
        circles: &[([f64; 2], f64)],
        robot: ([f64; 2], f64, [f64; 2]),
    ) -> [f64; 2] {
        let w = &self.walkers[k];
        let (x, v) = (w.pos, w.vel);
        let to = sub(target.0, x);
        let dist = hypot(to[0], to[1]);
        let e = if dist > 0.0 {
            [to[0] / dist, to[1] / dist]
        } else {
            [0.0, 0.0]
        };
        let want = if target.1 {
            w.speed.min(dist / RELAXATION)
        } else {
            w.speed
        };
        let mut a = [
            (want * e[0] - v[0]) / RELAXATION,
            (want * e[1] - v[1]) / RELAXATION,
        ];
        // the field of view's weight of what lies along `d` (from it to the walker)
        let seen = |d: [f64; 2]| {
            let len = hypot(d[0], d[1]);
            if len > 0.0 && -(e[0] * d[0] + e[1] * d[1]) / len < VIEW_EDGE_COS {
                BEHIND_WEIGHT
            } else {
                1.0
            }
        };
        // the evasion follows the walker's intent, its preferred velocity, no farther than
        // its waypoint
        let vd = [want * e[0], want * e[1]];
        let ahead = if want > 0.0 {
            HORIZON.min(dist / want)
        } else {
            0.0
        };
        let mut add = |f: [f64; 2], weight: f64| {
            a[0] += weight * f[0];
            a[1] += weight * f[1];
        };
        for (i, b) in self.bodies.iter().enumerate() {
            if i == w.body {
                continue;
            }
            match b.kind {
                Kind::Circle { center, radius } if !b.still() => {
                    let c = b.moved(center, t);
                    let d = sub(x, c);
                    let rij = w.radius + radius;
                    let vj = match self.walkers.iter().find(|o| o.body == i) {
                        Some(o) => o.vel,
                        None => {
                            let q = b.moved(center, t + 0.1);
                            [(q[0] - c[0]) / 0.1, (q[1] - c[1]) / 0.1]
                        }
                    };
                    add(repulsion(d, rij), seen(d));
                    add(evasion(e, d, sub(vd, vj), rij, ahead), seen(d));
                }
                _ if b.still() => {
                    let bc = b.bound_center;
                    if hypot(x[0] - bc[0], x[1] - bc[1]) > b.bound_radius + WALL_CUTOFF {
                        continue;
                    }
                    let Some(q) = b.nearest(x) else { continue };
                    let d = sub(x, q);
                    let len = hypot(d[0], d[1]);
                    if len <= WALL_CUTOFF {
                        let f = WALL_POTENTIAL / WALL_RANGE * (-len / WALL_RANGE).exp();
                        add([f * d[0] / len, f * d[1] / len], 1.0);
                        add(evasion(e, d, vd, w.radius, ahead), 1.0);
                    }
                }
                _ => {}
            }
        }
        for &(c, rc) in circles {
            let d = sub(x, c);
            add(repulsion(d, w.radius + rc), seen(d));
        }
        if !circles.is_empty() {
            let d = sub(x, robot.0);
            add(
                evasion(e, d, sub(vd, robot.2), w.radius + robot.1, ahead),
                seen(d),
            );
        }
        a
    }

    /// Where a walker of radius `r` at `from` ends taking `step`: in parts of at most `r / 2`,
    /// each pushed out of the static obstacles and the robot's circles ([`World::push_out`]);
    /// it stops at the last clear place when a part cannot be cleared (pressed between the
    /// robot and a wall, it stays where it was, and the robot runs into it).
    fn settle(
        &self,
        from: [f64; 2],
        step: [f64; 2],
        r: f64,
        robot: &[([f64; 2], f64)],
    ) -> [f64; 2] {
        let parts = (hypot(step[0], step[1]) / (0.5 * r))
            .ceil()
            .clamp(1.0, 1000.0) as usize;
        let mut at = from;
        for _ in 0..parts {
            let next = [
                at[0] + step[0] / parts as f64,
                at[1] + step[1] / parts as f64,
            ];
            match self.push_out(at, next, r, robot) {
                Some(p) => at = p,
                None => break,
            }
        }
        at
    }

    /// `p` pushed along the normal of the nearest point out of every static obstacle and
    /// robot circle (grown by [`ROBOT_GAP`]) a disc of radius `r` there overlaps; `None` when `p` lies inside or on one,
    /// when overlaps remain after a few passes, or when the place found lies `r` or more from
    /// `from` (the clear place before): a clear place nearer than `r` to a clear place is
    /// reached without crossing an obstacle (a wall between would lie within `r` of both).
    fn push_out(
        &self,
        from: [f64; 2],
        mut p: [f64; 2],
        r: f64,
        robot: &[([f64; 2], f64)],
    ) -> Option<[f64; 2]> {
        let grow = 1.0 + 1e-9;
        for _ in 0..PUSH_PASSES {
            let mut moved = false;
            for b in self.bodies.iter().filter(|b| b.still()) {
                let bc = b.bound_center;
                if hypot(p[0] - bc[0], p[1] - bc[1]) >= b.bound_radius + r {
                    continue;
                }
                let q = b.nearest(p)?;
                let d = sub(p, q);
                let len = hypot(d[0], d[1]);
                if len < r {
                    p = [q[0] + d[0] * r * grow / len, q[1] + d[1] * r * grow / len];
                    moved = true;
                }
            }
            for &(c, rc) in robot {
                let d = sub(p, c);
                let len = hypot(d[0], d[1]);
                let rij = r + rc + ROBOT_GAP;
                if len < rij {
                    if len == 0.0 {
                        return None;
                    }
                    p = [
                        c[0] + d[0] * rij * grow / len,
                        c[1] + d[1] * rij * grow / len,
                    ];
                    moved = true;
                }
            }
            if !moved {
                return (hypot(p[0] - from[0], p[1] - from[1]) < r).then_some(p);
            }
        }
        None
    }
}

/// The repulsion `A exp((r_ij - d_ij) / B) n_ij` of a circle whose centre lies `-d` from the
/// walker's, `rij` the sum of the radii (Helbing, Farkas & Vicsek 2000, with
/// [`PEOPLE_STRENGTH`] and [`PEOPLE_RANGE`]); nothing beyond a gap of 3 m.
fn repulsion(d: [f64; 2], rij: f64) -> [f64; 2] {
    let len = hypot(d[0], d[1]);
    if len == 0.0 || len - rij > PEOPLE_CUTOFF {
        return [0.0, 0.0];
    }
    let f = PEOPLE_STRENGTH * ((rij - len) / PEOPLE_RANGE).exp();
    [f * d[0] / len, f * d[1] / len]
}

/// The [`EVASION`] of a walker heading `e` from a body `-d` away (centre to centre), the two
/// closing at the relative velocity `w` (the walker's preferred one minus the body's), `reach` the sum of
/// their radii: their closest approach within `ahead` seconds, holding the velocities; when its
/// gap is below [`EVASION_MARGIN`], `EVASION (1 - t_c / HORIZON)` sideways (perpendicular to
/// `e`) toward the side of the body where the walker would pass it (its right when dead on).
fn evasion(e: [f64; 2], d: [f64; 2], w: [f64; 2], reach: f64, ahead: f64) -> [f64; 2] {
    let w2 = w[0] * w[0] + w[1] * w[1];
    let tc = if w2 > 0.0 {
        (-(d[0] * w[0] + d[1] * w[1]) / w2).clamp(0.0, ahead)
    } else {
        0.0
    };
    let m = [d[0] + w[0] * tc, d[1] + w[1] * tc];
    if hypot(m[0], m[1]) - reach >= EVASION_MARGIN {
        return [0.0, 0.0];
    }
    // the walker's left; it passes on the side where it would be at the closest approach
    let left = [-e[1], e[0]];
    let across = cross(e, m);
    let side = if across > 1e-9 * (1.0 + hypot(m[0], m[1])) {
        1.0
    } else {
        -1.0
    };
    let f = EVASION * (1.0 - tc / HORIZON) * side;
    [f * left[0], f * left[1]]
}
