//! The pair engine that every built-in method's sums run on: per-pair kernel values on the
//! band of [`Neighbours`], and the runs along its diagonals that each particle's sums visit
//! in ascending neighbour rank (so every sum is formed in the same order at any thread count
//! and on either SIMD path).

use crate::kernel;
use crate::neighbors::{Neighbours, uniform_length, within_reach};
use crate::parallel;
use crate::particles::Particles;
use std::ops::Range;

simd_fn! {
/// `W` (when `w` is not empty) and `dW/dx_i` of every slot of the band.
pub(super) fn kernel_pass(state: &Particles, band: &Neighbours, w: &mut [f64], dw: &mut [f64], near: &mut [u8]) {
    let (x, h) = (state.x.as_slice(), state.h.as_slice());
    let kernel = PairKernel::of(h);
    let parallel = parallel::worth_splitting(band.particles());
    if !w.is_empty() {
        parallel::for_each_piece_if(
            parallel,
            0..dw.len(),
            ((w, dw), near),
            &|r, ((w, dw), near): ((&mut [f64], &mut [f64]), &mut [u8])| {
                for (d, p0, at, len) in diagonal_pieces(band, r) {
                    let (w, dw) = (&mut w[at..at + len], &mut dw[at..at + len]);
                    kernel.lanes(x, h, (d, p0), Some(w), dw, &mut near[at..at + len]);
                }
            },
        );
    } else {
        parallel::for_each_piece_if(
            parallel,
            0..dw.len(),
            (dw, near),
            &|r, (dw, near): (&mut [f64], &mut [u8])| {
                for (d, p0, at, len) in diagonal_pieces(band, r) {
                    kernel.lanes(x, h, (d, p0), None, &mut dw[at..at + len], &mut near[at..at + len]);
                }
            },
        );
    }
}
}

/// How a pair's kernel is evaluated: with one smoothing length for every particle (its
/// inverse and the reach hoisted) or with each pair's own.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum PairKernel {
    /// Every particle has `h0`: `1 / h0` and the reach `h0 + h0`.
    Uniform {
        /// `1 / h0`.
        inv_h: f64,
        /// `h0 + h0`, every pair's `h_i + h_j` bit for bit.
        reach: f64,
    },
    /// Lengths differ: each pair's `h_ij = (h_i + h_j) / 2` and reach `h_i + h_j`.
    Varying,
}

impl PairKernel {
    /// The kernel evaluation for the smoothing lengths `h`.
    pub(crate) fn of(h: &[f64]) -> Self {
        match uniform_length(h) {
            // h0 + h0 is every pair's h_i + h_j, bit for bit: neither length is loaded
            Some(h0) => Self::Uniform {
                inv_h: 1.0 / h0,
                reach: h0 + h0,
            },
            None => Self::Varying,
        }
    }

    /// `W` (into `w`, if given), `dW/dx_i` and the support rule of the pairs
    /// `(r0 + l, r0 + l + d)`, `l < dw.len()`, of the diagonal `(d, r0)`.
    #[inline(always)]
    pub(crate) fn lanes(
        self,
        x: &[f64],
        h: &[f64],
        (d, r0): (usize, usize),
        w: Option<&mut [f64]>,
        dw: &mut [f64],
        near: &mut [u8],
    ) {
        let len = dw.len();
        let (xi, xj) = (&x[r0..r0 + len], &x[r0 + d..r0 + d + len]);
        let (hi, hj) = (&h[r0..r0 + len], &h[r0 + d..r0 + d + len]);
        let near = &mut near[..len];
        macro_rules! lanes {
            ($kernel:expr, $reach:expr) => {
                match w {
                    Some(w) => {
                        let w = &mut w[..len];
                        for l in 0..len {
                            (w[l], dw[l]) = $kernel(xi[l] - xj[l], 0.5 * (hi[l] + hj[l]));
                            near[l] = within_reach(xi[l], xj[l], $reach(hi[l], hj[l])) as u8;
                        }
                    }
                    None => {
                        for l in 0..len {
                            dw[l] = $kernel(xi[l] - xj[l], 0.5 * (hi[l] + hj[l])).1;
                            near[l] = within_reach(xi[l], xj[l], $reach(hi[l], hj[l])) as u8;
                        }
                    }
                }
            };
        }
        match self {
            Self::Uniform { inv_h, reach } => lanes!(
                |dx, _hij| kernel::w_and_dw_dx_select_inv(dx, inv_h),
                |_hi, _hj| reach
            ),
            Self::Varying => lanes!(kernel::w_and_dw_dx_select, |hi: f64, hj: f64| hi + hj),
        }
    }
}

