//! The membership grid: N direction bins `phi_k = -pi + 2 pi k / N` (`docs/ALGORITHM.md`,
//! "Conventions"), the argmax-with-ties rule, arcs of bins, and the interval-minimum painter that
//! turns eq. 3/4 and the free-distance scan of eq. 15 into O(M log M + N) work.

use crate::angle::{wrap, wrap_half};
use crate::error::{Error, Result};
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// [`wrap`] without the floating-point remainder: bit-identical to it for every input (the
/// remainder is exact, so for `a + pi` in `(-2 pi, 4 pi)` it is one exact subtraction of 2 pi
/// (Sterbenz) or the same rounded addition `rem_euclid` makes); other inputs take [`wrap`].
#[inline]
pub(crate) fn wrap_near(a: f64) -> f64 {
    let x = a + PI;
    if x > -TAU && x < 2.0 * TAU {
        wrap_diff(a)
    } else {
        wrap(a)
    }
}

/// [`wrap_near`] where `a + pi` lies in `(-2 pi, 4 pi)`, as for a difference of two angles in
/// `[-pi, pi]`: at most one turn added or taken away, as selects without branches, so that
/// loops over bins vectorise.
#[inline(always)]
pub(crate) fn wrap_diff(a: f64) -> f64 {
    let x = a + PI;
    let r = if x >= TAU { x - TAU } else { x };
    let r = if x < 0.0 { x + TAU } else { r };
    let r = r - PI;
    if r >= PI {
        r - TAU
    } else {
        r
    }
}

