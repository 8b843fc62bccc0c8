//! Pair search: which particles interact.
//!
//! **Support rule.** Particles `i` and `j` interact when `|x_i - x_j| < h_i + h_j`, that is when
//! their distance is inside the support `2 h_ij` of the kernel evaluated with the mean smoothing
//! length `h_ij = (h_i + h_j) / 2`. The rule is symmetric, so every pair is found once and the
//! schemes can use `h_ij` for both particles (as Liu & Liu's code does).
//!
//! Two searches give the same pair set:
//! - [`SearchMethod::AllPairs`]: the paper's direct test of all `N (N - 1) / 2` pairs, `O(N^2)`;
//! - [`SearchMethod::Sorted`]: keep the particle indices sorted by position (an insertion sort,
//!   `O(N)` when particles barely reorder between steps), then sweep each particle's right-hand
//!   neighbours until the distance exceeds `h_i + max h`, `O(N)` for bounded neighbour counts.
//!
//! Both list a pair as `(i, j)` with `i < j`. When the particles are indexed left to right the
//! two searches emit the pairs in the same order, so the schemes give bit-identical rates.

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

/// Interacting pairs as two parallel index arrays, `i[k] < j[k]`.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct PairList {
    /// First particle of each pair (the smaller index).
    pub i: Vec<u32>,
    /// Second particle of each pair (the larger index).
    pub j: Vec<u32>,
}

impl PairList {
    /// Number of pairs.
    pub fn len(&self) -> usize {
        self.i.len()
    }

    /// True when no pair interacts.
    pub fn is_empty(&self) -> bool {
        self.i.is_empty()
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

/// True when particles at `xi`, `xj` with smoothing lengths `hi`, `hj` interact (the support rule).
#[inline]
pub fn interacts(xi: f64, xj: f64, hi: f64, hj: f64) -> bool {
    (xi - xj).abs() < hi + hj
}

/// A reusable pair search; it keeps its sort order between calls so re-sorting is cheap.
#[derive(Debug, Clone)]
pub struct NeighborSearch {
    method: SearchMethod,
    order: Vec<u32>,
}

impl NeighborSearch {
    /// A search of the given kind.
    pub fn new(method: SearchMethod) -> Self {
        Self {
            method,
            order: Vec::new(),
        }
    }

    /// The kind of search.
    pub fn method(&self) -> SearchMethod {
        self.method
    }

    /// Fill `pairs` with every interacting pair of the particles at `x` with lengths `h`.
    ///
    /// `pairs` keeps its capacity between calls, so a time loop does not allocate once the
    /// list has reached its working size.
    pub fn find(&mut self, x: &[f64], h: &[f64], pairs: &mut PairList) {
        assert_eq!(
            x.len(),
            h.len(),
            "positions and smoothing lengths differ in length"
        );
        pairs.clear();
        match self.method {
            SearchMethod::AllPairs => all_pairs(x, h, pairs),
            SearchMethod::Sorted => {
                self.update_order(x);
                sweep(&self.order, x, h, pairs);
            }
        }
    }

    /// Bring `order` up to date: indices sorted by position, ties by index.
    fn update_order(&mut self, x: &[f64]) {
        let n = x.len();
        if self.order.len() != n {
            self.order.clear();
            self.order.extend(0..n as u32);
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
    }
}

/// The paper's search: test every pair.
fn all_pairs(x: &[f64], h: &[f64], pairs: &mut PairList) {
    let n = x.len();
    for a in 0..n {
        for b in a + 1..n {
            if interacts(x[a], x[b], h[a], h[b]) {
                pairs.push(a as u32, b as u32);
            }
        }
    }
}

/// Sweep the sorted order: for each particle, the neighbours to its right until out of reach.
fn sweep(order: &[u32], x: &[f64], h: &[f64], pairs: &mut PairList) {
    let h_max = h.iter().copied().fold(0.0, f64::max);
    for (a, &i) in order.iter().enumerate() {
        let (xi, hi) = (x[i as usize], h[i as usize]);
        let reach = hi + h_max;
        for &j in &order[a + 1..] {
            let d = x[j as usize] - xi;
            if d >= reach {
                break;
            }
            if d < hi + h[j as usize] {
                pairs.push(i, j);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn sorted_pairs(pairs: &PairList) -> Vec<(u32, u32)> {
        let mut v: Vec<_> = pairs
            .i
            .iter()
            .copied()
            .zip(pairs.j.iter().copied())
            .collect();
        v.sort_unstable();
        v
    }

    proptest! {
        #[test]
        fn both_searches_find_the_same_pairs(
            layout in prop::collection::vec((-1.0f64..1.0, 0.001f64..0.2), 0..120)
        ) {
            let x: Vec<f64> = layout.iter().map(|p| p.0).collect();
            let h: Vec<f64> = layout.iter().map(|p| p.1).collect();
            let mut all = PairList::default();
            let mut fast = PairList::default();
            NeighborSearch::new(SearchMethod::AllPairs).find(&x, &h, &mut all);
            let mut sorted = NeighborSearch::new(SearchMethod::Sorted);
            sorted.find(&x, &h, &mut fast);
            prop_assert_eq!(sorted_pairs(&all), sorted_pairs(&fast));
            // After moving the particles, the re-sorted search still agrees.
            let moved: Vec<f64> = x.iter().enumerate().map(|(k, xi)| xi + 0.05 * ((k * 7919 % 13) as f64 - 6.0) / 6.0).collect();
            NeighborSearch::new(SearchMethod::AllPairs).find(&moved, &h, &mut all);
            sorted.find(&moved, &h, &mut fast);
            prop_assert_eq!(sorted_pairs(&all), sorted_pairs(&fast));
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
    }

    #[test]
    fn support_rule_is_strict() {
        assert!(interacts(0.0, 0.299, 0.15, 0.15));
        assert!(!interacts(0.0, 0.3, 0.15, 0.15));
        assert!(interacts(0.0, 0.25, 0.05, 0.25));
    }
}
