//! The last-line safety governor: a candidate command is followed for one cycle (and any
//! configured latency), then the base brakes at its limits; the governor checks that every
//! circle of the footprint keeps `safe_distance / 2 + margin` from every scan point along that
//! whole stopping trajectory, rotation included, and scales the command down (to a stop) when
//! it would not. Motion towards a point already inside that distance is never commanded, and
//! motion into directions the scan has been blind to is slowed, then stopped. See
//! `docs/ALGORITHM.md`, "Safety layer".

use super::blind::BlindSectors;
use super::limits::{check_velocity, MotionLimits};
use super::points::{collect_hits, disc_hits, sort_points, Points, Sorted, SORT_BLOCK};
use crate::distance::hypot;
use crate::error::{non_negative, positive, Error, Result};
use crate::footprint::{Circle, Footprint};
use crate::scan::{validate_points, LaserScan};

/// Largest rotation \[rad\] of one checked piece of a stopping trajectory is chosen so that no
/// circle centre moves more than this \[m\] by rotation within it.
const ROTATION_STEP: f64 = 0.02;
/// At most this many halvings of a trajectory's turn (a faster turn inflates the circles more
/// instead).
const MAX_DEPTH: usize = 8;
/// How far apart \[cycles\] a base that moves cycle by cycle may pair translation and rotation
/// compared with the continuous model of the check (the property test of `tests/safety.rs`
/// measures it against the simulator's base).
const PAIRING: f64 = 0.5;
/// Spacing \[m\] of the checks of circle motion near points already too near ...
const CLOSE_STEP: f64 = 0.001;
/// ... and how much \[m\] nearer than at the start such a point may come between checks.
const CLOSE_SLACK: f64 = 0.0005;
/// The most headings checked per circle there (a turn that moves a centre by more than 4 m
/// is checked at coarser steps).
const CLOSE_HEADINGS: usize = 4096;
/// Scale steps of the search for the largest safe fraction of a command.
const BISECTIONS: usize = 5;

/// Settings of the [`Governor`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GovernorConfig {
    /// The controller's safe distance `d_s` \[m\]: the governor keeps `d_s / 2 + margin`.
    pub safe_distance: f64,
    /// Extra clearance \[m\] kept beyond `d_s / 2` (range noise, the base's tracking error);
    /// 0.005.
    pub margin: f64,
    /// The base's limits; the simulator's by default.
    pub limits: MotionLimits,
    /// Time \[s\] a command is still followed after the cycle it was meant for, before the
    /// base can act on the next one (0: the command acts at once for one cycle, as in the
    /// simulator).
    pub latency: f64,
    /// Number of direction sectors of the blind-time memory (36, 10 degrees each), >= 4.
    pub sectors: usize,
    /// Blind time \[s\] after which motion into a blind sector stops (0.5); the speed into
    /// it falls linearly from full to zero over this time.
    pub blind_time: f64,
    /// Half-width \[rad\] of the cone of sectors that a translation sweeps (60 degrees).
    pub blind_half_angle: f64,
}

impl Default for GovernorConfig {
    fn default() -> Self {
        GovernorConfig::DEFAULT
    }
}

impl GovernorConfig {
    /// The defaults: `d_s` 0.2 m, margin 5 mm, the simulator's limits, no latency, 36 sectors,
    /// 0.5 s, 60 degrees.
    pub const DEFAULT: GovernorConfig = GovernorConfig {
        safe_distance: 0.2,
        margin: 0.005,
        limits: MotionLimits::DEFAULT,
        latency: 0.0,
        sectors: 36,
        blind_time: 0.5,
        blind_half_angle: super::limits::SIXTY_DEGREES,
    };

    /// Check every field; the error names the field.
    pub fn validate(&self) -> Result<()> {
        non_negative("safe_distance", self.safe_distance)?;
        non_negative("margin", self.margin)?;
        self.limits.validate()?;
        non_negative("latency", self.latency)?;
        if self.sectors < 4 || self.sectors > 3600 {
            return Err(Error::invalid(
                "sectors",
                format!("must be in 4..=3600, got {}", self.sectors),
            ));
        }
        positive("blind_time", self.blind_time)?;
        if !(self.blind_half_angle.is_finite()
            && self.blind_half_angle > 0.0
            && self.blind_half_angle <= std::f64::consts::PI)
        {
            return Err(Error::invalid(
                "blind_half_angle",
                format!("must be in (0, pi], got {}", self.blind_half_angle),
            ));
        }
        Ok(())
    }

    /// The clearance \[m\] the governor keeps: `safe_distance / 2 + margin`.
    pub fn keep(&self) -> f64 {
        self.safe_distance / 2.0 + self.margin
    }
}

/// What the governor did to one command.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
pub enum Intervention {
    /// The command was safe as it was.
    #[default]
    None,
    /// Slowed because it moved into directions the scan has been blind to.
    Blind,
    /// Scaled down to keep the clearance along the stopping trajectory.
    Scaled,
    /// Stopped: no fraction of the command was safe (or every direction was blind).
    Stopped,
}

impl Intervention {
    /// `none`, `blind`, `scaled` or `stopped`.
    pub fn as_str(&self) -> &'static str {
        match self {
            Intervention::None => "none",
            Intervention::Blind => "blind",
            Intervention::Scaled => "scaled",
            Intervention::Stopped => "stopped",
        }
    }
}