/// `max(start, values...)`, NaN values ignored (as by `f64::max`), with eight independent
/// maxima and compare-and-select (no chain of dependent comparisons, no NaN fix-ups).
#[inline]
pub(crate) fn max_of(values: &[f64], start: f64) -> f64 {
    let mut m8 = [start; 8];
    let mut chunks = values.chunks_exact(8);
    for c in &mut chunks {
        for (m, &v) in m8.iter_mut().zip(c) {
            *m = if v > *m { v } else { *m };
        }
    }
    for &v in chunks.remainder() {
        m8[0] = if v > m8[0] { v } else { m8[0] };
    }
    m8.iter().fold(start, |a, &b| a.max(b))
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn argmax_slice_avx2(phis: &[f64], values: &[f64], preferred: f64, tol: f64) -> usize {
    argmax_slice(phis, values, preferred, tol)
}

/// [`DirectionGrid::argmax_within`] of `values` (`values[k]` for the bin at angle `phis[k]`,
/// as many of each): the same bin, with the maximum by [`max_of`] and the bins within `tol` of
/// it sought eight at a time (one vector test for the eight, nearly always none), in loops
/// that vectorise. For callers compiled for AVX2 as well as for the baseline target.
#[inline(always)]
pub(crate) fn argmax_slice(phis: &[f64], values: &[f64], preferred: f64, tol: f64) -> usize {
    let threshold = max_of(values, f64::NEG_INFINITY) - tol;
    let phis = &phis[..values.len()];
    if preferred.abs() <= PI {
        // phi_k - preferred + pi lies in [-pi, 3 pi]: wrap_near is wrap_diff (no remainder,
        // which the compiler would compute for every lane of the vectorised search)
        nearest_candidate(phis, values, threshold, |phi| {
            wrap_diff(phi - preferred).abs()
        })
    } else {
        nearest_candidate(phis, values, threshold, |phi| {
            wrap_near(phi - preferred).abs()
        })
    }
}

/// The first bin k with `values[k] >= threshold` and the smallest `distance(phis[k])`, 0 if
/// none ([`argmax_slice`]).
#[inline(always)]
fn nearest_candidate(
    phis: &[f64],
    values: &[f64],
    threshold: f64,
    distance: impl Fn(f64) -> f64,
) -> usize {
    let mut best = 0;
    let mut best_d = f64::INFINITY;
    // the candidates in increasing k, the nearest kept (the first of equals)
    let mut consider = |k: usize, v: f64| {
        if v >= threshold {
            let d = distance(phis[k]);
            if d < best_d {
                best_d = d;
                best = k;
            }
        }
    };
    let mut chunks = values.chunks_exact(8);
    let mut k = 0;
    for c in &mut chunks {
        // no short-circuit: eight comparisons and one test
        if c.iter().fold(false, |any, &v| any | (v >= threshold)) {
            for (j, &v) in c.iter().enumerate() {
                consider(k + j, v);
            }
        }
        k += 8;
    }
    for (j, &v) in chunks.remainder().iter().enumerate() {
        consider(k + j, v);
    }
    best
}

/// [`wrap_half_near`] where `a + pi/2` lies in `(-pi, 2 pi)` (as for `a = phi - delta`, `phi`
/// in `[-pi, pi]`, `delta` in `[-pi/2, pi/2)`): selects instead of branches.
#[inline(always)]
pub(crate) fn wrap_half_diff(a: f64) -> f64 {
    let x = a + FRAC_PI_2;
    let r = if x >= PI { x - PI } else { x };
    let r = if x < 0.0 { x + PI } else { r };
    let r = r - FRAC_PI_2;
    if r >= FRAC_PI_2 {
        r - PI
    } else {
        r
    }
}

/// [`wrap_half`] without the floating-point remainder; bit-identical like [`wrap_near`].
#[inline]
pub(crate) fn wrap_half_near(a: f64) -> f64 {
    let x = a + FRAC_PI_2;
    if x > -PI && x < TAU {
        wrap_half_diff(a)
    } else {
        wrap_half(a)
    }
}

/// Largest supported number of direction bins.
pub const MAX_DIRECTIONS: usize = 1 << 17;

/// Tolerance of the argmax-with-ties rule (`docs/ALGORITHM.md`, "Conventions").
pub const TIE_EPS: f64 = 1e-12;

/// The direction grid with cached angles, cosines and sines.
#[derive(Debug, Clone, PartialEq)]
pub struct DirectionGrid {
    phi: Vec<f64>,
    cos: Vec<f64>,
    sin: Vec<f64>,
}

impl DirectionGrid {
    /// A grid of `n` bins; `n` must be a multiple of 4 and at least 8.
    pub fn new(n: usize) -> Result<Self> {
        if n < 8 || n % 4 != 0 || n > MAX_DIRECTIONS {
            return Err(Error::invalid(
                "directions",
                format!("must be a multiple of 4 in 8..={MAX_DIRECTIONS}, got {n}"),
            ));
        }
        let phi: Vec<f64> = (0..n).map(|k| -PI + TAU * k as f64 / n as f64).collect();
        let cos = phi.iter().map(|p| p.cos()).collect();
        let sin = phi.iter().map(|p| p.sin()).collect();
        Ok(DirectionGrid { phi, cos, sin })
    }

    /// Number of bins N.
    #[inline]
    pub fn len(&self) -> usize {
        self.phi.len()
    }

    /// Always false (a grid has at least 8 bins).
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.phi.is_empty()
    }

    /// Bin width 2 pi / N.
    #[inline]
    pub fn step(&self) -> f64 {
        TAU / self.len() as f64
    }

    /// `phi_k`.
    #[inline]
    pub fn phi(&self, k: usize) -> f64 {
        self.phi[k]
    }

    /// All `phi_k`.
    pub fn phis(&self) -> &[f64] {
        &self.phi
    }

    /// `cos(phi_k)` of every bin.
    #[inline]
    pub(crate) fn cos_table(&self) -> &[f64] {
        &self.cos
    }

    /// `sin(phi_k)` of every bin.
    #[inline]
    pub(crate) fn sin_table(&self) -> &[f64] {
        &self.sin
    }

    /// `cos(phi_k)`.
    #[inline]
    pub fn cos(&self, k: usize) -> f64 {
        self.cos[k]
    }

    /// `sin(phi_k)`.
    #[inline]
    pub fn sin(&self, k: usize) -> f64 {
        self.sin[k]
    }

    /// The bin nearest to angle `a`.
    #[inline]
    pub fn nearest(&self, a: f64) -> usize {
        let n = self.len();
        let t = (wrap(a) + PI) / self.step();
        (t.round() as isize).rem_euclid(n as isize) as usize
    }

    /// Bin `k + shift` modulo N.
    #[inline]
    pub fn shift(&self, k: usize, shift: isize) -> usize {
        (k as isize + shift).rem_euclid(self.len() as isize) as usize
    }

    /// argmax with ties (`docs/ALGORITHM.md`, "Conventions"): among bins within [`TIE_EPS`] of the
    /// maximum, the one with the smallest `|wrap(phi_k - preferred)|`, then the lowest k.
    pub fn argmax_with_ties(&self, value: impl Fn(usize) -> f64, preferred: f64) -> usize {
        self.argmax_within(value, preferred, TIE_EPS)
    }

    /// Like [`DirectionGrid::argmax_with_ties`] with a wider band: among bins within `tol` of
    /// the maximum, the one nearest to `preferred`, then the lowest k.
    pub fn argmax_within(&self, value: impl Fn(usize) -> f64, preferred: f64, tol: f64) -> usize {
        let n = self.len();
        // eight independent maxima (no chain of dependent comparisons); the maximum of the
        // values is the same in any order
        let mut m8 = [f64::NEG_INFINITY; 8];
        for k in (0..n - n % 8).step_by(8) {
            for (j, m) in m8.iter_mut().enumerate() {
                let v = value(k + j);
                *m = if v > *m { v } else { *m };
            }
        }
        for k in n - n % 8..n {
            let v = value(k);
            m8[0] = if v > m8[0] { v } else { m8[0] };
        }
        let max = m8.iter().fold(f64::NEG_INFINITY, |a, &b| a.max(b));
        let mut best = 0;
        let mut best_d = f64::INFINITY;
        for k in 0..n {
            if value(k) >= max - tol {
                let d = wrap_near(self.phi[k] - preferred).abs();
                if d < best_d {
                    best_d = d;
                    best = k;
                }
            }
        }
        best
    }

    /// [`DirectionGrid::argmax_within`] of `values` (`values[k]` for bin k, values beyond the
    /// last bin ignored): the same bin, by [`argmax_slice`], compiled for 4 lanes on x86-64
    /// CPUs with AVX2 (checked at run time).
    ///
    /// # Panics
    ///
    /// If `values` holds fewer values than there are bins.
    pub(crate) fn argmax_of(&self, values: &[f64], preferred: f64, tol: f64) -> usize {
        let values = &values[..self.len()];
        #[cfg(target_arch = "x86_64")]
        {
            if crate::simd::avx2() {
                // SAFETY: the CPU supports AVX2 (checked just above).
                return unsafe { argmax_slice_avx2(&self.phi, values, preferred, tol) };
            }
        }
        argmax_slice(&self.phi, values, preferred, tol)
    }

    /// The bins k with `|wrap(phi_k - center)| < half` (strict), `0 <= half <= pi/2`,
    /// as at most two increasing index ranges. Bins at the edges are decided by the exact
    /// predicate, so this agrees with evaluating every bin.
    pub fn arc(&self, center: f64, half: f64) -> Arc {
        let n = self.len() as isize;
        if half <= 0.0 {
            return Arc::EMPTY;
        }
        let step = self.step();
        let t = (wrap(center) + PI) / step;
        let hb = half / step;
        let inside = |k: isize| {
            let kk = k.rem_euclid(n) as usize;
            wrap_near(self.phi[kk] - center).abs() < half
        };
        let mut lo = (t - hb).ceil() as isize;
        let mut hi = (t + hb).floor() as isize;
        // fix the ends against the exact predicate (rounding of t and hb)
        while lo <= hi && !inside(lo) {
            lo += 1;
        }
        while lo <= hi && !inside(hi) {
            hi -= 1;
        }
        if lo > hi {
            // maybe a single bin is inside despite rounding
            let k = t.round() as isize;
            if inside(k) {
                lo = k;
                hi = k;
            } else {
                return Arc::EMPTY;
            }
        }
        while hi - lo + 1 < n && inside(lo - 1) {
            lo -= 1;
        }
        while hi - lo + 1 < n && inside(hi + 1) {
            hi += 1;
        }
        Arc::from_span(lo, hi, n)
    }
}

