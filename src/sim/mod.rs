//! A 2D kinematic simulator for tests, demos and benchmarks (`docs/ALGORITHM.md`, "Simulator").
//!
//! A [`Simulation`] runs one episode: each control cycle scans the [`World`] with a simulated
//! [`Lidar`] from the robot origin, gives the scan and the goal (robot frame) to the
//! [`Controller`], lets the omnidirectional robot's velocity follow the command under
//! acceleration limits, integrates the pose over `dt`, and checks collision, clearance and the
//! endings of the episode (goal reached, collision, stuck, time limit).
//!
//! ```
//! use fuzzyavoid::sim::{EpisodeConfig, LidarConfig, MotionConfig, Obstacle, ObstacleShape,
//!                       Outcome, Simulation, World};
//! use fuzzyavoid::{Circle, Controller, Footprint, Params};
//! let fp = Footprint::from_circles(vec![Circle::new([0.0, 0.0], 0.3)?])?;
//! let ctrl = Controller::new(fp.clone(), Params::default())?;
//! let post = Obstacle::new("post", ObstacleShape::Circle { center: [1.5, 0.6], radius: 0.2 })?;
//! let world = World::new(vec![post])?;
//! let mut sim = Simulation::new(fp, ctrl, world, [0.0, 0.0, 0.0], LidarConfig::default(),
//!                               MotionConfig::default(), EpisodeConfig::new([3.0, 0.0]))?;
//! let result = sim.run();
//! assert_eq!(result.outcome, Outcome::Reached);
//! assert!(result.min_clearance > 0.0);
//! # Ok::<(), fuzzyavoid::Error>(())
//! ```

mod builder;
mod crowd;
mod episode;
mod lidar;
mod world;

pub use builder::SimulationBuilder;
pub use crowd::{Crowd, KEEP_CLEAR, MAX_FILL, MAX_WALKERS, PLACEMENT_TRIES};
pub use episode::{EpisodeConfig, EpisodeResult, Outcome, Sample, STUCK_EXCURSION};
pub use lidar::{Gaussian, Lidar, LidarConfig, SplitMix64, MAX_BEAMS};
pub use world::social;
pub use world::{Behavior, Obstacle, ObstacleShape, Route, World};

use crate::angle::wrap;
use crate::controller::{Command, Controller};
use crate::distance::hypot;
use crate::error::{finite, Error, Result};
use crate::footprint::Footprint;
use crate::nav::{Guidance, NavConfig, NavState, Navigator};
use crate::safety::{MotionLimits, Mover};
use crate::scan::LaserScan;
use crate::track::{Tracker, TrackerConfig};

/// Largest number of control cycles an episode may have (`max_time / dt`).
pub const MAX_CYCLES: usize = 10_000_000;

/// Collision checks between two cycle poses are spaced at most this far apart \[m\] ...
const SUBSTEP_DISTANCE: f64 = 0.02;
/// ... and at most this much rotation apart \[rad\] (3 degrees).
const SUBSTEP_ANGLE: f64 = 3.0 * std::f64::consts::PI / 180.0;

/// Motion limits of the omnidirectional base (the safety layer's [`MotionLimits`]; the
/// controller of a simulation gets the same). Defaults: the paper's (0.5 m/s^2, 60 deg/s^2,
/// 0.1 s).
pub type MotionConfig = MotionLimits;

