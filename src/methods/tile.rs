//! Tiles: the band's pairs a few blocks of particles at a time, in arrays that stay in cache.
//!
//! A per-pair array over the whole band holds `width * n` values: at N = 1e6 and 16
//! neighbours a side that is 128 MB an array, written by one pass and read back by the next
//! from memory. A [`Tile`] of [`TILE`] ranks instead holds only the pairs that its particles'
//! sums read, each computed by the same arithmetic as the band-wide pass (so the same bits),
//! and its blocks' gathers read them while they are in cache. A pair that straddles two tiles
//! is computed by each: the same value twice.

use super::pairs::{BLOCK, Run, aligned_chunks, runs};
use crate::neighbors::Neighbours;
use crate::parallel;
use std::ops::Range;

/// Ranks per tile: a multiple of [`BLOCK`], small enough that a tile's per-pair arrays
/// (`width * (TILE + width)` slots) stay in a core's L2 cache at the usual widths.
pub(crate) const TILE: usize = 2 * BLOCK;

/// The ranks `start .. end` and the pairs their sums read: `(r, r + d)` for `d <= width` and
/// `first <= r < end`, stored at slot `(d - 1) len + r - first` of the tile's arrays.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Tile {
    /// First rank of the tile.
    pub start: usize,
    /// One past its last rank.
    pub end: usize,
    /// The diagonals its blocks' sums visit (the largest of their widths).
    pub width: usize,
    /// The leftmost rank of a pair it holds.
    first: usize,
    /// Slots per diagonal.
    len: usize,
    /// Particles of the band.
    n: usize,
}

impl Tile {
    /// The tile of ranks `start .. end` of `band`.
    pub(crate) fn new(band: &Neighbours, start: usize, end: usize) -> Self {
        let (right, left) = band.widths(start, end);
        let width = right.max(left);
        let first = start.saturating_sub(width);
        Self {
            start,
            end,
            width,
            first,
            len: end - first,
            n: band.particles(),
        }
    }

    /// Slots of the tile's per-pair arrays.
    pub(crate) fn slots(&self) -> usize {
        self.width * self.len
    }

    /// The tile's pairs, one run per diagonal: `(d, r0, at, len)` for the pairs
    /// `(r0 + l, r0 + l + d)`, `l < len`, at the slots `at + l` (the shape of
    /// [`super::pairs::diagonal_pieces`]).
    pub(crate) fn pieces(&self) -> impl Iterator<Item = (usize, usize, usize, usize)> + '_ {
        (1..=self.width).filter_map(move |d| {
            let r0 = self.start.saturating_sub(d);
            let r1 = self.end.min(self.n.saturating_sub(d));
            (r0 < r1).then(|| (d, r0, (d - 1) * self.len + r0 - self.first, r1 - r0))
        })
    }

    /// The runs of the block `start .. end` (within the tile) as [`runs`] gives them, with
    /// their pairs' slots in the tile's arrays.
    pub(crate) fn runs<'a>(
        &'a self,
        band: &'a Neighbours,
        start: usize,
        end: usize,
    ) -> impl Iterator<Item = Run> + 'a {
        debug_assert!(self.start <= start && end <= self.end);
        runs(band, start, end).map(|run| {
            let d = run.p0.abs_diff(run.q0);
            let left = run.p0.min(run.q0);
            Run {
                slot0: (d - 1) * self.len + left - self.first,
                ..run
            }
        })
    }

    /// Run `body(start, end, outputs)` for the tile's blocks in order (aligned with the band's,
    /// as [`super::pairs::for_each_block`] cuts them).
    #[inline(always)]
    pub(crate) fn blocks<S, F>(&self, outputs: S, body: F)
    where
        S: parallel::SplitMut,
        F: FnMut(usize, usize, S),
    {
        aligned_chunks(self.start..self.end, BLOCK, outputs, body);
    }
}

/// Run `body(tile, outputs)` for tiles of at most [`TILE`] particles, in parallel pieces for
/// large `n`; `outputs` hold one value per particle, cut to the tile.
pub(crate) fn for_each_tile<O, F>(band: &Neighbours, outputs: O, body: &F)
where
    O: parallel::SplitMut,
    F: Fn(&Tile, O) + Sync,
{
    parallel::for_each_piece(
        0..band.particles(),
        outputs,
        &|piece: Range<usize>, out: O| {
            aligned_chunks(piece, TILE, out, |start, end, out| {
                body(&Tile::new(band, start, end), out);
            });
        },
    );
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::neighbors::{NeighborSearch, SearchMethod};

    /// Every lane of every block's runs finds, at its slot of the tile, the pair that
    /// [`Tile::pieces`] stored there: the same ranks and diagonal (on a layout whose widths
    /// differ from block to block, for tiles cut at a piece's unaligned start too).
    #[test]
    fn each_run_reads_the_slot_its_tile_filled_with_its_pair() {
        let n = 3 * TILE + 77;
        // dense on the left (about 12 neighbours a side), sparse on the right (about 3)
        let x: Vec<f64> = (0..n)
            .map(|i| {
                if i < n / 2 {
                    i as f64
                } else {
                    (n / 2) as f64 + 4.0 * (i - n / 2) as f64
                }
            })
            .collect();
        let h = vec![6.0; n];
        let mut band = Neighbours::default();
        NeighborSearch::new(SearchMethod::Sorted).band(&x, &h, &mut band);
        assert!(band.width() >= 10);
        for start in [0, 100, TILE, 2 * TILE + 5] {
            let end = ((start / TILE + 1) * TILE).min(n);
            let tile = Tile::new(&band, start, end);
            let mut stored = vec![None; tile.slots()];
            for (d, r0, at, len) in tile.pieces() {
                for l in 0..len {
                    assert!(stored[at + l].is_none(), "slot {} filled twice", at + l);
                    stored[at + l] = Some((r0 + l, d));
                }
            }
            let mut visited = 0;
            tile.blocks((), |b0, b1, ()| {
                for run in tile.runs(&band, b0, b1) {
                    let d = run.p0.abs_diff(run.q0);
                    for l in 0..run.len {
                        let left = (run.p0 + l).min(run.q0 + l);
                        assert_eq!(stored[run.slot0 + l], Some((left, d)), "tile at {start}");
                        visited += 1;
                    }
                }
            });
            assert!(visited > 0);
        }
    }
}