/// A set of bins as up to two half-open index ranges `[a.0, a.1)`, `[b.0, b.1)`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Arc {
    /// First range.
    pub a: (usize, usize),
    /// Second range (empty unless the arc crosses bin 0).
    pub b: (usize, usize),
}

impl Arc {
    /// No bins.
    pub const EMPTY: Arc = Arc {
        a: (0, 0),
        b: (0, 0),
    };

    fn from_span(lo: isize, hi: isize, n: isize) -> Arc {
        if hi - lo + 1 >= n {
            return Arc {
                a: (0, n as usize),
                b: (0, 0),
            };
        }
        let l = lo.rem_euclid(n);
        let h = hi.rem_euclid(n);
        if l <= h {
            Arc {
                a: (l as usize, h as usize + 1),
                b: (0, 0),
            }
        } else {
            Arc {
                a: (l as usize, n as usize),
                b: (0, h as usize + 1),
            }
        }
    }

    /// Whether the arc holds no bin.
    pub fn is_empty(&self) -> bool {
        self.a.0 >= self.a.1 && self.b.0 >= self.b.1
    }

    /// Whether bin k is in the arc.
    pub fn contains(&self, k: usize) -> bool {
        (self.a.0..self.a.1).contains(&k) || (self.b.0..self.b.1).contains(&k)
    }

