//! The controller: one cycle of translational and rotational inference (paper section 3;
//! `docs/ALGORITHM.md`).
//!
//! All buffers live in the [`Controller`]; once warm (after a step with at least as many
//! points), a step allocates nothing.

use crate::angle::{atan2_fast_points, wrap, ATAN2_FAST_ERROR};
use crate::distance::{self, hypot};
use crate::error::{finite, non_negative, Error, Result};
use crate::footprint::{Circle, Footprint, FootprintTables};
use crate::gaps::{is_movable, Gap, GapFinder, Runs};
use crate::grid::DirectionGrid;
use crate::params::{Mode, Params};
use crate::safety::{self, Governor, SafetyConfig, SafetyReport};
use crate::scan::{validate_points, BeamTrig, LaserScan};
use crate::{rotational, translational};
use std::f64::consts::{FRAC_PI_2, PI};

mod evade;
mod stages;
#[cfg(test)]
mod tests;

use stages::*;

/// D6: the shortest free travel that counts as fully free \[m\].
const MIN_HORIZON: f64 = 0.3;

/// D10: points closer than `d_s` by less than this \[m\] do not close the gate.
const GATE_TOLERANCE: f64 = 0.03;
/// D10: time \[s\] a turn needs beyond `|turn| / omega_max` (acceleration, settling).
const TURN_SETTLE: f64 = 0.7;
/// D10: extra distance \[m\] kept before a deferred turn starts.
const LEAD_MARGIN: f64 = 0.1;
/// Guided by a path ([`Controller::step_scan_facing`]): a movable gap steers the translation
/// (D5) only when it lies within this of the direction the path goes on \[rad\] (20 deg).
const SUBGOAL_AGREEMENT: f64 = 20.0 * PI / 180.0;

/// D9: the dead band holds while the translation runs at least this share of the speed the goal
/// MF allows (`v_max min(1, |P_G| / t_l_th)`, eq. 6); slower, the obstacles hold the robot back
/// and a small alignment turn may be what lets it through.
const DEAD_BAND_PACE: f64 = 0.5;

/// D5: a gap at most this much \[m\] wider than the robot needs is led through on its line.
const TIGHT_SLACK: f64 = 0.3;

/// D8: spacing of the virtual points across a gap the robot cannot pass \[m\].
pub const VIRTUAL_SPACING: f64 = 0.05;

/// The command of one cycle (`docs/ALGORITHM.md`, "Command and explain()"). Robot frame, SI units.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Command {
    /// Forward velocity \[m/s\].
    pub vx: f64,
    /// Leftward velocity \[m/s\].
    pub vy: f64,
    /// Turn rate, CCW positive \[rad/s\] (eq. 21).
    pub omega: f64,
    /// Travel direction `phi_out` \[rad\] (eq. 8).
    pub heading: f64,
    /// Speed `v_out` \[m/s\] (eq. 9).
    pub speed: f64,
    /// Rotation `phi_ori` \[rad\] (eq. 20).
    pub turn: f64,
    /// Whether the gate was open (the robot could face the goal and move; no rotational
    /// obstacle MF was built).
    pub gate_open: bool,
    /// Number of movable gaps (eq. 11) found this cycle (0 when the gate is open).
    pub gaps: usize,
    /// What the safety layer did (`vx`, `vy`, `omega` are its output; `heading`, `speed` and
    /// `turn` stay the fuzzy inference's).
    pub safety: SafetyReport,
}

/// Every membership function of the last cycle, on the direction grid (`docs/ALGORITHM.md`,
/// "Command and explain()").
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Memberships {
    /// Translational obstacle MF (eq. 3, 4).
    pub t_mu_o: Vec<f64>,
    /// Translational goal MF (eq. 5, 6).
    pub t_mu_g: Vec<f64>,
    /// Translational mix (eq. 7).
    pub t_mu_mix: Vec<f64>,
    /// Max of the gap MFs (eq. 12-14); zero when the gate is open.
    pub r_mu_m: Vec<f64>,
    /// Environment MF (eq. 15); zero when the gate is open.
    pub r_mu_e: Vec<f64>,
    /// Rotational obstacle MF (eq. 16); zero when the gate is open.
    pub r_mu_o: Vec<f64>,
    /// Rotational goal MF (eq. 17, 18).
    pub r_mu_g: Vec<f64>,
    /// Rotational mix (eq. 19).
    pub r_mu_mix: Vec<f64>,
    /// Environment width `w_E(theta)` (eq. 15); zero when the gate is open.
    pub w_e: Vec<f64>,
    /// The D5 waypoint (robot frame) the translation steered for, if one was used.
    pub waypoint: Option<[f64; 2]>,
}

