//! Pair search: which particles interact.
//!
//! **Support rule.** Particles `i` and `j` interact when `|x_i - x_j| < h_i + h_j`, that is when
//! their distance is inside the support `2 h_ij` of the kernel evaluated with the mean smoothing
//! length `h_ij = (h_i + h_j) / 2`. The rule is symmetric, so every pair is found once and the
//! schemes can use `h_ij` for both particles (as Liu & Liu's code does).
//!
//! Two searches give the same pairs:
//! - [`SearchMethod::AllPairs`]: the paper's direct test of all `N (N - 1) / 2` pairs, `O(N^2)`,
//!   serial (it is the reference the fast path is measured against);
//! - [`SearchMethod::Sorted`]: keep the particle indices sorted by position (an insertion sort,
//!   `O(N)` when particles barely reorder between steps), then sweep each particle's
//!   neighbours until the distance exceeds `h_i + max h`, `O(N)` for bounded neighbour counts
//!   (in parallel for large `N`).
//!
//! The pairs come in two shapes: a [`PairList`] (`(i, j)`, `i < j`, in lexicographic order
//! whatever the layout), for the static operators; and a [`Neighbours`] band, for the
//! time-dependent schemes, which sum each particle's terms in ascending neighbour position.
//! Both searches give the same list and the same band, so the schemes give bit-identical
//! rates with either.

use crate::parallel;
use serde::{Deserialize, Serialize};

/// Which pair search to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum SearchMethod {
    /// `O(N)` sort-and-sweep exploiting 1D ordering.
    #[default]
    Sorted,
    /// The paper's `O(N^2)` test of every pair.
    AllPairs,
}

/// Interacting pairs as two parallel index arrays, `i[k] < j[k]`, in lexicographic order
/// (by `i`, then by `j`) whatever the layout, so both searches give the same list.
///
/// The explicit list serves the static operators and tests; the time-dependent schemes read
/// the same pairs through [`Neighbours`].
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct PairList {
    i: Vec<u32>,
    j: Vec<u32>,
}

impl PairList {
    /// The pairs `(i[k], j[k])` of `pairs` among `n` particles, put in canonical order (each
    /// pair with its smaller index first, then sorted); for tests and hand-made lists.
    ///
    /// # Panics
    /// If a pair repeats, joins a particle to itself, or names a particle `>= n`.
    pub fn from_pairs(n: usize, pairs: impl IntoIterator<Item = (u32, u32)>) -> Self {
        let mut list: Vec<(u32, u32)> = pairs
            .into_iter()
            .map(|(a, b)| if a < b { (a, b) } else { (b, a) })
            .collect();
        list.sort_unstable();
        assert!(
            list.windows(2).all(|w| w[0] != w[1]),
            "a pair is listed twice"
        );
        assert!(
            list.iter().all(|&(a, b)| a < b && (b as usize) < n),
            "a pair joins a particle to itself or names a particle beyond {n}"
        );
        let (i, j) = list.into_iter().unzip();
        Self { i, j }
    }

    /// Number of pairs.
    pub fn len(&self) -> usize {
        self.i.len()
    }

    /// True when no pair interacts.
    pub fn is_empty(&self) -> bool {
        self.i.is_empty()
    }

    /// First particle of each pair (the smaller index).
    pub fn i(&self) -> &[u32] {
        &self.i
    }

    /// Second particle of each pair (the larger index).
    pub fn j(&self) -> &[u32] {
        &self.j
    }

    fn clear(&mut self) {
        self.i.clear();
        self.j.clear();
    }

    #[inline]
    fn push(&mut self, a: u32, b: u32) {
        let (lo, hi) = if a < b { (a, b) } else { (b, a) };
        self.i.push(lo);
        self.j.push(hi);
    }
}

/// Ranks per block of the band: the unit of the band's local widths and of the schemes'
/// SIMD gathers (a block's accumulators live on the stack).
pub const BLOCK: usize = 256;

/// The interacting pairs as the time-dependent schemes read them: a band.
///
/// Rank the particles by position (ties by index): rank `r` is particle `order[r]`, or simply
/// particle `r` when the particles are indexed left to right (always so in a run: the
/// integrator stops a run whose particles cross). Every interacting pair then joins ranks
/// `r` and `r + d` with `1 <= d <= width`, so a per-pair quantity lives in slot
/// `(d - 1) n + r` of an array of `width * n` values, and particle `r`'s neighbours are among
/// the ranks `r - width .. r + width` (those that pass the support rule). The schemes sum
/// over them in ascending rank, which for particles indexed left to right is the order of
/// the [`PairList`], walking the band diagonal by diagonal with the ranks in SIMD lanes.
///
/// Each block of [`BLOCK`] ranks also knows its own widths to the right and to the left, so
/// a region with few neighbours (the right half of the shock tube: 4 a side against 16 on the
/// left) costs what its pairs cost. Only the shape is stored, no index per pair: the support
/// rule is re-tested where a pair is visited, with the same arithmetic as the search.
#[derive(Debug, Clone, Default)]
pub struct Neighbours {
    n: usize,
    width: usize,
    pairs: u64,
    /// rank -> particle; empty when the particles are indexed left to right
    order: Vec<u32>,
    /// per block: the largest `d` of a pair `(r, r + d)` with `r` in the block
    right: Vec<u32>,
    /// per block: the largest `d` of a pair `(r - d, r)` with `r` in the block
    left: Vec<u32>,
    /// per block: pairs `(r, r + d)` with `r` in the block (scratch of the sweep)
    counts: Vec<u64>,
}

