//! The simulated lidar (`docs/ALGORITHM.md`, "Simulator"): evenly spread beams, ray cast
//! against the world from the robot origin, optional seeded Gaussian range noise.

use super::world::{ScanScratch, World};
use crate::error::{non_negative, Error, Result};
use std::f64::consts::{PI, TAU};

/// Lidar parameters. Defaults: the paper's sensor (1440 beams over the full circle, 4 m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LidarConfig {
    /// Number of beams, >= 1 (1440).
    pub beams: usize,
    /// Field of view \[rad\], in (0, 2 pi] (2 pi). At least `2 pi - 1e-9` means the full circle.
    pub fov: f64,
    /// Longest range \[m\], > 0 (4.0); may be `+inf`. Beams with no hit within it read `+inf`.
    pub range_max: f64,
    /// Standard deviation of the Gaussian range noise \[m\], >= 0 (0: exact ranges).
    pub noise_std: f64,
    /// Seed of the noise generator and of the dropouts (0).
    pub seed: u64,
    /// Fraction of beams dropped at random in each scan, in \[0, 1) (0); a dropped beam reads
    /// NaN, as a driver reports a beam without a valid echo.
    pub dropout: f64,
    /// A time window `[start, end]` \[s\] in which every beam reads NaN (a sensor blackout).
    pub blackout: Option<[f64; 2]>,
}

impl Default for LidarConfig {
    fn default() -> Self {
        LidarConfig {
            beams: 1440,
            fov: TAU,
            range_max: 4.0,
            noise_std: 0.0,
            seed: 0,
            dropout: 0.0,
            blackout: None,
        }
    }
}

impl LidarConfig {
    /// Check every field; the error names the field.
    pub fn validate(&self) -> Result<()> {
        if self.beams == 0 {
            return Err(Error::invalid("beams", "must be >= 1, got 0"));
        }
        if self.beams > MAX_BEAMS {
            return Err(Error::invalid(
                "beams",
                format!("must be at most {MAX_BEAMS}, got {}", self.beams),
            ));
        }
        if !(self.fov.is_finite() && self.fov > 0.0 && self.fov <= TAU + 1e-9) {
            return Err(Error::invalid(
                "fov",
                format!("must be in (0, 2 pi], got {}", self.fov),
            ));
        }
        if self.range_max.is_nan() || self.range_max <= 0.0 {
            return Err(Error::invalid(
                "range_max",
                format!("must be > 0 (may be inf), got {}", self.range_max),
            ));
        }
        non_negative("noise_std", self.noise_std)?;
        if !(self.dropout.is_finite() && (0.0..1.0).contains(&self.dropout)) {
            return Err(Error::invalid(
                "dropout",
                format!("must be in [0, 1), got {}", self.dropout),
            ));
        }
        if let Some([a, b]) = self.blackout {
            if !(a.is_finite() && b.is_finite() && a >= 0.0 && b >= a) {
                return Err(Error::invalid(
                    "blackout",
                    format!("must be [start, end] with 0 <= start <= end, got [{a}, {b}]"),
                ));
            }
        }
        Ok(())
    }

    /// Whether the beams cover the full circle (`fov >= 2 pi - 1e-9`).
    pub fn is_full_circle(&self) -> bool {
        self.fov >= TAU - 1e-9
    }

    /// `(angle_min, angle_increment)` of the beams in the robot frame: full circle
    /// `(-pi, 2 pi / beams)`; otherwise `(-fov / 2, fov / (beams - 1))`, and a single beam of a
    /// partial field of view points straight ahead (`(0, fov)`).
    pub fn angles(&self) -> (f64, f64) {
        let n = self.beams.max(1);
        if self.is_full_circle() {
            (-PI, TAU / n as f64)
        } else if n == 1 {
            (0.0, self.fov)
        } else {
            (-0.5 * self.fov, self.fov / (n - 1) as f64)
        }
    }
}

/// Upper bound on the number of beams (a 0.0036 degree resolution).
pub const MAX_BEAMS: usize = 100_000;

/// The beam layout: robot-frame unit directions and the map from an angular interval to the
/// beams inside it.
#[derive(Debug, Clone)]
pub(crate) struct Beams {
    angle_min: f64,
    inc: f64,
    full: bool,
    dirs: Vec<[f64; 2]>,
}

impl Beams {
    fn new(cfg: &LidarConfig) -> Self {
        let (angle_min, inc) = cfg.angles();
        let dirs = (0..cfg.beams)
            .map(|k| {
                let (s, c) = (angle_min + k as f64 * inc).sin_cos();
                [c, s]
            })
            .collect();
        Beams {
            angle_min,
            inc,
            full: cfg.is_full_circle(),
            dirs,
        }
    }