/// The governed command of one cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Governed {
    /// Forward velocity \[m/s\].
    pub vx: f64,
    /// Leftward velocity \[m/s\].
    pub vy: f64,
    /// Turn rate \[rad/s\].
    pub omega: f64,
    /// The fraction of the candidate command kept, in \[0, 1\] (1: untouched).
    pub scale: f64,
    /// What the governor did.
    pub intervention: Intervention,
    /// The footprint's clearance to the nearest scan point now \[m\], among the points within
    /// reach of this cycle's stopping trajectory (`+inf` when there is none; negative when a
    /// point lies inside a circle).
    pub clearance: f64,
}

impl Default for Governed {
    fn default() -> Self {
        Governed {
            vx: 0.0,
            vy: 0.0,
            omega: 0.0,
            scale: 1.0,
            intervention: Intervention::None,
            clearance: f64::INFINITY,
        }
    }
}

/// How often and how much the governor intervened since it was made (or reset).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Interventions {
    /// Commands governed.
    pub cycles: usize,
    /// Commands changed (blind, scaled or stopped).
    pub intervened: usize,
    /// Commands slowed for blind directions.
    pub blind: usize,
    /// Commands stopped.
    pub stopped: usize,
    /// Sum over the changed commands of `1 - scale`: the mean reduction is this over
    /// `intervened`.
    pub reduction: f64,
    /// The smallest scale kept (1 when it never intervened).
    pub min_scale: f64,
}

impl Interventions {
    fn record(&mut self, g: &Governed) {
        if self.cycles == 0 {
            self.min_scale = 1.0;
        }
        self.cycles += 1;
        if g.intervention != Intervention::None {
            self.intervened += 1;
            self.reduction += 1.0 - g.scale;
            self.min_scale = self.min_scale.min(g.scale);
        }
        match g.intervention {
            Intervention::Blind => self.blind += 1,
            Intervention::Stopped => self.stopped += 1,
            _ => {}
        }
    }
}

/// The last-line safety governor, usable around any command (this crate's controller runs one
/// by default; see [`crate::Controller::set_safety`]).
///
/// ```
/// use fuzzyavoid::safety::{Governor, GovernorConfig};
/// use fuzzyavoid::{Circle, Footprint};
/// let fp = Footprint::from_circles(vec![Circle::new([0.0, 0.0], 0.3)?])?;
/// let mut gov = Governor::new(&fp, GovernorConfig::default())?;
/// // a wall 0.6 m ahead; the base already moves forward at 0.5 m/s
/// let wall: Vec<[f64; 2]> = (0..21).map(|i| [0.6, -1.0 + 0.1 * i as f64]).collect();
/// let g = gov.govern_points(&wall, [0.5, 0.0, 0.0], Some([0.5, 0.0, 0.0]))?;
/// assert!(g.vx < 0.5); // it cannot stop in time at full speed
/// # Ok::<(), fuzzyavoid::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct Governor {
    config: GovernorConfig,
    circles: Vec<Circle>,
    /// Largest `|centre|` of the circles \[m\].
    center_reach: f64,
    /// Largest `|centre| + radius` \[m\].
    reach: f64,
    blind: BlindSectors,
    /// Scratch: the scan's points (robot frame) ...
    points: Vec<[f64; 2]>,
    /// ... and the sines and cosines of its beams.
    trig: crate::scan::BeamTrig,
    /// Scratch: the points that a trajectory of this cycle can come near, farther than the
    /// kept clearance now.
    near: Points,
    /// Scratch: the smallest squared distance of a point to each circle's centre, and per
    /// circle the lanes it is found in.
    nearest2: Vec<f64>,
    lanes: Vec<[f64; SORT_BLOCK]>,
    /// Scratch of the sweep: the points inside the bounds of the pieces being checked (at most
    /// `MAX_DEPTH + 1` subsets of the points at once).
    arena: Vec<[f64; 2]>,
    /// Scratch: the points within the kept clearance of the footprint now, each with the set
    /// of circles (bit i: circle i, the first 64) it is that near to.
    close: Vec<([f64; 2], u64)>,
    last: [f64; 3],
    stats: Interventions,
    /// Bodies that move ([`Governor::set_movers`]), robot frame.
    movers: Vec<Mover>,
    /// This cycle's trajectory of braking at once, with movers (each candidate is compared with
    /// it over the same time), and its shortfall at the last horizon asked for (horizon, value).
    brake: Option<Stopping>,
    brake_shortfall: Option<(f64, (f64, f64))>,
    /// This call leaves the movers to the caller (D12's escape keeps clear of them).
    movers_trusted: bool,
    /// Scratch: the base's poses along a stopping trajectory (time, distance, sine, cosine).
    mover_poses: Vec<[f64; 4]>,
}

/// A body that moves (a tracked person, [`crate::track::Track`]), as the governor sees it:
/// robot frame at this cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mover {
    /// Centre now \[m\].
    pub center: [f64; 2],
    /// Velocity over the ground, in the robot frame of this cycle \[m/s\].
    pub velocity: [f64; 2],
    /// Radius \[m\].
    pub radius: f64,
}