impl Neighbours {
    /// Number of particles.
    pub fn particles(&self) -> usize {
        self.n
    }

    /// The largest rank offset of an interacting pair (0 without pairs).
    pub fn width(&self) -> usize {
        self.width
    }

    /// Number of interacting pairs.
    pub fn pair_count(&self) -> u64 {
        self.pairs
    }

    /// The particle at each rank, or `None` when particle `r` has rank `r`.
    pub fn order(&self) -> Option<&[u32]> {
        (!self.order.is_empty()).then_some(self.order.as_slice())
    }

    /// Slots of a per-pair array: `width * n`.
    pub fn slots(&self) -> usize {
        self.width * self.n
    }

    /// The widths (right, left) of the ranks `start .. end` (the largest over their blocks).
    #[inline]
    pub fn widths(&self, start: usize, end: usize) -> (usize, usize) {
        if start >= end {
            return (0, 0);
        }
        let blocks = start / BLOCK..(end - 1) / BLOCK + 1;
        let max = |w: &[u32]| w[blocks.clone()].iter().copied().max().unwrap_or(0) as usize;
        (max(&self.right), max(&self.left))
    }

    /// A copy for the same pairs with the ranks as indices (drops the order).
    pub fn ranked(&self) -> Self {
        Self {
            order: Vec::new(),
            ..self.clone()
        }
    }

    fn reset(&mut self, n: usize) {
        self.n = n;
        self.width = 0;
        self.pairs = 0;
        self.order.clear();
        let blocks = n.div_ceil(BLOCK);
        for w in [&mut self.right, &mut self.left] {
            w.clear();
            w.resize(blocks, 0);
        }
    }

    /// Record the pair of ranks `(a, b)`, `a < b`.
    #[inline]
    fn add(&mut self, a: usize, b: usize) {
        let d = (b - a) as u32;
        self.pairs += 1;
        let (ra, lb) = (&mut self.right[a / BLOCK], &mut self.left[b / BLOCK]);
        *ra = (*ra).max(d);
        *lb = (*lb).max(d);
        self.width = self.width.max(d as usize);
    }
}

impl PartialEq for Neighbours {
    /// The same pairs (scratch ignored).
    fn eq(&self, other: &Self) -> bool {
        (
            self.n,
            self.width,
            self.pairs,
            &self.order,
            &self.right,
            &self.left,
        ) == (
            other.n,
            other.width,
            other.pairs,
            &other.order,
            &other.right,
            &other.left,
        )
    }
}

impl Eq for Neighbours {}

/// The support rule for ranks sorted by position: `left` at `x_l`, `right` at `x_r >= x_l`.
/// The same comparison as [`interacts`] (`|x_l - x_r| = x_r - x_l` exactly).
#[inline(always)]
pub fn interacts_sorted(x_left: f64, x_right: f64, h_left: f64, h_right: f64) -> bool {
    within_reach(x_left, x_right, h_left + h_right)
}

/// [`interacts_sorted`] with the pair's reach `h_left + h_right` given (where every particle
/// has the same `h`, `h + h` is the same for every pair).
#[inline(always)]
pub fn within_reach(x_left: f64, x_right: f64, reach: f64) -> bool {
    x_right - x_left < reach
}

/// True when particles at `xi`, `xj` with smoothing lengths `hi`, `hj` interact (the support rule).
#[inline]
pub fn interacts(xi: f64, xj: f64, hi: f64, hj: f64) -> bool {
    (xi - xj).abs() < hi + hj
}

/// Which pairs a band holds.
///
/// A method whose kernel is evaluated at each particle's own `h_i` and `h_j` (the grad-h
/// form of [`crate::methods`]) reaches `2 max(h_i, h_j)`, farther than the mean-length rule
/// when the lengths differ: it asks for [`SupportRule::Larger`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum SupportRule {
    /// `|x_i - x_j| < h_i + h_j`: the support `2 h_ij` of the kernel at the mean length.
    #[default]
    Mean,
    /// `|x_i - x_j| < 2 k max(h_i, h_j)` with the factor `k >= 1`: both kernels' supports,
    /// with room for the lengths to grow by `k` before the band is found again.
    Larger(f64),
}

