//! The navigator: the map, the costs and the plan around the reactive controller
//! (`docs/ALGORITHM.md`, "Navigation"). Each cycle the scan goes into the grid; on a period
//! the costs are rebuilt and the path replanned from the robot to the goal; the goal handed to
//! the controller is the carrot on that path, so the paper's method still does all the local
//! avoidance.

use super::recovery::{
    Block, Monitor, BACKOFF_TIME, BLOCK_TIME, MAX_RECOVERIES, NO_PROGRESS_TIME, UNREACHABLE_PLANS,
};
use super::{
    carrot, facing_point, remaining_length, CostConfig, Costmap, GridConfig, HeldHeading,
    OccupancyGrid,
};
use crate::controller::{Command, Controller};
use crate::error::{finite, non_negative, positive, Error, Result};
use crate::footprint::Footprint;
use crate::safety::{replace_movers, Mover};
use crate::scan::{Beam, LaserScan};

/// Settings of the navigation layer (`[navigation]` in a scenario).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NavConfig {
    /// Grid cell size \[m\].
    pub resolution: f64,
    /// Side of the rolling window \[m\].
    pub size: f64,
    /// Replanning period \[s\] (also replanned at once when the path is blocked).
    pub replan_period: f64,
    /// Carrot distance along the path \[m\]. The controller's speed grows with the distance
    /// to its goal up to `t_l_th` (eq. 6), so a look-ahead of `t_l_th` lets it run at full
    /// speed where the path is straight; the carrot comes nearer where the path turns round
    /// an obstacle (it must stay in line of sight), and the robot slows there.
    pub lookahead: f64,
    /// Soft cost band beyond the footprint's reach \[m\]; `None`: the controller's `d_s`.
    pub inflation: Option<f64>,
    /// Recover when the robot stops making progress: back off, close the passage ahead for a
    /// while, clear the map near the robot and replan; give up (`stuck`) after
    /// [`MAX_RECOVERIES`] without progress ([`super::recovery`]).
    pub recovery: bool,
    /// The share of `d_s` the controller's fuzzy rules keep after every other recovery, until
    /// the robot has left the place ([`Navigator::rules_safe_distance`]): a passage a few
    /// centimetres narrower than `w + 2 d_s` is tried once more before it is closed. The
    /// safety layer keeps the configured `d_s` (its `d_s / 2 + margin`). 1: never squeeze.
    pub squeeze: f64,
}

impl NavConfig {
    /// The defaults: 5 cm cells, a 12 m window, replanned every 1 s, a carrot 2 m ahead (the
    /// default `t_l_th`), recovery on.
    pub const DEFAULT: NavConfig = NavConfig {
        resolution: 0.05,
        size: 12.0,
        replan_period: 1.0,
        lookahead: 2.0,
        inflation: None,
        recovery: true,
        squeeze: 0.75,
    };

    /// Checks every field. Errors name the field.
    pub fn validate(&self) -> Result<()> {
        positive("resolution", self.resolution)?;
        positive("size", self.size)?;
        positive("replan_period", self.replan_period)?;
        positive("lookahead", self.lookahead)?;
        if !(0.5..=1.0).contains(&self.squeeze) {
            return Err(Error::invalid(
                "squeeze",
                format!("must be within [0.5, 1], got {}", self.squeeze),
            ));
        }
        if let Some(i) = self.inflation {
            finite("inflation", i)?;
            non_negative("inflation", i)?;
        }
        self.grid().validate()
    }

    fn grid(&self) -> GridConfig {
        GridConfig {
            resolution: self.resolution,
            size: self.size,
            ..GridConfig::default()
        }
    }
}

impl Default for NavConfig {
    fn default() -> Self {
        NavConfig::DEFAULT
    }
}

/// What the navigator is doing.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum NavState {
    /// Following the plan (or heading for the goal when it is within the look-ahead).
    Following,
    /// Backing off along the way it came, before replanning ([`super::recovery`]).
    BackingOff,
    /// The map closes the goal off (for [`UNREACHABLE_PLANS`] plans running): a final state.
    Unreachable,
    /// [`MAX_RECOVERIES`] recoveries brought no progress: a final state.
    Stuck,
}