/// One episode of the robot in a world. `Send`: it can run on another thread.
#[derive(Debug, Clone)]
pub struct Simulation {
    footprint: Footprint,
    controller: Controller,
    world: World,
    lidar: Lidar,
    motion: MotionConfig,
    episode: EpisodeConfig,
    /// Largest distance of a footprint circle centre from the robot origin.
    center_reach: f64,
    pose: [f64; 3],
    /// Velocity in the world frame.
    velocity: [f64; 2],
    omega: f64,
    time: f64,
    cycles: usize,
    outcome: Outcome,
    last_command: Command,
    min_speed_limit: f64,
    trajectory: Vec<Sample>,
    /// The centres of the social walkers at each sample of the trajectory, walker by walker.
    walker_track: Vec<[f64; 2]>,
    path_length: f64,
    rotation: f64,
    max_abs_yaw: f64,
    min_clearance: f64,
    /// Signed clearance to each obstacle at the current pose.
    current: Vec<f64>,
    /// Smallest clearance to each obstacle so far.
    clearance_min: Vec<f64>,
    /// The navigation layer, when on: the map, the plan and the carrot the controller steers
    /// to.
    navigator: Option<Navigator>,
    /// Points to pass, in order, before the goal (world frame).
    waypoints: Vec<[f64; 2]>,
    /// Index of the next waypoint to pass (`waypoints.len()`: all passed, the goal is next).
    next_waypoint: usize,
    /// The target of each cycle, when the navigation layer is on.
    carrots: Vec<[f64; 2]>,
    /// The tracker whose moving tracks the governor keeps clear of, when on.
    prediction: Option<Prediction>,
}

/// A tracker on the simulated scans and odometry, and its moving tracks as the governor's
/// (and the navigation map's) movers.
#[derive(Debug, Clone)]
struct Prediction {
    tracker: Tracker,
    movers: Vec<Mover>,
}

impl Simulation {
    /// An episode of the robot with `footprint` (the body that collides), driven by
    /// `controller`, in `world`, from `start` (x, y, yaw in radians).
    ///
    /// Errors name the offending field (`start`, `beams`, `fov`, `range_max`, `noise_std`,
    /// `a_max`, `alpha_max`, `dt`, `goal`, `goal_tolerance`, `max_time`, `stuck_window`,
    /// `stuck_distance`); `start` also when the footprint overlaps an obstacle there, `goal` when
    /// the goal lies inside an obstacle (both at time 0), and `max_time` when the episode would
    /// have more than [`MAX_CYCLES`] cycles.
    pub fn new(
        footprint: Footprint,
        mut controller: Controller,
        world: World,
        start: [f64; 3],
        lidar: LidarConfig,
        motion: MotionConfig,
        episode: EpisodeConfig,
    ) -> Result<Self> {
        for v in start {
            finite("start", v).map_err(|_| {
                Error::invalid(
                    "start",
                    format!(
                        "must be finite, got ({}, {}, {})",
                        start[0], start[1], start[2]
                    ),
                )
            })?;
        }
        let lidar = Lidar::new(lidar)?;
        motion.validate()?;
        // the controller's safety layer knows the base it drives, and starts afresh
        let mut safety = *controller.safety();
        safety.settings.limits = motion;
        controller.set_safety(safety)?;
        controller.reset();
        episode.validate()?;
        let cycles = (episode.max_time / motion.dt).ceil();
        if cycles > MAX_CYCLES as f64 {
            return Err(Error::invalid(
                "max_time",
                format!(
                    "max_time / dt = {cycles} cycles, at most {MAX_CYCLES} allowed (raise dt or lower max_time)"
                ),
            ));
        }
        let pose = [start[0], start[1], wrap(start[2])];
        if let Some(i) = world.footprint_overlaps(&footprint, pose, 0.0) {
            return Err(Error::invalid(
                "start",
                format!(
                    "the footprint at ({}, {}, {} rad) overlaps obstacle {i} ({:?})",
                    start[0],
                    start[1],
                    start[2],
                    world.obstacles()[i].name
                ),
            ));
        }
        if let Some(i) = world.obstacle_at(episode.goal, 0.0) {
            return Err(Error::invalid(
                "goal",
                format!(
                    "({}, {}) lies inside obstacle {i} ({:?})",
                    episode.goal[0],
                    episode.goal[1],
                    world.obstacles()[i].name
                ),
            ));
        }
        let center_reach = footprint
            .circles()
            .iter()
            .map(|c| hypot(c.center[0], c.center[1]))
            .fold(0.0, f64::max);
        let n = world.body_count();
        let mut current = Vec::with_capacity(n);
        for i in 0..n {
            current.push(world.signed_clearance_of(i, &footprint, pose, 0.0));
        }
        let clearance_min: Vec<f64> = current.iter().map(|&c| c.max(0.0)).collect();
        let min_clearance = clearance_min.iter().copied().fold(f64::INFINITY, f64::min);
        // room for the usual episode lengths up front; very long ones grow amortised
        let mut trajectory = Vec::with_capacity((cycles as usize + 2).min(1 << 16));
        trajectory.push(Sample {
            t: 0.0,
            x: pose[0],
            y: pose[1],
            yaw: pose[2],
            ..Sample::default()
        });
        let walkers = world.walkers().count();
        let mut walker_track = Vec::with_capacity(trajectory.capacity() * walkers);
        walker_track.extend(world.walkers().map(|(_, p)| p));
        Ok(Simulation {
            footprint,
            controller,
            world,
            lidar,
            motion,
            episode,
            center_reach,
            pose,
            velocity: [0.0, 0.0],
            omega: 0.0,
            time: 0.0,
            cycles: 0,
            outcome: Outcome::Running,
            last_command: Command::default(),
            min_speed_limit: f64::INFINITY,
            trajectory,
            walker_track,
            path_length: 0.0,
            rotation: 0.0,
            max_abs_yaw: pose[2].abs(),
            min_clearance,
            current,
            clearance_min,
            navigator: None,
            waypoints: Vec::new(),
            next_waypoint: 0,
            carrots: Vec::new(),
            prediction: None,
        })
    }