impl SupportRule {
    /// Whether ranks sorted by position (`left` at `x_l`, `right` at `x_r >= x_l`) interact.
    #[inline(always)]
    pub fn holds(self, x_left: f64, x_right: f64, h_left: f64, h_right: f64) -> bool {
        within_reach(x_left, x_right, self.reach(h_left, h_right))
    }

    /// The gap below which two ranks of lengths `h_left`, `h_right` interact: `h_l + h_r`
    /// ([`interacts_sorted`]) or `2 k max(h_l, h_r)`.
    #[inline(always)]
    fn reach(self, h_left: f64, h_right: f64) -> f64 {
        match self {
            SupportRule::Mean => h_left + h_right,
            SupportRule::Larger(k) => 2.0 * k * h_left.max(h_right),
        }
    }

    /// How far a rank of length `h` reaches on its own: a pair holds only where the gap is
    /// below the own reach of one of its ranks (`2 k max(h_l, h_r)` is the larger of the two
    /// reaches, exactly; the mean rule's `h_l + h_r` is at most `2 max(h_l, h_r)`, which
    /// rounding keeps).
    #[inline(always)]
    fn own_reach(self, h: f64) -> f64 {
        match self {
            SupportRule::Mean => 2.0 * h,
            SupportRule::Larger(k) => 2.0 * k * h,
        }
    }
}

/// A reusable pair search; it keeps its sort order between calls so re-sorting is cheap.
#[derive(Debug, Clone)]
pub struct NeighborSearch {
    method: SearchMethod,
    order: Vec<u32>,
    /// Positions and lengths in rank order when the particles are not indexed left to right.
    sorted_x: Vec<f64>,
    sorted_h: Vec<f64>,
    /// particle -> rank when the particles are not indexed left to right
    rank: Vec<u32>,
    /// the width of the last band found (the next search tries it first)
    width: usize,
    loose: Vec<(u32, u32)>,
}

impl NeighborSearch {
    /// A search of the given kind.
    pub fn new(method: SearchMethod) -> Self {
        Self {
            method,
            order: Vec::new(),
            sorted_x: Vec::new(),
            sorted_h: Vec::new(),
            rank: Vec::new(),
            width: 0,
            loose: Vec::new(),
        }
    }

    /// The kind of search.
    pub fn method(&self) -> SearchMethod {
        self.method
    }

    /// Fill `pairs` with every interacting pair of the particles at `x` with lengths `h`.
    ///
    /// Both methods give the same list in the same (canonical) order for any layout.
    pub fn find(&mut self, x: &[f64], h: &[f64], pairs: &mut PairList) {
        check_lengths(x, h);
        pairs.clear();
        let ordered = self.method == SearchMethod::Sorted && self.update_order(x);
        match self.method {
            SearchMethod::AllPairs => all_pairs(x, h, SupportRule::Mean, |a, b| {
                pairs.push(a as u32, b as u32)
            }),
            SearchMethod::Sorted if ordered => {
                // indexed left to right: the sweep emits the canonical order itself
                let h_max = h_max(h);
                for a in 0..x.len() {
                    let (xa, ha) = (x[a], h[a]);
                    for b in a + 1..x.len() {
                        let d = x[b] - xa;
                        if d >= ha + h_max {
                            break;
                        }
                        if d < ha + h[b] {
                            pairs.push(a as u32, b as u32);
                        }
                    }
                }
            }
            SearchMethod::Sorted => {
                self.loose.clear();
                let loose = &mut self.loose;
                sweep_ranks(&self.order, x, h, |a, b| loose.push((a, b)));
                loose
                    .iter_mut()
                    .for_each(|p| *p = (p.0.min(p.1), p.0.max(p.1)));
                loose.sort_unstable();
                for &(a, b) in loose.iter() {
                    pairs.push(a, b);
                }
            }
        }
    }

    /// Find the interacting pairs of the particles at `x` with lengths `h` as a band.
    ///
    /// Both methods find the same pairs (the same [`Neighbours`]). Nothing is allocated once
    /// the search has seen `n` particles, unless they are not indexed left to right.
    pub fn band(&mut self, x: &[f64], h: &[f64], out: &mut Neighbours) {
        self.band_with(x, h, SupportRule::Mean, out);
    }