    /// The arc as one cyclic span `(first bin, count)` on a grid of `n` bins (`(0, 0)` when
    /// empty).
    pub fn span(&self, n: usize) -> (usize, usize) {
        match (self.a.0 < self.a.1, self.b.0 < self.b.1) {
            (false, false) => (0, 0),
            (false, true) => (self.b.0, self.b.1 - self.b.0),
            (true, false) => (self.a.0, self.a.1 - self.a.0),
            (true, true) => {
                // `a` ends at bin N - 1 and `b` starts at bin 0
                debug_assert!(self.a.1 == n && self.b.0 == 0);
                (self.a.0, self.a.1 - self.a.0 + self.b.1)
            }
        }
    }

    /// The bins of the arc.
    pub fn bins(&self) -> impl Iterator<Item = usize> {
        (self.a.0..self.a.1).chain(self.b.0..self.b.1)
    }
}

/// Interval-minimum painter on the circular grid: after painting arcs in *ascending* order of
/// value, each bin holds the value of the first arc that covered it, i.e. the minimum.
/// Union-find over "next unpainted bin" makes the total work O(N alpha(N) + number of arcs).
#[derive(Debug, Clone, Default)]
pub struct MinPainter {
    next: Vec<u32>,
    /// The painted values; `fill` where no arc covered the bin.
    pub value: Vec<f64>,
}

impl MinPainter {
    /// Reset for a grid of `n` bins, every bin holding `fill`.
    pub fn reset(&mut self, n: usize, fill: f64) {
        self.next.clear();
        self.next.extend(0..=n as u32);
        self.value.clear();
        self.value.resize(n, fill);
    }

    fn find(&mut self, mut k: usize) -> usize {
        // path halving
        while self.next[k] as usize != k {
            let nk = self.next[self.next[k] as usize];
            self.next[k] = nk;
            k = nk as usize;
        }
        k
    }

    /// Paint `[lo, hi)` with `v` where not yet painted.
    pub fn paint_range(&mut self, lo: usize, hi: usize, v: f64) {
        let mut k = self.find(lo);
        while k < hi {
            self.value[k] = v;
            self.next[k] = (k + 1) as u32;
            k = self.find(k + 1);
        }
    }

    /// Paint an arc with `v` where not yet painted.
    pub fn paint(&mut self, arc: &Arc, v: f64) {
        if arc.a.0 < arc.a.1 {
            self.paint_range(arc.a.0, arc.a.1, v);
        }
        if arc.b.0 < arc.b.1 {
            self.paint_range(arc.b.0, arc.b.1, v);
        }
    }
}