impl Mover {
    /// Whether the point `q` (robot frame \[m\]) lies within the disc's radius plus `margin`
    /// \[m\] of its centre now: a return of this body.
    ///
    /// ```
    /// use fuzzyavoid::safety::Mover;
    /// let person = Mover { center: [2.0, 0.0], velocity: [0.0, 1.0], radius: 0.3 };
    /// assert!(person.holds([1.75, 0.0], 0.0));
    /// assert!(!person.holds([1.6, 0.0], 0.0));
    /// assert!(person.holds([1.6, 0.0], 0.15));
    /// assert!(!person.holds([1.5, 0.0], 0.15));
    /// ```
    pub fn holds(&self, q: [f64; 2], margin: f64) -> bool {
        let r = self.radius + margin;
        let (dx, dy) = (q[0] - self.center[0], q[1] - self.center[1]);
        dx * dx + dy * dy < r * r
    }
}

/// `kept` becomes `movers` when every field of every mover is finite and every radius at least
/// 0. Errors: `movers`, naming the first that is not (`kept` unchanged).
pub(crate) fn replace_movers(kept: &mut Vec<Mover>, movers: &[Mover]) -> Result<()> {
    for m in movers {
        let ok = [
            m.center[0],
            m.center[1],
            m.velocity[0],
            m.velocity[1],
            m.radius,
        ]
        .iter()
        .all(|v| v.is_finite())
            && m.radius >= 0.0;
        if !ok {
            return Err(Error::invalid(
                "movers",
                format!("must be finite with radius >= 0, got {m:?}"),
            ));
        }
    }
    kept.clear();
    kept.extend_from_slice(movers);
    Ok(())
}

/// How long \[s\] the base is followed at rest after its stop when compared with the movers.
const MOVER_REST: f64 = 2.0;

/// Time step \[s\] at which a stopping trajectory is compared with the movers.
const MOVER_STEP: f64 = 0.05;

impl Governor {
    /// A governor for `footprint`. Errors: a bad field of `config` (named), an empty footprint
    /// (`footprint`).
    pub fn new(footprint: &Footprint, config: GovernorConfig) -> Result<Self> {
        config.validate()?;
        let mut g = Governor {
            config,
            circles: Vec::new(),
            center_reach: 0.0,
            reach: 0.0,
            blind: BlindSectors::new(config.sectors),
            points: Vec::new(),
            movers: Vec::new(),
            brake: None,
            brake_shortfall: None,
            movers_trusted: false,
            mover_poses: Vec::new(),
            trig: Default::default(),
            near: Points::default(),
            close: Vec::new(),
            arena: Vec::new(),
            nearest2: Vec::new(),
            lanes: Vec::new(),
            last: [0.0; 3],
            stats: Interventions::default(),
        };
        g.set_footprint(footprint)?;
        Ok(g)
    }

    /// Replace the footprint (arms that moved). Errors on an empty footprint.
    pub fn set_footprint(&mut self, footprint: &Footprint) -> Result<()> {
        if footprint.circles().is_empty() {
            return Err(Error::invalid("footprint", "has no circle to protect"));
        }
        self.circles.clear();
        self.circles.extend_from_slice(footprint.circles());
        self.center_reach = 0.0;
        self.reach = 0.0;
        for c in &self.circles {
            let d = hypot(c.center[0], c.center[1]);
            self.center_reach = self.center_reach.max(d);
            self.reach = self.reach.max(d + c.radius);
        }
        Ok(())
    }

    /// Replace the settings (the blind-time memory restarts when the sector count changes).
    pub fn set_config(&mut self, config: GovernorConfig) -> Result<()> {
        config.validate()?;
        if config.sectors != self.blind.len() {
            self.blind = BlindSectors::new(config.sectors);
        }
        self.config = config;
        Ok(())
    }

    /// The settings.
    pub fn config(&self) -> &GovernorConfig {
        &self.config
    }

    /// How often and how much it intervened.
    pub fn stats(&self) -> Interventions {
        self.stats
    }

    /// Forget the past: blind times (every sector unseen), the last command, the statistics.
    pub fn reset(&mut self) {
        self.blind.reset();
        self.last = [0.0; 3];
        self.stats = Interventions::default();
    }

    /// Govern `command` `(vx, vy, omega)` (robot frame) against a polar scan. `velocity` is the
    /// base's present velocity `(vx, vy, omega)`; `None` takes the last governed command.
    /// Errors: a bad scan field, a non-finite `command` or `velocity`.
    pub fn govern_scan(
        &mut self,
        scan: &LaserScan,
        command: [f64; 3],
        velocity: Option<[f64; 3]>,
    ) -> Result<Governed> {
        scan.validate()?;
        let mut points = std::mem::take(&mut self.points);
        self.trig.points(scan, &mut points);
        let g = self.govern_checked(Source::Scan(scan), &points, command, velocity, None);
        self.points = points;
        g
    }

    /// Govern `command` against obstacle points (robot frame). A point array carries no beam
    /// information, so no direction counts as blind. Errors: a non-finite point, `command` or
    /// `velocity`.
    pub fn govern_points(
        &mut self,
        points: &[[f64; 2]],
        command: [f64; 3],
        velocity: Option<[f64; 3]>,
    ) -> Result<Governed> {
        validate_points(points)?;
        self.govern_checked(Source::Points, points, command, velocity, None)
    }

    /// Bodies that move, checked from the next command on as the points are but where each will
    /// be at each moment of the stopping trajectory (at its present velocity) and for 2 s after
    /// the base has stopped: no circle may come within the kept clearance of a mover's disc,
    /// nor nearer to one already that near, unless braking at once does too; then a command
    /// may do no worse than braking, nor meet a disc sooner. Until set again (an empty slice:
    /// none). Errors: a non-finite field or a negative radius
    /// (`movers`, nothing changed).
    pub fn set_movers(&mut self, movers: &[Mover]) -> Result<()> {
        replace_movers(&mut self.movers, movers)
    }