impl Memberships {
    fn resize(&mut self, n: usize) {
        for v in [
            &mut self.t_mu_o,
            &mut self.t_mu_g,
            &mut self.t_mu_mix,
            &mut self.r_mu_m,
            &mut self.r_mu_e,
            &mut self.r_mu_o,
            &mut self.r_mu_g,
            &mut self.r_mu_mix,
            &mut self.w_e,
        ] {
            v.clear();
            v.resize(n, 0.0);
        }
    }
}

/// The reactive controller.
#[derive(Debug, Clone)]
pub struct Controller {
    params: Params,
    /// The parameters the fuzzy rules read: `params` with the `d_s` of
    /// [`Controller::set_rules_safe_distance`] (the configured one unless squeezed).
    rules: Params,
    footprint: Footprint,
    grid: DirectionGrid,
    tables: FootprintTables,
    mf: Memberships,
    // per-cycle buffers
    pts: Vec<[f64; 2]>,
    /// `|P|` of each of `pts` (+inf for a point beyond both thresholds, see `select_points`).
    pts_d: Vec<f64>,
    /// The points of the translation (`near_tv`) as near-linear runs (departure D1).
    runs: Runs,
    /// Per-bin scratch of the sweeps.
    scratch: Vec<f64>,
    /// `[cos, sin]` of each beam of the last scan layout (see [`Controller::step_scan`]).
    beam_trig: BeamTrig,
    order: Vec<(f64, u32)>,
    /// The sort keys' angle estimates of `step`'s points.
    keys: Vec<f64>,
    /// D1's (run, circle) pairs in the order of their contact bounds.
    travel_pairs: Vec<(f64, u32, u32)>,
    /// D7's values of the committed side (scratch).
    sided: Vec<f64>,
    /// `(|P|, P)` of the points of the translation: the scan points within `t_l_th`
    /// (`near_tv[..n_real]`, in angular order), then D8's virtual points.
    near_tv: Vec<(f64, [f64; 2])>,
    /// How many of `near_tv` are scan points.
    n_real: usize,
    /// The points within `r_l_th` when it differs from `t_l_th` (else `near_tv[..n_real]`
    /// holds them).
    near_r: Vec<(f64, [f64; 2])>,
    ring: Vec<[f64; 2]>,
    rotated: Vec<Circle>,
    gap_finder: GapFinder,
    gaps: Vec<Gap>,
    movable: Vec<Gap>,
    grades: Vec<f64>,
    /// Buffers of the interval minima of eq. 4 and eq. 15.
    minimum: translational::MinimumScratch,
    /// Free distance `D(alpha)` of eq. 15 on the grid.
    free: Vec<f64>,
    /// Whether this cycle's scan is dense (the runs serve eq. 4 and eq. 15 too).
    dense: bool,
    /// Tests: never take the runs for eq. 4 and 15 (to compare both ways).
    #[cfg(test)]
    force_sparse: bool,
    // memory of the default mode (D7): the last heading relative to the target direction, and
    // the committed side; unused in paper mode
    last_heading: Option<f64>,
    side: i8,
    // the safety layer
    safety: SafetyConfig,
    governor: Governor,
    /// The last command sent (the present velocity when none is given).
    last_cmd: [f64; 3],
    /// D12's escape under way (`evade::plan_escape`).
    escape: Option<evade::Escape>,
    /// Scratch: the safety points without the movers' returns (D12).
    unmoved: Vec<[f64; 2]>,
    /// Every few of the scan's points that no mover holds: the walls D12's escape is followed
    /// against, made once a mover is in the command's way (an escape under way reads them).
    still: Vec<[f64; 2]>,
    /// D11: the raw scan's points (the safety layer's) while `pts` holds the median-filtered
    /// ones (the fuzzy part's); `raw_pts_in_use` says whether this cycle filtered.
    raw_pts: Vec<[f64; 2]>,
    raw_pts_in_use: bool,
    /// D11 scratch: the filtered ranges.
    median_ranges: Vec<f64>,
}