impl NavState {
    /// `following`, `backing_off`, `unreachable` or `stuck`.
    pub fn as_str(&self) -> &'static str {
        match self {
            NavState::Following => "following",
            NavState::BackingOff => "backing_off",
            NavState::Unreachable => "unreachable",
            NavState::Stuck => "stuck",
        }
    }

    /// Whether the navigator has given up (`Unreachable` or `Stuck`).
    pub fn is_final(&self) -> bool {
        matches!(self, NavState::Unreachable | NavState::Stuck)
    }
}

/// The map, the costs and the current plan of one robot.
#[derive(Debug, Clone)]
pub struct Navigator {
    config: NavConfig,
    grid: OccupancyGrid,
    costs: Costmap,
    path: Vec<[f64; 2]>,
    /// Scratch of the carrot's line of sight (the path's cost bound per candidate).
    sight: Vec<f64>,
    last_plan: Option<f64>,
    reachable: bool,
    /// The goal handed to the controller by the last cycle.
    carrot: Option<[f64; 2]>,
    state: NavState,
    monitor: Monitor,
    blocks: Vec<Block>,
    /// Back-off target and the time it ends.
    backoff: Option<([f64; 2], f64)>,
    /// Plans in a row that found no way (without keep-out discs).
    failed_plans: u32,
    /// Recoveries so far.
    recoveries: u32,
    /// Radius of the map cleared around the robot in a recovery \[m\].
    clear_radius: f64,
    /// The controller's speed law, for the final approach (`None`: the goal is handed over as
    /// it is).
    approach: Option<Approach>,
    /// The goal of the last cycle (a new one is planned to at once).
    goal: Option<[f64; 2]>,
    /// The controller's `d_s` \[m\].
    safe_distance: f64,
    /// Where the squeeze of the last recovery began (`None`: not squeezing).
    squeeze_from: Option<[f64; 2]>,
    /// Bodies that move ([`Navigator::set_movers`]): their returns stay out of the map.
    movers: Vec<Mover>,
    /// Scratch: the scan's ranges with the movers' returns invalid.
    masked: Vec<f64>,
}

/// How far \[m\] beyond a mover's radius a return still counts as the mover's (left out of the
/// map).
pub const MOVER_MAP_MARGIN: f64 = 0.15;

/// `scan`'s ranges into `out`, those of the returns that end within a mover's radius plus
/// [`MOVER_MAP_MARGIN`] made invalid (NaN); the movers in the robot frame of the scan's pose
/// (the scan's `mount` in that frame).
fn mask_movers(scan: &LaserScan, movers: &[Mover], out: &mut Vec<f64>) {
    let (mx, my, myaw) = scan.mount.map_or((0.0, 0.0, 0.0), |[x, y, a]| (x, y, a));
    out.clear();
    out.extend(scan.ranges.iter().enumerate().map(|(i, &r)| {
        let Beam::Return(range) = scan.beam(r) else {
            return r;
        };
        let (bs, bc) = (myaw + scan.angle_min + i as f64 * scan.angle_increment).sin_cos();
        let q = [mx + range * bc, my + range * bs];
        if movers.iter().any(|m| m.holds(q, MOVER_MAP_MARGIN)) {
            f64::NAN
        } else {
            r
        }
    }));
}

/// How far ahead \[s\] the plan keeps out of the movers' way ([`Navigator::set_movers`]).
pub const MOVER_PLAN_HORIZON: f64 = 2.0;
/// ... sampled at this step \[s\].
const MOVER_PLAN_STEP: f64 = 0.2;
/// A mover slower than this \[m/s\] is left to the map.
const MOVER_PLAN_SPEED: f64 = 0.1;

/// A recovery clears the map within the footprint's reach plus the soft band and this \[m\].
const CLEAR_MARGIN: f64 = 0.5;

/// The window must hold the footprint with `d_s` round it, and a cell of room to move.
fn check_window(footprint: &Footprint, safe_distance: f64, config: &NavConfig) -> Result<()> {
    let least = 2.0 * (footprint.reach() + safe_distance) + 2.0 * config.resolution;
    if config.size < least {
        return Err(Error::invalid(
            "size",
            format!(
                "the map's window ({} m) must hold the footprint with d_s round it: at least \
                 {least:.3} m",
                config.size
            ),
        ));
    }
    Ok(())
}

/// The costs of `footprint` keeping `safe_distance` \[m\] (see [`Navigator::new`]).
fn cost_config(footprint: &Footprint, safe_distance: f64, config: &NavConfig) -> CostConfig {
    let inscribed = 0.5 * footprint.min_width() + safe_distance;
    let band = footprint.reach() + config.inflation.unwrap_or(safe_distance);
    CostConfig {
        inscribed,
        band: band.max(inscribed),
        weight: 3.0,
        unknown: 0.1,
    }
}

