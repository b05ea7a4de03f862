//! The one place that decides which instruction set the optimized loops run with.
//!
//! Each hot loop has a plain form and, on x86-64, a form compiled for AVX2 (some with FMA) that
//! gives the same values (`docs/ALGORITHM.md`, "Conventions"; the golden tests hold on both,
//! also under emulation, `scripts/test-emulated.sh`). Which one runs is decided here, once per process: the CPU's
//! features, detected at run time, unless the environment variable `FUZZYAVOID_SIMD=plain`
//! asks for the plain forms everywhere (to compare, or to rule them out when chasing a fault).

use std::sync::OnceLock;

/// The instruction set the optimized loops use.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Level {
    /// The plain loops (any CPU; every other architecture than x86-64).
    Plain,
    /// AVX2 without FMA.
    Avx2,
    /// AVX2 and FMA.
    Avx2Fma,
}

impl Level {
    /// `"plain"`, `"avx2"` or `"avx2+fma"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Level::Plain => "plain",
            Level::Avx2 => "avx2",
            Level::Avx2Fma => "avx2+fma",
        }
    }
}

/// The level of this process: detected once, then kept.
pub fn level() -> Level {
    static LEVEL: OnceLock<Level> = OnceLock::new();
    *LEVEL.get_or_init(|| {
        if std::env::var("FUZZYAVOID_SIMD").is_ok_and(|v| v.eq_ignore_ascii_case("plain")) {
            return Level::Plain;
        }
        detect()
    })
}

#[cfg(target_arch = "x86_64")]
fn detect() -> Level {
    match (
        std::arch::is_x86_feature_detected!("avx2"),
        std::arch::is_x86_feature_detected!("fma"),
    ) {
        (true, true) => Level::Avx2Fma,
        (true, false) => Level::Avx2,
        _ => Level::Plain,
    }
}

#[cfg(not(target_arch = "x86_64"))]
fn detect() -> Level {
    Level::Plain
}

/// Whether the AVX2 forms run (only ever true where the CPU has AVX2).
#[inline]
#[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))] // (callers are x86-64 only)
pub(crate) fn avx2() -> bool {
    level() >= Level::Avx2
}

/// Whether the AVX2 + FMA forms run (only ever true where the CPU has both).
#[inline]
#[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))] // (callers are x86-64 only)
pub(crate) fn avx2_fma() -> bool {
    level() == Level::Avx2Fma
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_level_never_claims_more_than_the_cpu_has() {
        #[cfg(target_arch = "x86_64")]
        {
            if avx2() {
                assert!(std::arch::is_x86_feature_detected!("avx2"));
            }
            if avx2_fma() {
                assert!(std::arch::is_x86_feature_detected!("fma"));
            }
        }
        #[cfg(not(target_arch = "x86_64"))]
        assert_eq!(level(), Level::Plain);
        assert!(["plain", "avx2", "avx2+fma"].contains(&level().as_str()));
    }
}