impl Controller {
    /// A controller for `footprint` with `params`; errors name the offending parameter.
    pub fn new(footprint: Footprint, params: Params) -> Result<Self> {
        params.validate()?;
        let grid = DirectionGrid::new(params.directions)?;
        let tables = footprint.tables(&grid);
        params.validate_for(tables.contour_max)?;
        let mut mf = Memberships::default();
        mf.resize(grid.len());
        let rotated = footprint.circles().to_vec();
        let safety = SafetyConfig::default();
        let governor = Governor::new(&footprint, governor_config(&safety, &params))?;
        Ok(Controller {
            params,
            rules: params,
            footprint,
            grid,
            tables,
            mf,
            pts: Vec::new(),
            pts_d: Vec::new(),
            runs: Runs::default(),
            scratch: Vec::new(),
            beam_trig: BeamTrig::default(),
            order: Vec::new(),
            keys: Vec::new(),
            travel_pairs: Vec::new(),
            sided: Vec::new(),
            near_tv: Vec::new(),
            n_real: 0,
            near_r: Vec::new(),
            ring: Vec::new(),
            rotated,
            gap_finder: GapFinder::default(),
            gaps: Vec::new(),
            movable: Vec::new(),
            grades: Vec::new(),
            minimum: translational::MinimumScratch::default(),
            free: Vec::new(),
            dense: false,
            #[cfg(test)]
            force_sparse: false,
            raw_pts: Vec::new(),
            raw_pts_in_use: false,
            median_ranges: Vec::new(),
            last_heading: None,
            side: 0,
            safety,
            governor,
            last_cmd: [0.0; 3],
            escape: None,
            unmoved: Vec::new(),
            still: Vec::new(),
        })
    }

    /// A controller with the given safety stages (see [`SafetyConfig`]).
    pub fn with_safety(footprint: Footprint, params: Params, safety: SafetyConfig) -> Result<Self> {
        let mut c = Controller::new(footprint, params)?;
        c.set_safety(safety)?;
        Ok(c)
    }

    /// Replace the safety stages and their settings (limits, governor). Errors name the field.
    pub fn set_safety(&mut self, safety: SafetyConfig) -> Result<()> {
        self.governor
            .set_config(governor_config(&safety, &self.params))?;
        self.safety = safety;
        Ok(())
    }

    /// The safety stages in force.
    pub fn safety(&self) -> &SafetyConfig {
        &self.safety
    }

    /// How often and how much the governor intervened since the controller was made or reset.
    pub fn interventions(&self) -> safety::Interventions {
        self.governor.stats()
    }

    /// Forget the memory of past cycles (departure D7's last heading). Paper mode has none.
    pub fn reset(&mut self) {
        self.last_heading = None;
        self.side = 0;
        self.last_cmd = [0.0; 3];
        self.escape = None;
        self.governor.reset();
    }

    /// Have the fuzzy rules (eq. 3-21 and the default mode's departures) keep `safe_distance`
    /// \[m\] instead of the configured `d_s` (`None`: the configured one again), for a robot
    /// that must squeeze through a passage narrower than `w + 2 d_s` (the navigation layer's
    /// recovery, [`crate::nav::Navigator::rules_safe_distance`]). The safety layer (braking
    /// bound, governor) keeps the configured `d_s` whatever this is, and [`Controller::params`]
    /// still gives it. Errors: `safe_distance` not finite, negative or above the configured
    /// `d_s` (named).
    pub fn set_rules_safe_distance(&mut self, safe_distance: Option<f64>) -> Result<()> {
        let configured = self.params.safe_distance;
        let d = match safe_distance {
            None => configured,
            Some(d) => {
                finite("safe_distance", d)?;
                non_negative("safe_distance", d)?;
                if d > configured {
                    return Err(Error::invalid(
                        "safe_distance",
                        format!("must be at most the configured d_s ({configured} m), got {d}"),
                    ));
                }
                d
            }
        };
        self.rules.safe_distance = d;
        Ok(())
    }