    /// Robot-frame unit direction of each beam.
    pub(crate) fn dirs(&self) -> &[[f64; 2]] {
        &self.dirs
    }

    /// Call `f(k)` for every beam `k` whose world direction lies in `[start, start + width]`
    /// (world angles; the sensor faces `yaw`), with a margin of 1e-9 rad on both sides. A beam
    /// may be visited twice; `width >= 2 pi` visits every beam once.
    #[inline]
    pub(crate) fn visit(&self, yaw: f64, start: f64, width: f64, mut f: impl FnMut(usize)) {
        let n = self.dirs.len();
        if n == 0 {
            return;
        }
        if width >= TAU || !start.is_finite() || !width.is_finite() {
            (0..n).for_each(f);
            return;
        }
        const MARGIN: f64 = 1e-9;
        let rel = (start - yaw - self.angle_min).rem_euclid(TAU);
        let inc = self.inc;
        if self.full {
            let k0 = ((rel - MARGIN) / inc).ceil() as i64;
            let k1 = (((rel + width + MARGIN) / inc).floor() as i64).min(k0 + n as i64 - 1);
            for k in k0..=k1 {
                f(k.rem_euclid(n as i64) as usize);
            }
        } else {
            let last = (n - 1) as f64;
            for shift in [0.0, -TAU] {
                let k0 = ((rel + shift - MARGIN) / inc).ceil().max(0.0);
                let k1 = ((rel + shift + width + MARGIN) / inc).floor().min(last);
                if k0 <= k1 {
                    for k in k0 as usize..=k1 as usize {
                        f(k);
                    }
                }
            }
        }
    }
}

