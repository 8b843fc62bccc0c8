//! The cost of a variant at an accuracy level: interpolated in log-log between the two runs
//! whose errors bracket it, at most the coarsest run, or not reached.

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

    pub(super) fn text(self, fmt: impl Fn(f64) -> String) -> String {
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

/// A level as a metric key: `1e-2`, `5e-3`, `2.5e-3`.
pub fn level_key(level: f64) -> String {
    let exp = level.log10().floor() as i32;
    let mant = level / 10f64.powi(exp);
    let mant = (mant * 1000.0).round() / 1000.0;
    if (mant - mant.round()).abs() < 1e-9 {
        format!("{}e{exp}", mant.round() as i64)
    } else {
        format!("{mant}e{exp}")
    }
}

#[cfg(test)]
mod tests {
    use super::super::costs::{pairs_text, seconds_text};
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
        assert_eq!(LevelCost::NotReached.text(pairs_text), "not reached");
        assert_eq!(LevelCost::AtMost(1.0).text(seconds_text), "≤ 1 s");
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
    fn level_keys_are_short() {
        assert_eq!(level_key(1e-2), "1e-2");
        assert_eq!(level_key(5e-3), "5e-3");
        assert_eq!(level_key(2.5e-3), "2.5e-3");
        assert_eq!(level_key(0.03), "3e-2");
    }
}
