//! Rankings: the cost of a variant at an accuracy level (interpolated in log-log between the two
//! runs whose errors bracket it, at most the coarsest run, or not reached), the variants ranked
//! by that cost, and the cheapest of them with its lead over the next.

/// The cost of reaching an accuracy level.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LevelCost {
    /// Interpolated between two resolutions.
    Interpolated(f64),
    /// Already met by the coarsest resolution: at most this.
    AtMost(f64),
    /// Not met by any resolution.
    NotReached,
}

impl LevelCost {
    /// The cost as a number (`None` when not reached).
    pub fn value(self) -> Option<f64> {
        match self {
            LevelCost::Interpolated(c) | LevelCost::AtMost(c) => Some(c),
            LevelCost::NotReached => None,
        }
    }

    /// The cost as a table cell, its number written by `fmt`.
    pub fn text(self, fmt: impl Fn(f64) -> String) -> String {
        match self {
            LevelCost::Interpolated(c) => fmt(c),
            LevelCost::AtMost(c) => format!("≤ {}", fmt(c)),
            LevelCost::NotReached => "not reached".into(),
        }
    }
}

/// The cost at which the error first falls to `level`, from points `(cost, error)` in order of
/// increasing resolution (see the module documentation). Points with a non-finite or
/// non-positive cost or error are skipped.
pub fn cost_at_level(points: &[(f64, f64)], level: f64) -> LevelCost {
    let pts: Vec<(f64, f64)> = points
        .iter()
        .copied()
        .filter(|(c, e)| c.is_finite() && *c > 0.0 && e.is_finite() && *e > 0.0)
        .collect();
    let Some(i) = pts.iter().position(|&(_, e)| e <= level) else {
        return LevelCost::NotReached;
    };
    if i == 0 {
        return LevelCost::AtMost(pts[0].0);
    }
    let ((c0, e0), (c1, e1)) = (pts[i - 1], pts[i]);
    let t = (level.ln() - e0.ln()) / (e1.ln() - e0.ln());
    LevelCost::Interpolated((c0.ln() + t * (c1.ln() - c0.ln())).exp())
}

/// The variants that reach the level, cheapest first (equal costs by name), with their costs.
pub fn by_cost(costs: &[(String, LevelCost)]) -> Vec<(&String, f64)> {
    let mut ranked: Vec<(&String, f64)> = costs
        .iter()
        .filter_map(|(v, c)| c.value().map(|x| (v, x)))
        .collect();
    ranked.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(b.0)));
    ranked
}

/// The head of a ranking.
#[derive(Debug, Clone, PartialEq)]
pub enum Cheapest<'a> {
    /// No variant reaches the level.
    None,
    /// One variant alone reaches it.
    Only(&'a str),
    /// The cheapest, the next and the factor by which the next costs more.
    Ahead {
        /// The cheapest variant.
        cheapest: &'a str,
        /// The next cheapest.
        next: &'a str,
        /// `cost(next) / cost(cheapest)`.
        factor: f64,
    },
}

/// The head of `ranked` (as [`by_cost`] gives it).
pub fn cheapest<'a>(ranked: &[(&'a String, f64)]) -> Cheapest<'a> {
    match ranked {
        [] => Cheapest::None,
        [(v, _)] => Cheapest::Only(v),
        [(v, a), (w, b), ..] => Cheapest::Ahead {
            cheapest: v,
            next: w,
            factor: b / a,
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cost_is_interpolated_in_log_log_between_the_bracketing_runs() {
        // error halves when the cost quadruples: e = c^(-1/2)
        let pts = [(1.0, 1.0), (4.0, 0.5), (16.0, 0.25)];
        match cost_at_level(&pts, 0.5f64.powf(1.5)) {
            LevelCost::Interpolated(c) => assert!((c - 8.0).abs() < 1e-12, "{c}"),
            other => panic!("{other:?}"),
        }
        // exactly on a run
        assert_eq!(
            cost_at_level(&pts, 0.25)
                .value()
                .map(|c| (c - 16.0).abs() < 1e-12),
            Some(true)
        );
    }

    #[test]
    fn levels_met_at_once_or_never_are_labelled() {
        let pts = [(1.0, 1.0), (4.0, 0.5)];
        assert_eq!(cost_at_level(&pts, 2.0), LevelCost::AtMost(1.0));
        assert_eq!(cost_at_level(&pts, 0.1), LevelCost::NotReached);
        assert_eq!(cost_at_level(&[], 0.1), LevelCost::NotReached);
        let s = |c: f64| format!("{c} s");
        assert_eq!(LevelCost::NotReached.text(s), "not reached");
        assert_eq!(LevelCost::AtMost(1.0).text(s), "≤ 1 s");
        assert_eq!(LevelCost::Interpolated(2.5).text(s), "2.5 s");
    }

    #[test]
    fn the_first_crossing_counts_and_bad_points_are_skipped() {
        // non-monotone: the error dips below the level, rises, and falls again
        let pts = [
            (1.0, 1.0),
            (2.0, f64::NAN),
            (4.0, 0.25),
            (8.0, 0.6),
            (16.0, 0.1),
        ];
        match cost_at_level(&pts, 0.5) {
            LevelCost::Interpolated(c) => assert!((c - 2.0).abs() < 1e-12, "{c}"),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn variants_are_ranked_cheapest_first_with_ties_by_name() {
        let costs = vec![
            ("sph".to_string(), LevelCost::Interpolated(300.0)),
            ("gspm".to_string(), LevelCost::NotReached),
            ("cspm".to_string(), LevelCost::AtMost(100.0)),
            ("b".to_string(), LevelCost::Interpolated(300.0)),
        ];
        let ranked = by_cost(&costs);
        let names: Vec<&str> = ranked.iter().map(|(v, _)| v.as_str()).collect();
        assert_eq!(names, ["cspm", "b", "sph"]);
        assert_eq!(
            cheapest(&ranked),
            Cheapest::Ahead {
                cheapest: "cspm",
                next: "b",
                factor: 3.0
            }
        );
        assert_eq!(cheapest(&ranked[2..]), Cheapest::Only("sph"));
        assert_eq!(cheapest(&[]), Cheapest::None);
    }
}