    /// The bodies that move, as last set ([`Governor::set_movers`]).
    pub fn movers(&self) -> &[Mover] {
        &self.movers
    }

    /// The controller's entry: `points` are `scan`'s returns (or the user's points when `scan`
    /// is `None`), already checked. `movers_trusted`: the caller has already kept `command`'s
    /// motion clear of the movers (D12's escape) and taken their returns out of `points`; the
    /// stopping trajectory is checked against `points` alone. `slide`: a command to check too
    /// when `command` would be cut (D12: the escape's without its part towards the nearest
    /// still point), sent instead if it keeps more of its translation; the result's `scale`
    /// is then the speed sent over the speed of `command`.
    pub(crate) fn govern_prepared(
        &mut self,
        scan: Option<&LaserScan>,
        points: &[[f64; 2]],
        command: [f64; 3],
        velocity: Option<[f64; 3]>,
        (movers_trusted, slide): (bool, Option<[f64; 3]>),
    ) -> Result<Governed> {
        let src = match scan {
            Some(s) => Source::Scan(s),
            None => Source::Points,
        };
        self.movers_trusted = movers_trusted;
        let g = self.govern_checked(src, points, command, velocity, slide);
        self.movers_trusted = false;
        g
    }

    fn govern_checked(
        &mut self,
        src: Source,
        points: &[[f64; 2]],
        command: [f64; 3],
        velocity: Option<[f64; 3]>,
        slide: Option<[f64; 3]>,
    ) -> Result<Governed> {
        check_velocity("command", command)?;
        if let Some(v) = velocity {
            check_velocity("velocity", v)?;
        }
        if let Some(v) = slide {
            check_velocity("slide", v)?;
        }
        match src {
            Source::Scan(s) => self.blind.observe(s, self.config.limits.dt),
            Source::Points => self.blind.all_seen(),
        }
        let v0 = velocity.unwrap_or(self.last);
        let mut g = self.decide(points, command, v0);
        if let Some(alt) = slide.filter(|_| g.scale < 1.0) {
            let g2 = self.decide(points, alt, v0);
            let asked = hypot(command[0], command[1]);
            let sent = hypot(g2.vx, g2.vy);
            if asked > 0.0 && sent > hypot(g.vx, g.vy) {
                g = Governed {
                    scale: (sent / asked).min(1.0),
                    intervention: Intervention::Scaled,
                    ..g2
                };
            }
        }
        self.last = [g.vx, g.vy, g.omega];
        self.stats.record(&g);
        Ok(g)
    }

    /// The decision proper.
    fn decide(&mut self, points: &[[f64; 2]], command: [f64; 3], v0: [f64; 3]) -> Governed {
        let cfg = self.config;
        let lim = cfg.limits;
        let keep = cfg.keep();
        let mut u = command;
        let mut intervention = Intervention::None;
        let mut scale = 1.0f64;

        // blind directions: the translation is slowed by how long its cone has been blind;
        // with nothing seen anywhere the turn stops too
        let speed = hypot(u[0], u[1]);
        if speed > 0.0 {
            let age = self
                .blind
                .age_towards(u[1].atan2(u[0]), cfg.blind_half_angle);
            let f = (1.0 - age / cfg.blind_time).clamp(0.0, 1.0);
            if f < 1.0 {
                u[0] *= f;
                u[1] *= f;
                scale = f;
                intervention = Intervention::Blind;
            }
        }
        if u[2] != 0.0 && self.blind.min_age() > 0.0 {
            let f = (1.0 - self.blind.min_age() / cfg.blind_time).clamp(0.0, 1.0);
            if f < 1.0 {
                u[2] *= f;
                scale = scale.min(f);
                intervention = Intervention::Blind;
            }
        }

        // the points a stopping trajectory of this cycle can come near
        let v_bound = hypot(v0[0], v0[1]).max(hypot(u[0], u[1])) + lim.a_max * lim.dt;
        let travel = lim.stopping_distance(v_bound, lim.dt + cfg.latency);
        let radius = self.circles.iter().map(|c| c.radius).fold(0.0, f64::max);
        let reach = self.center_reach + radius + keep + travel + 2.0 * ROTATION_STEP;
        let reach2 = reach * reach;
        // one pass: per circle the smallest squared centre distance of a point in reach (the
        // clearance is its root minus the radius); the points in reach to `near`, those nearer
        // than `keep` to a circle to `close` instead, with the circles they are near
        let mut nearest2 = std::mem::take(&mut self.nearest2);
        sort_points(
            points,
            &self.circles,
            (keep, reach2),
            Sorted {
                near: &mut self.near,
                close: &mut self.close,
                lanes: &mut self.lanes,
                nearest2: &mut nearest2,
            },
        );
        let clearance = self
            .circles
            .iter()
            .zip(&nearest2)
            .map(|(c, &d2)| d2.sqrt() - c.radius)
            .fold(f64::INFINITY, f64::min);
        self.nearest2 = nearest2;
        // room for the sweep's subsets and the close check's headings, once per scan size (no
        // allocation once warm)
        let most =
            ((self.near.x.len() + self.close.len()) * (MAX_DEPTH + 1)).max(CLOSE_HEADINGS + 1);
        self.arena.reserve(most.saturating_sub(self.arena.len()));

        // braking at once, which no command need do better than with the movers
        self.brake = (!self.movers.is_empty() && !self.movers_trusted)
            .then(|| Stopping::new(&lim, cfg.latency, [0.0; 3], v0));
        self.brake_shortfall = None;
        let kept = largest_safe(|s| self.trajectory_is_safe([s * u[0], s * u[1], s * u[2]], v0));
        if kept < 1.0 {
            u = [kept * u[0], kept * u[1], kept * u[2]];
            scale *= kept;
            intervention = if kept == 0.0 {
                Intervention::Stopped
            } else {
                Intervention::Scaled
            };
        }
        if intervention == Intervention::Blind && u == [0.0; 3] && command != [0.0; 3] {
            intervention = Intervention::Stopped;
        }
        Governed {
            vx: u[0],
            vy: u[1],
            omega: u[2],
            scale,
            intervention,
            clearance,
        }
    }