    /// [`Self::band`] with the pairs of `rule`.
    pub fn band_with(&mut self, x: &[f64], h: &[f64], rule: SupportRule, out: &mut Neighbours) {
        check_lengths(x, h);
        let n = x.len();
        let ordered = self.update_order(x);
        out.reset(n);
        if !ordered {
            out.order.extend_from_slice(&self.order);
        }
        match (self.method, ordered) {
            (SearchMethod::Sorted, true) => sweep_band(x, h, rule, &mut self.width, out),
            (SearchMethod::Sorted, false) => {
                self.sorted_x.clear();
                self.sorted_h.clear();
                for &k in &self.order {
                    self.sorted_x.push(x[k as usize]);
                    self.sorted_h.push(h[k as usize]);
                }
                let (x, h) = (&self.sorted_x, &self.sorted_h);
                sweep_band(x, h, rule, &mut self.width, out);
            }
            (SearchMethod::AllPairs, _) => {
                self.rank.clear();
                if !ordered {
                    self.rank.resize(n, 0);
                    for (r, &k) in self.order.iter().enumerate() {
                        self.rank[k as usize] = r as u32;
                    }
                }
                let rank = &self.rank;
                all_pairs(x, h, rule, |a, b| {
                    if ordered {
                        out.add(a, b);
                    } else {
                        let (ra, rb) = (rank[a] as usize, rank[b] as usize);
                        out.add(ra.min(rb), ra.max(rb));
                    }
                });
            }
        }
    }

    /// Bring `order` up to date: indices sorted by position, ties by index. True when the
    /// order is the identity (the particles are indexed left to right).
    fn update_order(&mut self, x: &[f64]) -> bool {
        let n = x.len();
        assert!(
            u32::try_from(n).is_ok(),
            "{n} particles do not fit 32-bit indices"
        );
        if self.order.len() != n {
            self.order.clear();
            self.order.extend(0..n as u32);
        }
        // the usual case: still indexed left to right (the sort below would change nothing)
        if identity_and_sorted(&self.order, x) {
            return true;
        }
        // Insertion sort: O(N + inversions), and the order changes little between steps.
        let key = |k: u32| (x[k as usize], k);
        for a in 1..n {
            let item = self.order[a];
            let mut b = a;
            while b > 0
                && key(self.order[b - 1]).partial_cmp(&key(item))
                    == Some(std::cmp::Ordering::Greater)
            {
                self.order[b] = self.order[b - 1];
                b -= 1;
            }
            self.order[b] = item;
        }
        self.order.iter().enumerate().all(|(k, &o)| k == o as usize)
    }
}

parallel::simd_fn! {
/// Whether `order` is the identity and `x` ascends (`x[k] <= x[k + 1]`), branch-free over
/// all particles (compiled for AVX2 too: a conjunction, the same answer on either path).
fn identity_and_sorted(order: &[u32], x: &[f64]) -> bool {
    let mut identity = true;
    for (k, &o) in order.iter().enumerate() {
        identity &= k == o as usize;
    }
    identity && x.windows(2).fold(true, |sorted, w| sorted & (w[0] <= w[1]))
}
}

fn check_lengths(x: &[f64], h: &[f64]) {
    assert_eq!(
        x.len(),
        h.len(),
        "positions and smoothing lengths differ in length"
    );
}

/// The paper's search: test every pair (serial: it is the reference the fast path is
/// measured against), calling `hit(a, b)` with `a < b` in lexicographic order.
fn all_pairs(x: &[f64], h: &[f64], rule: SupportRule, mut hit: impl FnMut(usize, usize)) {
    let n = x.len();
    for a in 0..n {
        for b in a + 1..n {
            let (l, r) = if x[a] <= x[b] { (a, b) } else { (b, a) };
            let near = match rule {
                SupportRule::Mean => interacts(x[a], x[b], h[a], h[b]),
                _ => rule.holds(x[l], x[r], h[l], h[r]),
            };
            if near {
                hit(a, b);
            }
        }
    }
}

/// The largest smoothing length (0 for no particles).
fn h_max(h: &[f64]) -> f64 {
    h.iter().copied().fold(0.0, f64::max)
}

/// Sweep the ranks of `order`: for each, the neighbours to its right until out of reach,
/// calling `hit(i, j)` with the particle indices.
fn sweep_ranks(order: &[u32], x: &[f64], h: &[f64], mut hit: impl FnMut(u32, u32)) {
    let h_max = h_max(h);
    for (a, &i) in order.iter().enumerate() {
        let (xi, hi) = (x[i as usize], h[i as usize]);
        let reach = hi + h_max;
        for &j in &order[a + 1..] {
            let d = x[j as usize] - xi;
            if d >= reach {
                break;
            }
            if d < hi + h[j as usize] {
                hit(i, j);
            }
        }
    }
}

/// The smoothing length every particle has, if they all have the same: then every pair's
/// `h_ij = (h + h) / 2 = h` and `h_i + h_j = h + h`, exactly.
pub(crate) fn uniform_length(h: &[f64]) -> Option<f64> {
    h.first()
        .copied()
        .filter(|&h0| h.iter().all(|&hk| hk == h0))
}

/// The band of positions `x` sorted ascending, diagonal by diagonal with the ranks in SIMD
/// lanes (each block of ranks on its own, in parallel for large `N`).
///
/// First the width: `d` is wide enough when every rank's own reach ([`covered`]) ends before
/// its `(d + 1)`-th neighbour on either side; `width` is the guess to try first (the last
/// call's width), doubled until it holds. Then each block counts its pairs `(r, r + d)` and
/// finds its own widths. With one smoothing length for all, the same band comes from two
/// pointers per block instead ([`uniform_band`]).
fn sweep_band(x: &[f64], h: &[f64], rule: SupportRule, width: &mut usize, out: &mut Neighbours) {
    match uniform_length(h) {
        Some(h0) => uniform_band(x, rule.reach(h0, h0), width, out),
        None => sweep_band_simd(x, h, rule, width, out),
    }
}