    /// The `d_s` the fuzzy rules keep \[m\] (see [`Controller::set_rules_safe_distance`]).
    pub fn rules_safe_distance(&self) -> f64 {
        self.rules.safe_distance
    }

    /// The parameters.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// The footprint in use.
    pub fn footprint(&self) -> &Footprint {
        &self.footprint
    }

    /// The direction grid.
    pub fn grid(&self) -> &DirectionGrid {
        &self.grid
    }

    /// `l_R`, `w_R` tables and derived values of the current footprint.
    pub fn tables(&self) -> &FootprintTables {
        &self.tables
    }

    /// The membership functions of the last step.
    pub fn memberships(&self) -> &Memberships {
        &self.mf
    }

    /// The movable gaps of the last step (empty when the gate was open).
    pub fn movable_gaps(&self) -> &[Gap] {
        &self.movable
    }

    /// Replace the footprint (arms that move while driving). O(N circles), no allocation when
    /// the circle count does not grow. Errors if `t_threshold` becomes too small for it.
    pub fn set_footprint(&mut self, footprint: &Footprint) -> Result<()> {
        let mut tables = std::mem::take(&mut self.tables);
        tables.update(footprint, &self.grid);
        if let Err(e) = self.params.validate_for(tables.contour_max) {
            self.tables.update(&self.footprint, &self.grid);
            return Err(e);
        }
        self.governor.set_footprint(footprint)?;
        self.tables = tables;
        self.footprint.assign(footprint);
        self.rotated.clear();
        self.rotated.extend_from_slice(footprint.circles());
        Ok(())
    }

    /// Move one arm of the current footprint (see [`Footprint::set_arm_angle`]). No allocation.
    pub fn set_arm_angle(&mut self, index: usize, angle: f64) -> Result<()> {
        let old = self.footprint.arms().get(index).map(|a| a.angle);
        self.footprint.set_arm_angle(index, angle)?;
        self.tables.update(&self.footprint, &self.grid);
        if let Err(e) = self.params.validate_for(self.tables.contour_max) {
            if let Some(a) = old {
                self.footprint.set_arm_angle(index, a)?;
                self.tables.update(&self.footprint, &self.grid);
            }
            return Err(e);
        }
        self.governor.set_footprint(&self.footprint)?;
        Ok(())
    }

    /// One cycle for an obstacle point array (robot frame) and a goal (robot frame), assuming a
    /// full-circle scan. See [`Controller::step_points`].
    pub fn step(&mut self, points: &[[f64; 2]], goal: [f64; 2]) -> Result<Command> {
        self.step_points(points, goal, true)
    }

    /// One cycle for an obstacle point array. Points are put in `atan2` order (ties by range);
    /// `full_circle` says whether the sequence is cyclic for the gap search.
    /// Errors: a non-finite point (`points`) or goal (`goal`).
    pub fn step_points(
        &mut self,
        points: &[[f64; 2]],
        goal: [f64; 2],
        full_circle: bool,
    ) -> Result<Command> {
        self.step_points_moving(points, goal, full_circle, None)
    }

    /// [`Controller::step_points`] with the base's present velocity `(vx, vy, omega)` (robot
    /// frame, m/s and rad/s); `None`: unknown, the last command is taken for it. Errors also
    /// name a non-finite `velocity`.
    pub fn step_points_moving(
        &mut self,
        points: &[[f64; 2]],
        goal: [f64; 2],
        full_circle: bool,
        velocity: Option<[f64; 3]>,
    ) -> Result<Command> {
        validate_points(points)?;
        check_goal(goal)?;
        check_velocity(velocity)?;
        angular_order(points, &mut self.keys, &mut self.order, &mut self.pts);
        self.raw_pts_in_use = false;
        let cmd = self.cycle(goal, full_circle);
        self.secure(cmd, None, velocity)
    }