    /// Whether the base, given `command` now (from velocity `v0`) and then told to stop, keeps
    /// every circle `keep` away from every point farther than that from it now, and moves no
    /// circle towards a point nearer than that to it now (`close`: the distance must not fall
    /// at the start of the motion).
    ///
    /// The base model: the velocity moves to the dynamic window's answer at once and is held
    /// for one cycle plus the latency, then brakes at `a_max` along the same direction (so the
    /// origin moves on one straight segment) while the turn rate brakes at `alpha_max`. The
    /// trajectory is cut into pieces of small rotation; in each piece every circle is swept
    /// along a straight segment at the piece's middle heading, its radius grown by the most
    /// its centre can stray from that segment by rotating (`|centre| * rotation / 2`).
    fn trajectory_is_safe(&mut self, command: [f64; 3], v0: [f64; 3]) -> bool {
        let mut arena = std::mem::take(&mut self.arena);
        let ok = self.check_trajectory(command, v0, &mut arena);
        self.arena = arena;
        ok && self.movers_allow(command, v0)
    }

    /// Whether the stopping trajectory of `command` keeps clear of the bodies that move: no
    /// worse than braking at once (which a person walking into the robot may still make short
    /// of the clearance, or meet), both followed over the same time: to the end of the longer
    /// and then, the base at rest, [`MOVER_REST`] more (a stop in a person's lane is not safe
    /// because the person has not arrived by the time it ends). Where braking meets a mover,
    /// a command may meet it too, but not sooner.
    fn movers_allow(&mut self, command: [f64; 3], v0: [f64; 3]) -> bool {
        let Some(brake) = self.brake else {
            return true;
        };
        let st = Stopping::new(&self.config.limits, self.config.latency, command, v0);
        if st.speed == 0.0 && st.v1[2] == 0.0 {
            return true; // standing still
        }
        let horizon = st.t_end.max(brake.t_end) + MOVER_REST;
        let (b_short, b_meet) = match self.brake_shortfall {
            Some((at, b)) if at == horizon => b,
            _ => {
                let b =
                    self.mover_shortfall(&brake, horizon, (f64::NEG_INFINITY, f64::NEG_INFINITY));
                self.brake_shortfall = Some((horizon, b));
                b
            }
        };
        let least = (b_short.min(0.0) - 1e-9, b_meet - 1e-9);
        let (short, meet) = self.mover_shortfall(&st, horizon, least);
        short >= least.0 && meet >= least.1
    }