parallel::simd_fn! {
/// The body of [`sweep_band`].
fn sweep_band_simd(x: &[f64], h: &[f64], rule: SupportRule, width: &mut usize, out: &mut Neighbours) {
    let n = x.len();
    if n < 2 {
        return;
    }
    let mut d_max = (*width).clamp(1, n - 1);
    while d_max < n - 1 && !covered(x, h, rule, d_max + 1) {
        d_max = (2 * d_max).min(n - 1);
    }
    fill_blocks(n, width, out, |s, e| block_band(x, h, rule, s, e, d_max));
}
}

/// Each block's `(right width, left width, pairs)` from `block(s, e)` of its ranks `s .. e`
/// (in parallel for large `n`), then the band's pairs and width; `width` is set to it.
#[inline(always)]
fn fill_blocks(
    n: usize,
    width: &mut usize,
    out: &mut Neighbours,
    block: impl Fn(usize, usize) -> (u32, u32, u64) + Sync,
) {
    let blocks = n.div_ceil(BLOCK);
    let mut counts = std::mem::take(&mut out.counts);
    counts.clear();
    counts.resize(blocks, 0);
    parallel::for_each_piece_if(
        parallel::worth_splitting(n),
        0..blocks,
        (
            out.right.as_mut_slice(),
            (out.left.as_mut_slice(), counts.as_mut_slice()),
        ),
        &|bs: std::ops::Range<usize>,
          (right, (left, count)): (&mut [u32], (&mut [u32], &mut [u64]))| {
            for (k, b) in bs.enumerate() {
                (right[k], left[k], count[k]) = block(b * BLOCK, ((b + 1) * BLOCK).min(n));
            }
        },
    );
    out.pairs = counts.iter().sum();
    out.counts = counts;
    out.width = out.right.iter().copied().max().unwrap_or(0) as usize;
    *width = out.width;
}

/// The band of positions `x` sorted ascending where every pair has the same `reach` (one
/// smoothing length for all): the same [`Neighbours`] as [`sweep_band_simd`], from two
/// pointers per block instead of a test of every rank offset up to the width.
///
/// With one reach, the ranks a rank interacts with are contiguous on either side of it: the
/// gap `x_{r+d} - x_r` (as rounded) only grows with `d`, so the pairs `(r, r + d)` are
/// `d = 1 ..= k_r` and the pairs `(r - d, r)` are `d = 1 ..= l_r`, and the first rank out
/// of reach of `r` is never before the first one out of reach of `r - 1` (both pointers
/// only move right). A block's right width is its largest `k_r`, its left width its largest
/// `l_r`, its pairs the sum of its `k_r`. `width` is set to the band's width, as the
/// sweep sets it.
fn uniform_band(x: &[f64], reach: f64, width: &mut usize, out: &mut Neighbours) {
    let n = x.len();
    if n < 2 {
        return;
    }
    fill_blocks(n, width, out, |s, e| uniform_block_band(x, reach, s, e));
}

/// The band of the ranks `s .. e` of [`uniform_band`]: (right width, left width, pairs
/// `(r, r + d)`).
fn uniform_block_band(x: &[f64], reach: f64, s: usize, e: usize) -> (u32, u32, u64) {
    let n = x.len();
    // `first_out`: the first rank right of `r` out of its reach; `first_in`: the first rank
    // at or left of `r` within reach of it (`r` itself when none is)
    let mut first_out = s + 1;
    let mut first_in = s;
    while first_in > 0 && within_reach(x[first_in - 1], x[s], reach) {
        first_in -= 1;
    }
    let (mut right, mut left, mut pairs) = (0, 0, 0u64);
    for r in s..e {
        first_out = first_out.max(r + 1);
        while first_out < n && within_reach(x[r], x[first_out], reach) {
            first_out += 1;
        }
        while first_in < r && !within_reach(x[first_in], x[r], reach) {
            first_in += 1;
        }
        let (k, l) = ((first_out - r - 1) as u32, (r - first_in) as u32);
        right = right.max(k);
        left = left.max(l);
        pairs += u64::from(k);
    }
    (right, left, pairs)
}

