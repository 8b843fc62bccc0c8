//! The index's estimate choices: per error measure of the smooth field's refinement and per
//! accuracy level, the scheme whose first resolution meeting the level has the fewest
//! interacting pairs. Eq. (24) itself is estimated at one resolution only, so the levels are
//! measured on the smooth field, the study's only refinement. Typed, from [`Results`].

use super::{Params, Results, SmoothOrder};
use crate::report::finding::{EstimateChoice, Finding};

/// The series the levels are read from: the overall value and derivative errors.
const MEASURES: [(&str, &str); 2] = [("f", "L1(f)"), ("fx", "L1(f')")];

/// Every measure's choice at every level of the parameters.
pub(super) fn findings(p: &Params, study: &str, results: &Results) -> Vec<Finding> {
    let finest = p.refinement.iter().copied().max().unwrap_or(0);
    MEASURES
        .iter()
        .flat_map(|&(q, measure)| {
            let series: Vec<&SmoothOrder> = results
                .orders
                .iter()
                .filter(|o| o.region == "overall" && o.q == q)
                .collect();
            p.levels.iter().map(move |&level| {
                Finding::Estimate(choice(study, measure, level, &series, finest))
            })
        })
        .collect()
}

/// `(scheme, particles, pairs, error)` of a scheme's first resolution meeting `level`.
fn first_meeting(o: &SmoothOrder, level: f64) -> Option<(String, usize, usize, f64)> {
    let k = o.l1.iter().position(|&e| e <= level)?;
    Some((o.scheme.name().into(), o.particles[k], o.pairs[k], o.l1[k]))
}

fn choice(
    study: &str,
    measure: &str,
    level: f64,
    series: &[&SmoothOrder],
    finest: usize,
) -> EstimateChoice {
    let mut meeting: Vec<(String, usize, usize, f64)> = series
        .iter()
        .filter_map(|o| first_meeting(o, level))
        .collect();
    // fewest pairs first, then the smaller error (CSPM and GSPM share a layout's pairs)
    meeting.sort_by(|a, b| a.2.cmp(&b.2).then(a.3.total_cmp(&b.3)));
    EstimateChoice {
        study: study.into(),
        scene: "discontinuous-function".into(),
        field: "f = sin(pi x), the study's refinement".into(),
        measure: measure.into(),
        level,
        next: meeting
            .get(1)
            .map(|(s, n, pairs, _)| (s.clone(), *n, *pairs)),
        method: meeting.into_iter().next(),
        finest,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::measure::order::observed_order;
    use crate::methods::Scheme;

    fn series(scheme: Scheme, l1: &[f64], pairs: &[usize]) -> SmoothOrder {
        SmoothOrder {
            scheme,
            region: "overall",
            q: "f",
            fit: observed_order(&[0.1, 0.05, 0.025], l1),
            l1: l1.to_vec(),
            particles: vec![20, 40, 80],
            pairs: pairs.to_vec(),
        }
    }

    /// The cheapest first meeting wins, a tie in pairs goes to the smaller error, and a level
    /// no resolution meets has no scheme.
    #[test]
    fn the_fewest_pairs_that_meet_the_level_win() {
        let sph = series(Scheme::Sph, &[2e-2, 8e-3, 6e-3], &[50, 100, 200]);
        let cspm = series(Scheme::Cspm, &[2e-2, 5e-3, 1e-3], &[50, 100, 200]);
        let gspm = series(Scheme::Gspm, &[1e-2, 4e-3, 9e-4], &[50, 100, 200]);
        let all = [&sph, &cspm, &gspm];
        let c = choice("df", "L1(f)", 1e-2, &all, 80);
        assert_eq!(c.method, Some(("gspm".into(), 20, 50, 1e-2)));
        assert_eq!(c.next, Some(("cspm".into(), 40, 100)));
        let c = choice("df", "L1(f)", 7e-3, &all, 80);
        assert_eq!(c.method, Some(("gspm".into(), 40, 100, 4e-3)));
        assert_eq!(c.next, Some(("cspm".into(), 40, 100)));
        let c = choice("df", "L1(f)", 1e-4, &all, 80);
        assert_eq!((c.method, c.next), (None, None));
    }
}