    /// Points the robot must pass, in order, before the goal (world frame \[m\]): the
    /// controller (and the navigation layer, when on) steers to each in turn; one is passed
    /// when the robot origin comes within the goal tolerance of it, and the goal counts only
    /// once every waypoint is passed. Replaces earlier waypoints; call it before the first
    /// step. Errors (`waypoints`): a non-finite point, or one inside an obstacle at time 0.
    pub fn set_waypoints(&mut self, waypoints: Vec<[f64; 2]>) -> Result<()> {
        for (i, p) in waypoints.iter().enumerate() {
            if !(p[0].is_finite() && p[1].is_finite()) {
                return Err(Error::invalid(
                    "waypoints",
                    format!("point {i} must be finite, got ({}, {})", p[0], p[1]),
                ));
            }
            if let Some(k) = self.world.obstacle_at(*p, 0.0) {
                return Err(Error::invalid(
                    "waypoints",
                    format!(
                        "point {i} ({}, {}) lies inside obstacle {k} ({:?})",
                        p[0],
                        p[1],
                        self.world.obstacles()[k].name
                    ),
                ));
            }
        }
        self.waypoints = waypoints;
        self.next_waypoint = 0;
        Ok(())
    }

    /// The waypoints (world frame).
    pub fn waypoints(&self) -> &[[f64; 2]] {
        &self.waypoints
    }

    /// How many waypoints have been passed.
    pub fn waypoints_passed(&self) -> usize {
        self.next_waypoint
    }

    /// Where the robot heads now: the next waypoint, or the goal once all are passed; and the
    /// straight length of the rest of the route beyond it \[m\].
    fn current_target(&self) -> ([f64; 2], f64) {
        let goal = self.episode.goal;
        let Some(&next) = self.waypoints.get(self.next_waypoint) else {
            return (goal, 0.0);
        };
        let mut rest = 0.0;
        let mut at = next;
        for &p in self.waypoints[self.next_waypoint + 1..]
            .iter()
            .chain(std::iter::once(&goal))
        {
            rest += hypot(p[0] - at[0], p[1] - at[1]);
            at = p;
        }
        (next, rest)
    }