/// No rank's own reach ([`SupportRule::own_reach`]) gets to its `d`-th neighbour on either
/// side, so no pair is `d` or more ranks apart: sorted ranks `l < r` interact only where
/// `x_r - x_l` is below the own reach of `l` or of `r`, and the gap only grows with the offset
/// (rounding is monotone). A long length counts only as far as it reaches itself, not from
/// every rank (a free end's expanded particles do not widen the sweep of the dense interior).
#[inline(always)]
fn covered(x: &[f64], h: &[f64], rule: SupportRule, d: usize) -> bool {
    let n = x.len();
    if d >= n {
        return true;
    }
    let (lo, hi) = (&x[..n - d], &x[d..]);
    let (h_lo, h_hi) = (&h[..n - d], &h[d..]);
    (0..n - d).fold(true, |ok, r| {
        let gap = hi[r] - lo[r];
        ok & (gap >= rule.own_reach(h_lo[r])) & (gap >= rule.own_reach(h_hi[r]))
    })
}

/// The band of the ranks `s .. e`: (right width, left width, pairs `(r, r + d)`), for
/// `d <= d_max`.
#[inline(always)]
fn block_band(
    x: &[f64],
    h: &[f64],
    rule: SupportRule,
    s: usize,
    e: usize,
    d_max: usize,
) -> (u32, u32, u64) {
    let n = x.len();
    let (mut right, mut left, mut pairs) = (0, 0, 0u64);
    for d in 1..=d_max {
        // pairs (r, r + d) with r in the block
        let hi = e.min(n.saturating_sub(d));
        if s < hi {
            let c = count_interacting(x, h, rule, s, s + d, hi - s);
            if c > 0 {
                right = d as u32;
                pairs += c;
            }
        }
        // pairs (r - d, r) with r in the block
        let lo = s.max(d);
        if lo < e && count_interacting(x, h, rule, lo - d, lo, e - lo) > 0 {
            left = d as u32;
        }
    }
    (right, left, pairs)
}