    /// [`Governor::trajectory_is_safe`] with its scratch.
    fn check_trajectory(&self, command: [f64; 3], v0: [f64; 3], arena: &mut Vec<[f64; 2]>) -> bool {
        let lim = self.config.limits;
        let keep = self.config.keep();
        let st = Stopping::new(&lim, self.config.latency, command, v0);
        let (v1, speed, dir) = (st.v1, st.speed, st.dir);
        if speed == 0.0 && v1[2] == 0.0 {
            return true; // standing still
        }
        // the points already too near: no circle may approach them
        for (i, c) in self.circles.iter().enumerate() {
            let vc = [v1[0] - v1[2] * c.center[1], v1[1] + v1[2] * c.center[0]];
            for &(p, mask) in &self.close {
                let q = [p[0] - c.center[0], p[1] - c.center[1]];
                if near_to(mask, i) && q[0] * vc[0] + q[1] * vc[1] > 0.0 {
                    return false;
                }
            }
        }
        let (total_turn, t_end) = (st.total_turn, st.t_end);
        // a stop too long for f64 (speeds near 1e150 and beyond, or tiny limits) is refused
        // as unsafe; the headroom keeps every intermediate of s_at and th_at finite
        if !st.finite() {
            return false;
        }
        // origin distance and heading at time t
        let s_at = |t: f64| st.s_at(t);
        let th_at = |t: f64| st.th_at(t);
        // each circle on its own: its swept region is first bounded as a whole (one segment
        // at the middle heading, the radius grown by the most the centre strays from it by
        // turning); where points fall inside, the turn is halved and each half bounded again
        // from those points only, down to pieces that turn the centre by ROTATION_STEP at most
        let turning = total_turn > 0.0;
        for (i, c) in self.circles.iter().enumerate() {
            let arm = hypot(c.center[0], c.center[1]);
            // the capsule of the piece between times t_a and t_b
            let capsule = |t_a: f64, t_b: f64| {
                // a base that moves cycle by cycle pairs translation and rotation up to a
                // cycle apart: when it turns, the origin range is widened by a cycle each side
                let (s_a, s_b) = if turning {
                    (
                        s_at((t_a - PAIRING * lim.dt).max(0.0)),
                        s_at(t_b + PAIRING * lim.dt),
                    )
                } else {
                    (s_at(t_a), s_at(t_b))
                };
                let (th_a, th_b) = (th_at(t_a), th_at(t_b));
                let (sn, cs) = (0.5 * (th_a + th_b)).sin_cos();
                let stray = 0.5 * (th_b - th_a).abs() * arm;
                let start = [
                    cs * c.center[0] - sn * c.center[1] + s_a * dir[0],
                    sn * c.center[0] + cs * c.center[1] + s_a * dir[1],
                ];
                let rho = c.radius + keep + stray;
                (start, s_b - s_a, rho * rho, 2.0 * stray <= ROTATION_STEP)
            };
            arena.clear();
            let (a0, len0, rho2, leaf) = capsule(0.0, t_end);
            collect_hits(a0, dir, len0, rho2, &self.near, arena);
            for &(p, mask) in &self.close {
                // the points near another circle, not this one
                if !near_to(mask, i) && disc_hits(a0, dir, len0, rho2, p) {
                    arena.push(p);
                }
            }
            if arena.is_empty() {
                continue;
            }
            if leaf {
                return false;
            }
            let all = arena.len();
            if !descend(&capsule, &th_at, t_end, dir, (0.0, t_end), 0, 0..all, arena) {
                return false;
            }
        }
        // the points already too near: whatever the pairing of translation and rotation (a
        // base that stops translating before it stops turning), no circle comes nearer than at
        // the start: the nearest the circle gets over every origin offset on the path and
        // every heading turned through, headings checked every CLOSE_STEP of circle motion
        if !self.close.is_empty() {
            let (s_end, turn) = (s_at(t_end), th_at(t_end));
            let seg = [s_end * dir[0], s_end * dir[1]];
            let l2 = seg[0] * seg[0] + seg[1] * seg[1];
            let inv_l2 = if l2 > 0.0 { 1.0 / l2 } else { 0.0 };
            for (i, c) in self.circles.iter().enumerate() {
                if !self.close.iter().any(|&(_, mask)| near_to(mask, i)) {
                    continue;
                }
                // the circle's centre at each heading checked (the arena is free again)
                let arm = hypot(c.center[0], c.center[1]);
                let steps =
                    ((turn.abs() * arm / CLOSE_STEP).ceil() as usize).clamp(1, CLOSE_HEADINGS);
                arena.clear();
                arena.extend((0..=steps).map(|j| {
                    let (sn, cs) = (turn * j as f64 / steps as f64).sin_cos();
                    [
                        cs * c.center[0] - sn * c.center[1],
                        sn * c.center[0] + cs * c.center[1],
                    ]
                }));
                for &(p, mask) in &self.close {
                    if !near_to(mask, i) {
                        continue;
                    }
                    // d < d0 - CLOSE_SLACK, squared; never when d0 <= CLOSE_SLACK
                    let (dx, dy) = (p[0] - c.center[0], p[1] - c.center[1]);
                    let floor = (dx * dx + dy * dy).sqrt() - CLOSE_SLACK;
                    if floor <= 0.0 {
                        continue;
                    }
                    let floor2 = floor * floor;
                    for rc in arena.iter() {
                        let q = [p[0] - rc[0], p[1] - rc[1]];
                        if segment_distance2(q, seg, inv_l2) < floor2 {
                            return false;
                        }
                    }
                }
            }
        }
        true
    }

