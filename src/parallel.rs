//! Deterministic data parallelism for the hot path.
//!
//! Every parallel loop of the crate is a loop over *items* (particles or pairs) whose outputs
//! are disjoint slices, and every item's result is computed by the same code in the same
//! order whichever thread runs it. Work is split by halving a range (`rayon::join`) until a
//! piece holds at most `grain` items, so the results are bit-for-bit the same at any thread
//! count, and the same as the serial loop (which is the single piece `0..n`). No loop here
//! reduces across items: sums over neighbours happen inside one item.
//!
//! Small problems run serially: below [`PARALLEL_MIN_ITEMS`] items the cost of waking a
//! second thread (tens of microseconds on a loaded machine) exceeds the work.

use std::ops::Range;

/// Fewest items for which a loop is split across threads.
pub const PARALLEL_MIN_ITEMS: usize = 32_768;

/// Items per piece of a parallel loop (the halving stops below this).
pub const GRAIN: usize = 8_192;

/// Whether a loop over `n` items should run on several threads.
#[inline]
pub fn worth_splitting(n: usize) -> bool {
    n >= PARALLEL_MIN_ITEMS && rayon::current_num_threads() > 1
}

/// Mutable outputs that can be cut in two at an item boundary (slices and tuples of them).
pub trait SplitMut: Sized + Send {
    /// The first `at` elements and the rest.
    fn split_at(self, at: usize) -> (Self, Self);
}

impl<T: Send> SplitMut for &mut [T] {
    #[inline]
    fn split_at(self, at: usize) -> (Self, Self) {
        self.split_at_mut(at)
    }
}

impl SplitMut for () {
    #[inline]
    fn split_at(self, _at: usize) -> (Self, Self) {
        ((), ())
    }
}

impl<A: SplitMut, B: SplitMut> SplitMut for (A, B) {
    #[inline]
    fn split_at(self, at: usize) -> (Self, Self) {
        let (a0, a1) = self.0.split_at(at);
        let (b0, b1) = self.1.split_at(at);
        ((a0, b0), (a1, b1))
    }
}

impl<A: SplitMut, B: SplitMut, C: SplitMut> SplitMut for (A, B, C) {
    #[inline]
    fn split_at(self, at: usize) -> (Self, Self) {
        let (a0, a1) = self.0.split_at(at);
        let (b0, b1) = self.1.split_at(at);
        let (c0, c1) = self.2.split_at(at);
        ((a0, b0, c0), (a1, b1, c1))
    }
}

impl<A: SplitMut, B: SplitMut, C: SplitMut, D: SplitMut> SplitMut for (A, B, C, D) {
    #[inline]
    fn split_at(self, at: usize) -> (Self, Self) {
        let (a0, a1) = self.0.split_at(at);
        let (b0, b1) = self.1.split_at(at);
        let (c0, c1) = self.2.split_at(at);
        let (d0, d1) = self.3.split_at(at);
        ((a0, b0, c0, d0), (a1, b1, c1, d1))
    }
}

/// Run `body(piece, out_piece)` over `items`, where `out` holds one element per item
/// (`out[0]` belongs to `items.start`). Serial unless [`worth_splitting`] the range.
pub fn for_each_piece<S, F>(items: Range<usize>, out: S, body: &F)
where
    S: SplitMut,
    F: Fn(Range<usize>, S) + Sync,
{
    let start = items.start;
    let parallel = worth_splitting(items.len());
    split(items, out, &|item| item - start, parallel, body);
}

/// [`for_each_piece`], split across threads only if `parallel` (for loops over pairs or
/// blocks, whose worth is judged by the number of particles).
pub fn for_each_piece_if<S, F>(parallel: bool, items: Range<usize>, out: S, body: &F)
where
    S: SplitMut,
    F: Fn(Range<usize>, S) + Sync,
{
    let start = items.start;
    let grain = GRAIN.min(items.len().div_ceil(8)).max(1);
    split_with(items, out, &|item| item - start, parallel, grain, body);
}