/// How many of the pairs `(a + l, b + l)`, `l < len`, interact under `rule`: a helper inlined
/// into its caller (a closure would be compiled on its own, without the caller's AVX2).
#[inline(always)]
fn count_interacting(
    x: &[f64],
    h: &[f64],
    rule: SupportRule,
    a: usize,
    b: usize,
    len: usize,
) -> u64 {
    let (xa, xb, ha, hb) = (
        &x[a..a + len],
        &x[b..b + len],
        &h[a..a + len],
        &h[b..b + len],
    );
    let mut c = 0u64;
    match rule {
        SupportRule::Mean => {
            for l in 0..len {
                c += interacts_sorted(xa[l], xb[l], ha[l], hb[l]) as u64;
            }
        }
        SupportRule::Larger(_) => {
            for l in 0..len {
                c += rule.holds(xa[l], xb[l], ha[l], hb[l]) as u64;
            }
        }
    }
    c
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn pair_vec(pairs: &PairList) -> Vec<(u32, u32)> {
        pairs
            .i()
            .iter()
            .copied()
            .zip(pairs.j().iter().copied())
            .collect()
    }

    /// The band the pairs imply (ranks = indices of a layout sorted left to right).
    fn band_of(n: usize, pairs: &PairList) -> Neighbours {
        let mut band = Neighbours::default();
        band.reset(n);
        for (a, b) in pair_vec(pairs) {
            band.add(a as usize, b as usize);
        }
        band
    }

    proptest! {
        #[test]
        fn both_searches_find_the_same_pairs_in_the_same_order(
            layout in prop::collection::vec((-1.0f64..1.0, 0.001f64..0.2), 0..120)
        ) {
            let x: Vec<f64> = layout.iter().map(|p| p.0).collect();
            let h: Vec<f64> = layout.iter().map(|p| p.1).collect();
            let mut all = PairList::default();
            let mut fast = PairList::default();
            NeighborSearch::new(SearchMethod::AllPairs).find(&x, &h, &mut all);
            let mut sorted = NeighborSearch::new(SearchMethod::Sorted);
            sorted.find(&x, &h, &mut fast);
            prop_assert_eq!(&all, &fast);
            // the canonical order: lexicographic
            let v = pair_vec(&all);
            prop_assert!(v.windows(2).all(|w| w[0] < w[1]));
            // the bands agree too
            let (mut band_all, mut band_fast) = (Neighbours::default(), Neighbours::default());
            NeighborSearch::new(SearchMethod::AllPairs).band(&x, &h, &mut band_all);
            sorted.band(&x, &h, &mut band_fast);
            prop_assert_eq!(&band_all, &band_fast);
            prop_assert_eq!(band_fast.pair_count(), all.len() as u64);
            // After moving the particles, the re-sorted search still agrees.
            let moved: Vec<f64> = x.iter().enumerate().map(|(k, xi)| xi + 0.05 * ((k * 7919 % 13) as f64 - 6.0) / 6.0).collect();
            NeighborSearch::new(SearchMethod::AllPairs).find(&moved, &h, &mut all);
            sorted.find(&moved, &h, &mut fast);
            prop_assert_eq!(&all, &fast);
        }

        #[test]
        fn the_band_holds_every_pair_of_an_ordered_layout(
            steps in prop::collection::vec((0.0f64..0.05, 0.001f64..0.1), 1..300)
        ) {
            let mut x = Vec::new();
            let mut at = 0.0;
            for s in &steps {
                at += s.0;
                x.push(at);
            }
            let h: Vec<f64> = steps.iter().map(|s| s.1).collect();
            let mut pairs = PairList::default();
            NeighborSearch::new(SearchMethod::AllPairs).find(&x, &h, &mut pairs);
            for method in [SearchMethod::Sorted, SearchMethod::AllPairs] {
                let mut band = Neighbours::default();
                NeighborSearch::new(method).band(&x, &h, &mut band);
                prop_assert_eq!(&band, &band_of(x.len(), &pairs));
                prop_assert!(band.order().is_none());
            }
        }
    }

    proptest! {
        /// With [`SupportRule::Larger`] the band holds exactly the pairs closer than
        /// `2 k max(h_i, h_j)` (a brute-force test of every pair), which covers both kernels'
        /// supports `2 h_i` and `2 h_j`; both searches agree, ordered or not.
        #[test]
        fn the_larger_rule_holds_both_supports(
            layout in prop::collection::vec((-1.0f64..1.0, 0.001f64..0.2), 2..120),
            k in 1.0f64..1.5,
        ) {
            let x: Vec<f64> = layout.iter().map(|p| p.0).collect();
            let h: Vec<f64> = layout.iter().map(|p| p.1).collect();
            let n = x.len();
            let mut ranked: Vec<usize> = (0..n).collect();
            ranked.sort_by(|&a, &b| (x[a], a).partial_cmp(&(x[b], b)).unwrap());
            let rank_of = |p: usize| ranked.iter().position(|&q| q == p).unwrap();
            let expected: Vec<(u32, u32)> = (0..n)
                .flat_map(|a| (a + 1..n).map(move |b| (a, b)))
                .filter(|&(a, b)| (x[a] - x[b]).abs() < 2.0 * k * h[a].max(h[b]))
                .map(|(a, b)| {
                    let (ra, rb) = (rank_of(a) as u32, rank_of(b) as u32);
                    (ra.min(rb), ra.max(rb))
                })
                .collect();
            let mut by_hand = band_of(n, &PairList::from_pairs(n, expected.iter().copied()));
            for method in [SearchMethod::Sorted, SearchMethod::AllPairs] {
                let mut band = Neighbours::default();
                NeighborSearch::new(method).band_with(&x, &h, SupportRule::Larger(k), &mut band);
                by_hand.order = band.order.clone();
                prop_assert_eq!(&band, &by_hand, "{:?}", method);
                for (a, b) in (0..n).flat_map(|a| (a + 1..n).map(move |b| (a, b))) {
                    let r = (x[a] - x[b]).abs();
                    let (ra, rb) = (rank_of(a) as u32, rank_of(b) as u32);
                    let pair = (ra.min(rb), ra.max(rb));
                    if r < 2.0 * h[a] || r < 2.0 * h[b] {
                        prop_assert!(expected.contains(&pair), "{:?} missing", pair);
                    }
                }
            }
        }
    }

    proptest! {
        /// With one smoothing length for all, the two-pointer band ([`uniform_band`]) is the
        /// band of the sweep of every rank offset ([`sweep_band_simd`]) and of the paper's
        /// test of every pair, over several blocks, with coincident particles and either rule.
        #[test]
        fn one_length_gives_the_sweeps_band(
            gaps in prop::collection::vec(prop_oneof![Just(0.0), 0.0f64..0.02], 2..700),
            h in 0.0005f64..0.1,
            larger in prop::option::of(1.0f64..1.5),
        ) {
            let x: Vec<f64> = gaps.iter().scan(-0.5, |at, g| { *at += g; Some(*at) }).collect();
            let hs = vec![h; x.len()];
            let rule = larger.map_or(SupportRule::Mean, SupportRule::Larger);
            let mut fast = Neighbours::default();
            let mut search = NeighborSearch::new(SearchMethod::Sorted);
            search.band_with(&x, &hs, rule, &mut fast);
            prop_assert_eq!(search.width, fast.width());
            let mut swept = Neighbours::default();
            swept.reset(x.len());
            sweep_band_simd(&x, &hs, rule, &mut 0, &mut swept);
            prop_assert_eq!(&fast, &swept);
            let mut all = Neighbours::default();
            NeighborSearch::new(SearchMethod::AllPairs).band_with(&x, &hs, rule, &mut all);
            prop_assert_eq!(&fast, &all);
        }
    }

    #[test]
    fn ordered_layout_gives_identical_pair_order() {
        let x: Vec<f64> = (0..50).map(|k| k as f64 * 0.1).collect();
        let h = vec![0.125; 50];
        let mut all = PairList::default();
        let mut fast = PairList::default();
        NeighborSearch::new(SearchMethod::AllPairs).find(&x, &h, &mut all);
        NeighborSearch::new(SearchMethod::Sorted).find(&x, &h, &mut fast);
        assert_eq!(all, fast);
        // interior particles see two neighbours each side (support 0.25, spacing 0.1)
        assert_eq!(all.len(), 49 + 48);
        let mut band = Neighbours::default();
        NeighborSearch::new(SearchMethod::Sorted).band(&x, &h, &mut band);
        assert_eq!((band.width(), band.pair_count()), (2, 97));
        assert_eq!(band.widths(0, 50), (2, 2));
    }

    #[test]
    fn large_ordered_layouts_give_the_same_band_in_parallel() {
        // above the parallel threshold, with varying h: blocks of uneven width
        let n = 3 * parallel::PARALLEL_MIN_ITEMS + 101;
        let x: Vec<f64> = (0..n)
            .map(|k| k as f64 + 0.3 * ((k * 7919 % 17) as f64 / 17.0))
            .collect();
        let h: Vec<f64> = (0..n)
            .map(|k| 0.6 + ((k * 104729) % 23) as f64 / 10.0)
            .collect();
        let mut fast = Neighbours::default();
        NeighborSearch::new(SearchMethod::Sorted).band(&x, &h, &mut fast);
        let mut expected = Neighbours::default();
        expected.reset(n);
        let h_max = h_max(&h);
        for a in 0..n {
            for b in a + 1..n {
                if x[b] - x[a] >= h[a] + h_max {
                    break;
                }
                if interacts(x[a], x[b], h[a], h[b]) {
                    expected.add(a, b);
                }
            }
        }
        assert_eq!(fast, expected);
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap();
        let mut serial = Neighbours::default();
        pool.install(|| NeighborSearch::new(SearchMethod::Sorted).band(&x, &h, &mut serial));
        assert_eq!(fast, serial);
    }

    /// A dense chain with long lengths at the ends and inside (a free end's expanded
    /// particles): the sweep must still find every pair of both rules, far reaches included.
    #[test]
    fn long_lengths_at_the_ends_keep_every_pair_of_every_block() {
        let n = 5 * BLOCK + 17;
        let mut x: Vec<f64> = (0..n)
            .map(|k| k as f64 + 0.4 * ((k * 7919 % 11) as f64 / 11.0))
            .collect();
        let mut h = vec![1.1; n];
        (h[1], h[n - 1], h[2 * BLOCK + 3]) = (300.0, 100.0, 20.0);
        // a flown-off end particle: long, but reaching nothing
        (x[0], h[0]) = (-2000.0, 500.0);
        for rule in [SupportRule::Mean, SupportRule::Larger(1.1)] {
            let mut expected = Neighbours::default();
            expected.reset(n);
            for a in 0..n {
                for b in a + 1..n {
                    if rule.holds(x[a], x[b], h[a], h[b]) {
                        expected.add(a, b);
                    }
                }
            }
            let mut band = Neighbours::default();
            NeighborSearch::new(SearchMethod::Sorted).band_with(&x, &h, rule, &mut band);
            assert_eq!(band, expected, "{rule:?}");
            // the sweep goes as far as the longest own reach, not the longest length's
            // reach from the densest ranks
            assert!(
                covered(&x, &h, rule, 700) && !covered(&x, &h, rule, 550),
                "{rule:?}"
            );
            let interior = (&x[2..n - 1], &h[2..n - 1]);
            assert!(covered(interior.0, interior.1, rule, 45), "{rule:?}");
            assert!(!covered(interior.0, interior.1, rule, 30), "{rule:?}");
        }
    }

    #[test]
    fn unordered_layouts_carry_their_order() {
        let x = [0.3, 0.0, 0.2, 0.1];
        let h = [0.06; 4];
        let mut band = Neighbours::default();
        NeighborSearch::new(SearchMethod::Sorted).band(&x, &h, &mut band);
        assert_eq!(band.order(), Some(&[1u32, 3, 2, 0][..]));
        assert_eq!((band.width(), band.pair_count()), (1, 3));
        let mut all = Neighbours::default();
        NeighborSearch::new(SearchMethod::AllPairs).band(&x, &h, &mut all);
        assert_eq!(band, all);
    }

    #[test]
    fn from_pairs_canonicalises() {
        let p = PairList::from_pairs(4, [(3, 1), (0, 2), (1, 0)]);
        assert_eq!(pair_vec(&p), vec![(0, 1), (0, 2), (1, 3)]);
    }

    #[test]
    fn support_rule_is_strict() {
        assert!(interacts(0.0, 0.299, 0.15, 0.15));
        assert!(!interacts(0.0, 0.3, 0.15, 0.15));
        assert!(interacts(0.0, 0.25, 0.05, 0.25));
        assert!(interacts_sorted(0.0, 0.299, 0.15, 0.15));
        assert!(!interacts_sorted(0.0, 0.3, 0.15, 0.15));
    }
}