    /// One control cycle; returns the outcome after it. Does nothing once the episode ended.
    ///
    /// Scan at the current pose and time; controller step with the goal in the robot frame;
    /// the world-frame velocity moves towards the command (turned into the world frame at the
    /// current yaw) by at most `a_max * dt` in norm, the turn rate by at most `alpha_max * dt`;
    /// the pose integrates over `dt`; collisions are checked at the new pose and, when the step
    /// moved more than 2 cm or turned more than 3 degrees, at intermediate poses near obstacles
    /// (a contact there ends the cycle at that pose). Endings, by priority: collided, reached,
    /// stuck, unreachable (the last two also from the navigation layer), timeout.
    pub fn step(&mut self) -> Outcome {
        if self.outcome != Outcome::Running {
            return self.outcome;
        }
        let dt = self.motion.dt;
        let [x, y, yaw] = self.pose;

        // sense and decide
        self.lidar.scan(&self.world, self.pose, self.time);
        let (angle_min, inc) = self.lidar.angles();
        let scan = LaserScan {
            ranges: self.lidar.ranges(),
            angle_min,
            angle_increment: inc,
            range_min: 0.0,
            range_max: self.lidar.config().range_max,
            mount: None,
        };
        let (s, c) = yaw.sin_cos();
        if let Some(p) = self.prediction.as_mut() {
            // the tracker reads the scan and the odometry (the true pose here); the governor
            // keeps clear of where its moving tracks will be
            p.movers.clear();
            if let Ok(tracks) = p.tracker.update(&scan, self.pose, self.time) {
                p.movers.extend(
                    tracks
                        .iter()
                        .filter(|t| t.moving)
                        .map(|t| t.mover(self.pose)),
                );
            }
            // (finite by construction); the map leaves out their returns (they are not
            // still obstacles: marked, they would close the way until swept clear)
            let _ = self.controller.set_movers(&p.movers);
            if let Some(nav) = self.navigator.as_mut() {
                let _ = nav.set_movers(&p.movers);
            }
        }
        // with the navigation layer the controller steers to the carrot on the planned path
        // (the scan and the pose are valid by construction: a failure keeps the goal)
        let (heading_for, rest) = self.current_target();
        let guidance = match self.navigator.as_mut() {
            Some(nav) => nav
                .goal_for(self.pose, &scan, self.time, heading_for)
                .ok()
                .map(|g| Guidance {
                    distance: g.distance + rest,
                    ..g
                }),
            // a waypoint: the controller steers to it but keeps its speed for the rest of
            // the route
            None if rest > 0.0 => Some(Guidance {
                target: heading_for,
                distance: hypot(heading_for[0] - x, heading_for[1] - y) + rest,
                ahead: heading_for,
            }),
            None => None,
        };
        let target = guidance.map_or(heading_for, |g| g.target);
        if self.navigator.is_some() {
            self.carrots.push(target);
        }
        let g = [target[0] - x, target[1] - y];
        let goal_robot = [c * g[0] + s * g[1], -s * g[0] + c * g[1]];
        // the base's velocity in the robot frame (odometry)
        let v = self.velocity;
        let here = [c * v[0] + s * v[1], -s * v[0] + c * v[1], self.omega];
        // the scan is valid by construction, the goal and the velocity finite, so the step
        // cannot fail
        if let Some(nav) = self.navigator.as_ref() {
            // (at most the configured d_s by construction)
            let _ = self
                .controller
                .set_rules_safe_distance(nav.rules_safe_distance());
        }
        let cmd = match guidance {
            Some(gd) => {
                // the rotational part faces where the path goes on (`Guidance::ahead`)
                let a = [gd.ahead[0] - x, gd.ahead[1] - y];
                let facing = [c * a[0] + s * a[1], -s * a[0] + c * a[1]];
                self.controller
                    .step_scan_facing(&scan, goal_robot, facing, gd.distance, Some(here))
            }
            None => self
                .controller
                .step_scan_moving(&scan, goal_robot, Some(here)),
        }
        .unwrap_or_default();
        self.last_command = cmd;
        self.min_speed_limit = self.min_speed_limit.min(cmd.safety.speed_limit);

        // follow the command under the acceleration limits
        let want = [c * cmd.vx - s * cmd.vy, s * cmd.vx + c * cmd.vy];
        let mut dv = [want[0] - self.velocity[0], want[1] - self.velocity[1]];
        let norm = hypot(dv[0], dv[1]);
        let lim = self.motion.a_max * dt;
        if norm > lim {
            dv = [dv[0] * lim / norm, dv[1] * lim / norm];
        }
        self.velocity = [self.velocity[0] + dv[0], self.velocity[1] + dv[1]];
        let dw_lim = self.motion.alpha_max * dt;
        self.omega += (cmd.omega - self.omega).clamp(-dw_lim, dw_lim);
        if !(self.velocity[0].is_finite() && self.velocity[1].is_finite() && self.omega.is_finite())
        {
            self.velocity = [0.0, 0.0];
            self.omega = 0.0;
        }

        // integrate
        let step = [self.velocity[0] * dt, self.velocity[1] * dt];
        let turn = self.omega * dt;
        let t0 = self.time;
        let velocity = [self.velocity[0], self.velocity[1], self.omega];
        self.cycles += 1;
        let mut t1 = self.cycles as f64 * dt;
        // the social walkers take their step over the cycle, seeing the robot where it is now
        // and how it moves
        self.world
            .step_walkers(t0, t1 - t0, &self.footprint, self.pose, velocity);
        let mut new_pose = [x + step[0], y + step[1], wrap(yaw + turn)];

        // collision between the two poses
        let moved = hypot(step[0], step[1]);
        let subs = (moved / SUBSTEP_DISTANCE)
            .max(turn.abs() / SUBSTEP_ANGLE)
            .ceil()
            .clamp(1.0, 1000.0) as usize;
        let mut hit = false;
        if subs > 1 {
            let sweep = moved + self.center_reach * turn.abs();
            'sub: for j in 1..subs {
                let f = j as f64 / subs as f64;
                let p = [x + f * step[0], y + f * step[1], wrap(yaw + f * turn)];
                let tj = t0 + f * (t1 - t0);
                for i in 0..self.current.len() {
                    if self.current[i] > sweep + self.world.speed(i) * (t1 - t0) {
                        continue; // too far to be reached within this cycle
                    }
                    if self.world.signed_clearance_of(i, &self.footprint, p, tj) < 0.0 {
                        new_pose = p;
                        t1 = tj;
                        hit = true;
                        break 'sub;
                    }
                }
            }
        }
        for i in 0..self.current.len() {
            let d = self
                .world
                .signed_clearance_of(i, &self.footprint, new_pose, t1);
            self.current[i] = d;
            hit |= d < 0.0;
            let d = d.max(0.0);
            if d < self.clearance_min[i] {
                self.clearance_min[i] = d;
            }
            if d < self.min_clearance {
                self.min_clearance = d;
            }
        }