/// A squeeze ends once the robot is this far from where it began \[m\].
const SQUEEZE_LEAVE: f64 = 1.5;

/// The controller's speed law: eq. 6 makes its speed `v_max * min(1, distance / t_l_th)`,
/// which near the goal decays exponentially (the last metre took 9 s at 0.5 m/s). The
/// navigator hands over, as the distance still to go, one whose eq. 6 speed is the braking
/// curve `sqrt(2 * 0.8 a_max * d)` to the goal `d` away along the path (capped at `v_max`):
/// full speed until the robot must brake, then a stop at the goal.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Approach {
    v_max: f64,
    a_max: f64,
    horizon: f64,
}

/// The share of `a_max` the final approach brakes with (a margin for the one-cycle latency).
const APPROACH_BRAKING: f64 = 0.8;

/// [`Guidance::ahead`]: the path is followed beyond the carrot while its bearing from the robot
/// stays within this of the carrot's \[rad\] (20 deg).
const FACING_TURN: f64 = 20.0 * std::f64::consts::PI / 180.0;

impl Approach {
    /// The distance \[m\] to hand the controller for a goal `d` \[m\] away along the way.
    fn distance(&self, d: f64) -> f64 {
        let v = (2.0 * APPROACH_BRAKING * self.a_max * d.max(0.0))
            .sqrt()
            .min(self.v_max);
        self.horizon * v / self.v_max
    }
}

/// What the navigator hands the controller for one cycle
/// ([`Controller::step_scan_facing`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Guidance {
    /// The point to steer to, world frame \[m\]: the carrot, a back-off point or the goal.
    pub target: [f64; 2],
    /// How far the robot still has to go \[m\], for the height of the goal MF (eq. 6).
    pub distance: f64,
    /// Where the path goes, world frame \[m\]: the point a look-ahead along it (whether in
    /// sight or not; the target when there is no path), for the rotational part.
    pub ahead: [f64; 2],
}

impl Navigator {
    /// A navigator for `footprint` keeping `safe_distance` \[m\] (the controller's `d_s`).
    /// Lethal: nearer than half the footprint's narrowest width plus `d_s` (the narrowest gap
    /// the controller passes, with the right heading and `d_s` each side: a path through a
    /// narrower one would have the controller dither in front of it); soft out to the
    /// footprint's reach plus the inflation. Errors: a bad field of
    /// `config`, a non-finite or negative `safe_distance` (named), a window (`size`) smaller
    /// than the footprint's reach plus `d_s` on each side, plus a cell.
    pub fn new(footprint: &Footprint, safe_distance: f64, config: NavConfig) -> Result<Self> {
        config.validate()?;
        non_negative("safe_distance", safe_distance)?;
        check_window(footprint, safe_distance, &config)?;
        let costs = Costmap::new(cost_config(footprint, safe_distance, &config))?;
        let band = costs.config().band;
        Ok(Navigator {
            config,
            grid: OccupancyGrid::new(config.grid())?,
            costs,
            path: Vec::new(),
            sight: Vec::new(),
            last_plan: None,
            reachable: true,
            carrot: None,
            state: NavState::Following,
            monitor: Monitor::new(),
            blocks: Vec::new(),
            backoff: None,
            failed_plans: 0,
            recoveries: 0,
            clear_radius: band + CLEAR_MARGIN,

            approach: None,
            goal: None,
            safe_distance,
            squeeze_from: None,
            movers: Vec::new(),
            masked: Vec::new(),
        })
    }

    /// A navigator for `controller`: its footprint and `d_s` as [`Navigator::new`], and its
    /// speed law (`v_max`, `t_l_th`) and braking (`a_max` of its safety layer's limits) for a
    /// final approach that does not crawl (see `Approach` in the source; `docs/ALGORITHM.md`,
    /// "Navigation"). Errors: a bad field of `config` (named).
    pub fn for_controller(controller: &Controller, config: NavConfig) -> Result<Self> {
        let p = controller.params();
        let mut nav = Navigator::new(controller.footprint(), p.safe_distance, config)?;
        nav.approach = Some(Approach {
            v_max: p.v_max,
            a_max: controller.safety().settings.limits.a_max,
            horizon: p.t_threshold,
        });
        if !p.rotation {
            // it keeps its heading: a gap it could pass only turned is closed to it (the
            // heading is set at each replan)
            nav.costs.set_held_heading(Some(HeldHeading {
                circles: controller.footprint().circles().to_vec(),
                yaw: 0.0,
                safe_distance: p.safe_distance,
            }));
        }
        Ok(nav)
    }

