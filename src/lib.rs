//! # fuzzyavoid
//!
//! Reactive obstacle avoidance for omnidirectional robots whose footprint changes (a body with
//! arms, a tray, a carried load), after Yorozu & Takahashi, "Obstacle Avoidance with
//! Translational and Efficient Rotational Motion Control Considering Movable Gaps and
//! Footprint for Autonomous Mobile Robot", IJCAS 14(5), 2016.
//!
//! One cycle takes the obstacle points of a scan (robot frame) and the goal, and returns
//! `(vx, vy, omega)`: a travel direction from fuzzy membership functions over direction
//! (translational control, eq. 3-9) and a turn from the movable gaps of the scan and the width
//! of the free space (rotational control, eq. 10-21), so the robot turns only when a gap
//! needs it.
//!
//! ```
//! use fuzzyavoid::{Arm, Controller, Footprint, Params, Side};
//! let arm = |side, y: f64| Arm { side, axis: [0.0, y], length: 0.25, radius: 0.25,
//!                                angle: 45f64.to_radians() };
//! let fp = Footprint::with_arms(0.35, &[arm(Side::Left, 0.25), arm(Side::Right, -0.25)])?;
//! let mut ctrl = Controller::new(fp, Params::default())?;
//! let wall: Vec<[f64; 2]> = (0..40).map(|i| [-1.0 + 0.1 * i as f64, 1.2]).collect();
//! let cmd = ctrl.step(&wall, [3.0, 0.0])?;
//! assert!(cmd.speed > 0.0 && cmd.speed <= 0.5);
//! # Ok::<(), fuzzyavoid::Error>(())
//! ```
//!
//! A whole run is a scenario file (`docs/scenario-format.md`), read by [`scenario::Scenario`]:
//! it builds the footprint, the controller with its safety layer, and the simulated episode.
//!
//! ```
//! use fuzzyavoid::scenario::Scenario;
//! let s = Scenario::from_toml(r#"
//!     obstacles = [{ kind = "segment", points = [[-1.0, 1.2], [9.0, 1.2]] }]
//!     [controller]
//!     v_max = 0.8
//!     [start]
//!     pose = [0.0, 0.0, 0.0]
//!     [goal]
//!     position = [6.0, 0.0]
//! "#)?;
//! let fp = s.footprint()?;                 // the paper's robot: body and two arms
//! assert_eq!(fp.circles().len(), 3);
//! let mut ctrl = s.controller(None)?;       // its parameters, in the file's mode
//! let wall: Vec<[f64; 2]> = (0..40).map(|i| [-1.0 + 0.1 * i as f64, 1.2]).collect();
//! let cmd = ctrl.step(&wall, s.episode.goal)?;
//! assert!(cmd.speed > 0.0 && cmd.speed <= 0.8);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

// Index loops over several parallel grid arrays read better than zipped iterators here.
#![allow(clippy::needless_range_loop)]

pub mod angle;
pub mod controller;
pub(crate) mod distance;
pub mod error;
pub mod footprint;
pub mod gaps;
pub mod geometry;
pub mod grid;
pub mod nav;
pub mod params;
pub mod rotational;
pub mod safety;
pub mod scan;
pub mod scenario;
pub mod sim;
pub mod simd;
pub mod track;
pub mod translational;

#[cfg(feature = "python")]
mod python;

pub use controller::{Command, Controller, Memberships};
pub use error::{Error, Result};
pub use footprint::{Arm, Circle, Footprint, FootprintTables, Side};
pub use params::{Departures, Mode, Params};
pub use safety::{Governor, GovernorConfig, MotionLimits, SafetyConfig, SafetyReport};
pub use scan::LaserScan;
pub use track::{Track, Tracker, TrackerConfig};
