//! [`SimulationBuilder`]: a [`Simulation`] from named parts, each with its default.

use super::{EpisodeConfig, LidarConfig, MotionConfig, Simulation, World};
use crate::error::Result;
use crate::nav::NavConfig;
use crate::{Controller, Footprint};

/// Builds a [`Simulation`] from named parts; what is not given keeps its default: an empty
/// world, the start at the origin facing +x, the paper's lidar ([`LidarConfig::default`]), the
/// base's limits ([`MotionConfig::default`]), the default endings ([`EpisodeConfig::new`]) and
/// no navigation layer. [`SimulationBuilder::build`] checks everything as
/// [`Simulation::new`] does (the errors name the field).
///
/// ```
/// use fuzzyavoid::sim::{Obstacle, ObstacleShape, Simulation, World};
/// use fuzzyavoid::{Controller, Footprint, Params};
/// let fp = Footprint::with_arms(0.3, &[])?; // one circle, r 0.3 m
/// let ctrl = Controller::new(fp.clone(), Params::default())?;
/// let post = Obstacle::new("post", ObstacleShape::Circle { center: [1.5, 0.1], radius: 0.2 })?;
/// let mut sim = Simulation::builder(fp, ctrl, [3.0, 0.0])
///     .world(World::new(vec![post])?)
///     .max_time(20.0)
///     .build()?;
/// let result = sim.run();
/// assert!(result.min_clearance > 0.0);
/// # Ok::<(), fuzzyavoid::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct SimulationBuilder {
    footprint: Footprint,
    controller: Controller,
    world: Option<World>,
    start: [f64; 3],
    lidar: LidarConfig,
    motion: MotionConfig,
    episode: EpisodeConfig,
    navigation: Option<NavConfig>,
    waypoints: Vec<[f64; 2]>,
}

impl Simulation {
    /// A [`SimulationBuilder`] for the robot with `footprint` (the body that collides), driven
    /// by `controller`, to `goal` (world frame \[m\]).
    pub fn builder(
        footprint: Footprint,
        controller: Controller,
        goal: [f64; 2],
    ) -> SimulationBuilder {
        SimulationBuilder {
            footprint,
            controller,
            world: None,
            start: [0.0, 0.0, 0.0],
            lidar: LidarConfig::default(),
            motion: MotionConfig::default(),
            episode: EpisodeConfig::new(goal),
            navigation: None,
            waypoints: Vec::new(),
        }
    }
}

impl SimulationBuilder {
    /// The world (default: empty).
    pub fn world(mut self, world: World) -> Self {
        self.world = Some(world);
        self
    }

    /// The start pose (x, y, yaw) \[m, rad\] (default: the origin, facing +x).
    pub fn start(mut self, pose: [f64; 3]) -> Self {
        self.start = pose;
        self
    }

    /// The lidar.
    pub fn lidar(mut self, lidar: LidarConfig) -> Self {
        self.lidar = lidar;
        self
    }

    /// The base's limits and cycle time.
    pub fn motion(mut self, motion: MotionConfig) -> Self {
        self.motion = motion;
        self
    }

    /// All the endings at once; its `goal` replaces the builder's.
    pub fn episode(mut self, episode: EpisodeConfig) -> Self {
        self.episode = episode;
        self
    }

    /// The time limit \[s\].
    pub fn max_time(mut self, max_time: f64) -> Self {
        self.episode.max_time = max_time;
        self
    }

    /// How near the goal counts as reached \[m\].
    pub fn goal_tolerance(mut self, tolerance: f64) -> Self {
        self.episode.goal_tolerance = tolerance;
        self
    }

    /// The navigation layer (`None`: off, the default).
    pub fn navigation(mut self, navigation: Option<NavConfig>) -> Self {
        self.navigation = navigation;
        self
    }

    /// Points to pass in order before the goal (world frame \[m\]).
    pub fn waypoints(mut self, waypoints: Vec<[f64; 2]>) -> Self {
        self.waypoints = waypoints;
        self
    }

    /// The simulation. Errors: as [`Simulation::new`], [`Simulation::set_navigation`] and
    /// [`Simulation::set_waypoints`], each naming the field.
    pub fn build(self) -> Result<Simulation> {
        let world = match self.world {
            Some(w) => w,
            None => World::new(Vec::new())?,
        };
        let mut sim = Simulation::new(
            self.footprint,
            self.controller,
            world,
            self.start,
            self.lidar,
            self.motion,
            self.episode,
        )?;
        if self.navigation.is_some() {
            sim.set_navigation(self.navigation)?;
        }
        if !self.waypoints.is_empty() {
            sim.set_waypoints(self.waypoints)?;
        }
        Ok(sim)
    }
}