    /// A new footprint (arms that moved): the lethal radius, the soft band and, for a robot
    /// that does not turn, the held footprint follow it from the next plan on, which comes at
    /// once. The map stays. Errors: a window (`size`) too small for it, as
    /// [`Navigator::new`] (nothing changed).
    pub fn set_footprint(&mut self, footprint: &Footprint) -> Result<()> {
        check_window(footprint, self.safe_distance, &self.config)?;
        self.costs
            .set_config(cost_config(footprint, self.safe_distance, &self.config))?;
        if let Some(h) = self.costs.held_heading().cloned() {
            self.costs.set_held_heading(Some(HeldHeading {
                circles: footprint.circles().to_vec(),
                ..h
            }));
        }
        self.clear_radius = self.costs.config().band + CLEAR_MARGIN;
        self.last_plan = None;
        Ok(())
    }

    /// Move arm `index` of `controller`'s footprint (the controller this navigator was made
    /// for) to `angle` \[rad\]: the controller ([`Controller::set_arm_angle`]) and the map's
    /// costs ([`Navigator::set_footprint`]) follow. Errors: a bad index or angle (as the
    /// controller's), a footprint the window cannot hold (`size`); nothing changed then.
    pub fn set_arm_angle(
        &mut self,
        controller: &mut Controller,
        index: usize,
        angle: f64,
    ) -> Result<()> {
        let old = controller.footprint().arms().get(index).map(|a| a.angle);
        controller.set_arm_angle(index, angle)?;
        if let Err(e) = self.set_footprint(controller.footprint()) {
            if let Some(a) = old {
                // (the angle it had was valid)
                let _ = controller.set_arm_angle(index, a);
            }
            return Err(e);
        }
        Ok(())
    }

    /// The configuration.
    pub fn config(&self) -> &NavConfig {
        &self.config
    }

    /// Bodies that move (a tracked person: [`crate::track::Track::mover`]), in the robot frame
    /// of the pose of the next scan handed to [`Navigator::goal_for`] or [`Navigator::step`]:
    /// that scan's returns within a mover's radius plus [`MOVER_MAP_MARGIN`] stay out of the
    /// map (a person walking by is not a still obstacle, and marked it would close the way
    /// until the scans swept it clear), and the plans keep out of where each mover faster
    /// than 0.1 m/s will be over the next [`MOVER_PLAN_HORIZON`] (its velocity kept; the way
    /// through is planned when that closes the goal off). For the navigator only: give the
    /// controller the same movers ([`Controller::set_movers`]) for its safety layer. Until set
    /// again (an empty slice: none). Errors: a non-finite field or a negative radius (`movers`, nothing changed).
    pub fn set_movers(&mut self, movers: &[Mover]) -> Result<()> {
        replace_movers(&mut self.movers, movers)
    }

    /// The bodies that move, as last set ([`Navigator::set_movers`]).
    pub fn movers(&self) -> &[Mover] {
        &self.movers
    }

    /// The map.
    pub fn grid(&self) -> &OccupancyGrid {
        &self.grid
    }

    /// The current path (world frame \[m\]); empty before the first plan or when none was
    /// found.
    pub fn path(&self) -> &[[f64; 2]] {
        &self.path
    }

    /// Whether the last plan found a way (false: the map closes the goal off).
    pub fn reachable(&self) -> bool {
        self.reachable
    }

    /// The goal handed to the controller by the last cycle (world frame \[m\]; `None` before
    /// the first).
    pub fn carrot(&self) -> Option<[f64; 2]> {
        self.carrot
    }

    /// What the navigator is doing.
    pub fn state(&self) -> NavState {
        self.state
    }

    /// Recoveries so far (each: a back-off, a keep-out disc, the map cleared near the robot,
    /// a replan).
    pub fn recoveries(&self) -> u32 {
        self.recoveries
    }

    /// The `d_s` \[m\] the controller's fuzzy rules should keep this cycle
    /// ([`crate::controller::Controller::set_rules_safe_distance`]): `squeeze * d_s` from every
    /// other recovery until the robot is 1.5 m from where it began, else `None`
    /// (the configured `d_s`). [`Navigator::step`] applies it.
    pub fn rules_safe_distance(&self) -> Option<f64> {
        self.squeeze_from
            .map(|_| self.config.squeeze * self.safe_distance)
    }