    /// How far short of the kept clearance the trajectory `st` brings a footprint circle of a
    /// mover's disc at the same moment (sampled every [`MOVER_STEP`] or less while the base
    /// moves, and exactly from the end of `st`, the base at rest where it stopped, to
    /// `horizon`), counted
    /// from the clearance there is now when that is less: the least of `gap(t) - min(keep,
    /// gap(0))` over movers, circles and times, a gap below 0 (the two meet) counted as 0;
    /// 0 or more when it keeps clear (and with no movers). With it, the first time they
    /// meet (infinite: never). It stops early, with what it has, once either falls below
    /// `least` (shortfall, time): the caller refuses the trajectory then.
    fn mover_shortfall(&mut self, st: &Stopping, horizon: f64, least: (f64, f64)) -> (f64, f64) {
        if self.movers.is_empty() {
            return (0.0, f64::INFINITY);
        }
        let keep = self.config.keep();
        // the base's pose (distance along `dir`, sine and cosine of the turn) every
        // MOVER_STEP or less while it moves, once a call; at rest from the last one on
        let n = ((st.t_end / MOVER_STEP).ceil() as usize).clamp(1, 400);
        let mut poses = std::mem::take(&mut self.mover_poses);
        poses.clear();
        poses.extend((0..=n).map(|k| {
            let t = st.t_end * k as f64 / n as f64;
            let (sn, cs) = st.th_at(t).sin_cos();
            [t, st.s_at(t), sn, cs]
        }));
        let (mut worst, mut meet) = (0.0f64, f64::INFINITY);
        'movers: for m in &self.movers {
            // one that cannot come within the kept clearance of any circle in the time adds
            // nothing (the base goes at most s_stop, the mover at its speed)
            let far = hypot(m.center[0], m.center[1])
                - m.radius
                - self.reach
                - st.s_stop
                - hypot(m.velocity[0], m.velocity[1]) * horizon;
            if far > keep {
                continue;
            }
            for c in &self.circles {
                let r = c.radius + m.radius;
                let at = |p: &[f64; 4]| {
                    [
                        p[3] * c.center[0] - p[2] * c.center[1] + p[1] * st.dir[0],
                        p[2] * c.center[0] + p[3] * c.center[1] + p[1] * st.dir[1],
                    ]
                };
                let gap = |p: &[f64; 4]| {
                    let q = at(p);
                    hypot(
                        m.center[0] + m.velocity[0] * p[0] - q[0],
                        m.center[1] + m.velocity[1] * p[0] - q[1],
                    ) - r
                };
                let g0 = gap(&poses[0]);
                let floor = keep.min(g0);
                let (mut t_prev, mut g_prev) = (0.0, g0);
                for p in &poses[1..] {
                    let g = gap(p);
                    if g < 0.0 && meet > t_prev {
                        // where the gap crosses 0, between the samples (linearly)
                        let cross = if g_prev > 0.0 {
                            t_prev + (p[0] - t_prev) * g_prev / (g_prev - g)
                        } else {
                            t_prev
                        };
                        meet = meet.min(cross);
                    }
                    (t_prev, g_prev) = (p[0], g);
                    worst = worst.min(g.max(0.0) - floor);
                }
                // at rest from the end of the stop to the horizon: the mover's nearest
                // approach and first contact on that straight line, exactly
                let (t0, rest) = (st.t_end, at(&poses[n]));
                let q0 = [
                    m.center[0] + m.velocity[0] * t0 - rest[0],
                    m.center[1] + m.velocity[1] * t0 - rest[1],
                ];
                let v = m.velocity;
                let vv = v[0] * v[0] + v[1] * v[1];
                let qv = q0[0] * v[0] + q0[1] * v[1];
                let span = (horizon - t0).max(0.0);
                let tau = if vv > 0.0 {
                    (-qv / vv).clamp(0.0, span)
                } else {
                    0.0
                };
                let g_min = hypot(q0[0] + v[0] * tau, q0[1] + v[1] * tau) - r;
                worst = worst.min(g_min.max(0.0) - floor);
                if g_min < 0.0 {
                    // |q0 + v t| = r: the earlier root, from the rest's start
                    let c0 = q0[0] * q0[0] + q0[1] * q0[1] - r * r;
                    let t_in = if c0 <= 0.0 {
                        0.0
                    } else {
                        let disc = (qv * qv - vv * c0).max(0.0);
                        (-qv - disc.sqrt()) / vv
                    };
                    meet = meet.min(t0 + t_in.clamp(0.0, span));
                }
                if worst < least.0 || meet < least.1 {
                    break 'movers; // refused: the rest cannot raise either
                }
            }
        }
        self.mover_poses = poses;
        (worst, meet)
    }
}

/// The base model of a stopping trajectory (see [`Governor::check_trajectory`]): the velocity
/// moves to the dynamic window's answer to `command` at once and is held for one cycle plus the
/// latency, then brakes at `a_max` along the same direction while the turn rate brakes at
/// `alpha_max`.
#[derive(Debug, Clone, Copy)]
struct Stopping {
    v1: [f64; 3],
    speed: f64,
    dir: [f64; 2],
    hold: f64,
    t_stop: f64,
    t_turn: f64,
    total_turn: f64,
    t_end: f64,
    s_stop: f64,
    a_max: f64,
    alpha_max: f64,
}

impl Stopping {
    fn new(lim: &MotionLimits, latency: f64, command: [f64; 3], v0: [f64; 3]) -> Self {
        let v1 = lim.window(v0, command);
        let speed = hypot(v1[0], v1[1]);
        let dir = if speed > 0.0 {
            [v1[0] / speed, v1[1] / speed]
        } else {
            [1.0, 0.0]
        };
        let hold = lim.dt + latency;
        let t_stop = speed / lim.a_max;
        let t_turn = v1[2].abs() / lim.alpha_max;
        Stopping {
            v1,
            speed,
            dir,
            hold,
            t_stop,
            t_turn,
            total_turn: v1[2].abs() * hold + v1[2] * v1[2] / (2.0 * lim.alpha_max),
            t_end: hold + t_stop.max(t_turn),
            s_stop: speed * hold + speed * speed / (2.0 * lim.a_max),
            a_max: lim.a_max,
            alpha_max: lim.alpha_max,
        }
    }

    /// Whether every intermediate of `s_at` and `th_at` stays finite (with headroom).
    fn finite(&self) -> bool {
        (4.0 * (self.s_stop + self.total_turn + self.t_end)).is_finite()
    }

    /// The origin's distance along `dir` at time `t` \[m\].
    fn s_at(&self, t: f64) -> f64 {
        let (speed, hold) = (self.speed, self.hold);
        if t <= hold {
            speed * t
        } else {
            let tau = (t - hold).min(self.t_stop);
            speed * hold + speed * tau - 0.5 * self.a_max * tau * tau
        }
    }

    /// The heading turned through at time `t` \[rad\].
    fn th_at(&self, t: f64) -> f64 {
        let (w, hold) = (self.v1[2], self.hold);
        if t <= hold {
            w * t
        } else {
            let tau = (t - hold).min(self.t_turn);
            w * hold + w * tau - 0.5 * w.signum() * self.alpha_max * tau * tau
        }
    }
}