/// Interval minimum on the circular grid without sorting (eq. 4 and eq. 15): each arc
/// `(first, count)` with its value is recorded in O(1) as two overlapping power-of-two blocks
/// of a sparse table (an arc across bin 0 as two ranges); [`ArcMinimum::finish`] pushes the
/// blocks down level by level, O(N log N) with simple loops, and leaves the table ready for the
/// next cycle. The result does not depend on the order of the arcs.
#[derive(Debug, Clone, Default)]
pub struct ArcMinimum {
    n: usize,
    /// `levels` rows of `n` cells; row `l` holds blocks of `2^l` cells.
    table: Vec<f64>,
    levels: usize,
    /// Whether a range was recorded since the last `finish` (otherwise there is nothing to
    /// push down).
    painted: bool,
    /// The smallest value of an arc that covers every bin.
    full: f64,
}

impl ArcMinimum {
    /// Prepare for a grid of `n` bins (allocates only when `n` changes).
    pub fn reset(&mut self, n: usize) {
        if self.n != n || self.table.is_empty() {
            self.n = n;
            self.levels = (usize::BITS - n.leading_zeros()) as usize;
            self.table.clear();
            self.table.resize(self.levels * n, f64::INFINITY);
        } else if self.painted {
            // recorded but not finished: start clean
            self.table.fill(f64::INFINITY);
        }
        self.full = f64::INFINITY;
        self.painted = false;
    }

    /// Record the arc of `count` bins starting at bin `first` (`first < N`) with value `v`.
    ///
    /// # Panics
    ///
    /// If `first >= N` (also before the first [`ArcMinimum::reset`], when N is 0).
    #[inline(always)]
    pub fn paint(&mut self, first: usize, count: usize, v: f64) {
        let n = self.n;
        // (also what keeps the unchecked cells of `paint_range` in the table)
        assert!(
            first < n,
            "ArcMinimum::paint: first bin {first} outside the {n} bins"
        );
        if count >= n {
            if v < self.full {
                self.full = v;
            }
        } else if first + count <= n {
            self.paint_range(first, count, v);
        } else {
            // across bin 0: two ranges
            self.paint_range(first, n - first, v);
            self.paint_range(0, first + count - n, v);
        }
    }

    /// Record `[first, first + count)`, `0 < count`, `first + count <= N`.
    #[inline(always)]
    fn paint_range(&mut self, first: usize, count: usize, v: f64) {
        if count == 0 {
            return;
        }
        let n = self.n;
        let l = (usize::BITS - 1 - count.leading_zeros()) as usize;
        let row = l * n;
        let a = row + first;
        let b = row + first + count - (1 << l);
        debug_assert!(l < self.levels && first + count <= n);
        // SAFETY: 2^l <= count <= N, so l < levels and a <= b < (l + 1) N <= levels N
        // (the table's length, kept by `reset`)
        unsafe {
            // no branch on the values (they are unpredictable)
            let ca = self.table.get_unchecked_mut(a);
            *ca = if v < *ca { v } else { *ca };
            let cb = self.table.get_unchecked_mut(b);
            *cb = if v < *cb { v } else { *cb };
        }
        self.painted = true;
    }

    /// Record an [`Arc`] with value `v`.
    pub fn paint_arc(&mut self, arc: &Arc, v: f64) {
        let (first, count) = arc.span(self.n);
        self.paint(first, count, v);
    }