    /// The keep-out discs in force.
    pub fn blocks(&self) -> &[Block] {
        &self.blocks
    }

    /// Forget the map, the plan and the recoveries.
    pub fn reset(&mut self) -> Result<()> {
        self.grid = OccupancyGrid::new(self.config.grid())?;
        self.path.clear();
        self.last_plan = None;
        self.reachable = true;
        self.carrot = None;
        self.state = NavState::Following;
        self.monitor = Monitor::new();
        self.blocks.clear();
        self.backoff = None;
        self.failed_plans = 0;
        self.recoveries = 0;
        self.goal = None;
        self.squeeze_from = None;
        Ok(())
    }

    /// One cycle: `scan` taken at `pose` (world frame: x, y \[m\], yaw \[rad\]) at `time` \[s\]
    /// goes into the map; the path to `goal` (world frame) is replanned when due; returns what
    /// to hand the controller ([`Guidance`]): the target (world frame) is the carrot on the
    /// path (the farthest point up to the look-ahead that the robot sees across no lethal
    /// cell), a point behind the robot while it backs off, or `goal` itself within the
    /// look-ahead, when no path is known or once the navigator has given up
    /// ([`Navigator::state`]); the distance is what remains of the path to the goal (the
    /// straight distance to the target without a path), shaped, for a navigator made by
    /// [`Navigator::for_controller`], so that the controller runs the braking curve to the
    /// goal (the final approach).
    /// Errors: a bad pose, scan or time (as [`OccupancyGrid::insert_scan`]), a non-finite
    /// `goal`.
    pub fn goal_for(
        &mut self,
        pose: [f64; 3],
        scan: &LaserScan,
        time: f64,
        goal: [f64; 2],
    ) -> Result<Guidance> {
        finite("goal", goal[0])?;
        finite("goal", goal[1])?;
        let here = [pose[0], pose[1]];
        let d_goal = ((goal[0] - here[0]).powi(2) + (goal[1] - here[1]).powi(2)).sqrt();
        let to_goal = Guidance {
            target: goal,
            distance: d_goal,
            ahead: goal,
        };
        let mut replan = false;
        if self.goal != Some(goal) {
            // a new goal (the next waypoint, or a new order after giving up): a fresh plan, a
            // fresh count of plans, recoveries and progress
            self.state = NavState::Following;
            self.goal = Some(goal);
            self.failed_plans = 0;
            self.backoff = None;
            self.squeeze_from = None;
            self.monitor.new_goal();
            replan = true;
        }
        if self
            .squeeze_from
            .is_some_and(|p| (p[0] - here[0]).hypot(p[1] - here[1]) > SQUEEZE_LEAVE)
        {
            self.squeeze_from = None;
        }
        // (a recovery clears the map near the robot before this scan goes in)
        if !self.state.is_final()
            && self.config.recovery
            && self.monitor.observe(here, time, d_goal)
            && d_goal > self.config.lookahead
        {
            replan |= self.recover(here, time);
        }
        if !self.state.is_final()
            && self.config.recovery
            && self.monitor.without_progress(time) > NO_PROGRESS_TIME
        {
            self.state = NavState::Stuck;
        }
        if self.movers.is_empty() {
            self.grid.insert_scan(pose, scan, time)?;
        } else {
            // the movers' returns are not still obstacles: marked, they would close the way
            // until swept clear
            mask_movers(scan, &self.movers, &mut self.masked);
            let masked = LaserScan {
                ranges: &self.masked,
                ..*scan
            };
            self.grid.insert_scan(pose, &masked, time)?;
        }
        if self.state.is_final() {
            return Ok(self.hand(to_goal));
        }
        let due = self
            .last_plan
            .is_none_or(|t| time - t >= self.config.replan_period - 1e-9);
        if replan || due || self.blocked() {
            self.replan(here, pose[2], goal, time)?;
            if self.state.is_final() {
                return Ok(self.hand(to_goal));
            }
        }
        if let Some((target, until)) = self.backoff {
            let d = ((target[0] - here[0]).powi(2) + (target[1] - here[1]).powi(2)).sqrt();
            if time < until && d > 0.15 {
                self.state = NavState::BackingOff;
                return Ok(self.hand(Guidance {
                    target,
                    distance: d,
                    ahead: target,
                }));
            }
            self.backoff = None;
            self.state = NavState::Following;
            // the try after the back-off gets its own time to make headway
            self.monitor.restart(here, time);
            // from where it stopped backing off, a fresh plan
            self.replan(here, pose[2], goal, time)?;
            if self.state.is_final() {
                return Ok(self.hand(to_goal));
            }
        }
        if !self.reachable {
            return Ok(self.hand(to_goal));
        }
        let approach = |d: f64| self.approach.map_or(d, |a| a.distance(d));
        let remaining = remaining_length(&self.path, here).max(d_goal);
        if remaining <= self.config.lookahead {
            return Ok(self.hand(Guidance {
                target: goal,
                distance: approach(d_goal),
                ahead: goal,
            }));
        }
        let target = super::plan::carrot_in_sight_with(
            &self.path,
            here,
            self.config.lookahead,
            &self.costs,
            &mut self.sight,
        )
        .unwrap_or(goal);
        let ahead = facing_point(&self.path, here, target, self.config.lookahead, FACING_TURN);
        Ok(self.hand(Guidance {
            target,
            distance: approach(remaining),
            ahead,
        }))
    }

