//! The tangled-particle policy: when particles that pass each other invalidate a run, and how
//! the crossings that do not are counted.
//!
//! In 1D the particles start indexed left to right. The neighbour search keeps its own order
//! by position (an insertion sort, `src/neighbors.rs`), so a particle that passes its neighbour
//! is still found by the pairs it should see, and the rates stay defined. A crossing is
//! therefore not by itself a breakdown:
//!
//! - a **local swap**, where particles exchange places only with an adjacent particle (every
//!   particle's rank by position is within one of its index), is counted and reported
//!   ([`Crossings`]), and the run goes on. The book's Fortran code makes the same swap at the
//!   contact of the shock tube at N = 12 800 and runs on;
//! - an **interpenetration**, where some particle has passed two or more others (its rank by
//!   position is two or more from its index: `x_i >= x_k` for some `k >= i + 2`), means one
//!   stretch of fluid has streamed into another. That is a breakdown,
//!   [`crate::failure::FailureCause::TangledParticles`].
//!
//! The rule has no tolerance to choose: it is topological. Two particles at the same position
//! are a (degenerate) crossing.

use serde::Serialize;

/// What the crossings scan of one state found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scan {
    /// Adjacent pairs out of order (`x_{i+1} <= x_i`).
    pub inverted_pairs: usize,
    /// The deepest adjacent inversion: its left index `i` and `(x_i - x_{i+1}) / h_i`.
    pub deepest: (usize, f64),
    /// The first particle `i` that has passed a particle two or more places to its right, and
    /// the gap `min_{k >= i + 2} x_k - x_i <= 0`.
    pub interpenetration: Option<(usize, f64)>,
}

/// Scan an unsorted state (`x` finite). `None` when every adjacent pair is in order.
pub fn scan(x: &[f64], h: &[f64]) -> Option<Scan> {
    let mut inverted_pairs = 0;
    let mut deepest = (0, f64::NEG_INFINITY);
    for i in 0..x.len().saturating_sub(1) {
        if x[i + 1] <= x[i] {
            inverted_pairs += 1;
            let depth = (x[i] - x[i + 1]) / h[i];
            if depth > deepest.1 {
                deepest = (i, depth);
            }
        }
    }
    (inverted_pairs > 0).then(|| Scan {
        inverted_pairs,
        deepest,
        interpenetration: interpenetration(x),
    })
}

/// The first `i` with `x_i >= min_{k >= i + 2} x_k`, and that gap (`min - x_i`): one pass
/// from the right with a running minimum (no allocation inside the time loop).
fn interpenetration(x: &[f64]) -> Option<(usize, f64)> {
    let mut right_min = f64::INFINITY;
    let mut first = None;
    for i in (0..x.len().saturating_sub(2)).rev() {
        right_min = right_min.min(x[i + 2]);
        let gap = right_min - x[i];
        if gap <= 0.0 {
            first = Some((i, gap));
        }
    }
    first
}

/// The local swaps of a run (see the module docs), written to `summary.json`'s
/// `details.crossings`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Crossings {
    /// Steps that ended with at least one adjacent pair out of order.
    pub steps: usize,
    /// The most adjacent pairs out of order at the end of one step.
    pub max_inverted_pairs: usize,
    /// The deepest adjacent inversion seen, `(x_i - x_{i+1}) / h_i`.
    pub max_depth_over_h: f64,
    /// The first crossing: its time and left particle (`None` when there was none).
    pub first: Option<FirstCrossing>,
}

/// When and where the first crossing of a run happened.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FirstCrossing {
    /// Simulated time at the end of the step.
    pub time: f64,
    /// The left particle of the inverted pair.
    pub particle: usize,
}

impl Crossings {
    /// Count the scan of the state at `time`.
    pub fn record(&mut self, scan: &Scan, time: f64) {
        self.steps += 1;
        self.max_inverted_pairs = self.max_inverted_pairs.max(scan.inverted_pairs);
        self.max_depth_over_h = self.max_depth_over_h.max(scan.deepest.1);
        self.first.get_or_insert(FirstCrossing {
            time,
            particle: scan.deepest.0,
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_ordered_state_has_no_crossing() {
        assert_eq!(scan(&[0.0, 1.0, 2.0, 3.0], &[1.0; 4]), None);
    }

    #[test]
    fn a_local_swap_is_counted_with_its_depth_and_is_not_an_interpenetration() {
        // particles 1 and 2 swapped by 0.25 with h = 0.5: depth 0.5 h; ranks (0, 2, 1, 3)
        let s = scan(&[0.0, 1.25, 1.0, 3.0], &[0.5; 4]).unwrap();
        assert_eq!(s.inverted_pairs, 1);
        assert_eq!(s.deepest, (1, 0.5));
        assert_eq!(s.interpenetration, None);
    }

    #[test]
    fn two_separate_swaps_are_two_inversions_and_still_local() {
        let s = scan(&[1.0, 0.0, 2.0, 4.0, 3.0], &[1.0; 5]).unwrap();
        assert_eq!(s.inverted_pairs, 2);
        assert_eq!(s.interpenetration, None);
    }

    #[test]
    fn passing_two_particles_is_an_interpenetration() {
        // particle 0 has passed particles 1 and 2: x_0 >= x_2
        let s = scan(&[2.5, 1.0, 2.0, 3.0], &[1.0; 4]).unwrap();
        assert_eq!(s.interpenetration, Some((0, -0.5)));
        // the same when it is particle 3 that streams left past 2 and 1
        let s = scan(&[0.0, 1.0, 2.0, 0.5, 4.0], &[1.0; 5]).unwrap();
        assert_eq!(s.interpenetration, Some((1, -0.5)));
    }

    #[test]
    fn coincident_particles_are_a_crossing_and_three_at_one_point_interpenetrate() {
        let s = scan(&[0.0, 1.0, 1.0, 2.0], &[1.0; 4]).unwrap();
        assert_eq!((s.inverted_pairs, s.deepest), (1, (1, 0.0)));
        assert_eq!(s.interpenetration, None);
        let s = scan(&[1.0, 1.0, 1.0], &[1.0; 3]).unwrap();
        assert_eq!(s.interpenetration, Some((0, 0.0)));
    }

    #[test]
    fn the_record_keeps_the_first_crossing_and_the_extremes() {
        let mut c = Crossings::default();
        c.record(
            &Scan {
                inverted_pairs: 1,
                deepest: (7, 0.1),
                interpenetration: None,
            },
            0.5,
        );
        c.record(
            &Scan {
                inverted_pairs: 3,
                deepest: (2, 0.05),
                interpenetration: None,
            },
            0.75,
        );
        assert_eq!(c.steps, 2);
        assert_eq!(c.max_inverted_pairs, 3);
        assert_eq!(c.max_depth_over_h, 0.1);
        assert_eq!(
            c.first,
            Some(FirstCrossing {
                time: 0.5,
                particle: 7
            })
        );
    }
}