    /// One cycle for a LaserScan-style polar scan, read as REP 117 does (see
    /// [`LaserScan::ranges`]); the gap search is cyclic when the beams cover the full circle.
    pub fn step_scan(&mut self, scan: &LaserScan, goal: [f64; 2]) -> Result<Command> {
        self.step_scan_moving(scan, goal, None)
    }

    /// [`Controller::step_scan`] with the base's present velocity `(vx, vy, omega)` (robot
    /// frame, m/s and rad/s); `None`: unknown, the last command is taken for it. Errors also
    /// name a non-finite `velocity`.
    pub fn step_scan_moving(
        &mut self,
        scan: &LaserScan,
        goal: [f64; 2],
        velocity: Option<[f64; 3]>,
    ) -> Result<Command> {
        scan.validate()?;
        check_goal(goal)?;
        check_velocity(velocity)?;
        self.scan_points(scan);
        let cmd = self.cycle(goal, scan.is_full_circle());
        self.secure(cmd, Some(scan), velocity)
    }

    /// [`Controller::step_scan_moving`] toward an intermediate `target` (robot frame \[m\]; a
    /// navigation layer's carrot) on the way to a goal `distance` \[m\] away along the way
    /// (clamped to at least `|target|`): the goal MF points at the target, and the target bounds
    /// the D6 horizon, but the MF's height (eq. 6, `min(1, distance / t_l_th)`) is that of
    /// the whole way, so the robot does not slow down for a carrot that is near only because
    /// the way turns. `distance = |target|` is [`Controller::step_scan_moving`]. Errors also
    /// name a NaN or negative `distance`.
    pub fn step_scan_toward(
        &mut self,
        scan: &LaserScan,
        target: [f64; 2],
        distance: f64,
        velocity: Option<[f64; 3]>,
    ) -> Result<Command> {
        self.step_scan_facing(scan, target, target, distance, velocity)
    }

    /// As [`Controller::step_scan_toward`], with the rotational part (eq. 10-21: the gate, the
    /// gap grades, the goal-facing turn, D10) facing `facing` (robot frame \[m\]: where a
    /// path goes on beyond the target, [`crate::nav::Guidance::ahead`]) instead of the target,
    /// and a gap subgoal (D5) kept only within 20 deg of that direction (`docs/ALGORITHM.md`,
    /// "Navigation"). `facing == target` is [`Controller::step_scan_toward`], bit for bit.
    /// Errors: as [`Controller::step_scan_toward`], and a non-finite `facing` (named).
    pub fn step_scan_facing(
        &mut self,
        scan: &LaserScan,
        target: [f64; 2],
        facing: [f64; 2],
        distance: f64,
        velocity: Option<[f64; 3]>,
    ) -> Result<Command> {
        scan.validate()?;
        check_goal(target)?;
        if !(facing[0].is_finite() && facing[1].is_finite()) {
            return Err(Error::invalid(
                "facing",
                format!("must be finite, got ({}, {})", facing[0], facing[1]),
            ));
        }
        check_velocity(velocity)?;
        if distance.is_nan() || distance < 0.0 {
            return Err(Error::invalid(
                "distance",
                format!("must be >= 0 m (may be inf), got {distance}"),
            ));
        }
        self.scan_points(scan);
        let cmd = self.cycle_toward(target, facing, distance, scan.is_full_circle());
        self.secure(cmd, Some(scan), velocity)
    }