/// SplitMix64 (Steele, Lea & Flood 2014): a 64-bit generator made of integer operations only,
/// so a seed gives the same stream on every machine.
#[derive(Debug, Clone)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    /// A generator started from `seed`.
    pub fn new(seed: u64) -> Self {
        SplitMix64 { state: seed }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A uniform number in (0, 1] (53 random bits).
    pub fn next_unit(&mut self) -> f64 {
        ((self.next_u64() >> 11) + 1) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

/// Standard normal numbers by the Box-Muller transform of [`SplitMix64`] uniforms; each pair of
/// uniforms gives two numbers, used in turn.
#[derive(Debug, Clone)]
pub struct Gaussian {
    rng: SplitMix64,
    spare: Option<f64>,
}

impl Gaussian {
    /// A generator started from `seed`.
    pub fn new(seed: u64) -> Self {
        Gaussian {
            rng: SplitMix64::new(seed),
            spare: None,
        }
    }

    /// The next standard normal number.
    pub fn sample(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        let u1 = self.rng.next_unit(); // in (0, 1]: ln is finite
        let u2 = self.rng.next_unit();
        let r = (-2.0 * u1.ln()).sqrt();
        let (s, c) = (TAU * u2).sin_cos();
        self.spare = Some(r * s);
        r * c
    }
}

/// A lidar: the beam layout, the noise generator and the range buffer of the last scan.
#[derive(Debug, Clone)]
pub struct Lidar {
    config: LidarConfig,
    beams: Beams,
    noise: Gaussian,
    /// The dropouts' generator (its own stream: the noise does not change with `dropout`).
    drops: SplitMix64,
    ranges: Vec<f64>,
    scratch: ScanScratch,
}

/// Mixed into the seed of the dropouts' generator.
const DROP_STREAM: u64 = 0xD1B5_4A32_D192_ED03;

impl Lidar {
    /// A lidar for `config` (validated; errors name the field).
    pub fn new(config: LidarConfig) -> Result<Self> {
        config.validate()?;
        Ok(Lidar {
            config,
            beams: Beams::new(&config),
            noise: Gaussian::new(config.seed),
            drops: SplitMix64::new(config.seed ^ DROP_STREAM),
            ranges: vec![f64::INFINITY; config.beams],
            scratch: ScanScratch::default(),
        })
    }

    /// The configuration.
    pub fn config(&self) -> &LidarConfig {
        &self.config
    }

    /// `(angle_min, angle_increment)` in the robot frame (see [`LidarConfig::angles`]).
    pub fn angles(&self) -> (f64, f64) {
        (self.beams.angle_min, self.beams.inc)
    }

    /// The ranges of the last scan (`+inf` before the first).
    pub fn ranges(&self) -> &[f64] {
        &self.ranges
    }

    /// Restart the noise generator from the configured seed.
    pub fn reset_noise(&mut self) {
        self.noise = Gaussian::new(self.config.seed);
        self.drops = SplitMix64::new(self.config.seed ^ DROP_STREAM);
    }

    /// Scan `world` at time `t` from the robot at `pose` (x, y, yaw): beam `k` at robot-frame
    /// angle `angle_min + k * angle_increment`, range to the first hit or `+inf`. With noise,
    /// every beam draws one normal number (hit or not, so the stream does not depend on the
    /// scene) and a hit reads `max(0, range + noise_std * z)`. With `dropout`, every beam draws
    /// one uniform number from a stream of its own and reads NaN when it falls below
    /// `dropout`; within the `blackout` window every beam reads NaN. No allocation once warm.
    pub fn scan(&mut self, world: &World, pose: [f64; 3], t: f64) -> &[f64] {
        world.scan_into(
            pose,
            &self.beams,
            self.config.range_max,
            t,
            &mut self.scratch,
            &mut self.ranges,
        );
        if self.config.noise_std > 0.0 {
            let sd = self.config.noise_std;
            for r in self.ranges.iter_mut() {
                let z = self.noise.sample();
                if r.is_finite() {
                    *r = (*r + sd * z).max(0.0);
                }
            }
        }
        if self.config.dropout > 0.0 {
            let p = self.config.dropout;
            for r in self.ranges.iter_mut() {
                if self.drops.next_unit() <= p {
                    *r = f64::NAN;
                }
            }
        }
        if let Some([a, b]) = self.config.blackout {
            if t >= a && t < b {
                self.ranges.fill(f64::NAN);
            }
        }
        &self.ranges
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splitmix_reference_values() {
        // first outputs of SplitMix64 from seed 0 (reference implementation)
        let mut r = SplitMix64::new(0);
        assert_eq!(r.next_u64(), 0xE220_A839_7B1D_CDAF);
        assert_eq!(r.next_u64(), 0x6E78_9E6A_A1B9_65F4);
    }

    #[test]
    fn gaussian_moments() {
        let mut g = Gaussian::new(42);
        let n = 200_000;
        let (mut s1, mut s2) = (0.0, 0.0);
        for _ in 0..n {
            let z = g.sample();
            s1 += z;
            s2 += z * z;
        }
        let mean = s1 / n as f64;
        let var = s2 / n as f64 - mean * mean;
        assert!(mean.abs() < 0.01, "mean {mean}");
        assert!((var - 1.0).abs() < 0.02, "var {var}");
    }

    #[test]
    fn beam_layout() {
        let full = LidarConfig::default();
        let (a, i) = full.angles();
        assert_eq!(a, -PI);
        assert!((i - TAU / 1440.0).abs() < 1e-15);
        let part = LidarConfig {
            beams: 181,
            fov: PI,
            ..LidarConfig::default()
        };
        let (a, i) = part.angles();
        assert!((a + PI / 2.0).abs() < 1e-15 && (i - PI / 180.0).abs() < 1e-15);
        let one = LidarConfig {
            beams: 1,
            fov: 1.0,
            ..LidarConfig::default()
        };
        assert_eq!(one.angles(), (0.0, 1.0));
    }

    #[test]
    fn visit_covers_the_interval() {
        for cfg in [
            LidarConfig::default(),
            LidarConfig {
                beams: 37,
                fov: 2.0,
                ..LidarConfig::default()
            },
            LidarConfig {
                beams: 1,
                fov: 1.0,
                ..LidarConfig::default()
            },
        ] {
            let b = Beams::new(&cfg);
            let (amin, inc) = cfg.angles();
            for yaw in [-3.0, -0.3, 0.0, 1.1, 2.9] {
                for (start, width) in [(-3.5, 0.2), (0.1, 0.0), (3.0, 0.5), (-1.0, 3.0)] {
                    let mut seen = vec![false; cfg.beams];
                    b.visit(yaw, start, width, |k| seen[k] = true);
                    for (k, &s) in seen.iter().enumerate() {
                        let ang = yaw + amin + k as f64 * inc;
                        let off = (ang - start).rem_euclid(TAU);
                        let inside = off <= width - 1e-9 || off >= TAU - 1e-10;
                        if inside {
                            assert!(s, "beam {k} at {ang} not visited for [{start}, +{width}]");
                        }
                        let outside = off > width + 1e-6 && off < TAU - 1e-6;
                        if outside {
                            assert!(!s, "beam {k} at {ang} visited for [{start}, +{width}]");
                        }
                    }
                }
            }
        }
    }
}