/// The diagonals computed for the block of rank `r`: every slot a sum can read, that is the
/// block's own pairs to the right and the pairs `(r, r + d)` that the left-going sums of the
/// later blocks within reach visit (so no slot a sum reads is left from an earlier step).
#[inline(always)]
fn slot_width(band: &Neighbours, r: usize) -> usize {
    let start = r / BLOCK * BLOCK;
    let end = (start + BLOCK + band.width()).min(band.particles());
    let (right, left) = band.widths(start, end);
    right.max(left)
}

/// The slots `range` of the band, cut into runs along one diagonal and one block of ranks:
/// `(d, r0, at, len)` for the pairs `(r0 + l, r0 + l + d)`, `l < len`, stored at `at + l`
/// relative to `range.start`. Slots past the end of a diagonal, and those of blocks whose
/// pairs do not reach that far, are skipped.
#[inline(always)]
pub(crate) fn diagonal_pieces(
    band: &Neighbours,
    range: Range<usize>,
) -> impl Iterator<Item = (usize, usize, usize, usize)> + '_ {
    let n = band.particles();
    let mut slot = range.start;
    std::iter::from_fn(move || {
        while slot < range.end {
            let (d, r0) = (slot / n + 1, slot % n);
            // one block of ranks at a time, within this diagonal and range
            let block_end = ((r0 / BLOCK + 1) * BLOCK).min(n);
            let stop = range.end.min((d - 1) * n + block_end);
            let valid_end = (stop - (d - 1) * n).min(n.saturating_sub(d));
            let at = slot - range.start;
            slot = stop;
            if valid_end > r0 && slot_width(band, r0) >= d {
                return Some((d, r0, at, valid_end - r0));
            }
        }
        None
    })
}

pub(crate) use crate::neighbors::BLOCK;

pub(crate) use crate::lanes::in_support;

/// Four per-particle outputs of a block, as [`for_each_block`] hands them out.
pub(crate) type Outputs4<'a> = (
    (&'a mut [f64], &'a mut [f64]),
    (&'a mut [f64], &'a mut [f64]),
);

/// Which particle of its pair the summing particle is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Side {
    /// The pair's left particle (the neighbour is to the right, rank `r + d`).
    First,
    /// The pair's right particle (the neighbour is to the left, rank `r - d`).
    Second,
}

/// One diagonal's run of a gather over the ranks `p0 .. p0 + len`: their neighbours are
/// `q0 .. q0 + len`, the pairs' values are at `slot0 ..` of the per-pair arrays, and the
/// accumulators of the run start at `acc0` in the block's.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Run {
    /// Which side of its pair each summing particle is.
    pub side: Side,
    /// First summing rank.
    pub p0: usize,
    /// First neighbour rank.
    pub q0: usize,
    /// First slot of the pairs.
    pub slot0: usize,
    /// Offset of `p0` in the block.
    pub acc0: usize,
    /// Number of lanes.
    pub len: usize,
}

impl Run {
    /// `values[p0 .. p0 + len]`: the summing particles' values.
    #[inline(always)]
    pub fn mine<'a>(&self, values: &'a [f64]) -> &'a [f64] {
        &values[self.p0..self.p0 + self.len]
    }

    /// `values[q0 .. q0 + len]`: the neighbours' values.
    #[inline(always)]
    pub fn theirs<'a>(&self, values: &'a [f64]) -> &'a [f64] {
        &values[self.q0..self.q0 + self.len]
    }

    /// The pairs' values.
    #[inline(always)]
    pub fn pair<'a, T>(&self, values: &'a [T]) -> &'a [T] {
        &values[self.slot0..self.slot0 + self.len]
    }

    /// The run's accumulators in a block.
    #[inline(always)]
    pub fn acc<'a>(&self, block: &'a mut [f64; BLOCK]) -> &'a mut [f64] {
        &mut block[self.acc0..self.acc0 + self.len]
    }

    /// Sign that turns the pair's `dW_ij/dx_i` into `dW/dx` of the summing particle.
    #[inline(always)]
    pub fn sign(&self) -> f64 {
        match self.side {
            Side::First => 1.0,
            Side::Second => -1.0,
        }
    }
}

