//! The controller: one cycle of translational and rotational inference (paper section 3;
//! `docs/ALGORITHM.md`).
//!
//! All buffers live in the [`Controller`]; once warm (after a step with at least as many
//! points), a step allocates nothing.

use crate::angle::{atan2_fast_points, ATAN2_FAST_ERROR};
use crate::distance::{self, hypot};
use crate::error::{finite, Error, Result};
use crate::footprint::{Circle, Footprint, FootprintTables};
use crate::gaps::{is_movable, Gap, GapFinder, Runs};
use crate::grid::DirectionGrid;
use crate::params::{Mode, Params};
use crate::safety::{self, Governor, SafetyConfig, SafetyReport};
use crate::scan::{validate_points, BeamTrig, LaserScan};
use crate::{rotational, translational};
use std::f64::consts::{FRAC_PI_2, PI};

/// D6: the shortest free travel that counts as fully free \[m\].
const MIN_HORIZON: f64 = 0.3;

/// D10: points closer than `d_s` by less than this \[m\] do not close the gate.
const GATE_TOLERANCE: f64 = 0.03;
/// D10: time \[s\] a turn needs beyond `|turn| / omega_max` (acceleration, settling).
const TURN_SETTLE: f64 = 0.7;
/// D10: extra distance \[m\] kept before a deferred turn starts.
const LEAD_MARGIN: f64 = 0.1;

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
            last_heading: None,
            side: 0,
            safety,
            governor,
            last_cmd: [0.0; 3],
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
        self.governor.reset();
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
                let mut free = safety::free_distance(circles, &self.pts, dir, needed);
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
            let g = self
                .governor
                .govern_prepared(scan, &self.pts, u, Some(v0))?;
            u = [g.vx, g.vy, g.omega];
            report.scale = g.scale;
            report.intervention = g.intervention;
            report.clearance = g.clearance;
        }
        cmd.vx = u[0];
        cmd.vy = u[1];
        cmd.omega = u[2];
        cmd.safety = report;
        self.last_cmd = u;
        Ok(cmd)
    }

    /// `scan.points_into(&mut self.pts)` with the beams' sines and cosines kept from one call to
    /// the next while the layout stays (see [`BeamTrig`]).
    #[inline(never)]
    fn scan_points(&mut self, scan: &LaserScan) {
        self.beam_trig.points(scan, &mut self.pts);
    }

    /// The inference proper on `self.pts` (angular order).
    #[inline(never)]
    fn cycle(&mut self, goal: [f64; 2], cyclic: bool) -> Command {
        let p = self.params;
        let dep = p.active_departures();
        let goal_dist = hypot(goal[0], goal[1]);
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
        let (open, mut turn, mut subgoal) = self.rotational(goal, phi_g);
        let mut deferred = false;
        if dep.just_in_time && !open && p.rotation {
            // D10: turn only once the goal-facing footprint is within the distance the turn needs
            let (gs, gc) = phi_g.sin_cos();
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
        self.mf.waypoint = subgoal;
        let (phi_t, reach_t) = match subgoal {
            Some(g) => (g[1].atan2(g[0]), hypot(g[0], g[1])),
            None => (phi_g, goal_dist),
        };
        let (heading, v_out) = self.translational(goal_dist, phi_t, reach_t);

        // ---- turn rate (eq. 21) and the rotation check (D4)
        let mut omega = 0.0;
        if p.rotation {
            let saturation = if dep.fast_turn { p.turn_saturation } else { PI };
            omega = rotational::turn_rate(turn, p.omega_max, saturation);
            if deferred || (dep.dead_band && open && turn.abs() < p.dead_band) {
                // D9: nothing to avoid and the front nearly faces the goal: do not turn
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

    /// Split the points by the thresholds (in angular order; `ring` for the segmentation) and
    /// decide whether the scan is dense (see [`translational::DENSE_POINTS_PER_BIN`]).
    #[inline(never)]
    fn select_points(&mut self, p: &Params) {
        let n = self.pts.len();
        // a point whose x^2 + y^2 (three roundings, relative error below 4e-16) exceeds
        // reach^2 by more than 1e-12 is beyond both thresholds (and so is its hypot, within an
        // ulp of the true range); only these comparisons read its range (here and in
        // close_gaps), so +inf stands for it
        let reach = p.t_threshold.max(p.r_threshold);
        let reach2 = reach * reach * (1.0 + 1e-12);
        grow(&mut self.pts_d, n, 0.0);
        distance::ranges_into(&self.pts, reach2, &mut self.pts_d[..n]);
        // the points are compacted into buffers that only grow, then cut to the kept length
        // (point by point without a branch, or four at a time where all four are kept)
        let (t_th, r_th) = (p.t_threshold, p.r_threshold);
        grow(&mut self.near_tv, n, (0.0, [0.0; 2]));
        grow(&mut self.ring, n, [0.0; 2]);
        self.near_r.clear();
        let (near_tv, ring) = (&mut self.near_tv[..n], &mut self.ring[..n]);
        let (mut n_t, mut n_r) = (0, 0);
        let pts_d = &self.pts_d[..n];
        if r_th == t_th {
            // (the default) `ring` holds the points of `near_tv`, and eq. 15 reads
            // `near_tv[..n_real]` (see `near_r`)
            // four at a time: along a scan the kept points come in long stretches
            let pts = &self.pts[..n];
            let (d4s, p4s) = (pts_d.chunks_exact(4), pts.chunks_exact(4));
            let (d_rest, p_rest) = (d4s.remainder(), p4s.remainder());
            for (d4, p4) in d4s.zip(p4s) {
                let keep = d4.iter().filter(|&&d| d < t_th).count();
                if keep == 4 {
                    for ((o, &d), &q) in near_tv[n_t..n_t + 4].iter_mut().zip(d4).zip(p4) {
                        *o = (d, q);
                    }
                    ring[n_t..n_t + 4].copy_from_slice(p4);
                    n_t += 4;
                } else if keep > 0 {
                    n_t = keep_within(d4, p4, t_th, near_tv, ring, n_t);
                }
            }
            n_t = keep_within(d_rest, p_rest, t_th, near_tv, ring, n_t);
            n_r = n_t;
        } else {
            grow(&mut self.near_r, n, (0.0, [0.0; 2]));
            let near_r = &mut self.near_r[..n];
            for (&q, &d) in self.pts.iter().zip(pts_d) {
                near_tv[n_t] = (d, q);
                ring[n_r] = q;
                near_r[n_r] = (d, q);
                n_t += (d < t_th) as usize;
                n_r += (d < r_th) as usize;
            }
            self.near_r.truncate(n_r);
        }
        self.pts_d.truncate(n);
        self.near_tv.truncate(n_t);
        self.ring.truncate(n_r);
        self.n_real = self.near_tv.len();
        self.dense = self.n_real >= translational::DENSE_POINTS_PER_BIN * self.grid.len();
        #[cfg(test)]
        if self.force_sparse {
            self.dense = false;
        }
    }

    /// Departure D8: the points the translation and the gate see: the real points within
    /// `t_l_th` plus, across every gap the robot cannot pass (eq. 11's test; with rotation off,
    /// its width against `w_R` along the gap's passage direction), virtual points every
    /// [`VIRTUAL_SPACING`] m, so that a narrow gap reads as a wall and the robot goes around
    /// instead of into it. Virtual points inside the robot's margin are left out.
    #[inline(never)]
    fn close_gaps(&mut self) {
        let p = self.params;
        let dep = p.active_departures();
        // (the virtual points go after the scan points of `select_points`)
        self.near_tv.truncate(self.n_real);
        self.runs.clear();
        // the runs serve D1 and D4, and eq. 4 and 15 in a dense scan
        let use_runs = self.dense || dep.travel_distance || (dep.rotation_check && p.rotation);
        if use_runs {
            // (the points within t_l_th, in scan order)
            self.runs.extend(&self.near_tv[..self.n_real]);
            self.runs.start_virtual();
        }
        if dep.close_gaps {
            let d_s = p.safe_distance;
            let t = &self.tables;
            let circles = self.footprint.circles();
            for g in &self.gaps {
                let need = if p.rotation {
                    t.w_min
                } else {
                    t.width[self.grid.nearest(g.passage_direction())]
                };
                if g.width > need + 2.0 * d_s {
                    continue;
                }
                let steps = (g.width / VIRTUAL_SPACING).ceil() as usize;
                let mut first = true;
                for i in 1..steps {
                    let f = i as f64 / steps as f64;
                    let q = [
                        g.a[0] + f * (g.b[0] - g.a[0]),
                        g.a[1] + f * (g.b[1] - g.a[1]),
                    ];
                    let d = hypot(q[0], q[1]);
                    let inside = circles
                        .iter()
                        .any(|c| hypot(q[0] - c.center[0], q[1] - c.center[1]) <= c.radius + d_s);
                    if d < p.t_threshold && !inside {
                        self.near_tv.push((d, q));
                        if use_runs {
                            self.runs.push(q, d, first);
                            first = false;
                        }
                    }
                }
            }
        }
        if use_runs {
            self.runs.build();
        }
    }

    /// Translational MFs (eq. 3-7) toward direction `phi_t` (a target `reach_t` away) and
    /// defuzzification (eq. 8, 9): returns `(phi_out, v_out)`.
    #[inline(never)]
    fn translational(&mut self, goal_dist: f64, phi_t: f64, reach_t: f64) -> (f64, f64) {
        let p = self.params;
        let circles = self.footprint.circles();
        let dep = p.active_departures();
        if dep.travel_distance {
            let horizon = if dep.target_horizon {
                reach_t.max(MIN_HORIZON)
            } else {
                f64::INFINITY
            };
            translational::obstacle_mf_travel_runs(
                &self.grid,
                &self.tables,
                circles,
                &self.runs,
                p.safe_distance,
                p.t_threshold,
                horizon,
                &mut self.scratch,
                &mut self.travel_pairs,
                &mut self.mf.t_mu_o,
            );
        } else {
            translational::nearest_in_windows_of(
                &self.grid,
                circles,
                p.safe_distance,
                &self.near_tv,
                self.dense.then_some(&self.runs),
                true,
                p.t_threshold,
                &mut self.minimum,
                &mut self.scratch,
            );
            translational::obstacle_mf_from_nearest(
                &self.tables,
                &self.scratch,
                p.safe_distance,
                p.t_threshold,
                &mut self.mf.t_mu_o,
            );
        }
        translational::goal_mf(
            &self.grid,
            goal_dist,
            phi_t,
            p.t_threshold,
            p.t_eta,
            &mut self.mf.t_mu_g,
        );
        let (k_out, v_out) = if dep.commit {
            translational::mix(&self.mf.t_mu_g, &self.mf.t_mu_o, &mut self.mf.t_mu_mix);
            // the kept heading is stored relative to the target direction, so it does not
            // drift with the robot's own rotation
            let prev = phi_t + self.last_heading.unwrap_or(0.0);
            let (k, side) = translational::committed_argmax_into(
                &self.grid,
                &self.mf.t_mu_mix,
                phi_t,
                prev,
                p.commit_band,
                self.side,
                &mut self.sided,
            );
            self.side = side;
            (k, self.mf.t_mu_mix[k] * p.v_max)
        } else {
            translational::mix_and_defuzzify(
                &self.grid,
                &self.mf.t_mu_g,
                &self.mf.t_mu_o,
                phi_t,
                p.v_max,
                None,
                &mut self.mf.t_mu_mix,
            )
        };
        let heading = self.grid.phi(k_out);
        self.last_heading = (v_out > 0.05 * p.v_max).then_some(crate::angle::wrap(heading - phi_t));
        (heading, v_out)
    }

    /// The gate and the rotational MFs (eq. 10-20). Returns `(gate open, phi_ori, gap centre)`;
    /// the gap centre is that of the movable gap whose MF decided `phi_ori`, if one did.
    #[inline(never)]
    fn rotational(&mut self, goal: [f64; 2], phi_g: f64) -> (bool, f64, Option<[f64; 2]>) {
        let p = self.params;
        let d_s = p.safe_distance;
        let dep = p.active_departures();
        let n = self.grid.len();
        let circles = self.footprint.circles();
        let (s, c) = phi_g.sin_cos();
        for (r, orig) in self.rotated.iter_mut().zip(circles) {
            r.center = [
                c * orig.center[0] - s * orig.center[1],
                s * orig.center[0] + c * orig.center[1],
            ];
            r.radius = orig.radius;
        }
        // D10: the gate ignores points the goal-facing footprint only grazes
        let d_gate = if dep.just_in_time {
            (d_s - GATE_TOLERANCE).max(0.0)
        } else {
            d_s
        };
        let open = rotational::gate_open(&self.rotated, &self.near_tv, phi_g, d_gate);
        self.movable.clear();
        self.grades.clear();
        if !p.rotation {
            for v in [
                &mut self.mf.r_mu_m,
                &mut self.mf.r_mu_e,
                &mut self.mf.r_mu_o,
                &mut self.mf.r_mu_g,
                &mut self.mf.r_mu_mix,
                &mut self.mf.w_e,
            ] {
                v.fill(0.0);
            }
            return (open, 0.0, None);
        }
        let t = &self.tables;
        let gmax = if open {
            self.mf.r_mu_m.fill(0.0);
            self.mf.r_mu_e.fill(0.0);
            self.mf.r_mu_o.fill(0.0);
            self.mf.w_e.fill(0.0);
            1.0
        } else {
            // eq. 11: movable gaps
            for g in &self.gaps {
                if is_movable(g, t.w_min, d_s) {
                    self.movable.push(*g);
                    self.grades
                        .push(rotational::gap_grade(g, goal, t.w_max, d_s));
                }
            }
            // eq. 12-14
            rotational::gap_mf(
                &self.grid,
                &self.movable,
                &self.grades,
                t.phi_star,
                dep.gap_normal,
                &mut self.mf.r_mu_m,
            );
            // eq. 15
            let h = t.w_min / 2.0 + d_s;
            let band = [Circle {
                center: [0.0, 0.0],
                radius: h,
            }];
            // the runs hold the real points within t_l_th only
            let runs = (self.dense && p.r_threshold <= p.t_threshold).then_some(&self.runs);
            translational::nearest_in_windows_of(
                &self.grid,
                &band,
                0.0,
                if p.r_threshold == p.t_threshold {
                    &self.near_tv[..self.n_real]
                } else {
                    &self.near_r
                },
                runs,
                false,
                p.r_threshold,
                &mut self.minimum,
                &mut self.free,
            );
            rotational::environment_width(&self.grid, &self.free, &mut self.mf.w_e);
            rotational::environment_mf(&self.grid, t, &self.mf.w_e, d_s, &mut self.mf.r_mu_e);
            // eq. 16
            let mf = &mut self.mf;
            for (((o, &m), &e), &phi) in mf
                .r_mu_o
                .iter_mut()
                .zip(&mf.r_mu_m)
                .zip(&mf.r_mu_e)
                .zip(self.grid.phis())
            {
                *o = m.max(e).min(rotational::fix_mf(phi));
            }
            // eq. 17
            rotational::goal_height(&self.grades, &self.mf.w_e, t.w_max, d_s)
        };
        // eq. 18-20
        rotational::goal_mf(&self.grid, gmax, phi_g, p.r_eta, &mut self.mf.r_mu_g);
        let k_ori = rotational::mix_and_defuzzify(
            &self.grid,
            &self.mf.r_mu_g,
            &self.mf.r_mu_o,
            &mut self.mf.r_mu_mix,
        );
        let turn = self.grid.phi(k_ori);
        // which gap decided the turn (its MF is the winning value at phi_ori)
        let mut subgoal = None;
        let m = self.mf.r_mu_m[k_ori];
        if !open && m > 0.0 && m >= self.mf.r_mu_g[k_ori] && m >= self.mf.r_mu_e[k_ori] {
            let norm = self.grades.iter().copied().fold(1.0f64, f64::max);
            let mut best = 0.0;
            let mut chosen = None;
            for (g, &mu) in self.movable.iter().zip(&self.grades) {
                let v = rotational::gap_triangle(g, mu / norm, t.phi_star, dep.gap_normal, turn);
                if v > best {
                    best = v;
                    chosen = Some(*g);
                }
            }
            if let Some(g) = chosen {
                // depth of the turned robot along the passage: its extent across phi_star
                let k_across = self.grid.shift(t.k_star, (n / 4) as isize);
                let depth = 0.5 * t.width[k_across] + d_s;
                subgoal = Some(rotational::gap_waypoint(&g, goal, t.w_min, d_s, depth));
            }
        } else if !open && dep.gap_subgoal {
            // no gap asks for a turn: lead through the tight gap ahead the robot fits as it is
            // (least detour to the goal), if any; wide gaps need no lining up
            let mut best = 0.0;
            let mut chosen = None;
            for g in &self.movable {
                let pass = g.passage_direction();
                let need = t.width[self.grid.nearest(pass)] + 2.0 * d_s;
                let ahead = crate::angle::wrap(g.direction - phi_g).abs() < FRAC_PI_2;
                if !ahead || g.width <= need || g.width > need + TIGHT_SLACK {
                    continue;
                }
                let m = hypot(g.center[0], g.center[1]);
                let gm = hypot(goal[0] - g.center[0], goal[1] - g.center[1]);
                let score = hypot(goal[0], goal[1]) / (m + gm).max(1e-9);
                if score > best {
                    best = score;
                    chosen = Some((*g, need - 2.0 * d_s, pass));
                }
            }
            if let Some((g, width, pass)) = chosen {
                let k_along = self.grid.nearest(pass + FRAC_PI_2);
                let depth = 0.5 * t.width[k_along] + d_s;
                subgoal = Some(rotational::gap_waypoint(&g, goal, width, d_s, depth));
            }
        }
        (open, turn, subgoal)
    }
}

/// Make `v` at least `n` long (appending `fill`); a longer `v` is left as it is.
/// The points of `pts` (ranges `ds`) below `t_th` written to `near` (with their ranges) and
/// `ring` from index `n_kept` on, branch-free (every point is written, the kept ones stay);
/// returns the new count.
fn keep_within(
    ds: &[f64],
    pts: &[[f64; 2]],
    t_th: f64,
    near: &mut [(f64, [f64; 2])],
    ring: &mut [[f64; 2]],
    mut n_kept: usize,
) -> usize {
    for (&d, &q) in ds.iter().zip(pts) {
        near[n_kept] = (d, q);
        ring[n_kept] = q;
        n_kept += (d < t_th) as usize;
    }
    n_kept
}

fn grow<T: Copy>(v: &mut Vec<T>, n: usize, fill: T) {
    if v.len() < n {
        v.resize(n, fill);
    }
}

/// `points` in the order of `(atan2(y, x), |P|, index)` (`docs/ALGORITHM.md`, "Scan input"), into
/// `pts` (`keys`, `order`: scratch). The keys come from [`atan2_fast`](crate::angle::atan2_fast);
/// two keys closer than twice its error are compared by `atan2` itself, equal angles by `hypot`, so
/// the order is exactly that of `(atan2, hypot, index)`. A sequence already in that order, or in
/// that order but for where it starts (a scan from another first beam: one descent, and the last
/// point before the first), is copied as it is or rotated after an O(M) check; anything else is
/// sorted.
fn angular_order(
    points: &[[f64; 2]],
    keys: &mut Vec<f64>,
    order: &mut Vec<(f64, u32)>,
    pts: &mut Vec<[f64; 2]>,
) {
    atan2_fast_points(points, keys);
    // at the origin atan2's own value (the signs of the zeros decide)
    for (k, p) in keys.iter_mut().zip(points) {
        if p[0] == 0.0 && p[1] == 0.0 {
            *k = p[1].atan2(p[0]);
        }
    }
    // estimates farther apart than twice their error are in atan2's order; closer ones are
    // compared by atan2 itself
    let tol = 4.0 * ATAN2_FAST_ERROR;
    let cmp = |(ka, ia): (f64, u32), (kb, ib): (f64, u32)| {
        let (pa, pb) = (points[ia as usize], points[ib as usize]);
        let by_angle = if (ka - kb).abs() > tol {
            ka.total_cmp(&kb)
        } else {
            pa[1].atan2(pa[0]).total_cmp(&pb[1].atan2(pb[0]))
        };
        by_angle
            .then_with(|| hypot(pa[0], pa[1]).total_cmp(&hypot(pb[0], pb[1])))
            .then(ia.cmp(&ib))
    };
    let m = keys.len();
    let key = |i: usize| (keys[i], i as u32);
    // the input order: at most one descent (keys more than `tol` apart in rising order need
    // no closer look)
    let mut descent = None;
    let mut sorted = true;
    for i in 1..m {
        if keys[i] - keys[i - 1] > tol {
            continue;
        }
        if cmp(key(i - 1), key(i)) == std::cmp::Ordering::Greater {
            if descent.is_some() {
                sorted = false;
                break;
            }
            descent = Some(i);
        }
    }
    if let Some(i) = descent.filter(|_| sorted) {
        // a rotation only if the last point comes before the first
        sorted = cmp(key(m - 1), key(0)) != std::cmp::Ordering::Greater;
        if sorted {
            pts.clear();
            pts.extend_from_slice(&points[i..]);
            pts.extend_from_slice(&points[..i]);
            return;
        }
    }
    pts.clear();
    if sorted {
        pts.extend_from_slice(points);
        return;
    }
    order.clear();
    order.extend(keys.iter().enumerate().map(|(i, &a)| (a, i as u32)));
    order.sort_unstable_by(|&a, &b| cmp(a, b));
    pts.extend(order.iter().map(|&(_, i)| points[i as usize]));
}

/// `min` over `near` of `travel_distance(circles, q, d_s, c, s)`, skipping the points outside
/// every circle's band along the direction (the travel is `None` there).
fn first_contact(circles: &[Circle], near: &[(f64, [f64; 2])], d_s: f64, c: f64, s: f64) -> f64 {
    let mut band = 0.0f64;
    for ci in circles {
        band = band.max((ci.center[0] * s - ci.center[1] * c).abs() + ci.radius + d_s);
    }
    let band = band * (1.0 + 1e-9) + 1e-12;
    let mut best = f64::INFINITY;
    for &(_, q) in near {
        if (q[0] * s - q[1] * c).abs() > band {
            continue;
        }
        if let Some(v) = translational::travel_distance(circles, q, d_s, c, s) {
            best = best.min(v);
        }
    }
    best
}

/// The governor's settings for a controller: its `d_s`.
fn governor_config(safety: &SafetyConfig, params: &Params) -> safety::GovernorConfig {
    safety::GovernorConfig {
        safe_distance: params.safe_distance,
        ..safety.settings
    }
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A dense scan gives the same bits with the runs for eq. 4 and 15 as without them (the
    /// two ways of the interval minimum), in both modes, over a few consecutive steps.
    #[test]
    fn dense_and_sparse_ways_agree() {
        use crate::footprint::{Arm, Side};
        use crate::params::Mode;
        use crate::sim::{Lidar, LidarConfig, Obstacle, ObstacleShape, World};
        let seg = |name: &str, a, b| Obstacle::new(name, ObstacleShape::Segment { a, b }).unwrap();
        let world = World::new(vec![
            seg("left", [-1.0, 1.2], [9.0, 1.2]),
            seg("right", [-1.0, -1.2], [9.0, -1.2]),
            Obstacle::new("box", ObstacleShape::from_ranges([3.8, 4.2], [0.1, 1.2])).unwrap(),
        ])
        .unwrap();
        let arm = |side, y: f64| Arm {
            side,
            axis: [0.0, y],
            length: 0.25,
            radius: 0.25,
            angle: 45f64.to_radians(),
        };
        let fp =
            Footprint::with_arms(0.35, &[arm(Side::Left, 0.25), arm(Side::Right, -0.25)]).unwrap();
        for (beams, noise) in [(4000, 0.0), (4000, 0.01)] {
            let mut lidar = Lidar::new(LidarConfig {
                beams,
                fov: std::f64::consts::TAU,
                range_max: 4.0,
                noise_std: noise,
                seed: 3,
                ..LidarConfig::default()
            })
            .unwrap();
            let ranges = lidar.scan(&world, [2.8, -0.2, 0.0], 0.0).to_vec();
            let (angle_min, inc) = lidar.angles();
            let scan = LaserScan::new(&ranges, angle_min, inc);
            for mode in [Mode::Paper, Mode::Default] {
                let params = Params {
                    mode,
                    directions: 360,
                    ..Params::default()
                };
                let mut runs = Controller::new(fp.clone(), params).unwrap();
                let mut points = Controller::new(fp.clone(), params).unwrap();
                points.force_sparse = true;
                for step in 0..3 {
                    let goal = [4.2 - 0.1 * step as f64, 0.2];
                    let a = runs.step_scan(&scan, goal).unwrap();
                    let b = points.step_scan(&scan, goal).unwrap();
                    assert!(runs.dense && !points.dense, "{beams} beams");
                    assert_eq!(format!("{a:?}"), format!("{b:?}"), "{mode:?} step {step}");
                    let (ma, mb) = (runs.memberships(), points.memberships());
                    for (x, y) in [
                        (&ma.t_mu_o, &mb.t_mu_o),
                        (&ma.r_mu_e, &mb.r_mu_e),
                        (&ma.w_e, &mb.w_e),
                        (&ma.t_mu_mix, &mb.t_mu_mix),
                    ] {
                        assert!(x.iter().zip(y).all(|(p, q)| p.to_bits() == q.to_bits()));
                    }
                }
            }
        }
    }

    /// `step_points` orders the points by (atan2, range, index) exactly, also where the angle
    /// estimates cannot tell points apart: signed zeros, the origin, +-pi, equal angles,
    /// angles a few ulps apart.
    #[test]
    fn point_order_is_the_atan2_order() {
        let fp = Footprint::from_circles(vec![Circle {
            center: [0.0, 0.0],
            radius: 0.2,
        }])
        .unwrap();
        let mut ctrl = Controller::new(fp, Params::default()).unwrap();
        let mut pts: Vec<[f64; 2]> = vec![
            [0.0, 0.0],
            [-0.0, 0.0],
            [0.0, -0.0],
            [-0.0, -0.0],
            [-1.0, 0.0],
            [-1.0, -0.0],
            [1.0, 0.0],
            [1.0, -0.0],
            [2.0, 2.0],
            [1.0, 1.0],
            [1.0, 1.0],
            [-1.5, 1e-300],
            [-1.5, -1e-300],
        ];
        // points a few ulps apart in angle, all round the circle (where the estimates alone
        // would order about one pair in eight wrongly)
        for i in 0..200 {
            let a = -3.1 + 0.031 * i as f64;
            let r = 1.0 + 0.1 * (i % 7) as f64;
            let p = [r * a.cos(), r * a.sin()];
            for j in 0..3 {
                pts.push([p[0] * (1.0 + 1e-16 * j as f64), p[1]]);
            }
        }
        let reference = |pts: &[[f64; 2]]| -> Vec<[f64; 2]> {
            let mut want: Vec<(f64, f64, usize)> = pts
                .iter()
                .enumerate()
                .map(|(i, p)| (p[1].atan2(p[0]), hypot(p[0], p[1]), i))
                .collect();
            want.sort_by(|a, b| {
                a.0.total_cmp(&b.0)
                    .then(a.1.total_cmp(&b.1))
                    .then(a.2.cmp(&b.2))
            });
            want.iter().map(|e| pts[e.2]).collect()
        };
        let bits = |v: &[[f64; 2]]| -> Vec<(u64, u64)> {
            v.iter().map(|p| (p[0].to_bits(), p[1].to_bits())).collect()
        };
        // a reproducible shuffle (the sort)
        let mut seed = 0x9e37_79b9u64;
        for i in (1..pts.len()).rev() {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1);
            pts.swap(i, (seed >> 33) as usize % (i + 1));
        }
        let mut arrangements = vec![pts.clone()];
        // already in order; in order from another first point (a rotation), also with the
        // rotation's seam between points of equal angle; reversed; two sorted halves
        let sorted = reference(&pts);
        arrangements.push(sorted.clone());
        let seam = (1..sorted.len())
            .find(|&i| bits(&sorted[i - 1..i]) == bits(&sorted[i..i + 1]))
            .expect("two equal points");
        for shift in [1, 5, 37, 300, seam, sorted.len() - 1] {
            let mut v = sorted.clone();
            v.rotate_left(shift);
            arrangements.push(v);
        }
        arrangements.push(sorted.iter().rev().copied().collect());
        let mut halves = sorted.clone();
        halves[..300].rotate_left(100);
        arrangements.push(halves);
        for (n, v) in arrangements.iter().enumerate() {
            ctrl.step(v, [3.0, 0.0]).unwrap();
            assert_eq!(bits(&ctrl.pts), bits(&reference(v)), "arrangement {n}");
        }
    }

    /// `step_scan` keeps exactly the returns of `LaserScan::points_into` (NaN, +-inf, ranges
    /// outside `[range_min, range_max]` dropped, both bounds included), and `select_points`
    /// splits them as its definition says, for equal and unequal thresholds and scans whose
    /// beam count and returns change from one step to the next.
    #[test]
    fn scan_points_and_lists_follow_their_definitions() {
        let fp = Footprint::from_circles(vec![Circle {
            center: [0.0, 0.0],
            radius: 0.2,
        }])
        .unwrap();
        let bits = |v: &[[f64; 2]]| -> Vec<[u64; 2]> {
            v.iter().map(|q| [q[0].to_bits(), q[1].to_bits()]).collect()
        };
        let pair_bits = |v: &[(f64, [f64; 2])]| -> Vec<[u64; 3]> {
            v.iter()
                .map(|&(d, q)| [d.to_bits(), q[0].to_bits(), q[1].to_bits()])
                .collect()
        };
        let special = [
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            -1.0,
            0.0,
            0.05,
            0.1,
            1.9999999999999998,
            2.0,
            2.0000000000000004,
            2.5,
            3.0,
            3.0000000000000004,
            1e300,
        ];
        for (t_threshold, r_threshold) in [(2.0, 2.0), (2.0, 2.5), (2.5, 2.0)] {
            let params = Params {
                t_threshold,
                r_threshold,
                ..Params::default()
            };
            let mut ctrl = Controller::new(fp.clone(), params).unwrap();
            let mut seed = 7u64;
            for (step, beams) in [360usize, 720, 101, 720, 1440, 3, 0, 360]
                .into_iter()
                .enumerate()
            {
                let ranges: Vec<f64> = (0..beams)
                    .map(|_| {
                        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1);
                        let u = (seed >> 11) as f64 / (1u64 << 53) as f64;
                        if u < 0.3 {
                            special[(seed >> 40) as usize % special.len()]
                        } else {
                            0.3 + 3.5 * u
                        }
                    })
                    .collect();
                let mut scan =
                    LaserScan::new(&ranges, -PI, std::f64::consts::TAU / beams.max(1) as f64);
                if step % 2 == 1 {
                    scan.range_min = 0.1;
                    scan.range_max = 3.0;
                    scan.mount = Some([0.1, -0.05, 0.3]);
                }
                let mut want = Vec::new();
                scan.points_into(&mut want);
                ctrl.step_scan(&scan, [3.0, 0.5]).unwrap();
                assert_eq!(bits(&ctrl.pts), bits(&want), "step {step}");
                // the ranges; +inf may stand for one beyond both thresholds
                let d: Vec<f64> = want.iter().map(|q| hypot(q[0], q[1])).collect();
                assert_eq!(ctrl.pts_d.len(), d.len());
                for (&got, &d) in ctrl.pts_d.iter().zip(&d) {
                    let beyond = got == f64::INFINITY && d > t_threshold.max(r_threshold);
                    assert!(got.to_bits() == d.to_bits() || beyond, "{got} for {d}");
                }
                let within = |th: f64| -> Vec<(f64, [f64; 2])> {
                    d.iter()
                        .zip(&want)
                        .filter(|e| *e.0 < th)
                        .map(|(&d, &q)| (d, q))
                        .collect()
                };
                let near_t = within(t_threshold);
                let near_r = within(r_threshold);
                assert_eq!(ctrl.n_real, near_t.len());
                assert_eq!(
                    pair_bits(&ctrl.near_tv[..ctrl.n_real]),
                    pair_bits(&near_t),
                    "step {step}"
                );
                let ring: Vec<[f64; 2]> = near_r.iter().map(|e| e.1).collect();
                assert_eq!(bits(&ctrl.ring), bits(&ring), "step {step}");
                if r_threshold == t_threshold {
                    assert!(ctrl.near_r.is_empty());
                } else {
                    assert_eq!(pair_bits(&ctrl.near_r), pair_bits(&near_r), "step {step}");
                }
            }
        }
    }
}