/// Like [`for_each_piece`] for outputs of varying length per item: item `p` owns
/// `out[offsets[p] - offsets[items.start] .. offsets[p + 1] - offsets[items.start]]`.
/// `weight` is the total work (e.g. the number of pairs) that decides whether to split.
pub fn for_each_segment<S, F>(items: Range<usize>, offsets: &[u32], weight: usize, out: S, body: &F)
where
    S: SplitMut,
    F: Fn(Range<usize>, S) + Sync,
{
    let base = offsets[items.start] as usize;
    let parallel = worth_splitting(weight.max(items.len()));
    split(
        items,
        out,
        &|item| offsets[item] as usize - base,
        parallel,
        body,
    );
}

/// Set every element of `values` to `value`, in parallel pieces for large slices (a serial
/// fill of the rates at N = 1e6 is 40 MB of stores that a second thread would wait for).
pub fn fill(values: &mut [f64], value: f64) {
    for_each_piece(0..values.len(), values, &|_, piece: &mut [f64]| {
        piece.fill(value)
    });
}

/// `to[i] = from[i]` for every element, in parallel pieces for large slices.
pub fn copy(to: &mut [f64], from: &[f64]) {
    assert_eq!(
        to.len(),
        from.len(),
        "copy between slices of different lengths"
    );
    for_each_piece(0..to.len(), to, &|range, piece: &mut [f64]| {
        piece.copy_from_slice(&from[range])
    });
}

/// Whether `test` holds on every piece of `items` (split like [`for_each_piece`]; the answer
/// does not depend on how the range is cut when `test` is a conjunction over its items).
pub fn all(items: Range<usize>, test: &(dyn Fn(Range<usize>) -> bool + Sync)) -> bool {
    fn halves(items: Range<usize>, test: &(dyn Fn(Range<usize>) -> bool + Sync)) -> bool {
        if items.len() <= GRAIN {
            return test(items);
        }
        let mid = items.start + items.len() / 2;
        let (left, right) = rayon::join(
            || halves(items.start..mid, test),
            || halves(mid..items.end, test),
        );
        left && right
    }
    if worth_splitting(items.len()) {
        halves(items, test)
    } else {
        test(items)
    }
}

fn split<S, F, O>(items: Range<usize>, out: S, offset: &O, parallel: bool, body: &F)
where
    S: SplitMut,
    F: Fn(Range<usize>, S) + Sync,
    O: Fn(usize) -> usize + Sync,
{
    split_with(items, out, offset, parallel, GRAIN, body);
}

fn split_with<S, F, O>(
    items: Range<usize>,
    out: S,
    offset: &O,
    parallel: bool,
    grain: usize,
    body: &F,
) where
    S: SplitMut,
    F: Fn(Range<usize>, S) + Sync,
    O: Fn(usize) -> usize + Sync,
{
    if !parallel || items.len() <= grain {
        body(items, out);
        return;
    }
    let mid = items.start + items.len() / 2;
    let (left, right) = out.split_at(offset(mid) - offset(items.start));
    rayon::join(
        || split_with(items.start..mid, left, offset, parallel, grain, body),
        || split_with(mid..items.end, right, offset, parallel, grain, body),
    );
}