    /// The safety layer after the fuzzy command (see [`crate::safety`]): braking bound, dynamic
    /// window (default mode), governor, each as [`SafetyConfig`] says.
    fn secure(
        &mut self,
        mut cmd: Command,
        scan: Option<&LaserScan>,
        velocity: Option<[f64; 3]>,
    ) -> Result<Command> {
        let sf = self.safety;
        if !sf.any() {
            return Ok(cmd);
        }
        let lim = sf.settings.limits;
        let v0 = velocity.unwrap_or(self.last_cmd);
        let mut report = SafetyReport::default();
        let mut u = [cmd.vx, cmd.vy, cmd.omega];
        if self.params.active_departures().evade && !self.governor.movers().is_empty() {
            // D12's escape: a translation that would meet a mover is replaced by a manoeuvre
            // that does not, from the base's velocity, heading held or turned
            let turning = evade::Turning {
                omega0: v0[2],
                alpha_max: lim.alpha_max,
                omega_max: self.params.omega_max,
            };
            let mut still = std::mem::take(&mut self.still);
            let plan = evade::plan_escape(
                self.footprint.circles(),
                self.governor.movers(),
                (
                    safety_points(&self.pts, &self.raw_pts, self.raw_pts_in_use),
                    &mut still,
                    sf.braking.then_some((lim, lim.dt + sf.settings.latency)),
                ),
                self.params.safe_distance,
                [v0[0], v0[1]],
                [u[0], u[1]],
                lim.a_max,
                self.params.v_max,
                Some(turning),
                self.escape,
            );
            self.still = still;
            self.escape = plan;
            if let Some(e) = plan {
                let w = e.command([v0[0], v0[1]], self.params.v_max, lim.a_max * lim.dt);
                u = [w[0], w[1], e.turn_rate(&turning)];
            }
        } else {
            self.escape = None;
        }
        if sf.braking {
            let speed = hypot(u[0], u[1]);
            if speed > 0.0 {
                let dir = [u[0] / speed, u[1] / speed];
                let circles = self.footprint.circles();
                // beyond what stopping from the fastest allowed speed needs, the bound does not
                // bind: points farther than that are left out
                let latency = lim.dt + sf.settings.latency;
                let needed = self.params.safe_distance
                    + lim.stopping_distance(self.params.v_max.max(speed), latency);
                let mut free = safety::free_distance(circles, self.safety_points(), dir, needed);
                if let Some(s) = scan {
                    // nothing is known beyond the sensor's range
                    let front = circles
                        .iter()
                        .map(|c| c.center[0] * dir[0] + c.center[1] * dir[1] + c.radius)
                        .fold(0.0, f64::max);
                    free = free.min(s.range_max - front);
                }
                let limit = lim.braking_speed(free - self.params.safe_distance, latency);
                report.speed_limit = limit;
                if speed > limit {
                    u[0] *= limit / speed;
                    u[1] *= limit / speed;
                }
            }
        }
        if sf.window && self.params.mode == Mode::Default {
            u = lim.window(v0, u);
        }
        if sf.governor {
            let points = safety_points(&self.pts, &self.raw_pts, self.raw_pts_in_use);
            // D12: an escape keeps clear of the movers; the governor checks it against the rest,
            // and still against a mover's returns already within its kept clearance (motion
            // into those it never allows)
            let trusted = self.escape.is_some();
            let g = if trusted {
                let movers = self.governor.movers();
                let keep = self.governor.config().keep();
                let circles = self.footprint.circles();
                let mut kept = std::mem::take(&mut self.unmoved);
                kept.clear();
                kept.extend(points.iter().copied().filter(|&p| {
                    !movers
                        .iter()
                        .any(|m| m.holds(p, crate::nav::MOVER_MAP_MARGIN))
                        || circles.iter().any(|c| {
                            hypot(p[0] - c.center[0], p[1] - c.center[1]) - c.radius < keep
                        })
                }));
                // the escape followed its walls sliding along them: should the governor cut
                // it, the same without its part towards the nearest still point too
                let slide = slide_along(circles, &self.still, u);
                let g = self
                    .governor
                    .govern_prepared(scan, &kept, u, Some(v0), (true, slide));
                self.unmoved = kept;
                g?
            } else {
                self.governor
                    .govern_prepared(scan, points, u, Some(v0), (false, None))?
            };
            u = [g.vx, g.vy, g.omega];
            report.scale = g.scale;
            report.intervention = g.intervention;
            report.clearance = g.clearance;
        }
        // (the escape under way, one cycle on)
        self.escape = self.escape.map(|e| e.advanced(lim.dt, u[2] * lim.dt));
        report.escaping = self.escape.is_some();
        cmd.vx = u[0];
        cmd.vy = u[1];
        cmd.omega = u[2];
        cmd.safety = report;
        self.last_cmd = u;
        Ok(cmd)
    }