        // bookkeeping
        self.path_length += hypot(new_pose[0] - x, new_pose[1] - y);
        self.rotation += self.omega.abs() * (t1 - t0);
        self.pose = new_pose;
        self.time = t1;
        self.max_abs_yaw = self.max_abs_yaw.max(new_pose[2].abs());
        let (s1, c1) = new_pose[2].sin_cos();
        self.trajectory.push(Sample {
            t: t1,
            x: new_pose[0],
            y: new_pose[1],
            yaw: new_pose[2],
            vx: c1 * self.velocity[0] + s1 * self.velocity[1],
            vy: -s1 * self.velocity[0] + c1 * self.velocity[1],
            omega: self.omega,
        });
        self.walker_track
            .extend(self.world.walkers_at(t1).map(|(_, p)| p));

        // waypoints passed, endings
        let tol = self.episode.goal_tolerance;
        while let Some(w) = self.waypoints.get(self.next_waypoint) {
            if hypot(w[0] - new_pose[0], w[1] - new_pose[1]) > tol {
                break;
            }
            self.next_waypoint += 1;
        }
        let nav_state = self.navigator.as_ref().map(Navigator::state);
        // with the navigation layer's recovery on, the navigator says when the robot is stuck
        // (its recoveries take longer than the episode's window: backing off, turning,
        // replanning; 45 s without progress); without it the episode's window does
        let window_decides = !self.navigator.as_ref().is_some_and(|n| n.config().recovery);
        let to_goal = hypot(
            self.episode.goal[0] - new_pose[0],
            self.episode.goal[1] - new_pose[1],
        );
        self.outcome = if hit {
            Outcome::Collided
        } else if to_goal <= tol && self.next_waypoint == self.waypoints.len() {
            Outcome::Reached
        } else if (window_decides && self.is_stuck()) || nav_state == Some(NavState::Stuck) {
            Outcome::Stuck
        } else if nav_state == Some(NavState::Unreachable) {
            Outcome::Unreachable
        } else if t1 >= self.episode.max_time - 1e-9 * dt {
            Outcome::Timeout
        } else {
            Outcome::Running
        };
        self.outcome
    }

    /// Whether the robot is within `stuck_distance` of its position of `stuck_window` ago and
    /// never went farther than [`STUCK_EXCURSION`] from it in between (only once
    /// `stuck_window` seconds have passed).
    fn is_stuck(&self) -> bool {
        let w = self.episode.stuck_window;
        let dt = self.motion.dt;
        if !w.is_finite() || self.time < w - 1e-9 * dt {
            return false;
        }
        // samples are at k * dt; take the latest one at or before `time - w`
        let back = ((self.time - w) / dt + 1e-9).floor().max(0.0) as usize;
        let Some(then) = self.trajectory.get(back) else {
            return false;
        };
        // back within `stuck_distance` of where it was, having stayed near it throughout the
        // window (dithering in place is stuck; a robot that went away and came back, as a
        // replanned route may, is not)
        let d = self.episode.stuck_distance;
        hypot(self.pose[0] - then.x, self.pose[1] - then.y) < d
            && self.trajectory[back..]
                .iter()
                .all(|p| hypot(p.x - then.x, p.y - then.y) < STUCK_EXCURSION.max(d))
    }

    /// Step until the episode ends (`max_time` bounds the loop) and return the result.
    pub fn run(&mut self) -> EpisodeResult {
        while self.step() == Outcome::Running {}
        self.result()
    }

    /// The result so far (complete once the outcome is not [`Outcome::Running`]).
    pub fn result(&self) -> EpisodeResult {
        let mut clearance: Vec<(String, f64)> = Vec::new();
        for (o, &d) in self.world.obstacles().iter().zip(&self.clearance_min) {
            match clearance.iter_mut().find(|(n, _)| *n == o.name) {
                Some(entry) => entry.1 = entry.1.min(d),
                None => clearance.push((o.name.clone(), d)),
            }
        }
        let names: Vec<&str> = self
            .world
            .walkers()
            .map(|(i, _)| self.world.obstacles()[i].name.as_str())
            .collect();
        let walkers = (names.iter().enumerate())
            .map(|(k, name)| {
                let track = self.walker_track.iter().skip(k).step_by(names.len());
                (name.to_string(), track.copied().collect())
            })
            .collect();
        EpisodeResult {
            outcome: self.outcome,
            reached: self.outcome == Outcome::Reached,
            collided: self.outcome == Outcome::Collided,
            stuck: self.outcome == Outcome::Stuck,
            time: self.time,
            path_length: self.path_length,
            min_clearance: self.min_clearance,
            clearance,
            total_rotation_deg: self.rotation.to_degrees(),
            max_abs_yaw_deg: self.max_abs_yaw.to_degrees(),
            cycles: self.cycles,
            interventions: self.controller.interventions(),
            min_speed_limit: self.min_speed_limit,
            recoveries: self.navigator.as_ref().map_or(0, Navigator::recoveries),
            carrots: self.carrots.clone(),
            trajectory: self.trajectory.clone(),
            walkers,
        }
    }

    /// The robot pose (x, y, yaw in [-pi, pi)).
    pub fn pose(&self) -> [f64; 3] {
        self.pose
    }

    /// The velocity the robot follows, world frame \[m/s\].
    pub fn velocity(&self) -> [f64; 2] {
        self.velocity
    }

    /// The turn rate the robot follows \[rad/s\].
    pub fn omega(&self) -> f64 {
        self.omega
    }

    /// Simulated time \[s\].
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Number of control cycles so far.
    pub fn cycles(&self) -> usize {
        self.cycles
    }

    /// The state of the episode.
    pub fn outcome(&self) -> Outcome {
        self.outcome
    }

    /// The controller's command of the last cycle (zero before the first).
    pub fn last_command(&self) -> Command {
        self.last_command
    }

    /// The ranges of the last scan (`+inf` before the first).
    pub fn last_scan(&self) -> &[f64] {
        self.lidar.ranges()
    }

    /// `(angle_min, angle_increment)` of the scan in the robot frame.
    pub fn scan_angles(&self) -> (f64, f64) {
        self.lidar.angles()
    }

    /// The trajectory so far, from the start pose.
    pub fn trajectory(&self) -> &[Sample] {
        &self.trajectory
    }

    /// Turn the navigation layer on (`Some`: a map from the scans, a path replanned on a
    /// period, the controller steering to the carrot; `docs/ALGORITHM.md`, "Navigation") or
    /// off (`None`, the default: the controller steers to the goal). Takes effect from the
    /// next step; a new map starts empty. Errors: a bad field of `config` (named).
    pub fn set_navigation(&mut self, config: Option<NavConfig>) -> Result<()> {
        self.navigator = match config {
            Some(c) => Some(Navigator::for_controller(&self.controller, c)?),
            None => None,
        };
        Ok(())
    }

    /// Turn prediction on (`true`: a [`Tracker`] with the default settings reads each scan
    /// and the pose, and the governor keeps every footprint circle clear of where each moving
    /// track will be at each moment of its stopping trajectory, [`Governor::set_movers`]; the
    /// navigation map leaves out their returns, [`Navigator::set_movers`]) or off (`false`,
    /// the default). Takes effect from the next step, with a fresh tracker.
    ///
    /// [`Governor::set_movers`]: crate::safety::Governor::set_movers
    pub fn set_prediction(&mut self, on: bool) {
        self.prediction = on.then(|| Prediction {
            tracker: Tracker::new(TrackerConfig::default())
                .expect("the default settings are valid"),
            movers: Vec::new(),
        });
        if !on {
            // (an empty list is always accepted)
            let _ = self.controller.set_movers(&[]);
            if let Some(nav) = self.navigator.as_mut() {
                let _ = nav.set_movers(&[]);
            }
        }
    }

    /// The tracker of the prediction, when on.
    pub fn tracker(&self) -> Option<&Tracker> {
        self.prediction.as_ref().map(|p| &p.tracker)
    }

    /// The navigation layer, when on.
    pub fn navigator(&self) -> Option<&Navigator> {
        self.navigator.as_ref()
    }

    /// The controller.
    pub fn controller(&self) -> &Controller {
        &self.controller
    }

    /// The controller, mutable (e.g. to move its footprint's arms between cycles).
    pub fn controller_mut(&mut self) -> &mut Controller {
        &mut self.controller
    }

    /// The world.
    pub fn world(&self) -> &World {
        &self.world
    }

    /// The footprint that collides.
    pub fn footprint(&self) -> &Footprint {
        &self.footprint
    }

    /// The lidar.
    pub fn lidar(&self) -> &Lidar {
        &self.lidar
    }

    /// The motion limits.
    pub fn motion(&self) -> &MotionConfig {
        &self.motion
    }

    /// The goal and the endings.
    pub fn episode(&self) -> &EpisodeConfig {
        &self.episode
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn assert_send<T: Send>() {}

    #[test]
    fn simulation_is_send() {
        assert_send::<Simulation>();
        assert_send::<World>();
    }
}