/// Define a function twice, compiled as the portable build does and compiled for AVX2, and
/// call the AVX2 one when the processor has it. Closures in the body (the per-block loops
/// handed to threads) inherit the target feature, and the `#[inline(always)]` helpers they
/// call are inlined into them.
///
/// The arithmetic is the same IEEE operations either way (Rust never contracts `a * b + c`
/// into a fused multiply-add), only done four lanes at a time instead of two, so the
/// results are bit-for-bit the same; [`set_wide_simd`] turns the wide path off to check.
macro_rules! simd_fn {
    ($(#[$attr:meta])* $vis:vis fn $name:ident($($arg:ident: $ty:ty),* $(,)?) $(-> $ret:ty)? $body:block) => {
        $(#[$attr])*
        $vis fn $name($($arg: $ty),*) $(-> $ret)? {
            #[cfg(target_arch = "x86_64")]
            {
                #[target_feature(enable = "avx2")]
                fn wide($($arg: $ty),*) $(-> $ret)? $body
                if $crate::parallel::wide_simd() {
                    // SAFETY: the processor supports AVX2 (checked by `wide_simd`).
                    return unsafe { wide($($arg),*) };
                }
            }
            fn portable($($arg: $ty),*) $(-> $ret)? $body
            portable($($arg),*)
        }
    };
}
pub(crate) use simd_fn;

static WIDE_SIMD: std::sync::atomic::AtomicU8 = std::sync::atomic::AtomicU8::new(2);

/// Whether the AVX2 path is on: detected once; off when `GSPM_SIMD=portable` is set or after
/// [`set_wide_simd`]`(false)`.
#[inline]
pub(crate) fn wide_simd() -> bool {
    use std::sync::atomic::Ordering::Relaxed;
    match WIDE_SIMD.load(Relaxed) {
        0 => false,
        1 => true,
        _ => {
            #[cfg(target_arch = "x86_64")]
            let on = std::is_x86_feature_detected!("avx2")
                && std::env::var("GSPM_SIMD").map_or(true, |v| v != "portable");
            #[cfg(not(target_arch = "x86_64"))]
            let on = false;
            WIDE_SIMD.store(on as u8, Relaxed);
            on
        }
    }
}

/// Allow (`true`, where the processor has AVX2) or forbid the AVX2 path of the pair loops;
/// results do not change, only speed. For tests and measurements.
pub fn set_wide_simd(on: bool) {
    #[cfg(target_arch = "x86_64")]
    let on = on && std::is_x86_feature_detected!("avx2");
    WIDE_SIMD.store(on as u8, std::sync::atomic::Ordering::Relaxed);
}

/// Whether the pair loops run on AVX2 (see [`set_wide_simd`]).
pub fn wide_simd_enabled() -> bool {
    wide_simd()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pieces_cover_every_item_once_with_matching_outputs() {
        let n = 3 * PARALLEL_MIN_ITEMS + 17;
        let mut out = vec![0usize; n];
        for_each_piece(
            0..n,
            out.as_mut_slice(),
            &|r: Range<usize>, o: &mut [usize]| {
                assert_eq!(r.len(), o.len());
                for (item, slot) in r.zip(o) {
                    *slot += item + 1;
                }
            },
        );
        assert!(out.iter().enumerate().all(|(k, &v)| v == k + 1));
    }

    #[test]
    fn fill_sets_every_element() {
        for n in [0, 5, 3 * PARALLEL_MIN_ITEMS + 17] {
            let mut v: Vec<f64> = (0..n).map(|k| k as f64).collect();
            fill(&mut v, -0.0);
            assert!(v.iter().all(|x| x.to_bits() == (-0.0f64).to_bits()), "{n}");
        }
    }

    #[test]
    fn copy_and_all_cover_every_item() {
        let n = 3 * PARALLEL_MIN_ITEMS + 17;
        let from: Vec<f64> = (0..n).map(|k| k as f64).collect();
        let mut to = vec![0.0; n];
        copy(&mut to, &from);
        assert_eq!(to, from);
        let from = &from;
        let below =
            |limit: usize| move |r: Range<usize>| r.into_iter().all(|k| from[k] < limit as f64);
        assert!(all(0..n, &below(n)));
        // one item anywhere fails it
        for bad in [0, n / 2, n - 1] {
            let test = |r: Range<usize>| r.into_iter().all(|k| k != bad);
            assert!(!all(0..n, &test), "{bad}");
        }
        assert!(all(0..0, &below(0)), "nothing to test holds");
    }

    #[test]
    fn segments_follow_their_offsets() {
        let n = 2 * PARALLEL_MIN_ITEMS;
        // segment lengths 0, 1, 2, 0, 1, 2, ...
        let offsets: Vec<u32> = (0..=n as u32)
            .map(|p| p / 3 * 3 + [0, 0, 1][p as usize % 3])
            .collect();
        let total = offsets[n] as usize;
        let mut out = vec![usize::MAX; total];
        for_each_segment(
            0..n,
            &offsets,
            total,
            out.as_mut_slice(),
            &|r: Range<usize>, mut o: &mut [usize]| {
                for p in r {
                    let len = (offsets[p + 1] - offsets[p]) as usize;
                    let (mine, rest) = o.split_at_mut(len);
                    mine.iter_mut().for_each(|v| *v = p);
                    o = rest;
                }
                assert!(o.is_empty());
            },
        );
        for p in 0..n {
            let seg = &out[offsets[p] as usize..offsets[p + 1] as usize];
            assert!(seg.iter().all(|&v| v == p));
        }
    }
}