    /// One cycle of navigation and control, for use without the simulator (a ROS node): the
    /// scan goes into the map and the guidance is found as [`Navigator::goal_for`] does, then
    /// `controller` (the one this navigator was made for, [`Navigator::for_controller`]) steps
    /// toward it ([`Controller::step_scan_facing`], the target and [`Guidance::ahead`] turned
    /// into the robot frame at `pose`). `velocity` is the base's odometry `(vx, vy, omega)` in the robot frame
    /// (`None`: the last command). Errors: as [`Navigator::goal_for`], and a bad `velocity`
    /// (named).
    pub fn step(
        &mut self,
        controller: &mut Controller,
        pose: [f64; 3],
        scan: &LaserScan,
        time: f64,
        goal: [f64; 2],
        velocity: Option<[f64; 3]>,
    ) -> Result<Command> {
        let g = self.goal_for(pose, scan, time, goal)?;
        controller.set_rules_safe_distance(self.rules_safe_distance())?;
        let (s, c) = pose[2].sin_cos();
        let local = |p: [f64; 2]| {
            let d = [p[0] - pose[0], p[1] - pose[1]];
            [c * d[0] + s * d[1], -s * d[0] + c * d[1]]
        };
        controller.step_scan_facing(scan, local(g.target), local(g.ahead), g.distance, velocity)
    }

    /// Record `g` as this cycle's guidance and return it.
    fn hand(&mut self, g: Guidance) -> Guidance {
        self.carrot = Some(g.target);
        g
    }

    /// The costs from the map (with the keep-out discs in force) and a plan from `here` to
    /// `goal`. No way with discs: the discs are dropped and the plan made again; no way
    /// without: counted, and [`UNREACHABLE_PLANS`] in a row make the goal unreachable.
    fn replan(&mut self, here: [f64; 2], yaw: f64, goal: [f64; 2], time: f64) -> Result<()> {
        self.blocks.retain(|b| b.until > time);
        self.costs.set_held_yaw(yaw);
        self.costs_with_blocks();
        let ahead = self.block_movers_ahead(here, yaw);
        self.reachable = self.costs.plan(here, goal, &mut self.path)?;
        if !self.reachable && ahead {
            // no way round where the movers will be: the way through (the controller's safety
            // layer keeps clear of them)
            self.costs_with_blocks();
            self.reachable = self.costs.plan(here, goal, &mut self.path)?;
        }
        if !self.reachable && !self.blocks.is_empty() {
            self.blocks.clear();
            self.costs.update(&self.grid);
            self.reachable = self.costs.plan(here, goal, &mut self.path)?;
        }
        self.last_plan = Some(time);
        if self.reachable {
            self.failed_plans = 0;
        } else {
            self.failed_plans += 1;
            if self.failed_plans >= UNREACHABLE_PLANS {
                self.state = NavState::Unreachable;
            }
        }
        Ok(())
    }

    /// The costs from the map with the keep-out discs in force closed.
    fn costs_with_blocks(&mut self) {
        self.costs.update(&self.grid);
        for b in &self.blocks {
            self.costs.block(b.centre, b.radius);
        }
    }