    /// Bodies that move (robot frame, [`crate::safety::Mover`]: tracked people) for the
    /// governor to keep clear of where each will be over the stopping trajectory
    /// ([`Governor::set_movers`]), from the next cycle on until set again. Errors: as there
    /// (`movers`).
    pub fn set_movers(&mut self, movers: &[crate::safety::Mover]) -> Result<()> {
        self.governor.set_movers(movers)
    }

    /// `scan.points_into(&mut self.pts)` with the beams' sines and cosines kept from one call to
    /// the next while the layout stays (see [`BeamTrig`]). With D11, `pts` gets the points of
    /// the median-filtered ranges and `raw_pts` those of the scan.
    #[inline(never)]
    fn scan_points(&mut self, scan: &LaserScan) {
        self.raw_pts_in_use = self.params.active_departures().range_median;
        if !self.raw_pts_in_use {
            self.beam_trig.points(scan, &mut self.pts);
            return;
        }
        self.beam_trig.points(scan, &mut self.raw_pts);
        let raise = self.median_raise();
        scan.median_ranges_into(raise, &mut self.median_ranges);
        let filtered = LaserScan {
            ranges: &self.median_ranges,
            ..*scan
        };
        self.beam_trig.points(&filtered, &mut self.pts);
    }

    /// D11: how far \[m\] a lone short beam may be raised: the rules' `d_s` less the governor's
    /// `d_s / 2 + margin` (`d_s / 2 - margin` unless squeezed), so that the fuzzy part's `d_s`
    /// from the filtered points still keeps the governor's `d_s / 2 + margin` from the raw ones,
    /// and the two never disagree about a passage.
    pub(crate) fn median_raise(&self) -> f64 {
        (self.rules.safe_distance - 0.5 * self.params.safe_distance - self.safety.settings.margin)
            .max(0.0)
    }

    /// The points the safety layer reads: the raw scan's (see [`Controller::scan_points`]).
    fn safety_points(&self) -> &[[f64; 2]] {
        safety_points(&self.pts, &self.raw_pts, self.raw_pts_in_use)
    }

    /// The inference proper on `self.pts` (angular order).
    fn cycle(&mut self, goal: [f64; 2], cyclic: bool) -> Command {
        self.cycle_toward(goal, goal, 0.0, cyclic)
    }