/// Every diagonal run of the block of ranks `start .. end` in the order of the particles'
/// sums: the neighbours to the left from the farthest (`d = width .. 1`), then those to the
/// right from the nearest (`d = 1 .. width`), so each lane adds its pair terms in ascending
/// neighbour rank, the order of the [`crate::neighbors::PairList`].
#[inline(always)]
pub(crate) fn runs(band: &Neighbours, start: usize, end: usize) -> impl Iterator<Item = Run> {
    let n = band.particles();
    let (right, left) = band.widths(start, end);
    let to_left = (1..=left).rev().filter_map(move |d| {
        let lo = start.max(d);
        (lo < end).then_some(Run {
            side: Side::Second,
            p0: lo,
            q0: lo - d,
            slot0: (d - 1) * n + lo - d,
            acc0: lo - start,
            len: end - lo,
        })
    });
    let to_right = (1..=right).filter_map(move |d| {
        let hi = end.min(n.saturating_sub(d));
        (start < hi).then_some(Run {
            side: Side::First,
            p0: start,
            q0: start + d,
            slot0: (d - 1) * n + start,
            acc0: 0,
            len: hi - start,
        })
    });
    to_left.chain(to_right)
}

pub(crate) use crate::parallel::simd_fn;

/// Run `body(start, end, outputs)` for blocks of at most [`BLOCK`] particles, in parallel
/// pieces for large `n`; `outputs` hold one value per particle, cut to the block.
pub(crate) fn for_each_block<S, F>(n: usize, outputs: S, body: &F)
where
    S: parallel::SplitMut,
    F: Fn(usize, usize, S) + Sync,
{
    parallel::for_each_piece(0..n, outputs, &|piece: Range<usize>, out: S| {
        // blocks aligned with the band's, so each sees its own widths
        aligned_chunks(piece, BLOCK, out, |start, end, block| {
            body(start, end, block)
        });
    });
}

/// Run `body(start, end, outputs)` for the ranks `range` cut at the multiples of `unit`, in
/// order; `outputs` hold one value per rank of `range`, cut to the chunk.
#[inline(always)]
pub(crate) fn aligned_chunks<S, F>(range: Range<usize>, unit: usize, mut out: S, mut body: F)
where
    S: parallel::SplitMut,
    F: FnMut(usize, usize, S),
{
    let mut start = range.start;
    while start < range.end {
        let end = ((start / unit + 1) * unit).min(range.end);
        let (chunk, rest) = out.split_at(end - start);
        body(start, end, chunk);
        out = rest;
        start = end;
    }
}

/// Run `body(p, ..)` for every particle `p`, writing one value per output.
macro_rules! per_particle {
    ($n:expr, ($out:ident), |$p:ident| $body:block) => {{
        $crate::parallel::for_each_piece(0..$n, $out.as_mut_slice(), &move |range: std::ops::Range<usize>, $out: &mut [f64]| {
            for (offset, $p) in range.enumerate() {
                $out[offset] = $body;
            }
        });
    }};
    ($n:expr, ($($out:ident),+), |$p:ident| $body:block) => {{
        let outs = ($($out.as_mut_slice()),+);
        $crate::parallel::for_each_piece(0..$n, outs, &move |range: std::ops::Range<usize>, ($($out),+): ($(per_particle!(@slice $out)),+)| {
            for (offset, $p) in range.enumerate() {
                let values = $body;
                per_particle!(@store offset, values, $($out),+);
            }
        });
    }};
    (@slice $out:ident) => { &mut [f64] };
    (@store $o:ident, $v:ident, $a:ident, $b:ident) => { ($a[$o], $b[$o]) = $v; };
    (@store $o:ident, $v:ident, $a:ident, $b:ident, $c:ident) => { ($a[$o], $b[$o], $c[$o]) = $v; };
    (@store $o:ident, $v:ident, $a:ident, $b:ident, $c:ident, $d:ident) => {
        ($a[$o], $b[$o], $c[$o], $d[$o]) = $v;
    };
}
pub(crate) use per_particle;
