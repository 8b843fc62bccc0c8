//! The similarity check of the particle-number study: run `2N` at `t/2` against run `N` at
//! `t`.

use crate::problems::tnt_slab::measure::DetonationMetrics;
use crate::report::{Report, sci};

/// How far the runs are from the scene's similarity: with `h0`, the burn ramp and `dt` all in
/// proportion to `dx` and no other length before the fronts reach the ends, run `2N` at `t/2`
/// is run `N` at `t` with every length halved, so its peak pressure is the same.
#[derive(Debug, Default, Clone, Copy, PartialEq)]
pub(super) struct Similarity {
    /// Largest `|peak p(2N, t/2) - peak p(N, t)| / p_cj` over the compared pairs.
    max_diff: f64,
    /// Pairs of runs and times compared.
    pairs: usize,
}

impl Similarity {
    pub(super) fn add(&mut self, other: Similarity) {
        self.max_diff = self.max_diff.max(other.max_diff);
        self.pairs += other.pairs;
    }
}

/// The study-wide metrics of the similarity check: the largest difference, the pairs.
pub(super) const SIMILARITY: [&str; 2] = ["similarity.max_peak_p_diff", "similarity.pairs"];

/// The metrics of family `v`'s similarity check.
pub(super) fn similarity_keys(v: &str) -> [String; 2] {
    SIMILARITY.map(|k| format!("{v}.{k}"))
}

/// A family's [`Similarity`] over its doubling N's and the peak times `t` with `t/2` also a
/// peak time, where the runs `n` and `2n` at `t` are comparable (`comparable(n, t)`: the same
/// settings and layout in cells, nothing yet at the ends).
pub(super) fn similarity(
    histories: &[(usize, Vec<DetonationMetrics>)],
    p_cj: f64,
    comparable: &dyn Fn(usize, f64) -> bool,
) -> Similarity {
    let at = |h: &[DetonationMetrics], t: f64| {
        h.iter()
            .find(|m| (m.time - t).abs() <= 1e-9 * t)
            .map(|m| m.peaks.p)
    };
    let mut out = Similarity::default();
    for (coarse, fine) in histories.iter().flat_map(|a| {
        histories
            .iter()
            .filter(move |b| b.0 == 2 * a.0)
            .map(move |b| (a, b))
    }) {
        for m in coarse.1.iter().filter(|m| comparable(coarse.0, m.time)) {
            if let Some(p_fine) = at(&fine.1, 0.5 * m.time) {
                out.add(Similarity {
                    max_diff: (p_fine - m.peaks.p).abs() / p_cj,
                    pairs: 1,
                });
            }
        }
    }
    out
}

/// Family `v`'s metrics `{v}.similarity.*`.
pub(super) fn similarity_metrics(r: &mut Report, v: &str, sim: &Similarity) {
    let [diff_key, pairs_key] = similarity_keys(v);
    r.metric(diff_key, sim.max_diff);
    r.metric(pairs_key, sim.pairs as f64);
}

/// The similarity check's paragraph and its study-wide metrics.
pub(super) fn similarity_text(r: &mut Report, sim: &Similarity) {
    let [diff_key, pairs_key] = SIMILARITY;
    r.metric(diff_key, sim.max_diff);
    r.metric(pairs_key, sim.pairs as f64);
    r.push(&format!(
        "**Similarity.** h0, the burn ramp and dt are all in proportion to dx, and nothing else has a \
         length until the fronts reach the ends, so the run with 2N particles at t/2 is the run with N at t \
         with every length halved: D t / dx, the cells the front has run, is the one variable. Over \
         {} pairs of runs and peak times of every family (N and 2N, t and t/2 both peak times, N even so \
         that both layouts straddle the detonation point alike, the coarse run's fronts still farther \
         than the ramp and two front bands from the ends), the peak \
         pressures differ by at most {} p_cj. So refining N at a fixed time is running the same discrete front \
         longer, and the peak at the finest N is the peak of the front that has run the most cells.\n\n",
        sim.pairs,
        sci(sim.max_diff)
    ));
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeMap;

    /// A history of peak pressures `p` at times `t` (us), the rest of the metrics empty.
    fn history(points: &[(f64, f64)]) -> Vec<DetonationMetrics> {
        points
            .iter()
            .map(|&(t, p)| DetonationMetrics {
                time: t * 1e-6,
                errors: BTreeMap::new(),
                behind_particles: 0,
                peaks: crate::problems::tnt_slab::measure::Peaks {
                    p,
                    v: 0.0,
                    rho: 0.0,
                    e: 0.0,
                },
                front_position_error: None,
                fronts: (None, None),
                plateau: None,
                fluctuation: None,
                flat_top: None,
                peak_state: None,
            })
            .collect()
    }

    #[test]
    fn similarity_compares_n_at_t_with_2n_at_half_t_where_comparable() {
        let mut r = Report::new();
        // N = 250 at 2 and 4 us against N = 500 at 1 and 2 us; N = 1000 is not a double of 250
        let h = vec![
            (250, history(&[(1.0, 5.0), (2.0, 10.0), (4.0, 20.0)])),
            (500, history(&[(1.0, 10.0), (2.0, 20.5)])),
            (1000, history(&[(1.0, 20.5)])),
        ];
        let all = similarity(&h, 100.0, &|_, _| true);
        similarity_metrics(&mut r, "x", &all);
        // (250, 2) ~ (500, 1): 0; (250, 4) ~ (500, 2): 0.5; (500, 2) ~ (1000, 1): 0
        assert_eq!(all.pairs, 3);
        assert!((all.max_diff - 0.005).abs() < 1e-15, "{}", all.max_diff);
        assert_eq!(r.metrics["x.similarity.pairs"], 3.0);
        // nothing comparable: no pairs, and the gate on the pair count would fail
        let none = similarity(&h, 100.0, &|_, _| false);
        assert_eq!((none.pairs, none.max_diff), (0, 0.0));
        // only the coarse times the rule lets through
        let early = similarity(&h, 100.0, &|_, t| t < 3e-6);
        assert_eq!((early.pairs, early.max_diff), (2, 0.0));
    }
}