    /// The inference toward `goal` with the goal MF's height taken at `way` \[m\] when that is
    /// farther than the goal, the rotational part facing `facing`
    /// ([`Controller::step_scan_facing`]).
    #[inline(never)]
    fn cycle_toward(
        &mut self,
        goal: [f64; 2],
        facing: [f64; 2],
        way: f64,
        cyclic: bool,
    ) -> Command {
        let p = self.rules;
        let dep = p.active_departures();
        let goal_dist = hypot(goal[0], goal[1]);
        let height_dist = if goal_dist > 0.0 {
            goal_dist.max(way)
        } else {
            0.0
        };
        let phi_g = if goal_dist > 0.0 {
            goal[1].atan2(goal[0])
        } else {
            0.0
        };
        self.select_points(&p);
        // eq. 10, 11: segmentation and gaps (used by D8 always, by the rotation when the gate
        // is closed)
        self.gap_finder
            .find_gaps(&self.ring, cyclic, p.safe_distance, &mut self.gaps);
        self.close_gaps();

        // ---- rotational inference first (eq. 10-20): its gaps may steer the translation (D5)
        let phi_f = if facing == goal || hypot(facing[0], facing[1]) == 0.0 {
            phi_g
        } else {
            facing[1].atan2(facing[0])
        };
        let (open, mut turn, mut subgoal) = self.rotational(facing, phi_f);
        let mut deferred = false;
        if dep.just_in_time && !open && p.rotation {
            // D10: turn only once the goal-facing footprint is within the distance the turn needs
            let (gs, gc) = phi_f.sin_cos();
            let block = first_contact(&self.rotated, &self.near_tv, p.safe_distance, gc, gs);
            let lead = p.v_max * (turn.abs() / p.omega_max + TURN_SETTLE) + LEAD_MARGIN;
            if block > lead {
                deferred = true;
                turn = 0.0;
                subgoal = None;
            }
        }

        // ---- translational (eq. 3-9)
        let subgoal = subgoal.filter(|_| dep.gap_subgoal);
        // guided by a path (facing != goal): a gap steers the translation only where the path
        // goes, not to a passage the planner did not choose
        let subgoal = if facing != goal {
            subgoal.filter(|g| wrap(g[1].atan2(g[0]) - phi_f).abs() <= SUBGOAL_AGREEMENT)
        } else {
            subgoal
        };
        // D12: out of the lane of a mover that would walk into the robot standing where it is
        let subgoal = if dep.evade && !self.governor.movers().is_empty() {
            evade::evade_target(
                self.footprint.circles(),
                self.governor.movers(),
                p.safe_distance,
                goal,
            )
            .or(subgoal)
        } else {
            subgoal
        };
        self.mf.waypoint = subgoal;
        let (phi_t, reach_t) = match subgoal {
            Some(g) => (g[1].atan2(g[0]), hypot(g[0], g[1])),
            None => (phi_g, goal_dist),
        };
        let (heading, v_out) = self.translational(height_dist, phi_t, reach_t);

        // ---- turn rate (eq. 21) and the rotation check (D4)
        let mut omega = 0.0;
        if p.rotation {
            let saturation = if dep.fast_turn { p.turn_saturation } else { PI };
            omega = rotational::turn_rate(turn, p.omega_max, saturation);
            if deferred
                || (dep.dead_band
                    && open
                    && turn.abs() < p.dead_band
                    && v_out
                        >= DEAD_BAND_PACE
                            * p.v_max
                            * translational::goal_height(height_dist, p.t_threshold))
            {
                // D9: nothing to avoid, the translation free to run and the front nearly facing
                // the goal: do not turn
                omega = 0.0;
            }
            if dep.rotation_check && omega != 0.0 {
                let (hs, hc) = heading.sin_cos();
                omega *= rotational::safe_turn_scale_runs(
                    self.footprint.circles(),
                    &self.runs,
                    self.tables.contour_max,
                    [v_out * hc, v_out * hs],
                    omega,
                    p.check_horizon,
                    p.safe_distance,
                );
            }
        }

        if goal_dist == 0.0 {
            // at the goal the command is zero
            return Command {
                heading,
                gate_open: open,
                gaps: self.movable.len(),
                ..Command::default()
            };
        }
        let (hs, hc) = heading.sin_cos();
        Command {
            vx: v_out * hc,
            vy: v_out * hs,
            omega,
            heading,
            speed: v_out,
            turn,
            gate_open: open,
            gaps: self.movable.len(),
            safety: SafetyReport::default(),
        }
    }
}
/// The governor's settings for a controller: its `d_s`.
fn governor_config(safety: &SafetyConfig, params: &Params) -> safety::GovernorConfig {
    safety::GovernorConfig {
        safe_distance: params.safe_distance,
        ..safety.settings
    }
}

/// The safety layer's points: `raw` when this cycle's fuzzy part read filtered ones (D11).
fn safety_points<'a>(pts: &'a [[f64; 2]], raw: &'a [[f64; 2]], raw_in_use: bool) -> &'a [[f64; 2]] {
    if raw_in_use {
        raw
    } else {
        pts
    }
}

/// D12: `u` without its translation's part towards the still point nearest the footprint
/// (robot frame), or `None` when it moves none towards it.
fn slide_along(circles: &[Circle], still: &[[f64; 2]], u: [f64; 3]) -> Option<[f64; 3]> {
    let (_, n) = evade::nearest_point(circles, still);
    let into = u[0] * n[0] + u[1] * n[1];
    (into > 0.0).then(|| [u[0] - into * n[0], u[1] - into * n[1], u[2]])
}

fn check_velocity(velocity: Option<[f64; 3]>) -> Result<()> {
    match velocity {
        Some(v) => safety::check_velocity("velocity", v),
        None => Ok(()),
    }
}

fn check_goal(goal: [f64; 2]) -> Result<()> {
    finite("goal", goal[0])
        .and_then(|_| finite("goal", goal[1]))
        .map(|_| ())
        .map_err(|_| {
            Error::invalid(
                "goal",
                format!("must be finite, got ({}, {})", goal[0], goal[1]),
            )
        })
}