/// The bounds of the piece of a stopping trajectory between two times, for one circle: the
/// start of the centre's segment, its length, the squared radius of the swept disc, and
/// whether the piece turns the centre little enough to be checked as it is.
type Capsule = ([f64; 2], f64, f64, bool);

/// Check the two halves (by heading) of the piece `span` whose bounds hold the points
/// `arena[points]`: each half's points are appended to `arena` and checked further, down to
/// pieces that need no halving, where any point inside is a hit (false). The arena holds at most
/// `MAX_DEPTH + 1` subsets at a time (each is dropped once checked).
#[allow(clippy::too_many_arguments)]
fn descend(
    capsule: &impl Fn(f64, f64) -> Capsule,
    th_at: &impl Fn(f64) -> f64,
    t_end: f64,
    dir: [f64; 2],
    span: (f64, f64),
    depth: usize,
    points: std::ops::Range<usize>,
    arena: &mut Vec<[f64; 2]>,
) -> bool {
    let (t_a, t_b) = span;
    let mid = 0.5 * (th_at(t_a).abs() + th_at(t_b).abs());
    let t_m = time_at_turn(mid, th_at, t_end).clamp(t_a, t_b);
    for half in [(t_a, t_m), (t_m, t_b)] {
        let (a, len, rho2, leaf) = capsule(half.0, half.1);
        let from = arena.len();
        for k in points.clone() {
            let p = arena[k];
            if disc_hits(a, dir, len, rho2, p) {
                arena.push(p);
            }
        }
        let to = arena.len();
        if to > from {
            if leaf || depth + 1 >= MAX_DEPTH {
                return false;
            }
            if !descend(capsule, th_at, t_end, dir, half, depth + 1, from..to, arena) {
                return false;
            }
        }
        arena.truncate(from);
    }
    true
}

/// The time in `[0, t_end]` at which the heading `th_at` has turned by `turn` in absolute value
/// (by bisection; the heading turns monotonically).
fn time_at_turn(turn: f64, th_at: &impl Fn(f64) -> f64, t_end: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, t_end);
    for _ in 0..30 {
        let mid = 0.5 * (lo + hi);
        if th_at(mid).abs() < turn {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    hi
}

/// The largest fraction in \[0, 1\] that `safe` accepts: 1 when it accepts 1, else found to
/// 1/32 by bisection (0, a stop, when no fraction is accepted: nothing brakes harder, whether
/// or not the stop itself keeps the clearance).
fn largest_safe(mut safe: impl FnMut(f64) -> bool) -> f64 {
    if safe(1.0) {
        return 1.0;
    }
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..BISECTIONS {
        let mid = 0.5 * (lo + hi);
        if safe(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

/// The squared distance from `q` to the segment from the origin to `seg`, given
/// `inv_l2 = 1 / |seg|^2` (0 for a segment of no length).
#[inline]
fn segment_distance2(q: [f64; 2], seg: [f64; 2], inv_l2: f64) -> f64 {
    let f = ((q[0] * seg[0] + q[1] * seg[1]) * inv_l2).clamp(0.0, 1.0);
    let (dx, dy) = (q[0] - f * seg[0], q[1] - f * seg[1]);
    dx * dx + dy * dy
}

/// Whether point `p` was near circle `i` at the start (`mask` from the partition of `decide`;
/// circles from the 65th on are never exempt).
fn near_to(mask: u64, i: usize) -> bool {
    i < 64 && mask & (1 << i) != 0
}

/// Where the points of a call came from.
#[derive(Clone, Copy)]
enum Source<'a> {
    Scan(&'a LaserScan<'a>),
    Points,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::footprint::Footprint;

    #[test]
    fn a_cut_command_gives_way_to_its_slide_when_that_keeps_more() {
        // a disc r 0.3 beside a wall 0.45 m to its left, moving at (0.8, 0.15) m/s and told to
        // go on: its stopping trajectory comes within 0.055 m of the wall; along the wall, not
        let fp = Footprint::from_circles(vec![Circle::new([0.0, 0.0], 0.3).unwrap()]).unwrap();
        let cfg = GovernorConfig {
            safe_distance: 0.1,
            ..GovernorConfig::default()
        };
        let mut gov = Governor::new(&fp, cfg).unwrap();
        let wall: Vec<[f64; 2]> = (0..81).map(|i| [-2.0 + 0.1 * i as f64, 0.45]).collect();
        let (u, v0) = ([0.8, 0.15, 0.0], Some([0.8, 0.15, 0.0]));
        let cut = gov
            .govern_prepared(None, &wall, u, v0, (false, None))
            .unwrap();
        assert!(cut.scale < 1.0, "{cut:?}");
        let slide = Some([0.8, 0.0, 0.0]);
        let g = gov
            .govern_prepared(None, &wall, u, v0, (false, slide))
            .unwrap();
        assert_eq!(
            (g.vx, g.vy, g.intervention),
            (0.8, 0.0, Intervention::Scaled)
        );
        assert!((g.scale - 0.8 / 0.8f64.hypot(0.15)).abs() < 1e-12, "{g:?}");
        // a command the governor leaves alone is sent as it is (away from the wall)
        let away = [0.5, -0.2, 0.0];
        let g = gov
            .govern_prepared(None, &wall, away, Some(away), (false, slide))
            .unwrap();
        assert_eq!(
            (g.vx, g.vy, g.intervention),
            (0.5, -0.2, Intervention::None)
        );
        // each call counted once
        assert_eq!(gov.stats().cycles, 3);
    }
}