    /// Closes in the costs where each moving mover will be over the next
    /// [`MOVER_PLAN_HORIZON`] (keeping its velocity; sampled every [`MOVER_PLAN_STEP`]), its
    /// disc grown by the costs' inscribed radius, but for the discs that reach the robot at
    /// `here` (world frame, heading `yaw`: the movers are in the robot frame). Returns whether
    /// it closed any.
    fn block_movers_ahead(&mut self, here: [f64; 2], yaw: f64) -> bool {
        let inscribed = self.costs.config().inscribed;
        let (s, c) = yaw.sin_cos();
        let world = |p: [f64; 2]| [here[0] + c * p[0] - s * p[1], here[1] + s * p[0] + c * p[1]];
        let steps = (MOVER_PLAN_HORIZON / MOVER_PLAN_STEP).round() as usize;
        let mut any = false;
        for m in &self.movers {
            if m.velocity[0].hypot(m.velocity[1]) < MOVER_PLAN_SPEED {
                continue;
            }
            let radius = m.radius + inscribed;
            for k in 0..=steps {
                let t = k as f64 * MOVER_PLAN_STEP;
                let p = [
                    m.center[0] + m.velocity[0] * t,
                    m.center[1] + m.velocity[1] * t,
                ];
                if p[0].hypot(p[1]) <= radius + self.config.resolution {
                    continue; // the robot's own place stays open
                }
                self.costs.block(world(p), radius);
                any = true;
            }
        }
        any
    }

    /// A recovery (the robot has not moved for [`super::recovery::STUCK_TIME`]): give up after
    /// [`MAX_RECOVERIES`] without progress; else close the tightest place of the path ahead
    /// with a keep-out disc, clear the map near the robot (the next scans fill in what is
    /// really there) and back off. Returns whether to replan now.
    fn recover(&mut self, here: [f64; 2], time: f64) -> bool {
        self.recoveries += 1;
        self.monitor.recoveries += 1;
        if self.monitor.recoveries > MAX_RECOVERIES {
            self.state = NavState::Stuck;
            return false;
        }
        // every other recovery tries the passage once more, squeezed; the next closes it
        if self.config.squeeze < 1.0 && self.monitor.recoveries % 2 == 1 {
            self.squeeze_from = Some(here);
        } else {
            self.squeeze_from = None;
            if let Some(b) = self.tightest_ahead(here, time) {
                self.blocks.push(b);
            }
        }
        // (`here` is finite and the radius positive, so this cannot fail)
        let _ = self.grid.clear_around(here[0], here[1], self.clear_radius);
        if let Some(t) = self.monitor.backoff_target(here) {
            self.backoff = Some((t, time + BACKOFF_TIME));
            self.state = NavState::BackingOff;
        }
        true
    }

    /// The keep-out disc for the tightest place of the path within two look-aheads of the
    /// robot (its costliest point, at least a fifth of a metre ahead): a disc twice as wide as
    /// the lethal-free room left there, so that the passage is closed. `None` without a path.
    fn tightest_ahead(&self, here: [f64; 2], time: f64) -> Option<Block> {
        if self.path.is_empty() {
            return None;
        }
        let step = self.config.resolution;
        let reach = 2.0 * self.config.lookahead;
        let inscribed = self.costs.config().inscribed;
        let mut best: Option<([f64; 2], f64)> = None;
        let mut l = 0.2f64.min(reach);
        while l <= reach + 1e-9 {
            let p = carrot(&self.path, here, l)?;
            let d = self.costs.clearance_at(p[0], p[1]).unwrap_or(f64::INFINITY);
            if best.is_none_or(|(_, bd)| d < bd) {
                best = Some((p, d));
            }
            l += step;
        }
        let (centre, d) = best?;
        let room = if d.is_finite() { d - inscribed } else { 0.0 };
        let radius = (2.0 * room.max(0.0) + 2.0 * step).clamp(2.0 * step, 0.6);
        Some(Block {
            centre,
            radius,
            until: time + BLOCK_TIME,
        })
    }

    /// Whether a cell of the current path (sampled every half cell) is now occupied.
    fn blocked(&self) -> bool {
        let step = 0.5 * self.config.resolution;
        self.path.windows(2).any(|w| {
            let (a, b) = (w[0], w[1]);
            let len = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
            let n = (len / step).ceil().max(1.0) as usize;
            (0..=n).any(|k| {
                let f = k as f64 / n as f64;
                self.grid
                    .is_occupied(a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]))
            })
        })
    }
}