    /// `out[k] = min(limit, values of the arcs covering bin k)`; clears the table. On x86-64
    /// CPUs with AVX2 (checked at run time) the loops are compiled for 4 lanes; the same values
    /// on every CPU (minima only).
    pub fn finish(&mut self, limit: f64, out: &mut Vec<f64>) {
        // every level (tracking the highest one written cost more in `paint` than it saved),
        // none when nothing was recorded
        let levels = if self.painted { self.levels } else { 0 };
        let base = limit.min(self.full);
        out.clear();
        #[cfg(target_arch = "x86_64")]
        let done = if crate::simd::avx2() {
            // SAFETY: the CPU supports AVX2 (checked just above).
            unsafe { push_down_avx2(&mut self.table, self.n, levels, base, out) };
            true
        } else {
            false
        };
        #[cfg(not(target_arch = "x86_64"))]
        let done = false;
        if !done {
            push_down::<false>(&mut self.table, self.n, levels, base, out);
        }
        self.full = f64::INFINITY;
        self.painted = false;
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn push_down_avx2(table: &mut [f64], n: usize, levels: usize, base: f64, out: &mut Vec<f64>) {
    push_down::<true>(table, n, levels, base, out);
}

/// The work of [`ArcMinimum::finish`] on the table of `levels` rows of `n` cells: the blocks
/// pushed down to row 0, `min(base, row 0 cell k)` appended to `out` for each k, every cell
/// reset to infinity. `AVX` only in code compiled for AVX2 ([`push_down_avx2`]).
#[inline(always)]
fn push_down<const AVX: bool>(
    table: &mut [f64],
    n: usize,
    levels: usize,
    base: f64,
    out: &mut Vec<f64>,
) {
    for l in (1..levels).rev() {
        let h = 1usize << (l - 1);
        let width = n + 1 - (1 << l);
        let (lower, upper) = table.split_at_mut(l * n);
        let below = &mut lower[(l - 1) * n..];
        let this = &mut upper[..width];
        // cell k of the row below takes block k (k < width) and block k - h (h <= k < h +
        // width): three plain loops over the stretches where it takes one, both, one
        // (each cell of the row below is read and written once)
        let (lo, hi) = (h.min(width), h.max(width));
        min_assign::<AVX>(&mut below[..lo], &this[..lo], None);
        if width > h {
            min_assign::<AVX>(
                &mut below[h..width],
                &this[h..width],
                Some(&this[..width - h]),
            );
        }
        min_assign::<AVX>(&mut below[hi..h + width], &this[hi - h..width], None);
        this.fill(f64::INFINITY);
    }
    let row0 = &mut table[..n];
    out.extend(row0.iter().map(|&a| if a < base { a } else { base }));
    row0.fill(f64::INFINITY);
}

/// `dst[k] = sel(src[k], dst[k])`, with `also` `sel(sel(also[k], src[k]), dst[k])`, where
/// `sel(a, b) = if a < b { a } else { b }` (a minimum). The slices have the same length. With `AVX` (only in code compiled for AVX2) 4 cells at a time by `vminpd`,
/// which is that select also for zeros and NaN, and a plain store (the compiler makes a masked
/// store of the select's loop, slow on some CPUs); the last 4 cells are taken again where the
/// length is no multiple of 4 (a second minimum changes nothing).
#[inline(always)]
fn min_assign<const AVX: bool>(dst: &mut [f64], src: &[f64], also: Option<&[f64]>) {
    let m = dst.len();
    let src = &src[..m];
    let also = also.map(|a| &a[..m]);
    #[cfg(target_arch = "x86_64")]
    if AVX && m >= 4 {
        use std::arch::x86_64::{_mm256_loadu_pd, _mm256_min_pd, _mm256_storeu_pd};
        let (d, s) = (dst.as_mut_ptr(), src.as_ptr());
        let a = also.map(|a| a.as_ptr());
        // SAFETY (each call): cells k..k + 4 lie in each slice (k + 4 <= m, the length of
        // each); AVX is set only in code compiled for AVX2, which runs on CPUs that have it
        // (`ArcMinimum::finish`)
        let four = |k: usize| unsafe {
            let mut v = _mm256_loadu_pd(s.add(k));
            if let Some(a) = a {
                v = _mm256_min_pd(_mm256_loadu_pd(a.add(k)), v);
            }
            _mm256_storeu_pd(d.add(k), _mm256_min_pd(v, _mm256_loadu_pd(d.add(k))));
        };
        let mut k = 0;
        while k + 16 <= m {
            four(k);
            four(k + 4);
            four(k + 8);
            four(k + 12);
            k += 16;
        }
        while k + 4 <= m {
            four(k);
            k += 4;
        }
        if k < m {
            four(m - 4);
        }
        return;
    }
    match also {
        Some(a) => {
            for ((b, &v), &w) in dst.iter_mut().zip(src).zip(a) {
                let m = if w < v { w } else { v };
                *b = if m < *b { m } else { *b };
            }
        }
        None => {
            for (b, &v) in dst.iter_mut().zip(src) {
                *b = if v < *b { v } else { *b };
            }
        }
    }
}

#[cfg(test)]
pub(crate) mod tests;
