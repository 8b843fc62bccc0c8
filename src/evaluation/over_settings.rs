//! A property measured over a sweep of settings (snapshot times, Courant numbers, h/dx), so
//! that a conclusion states how often it holds rather than what one setting showed.

use crate::report::Report;

/// The statistic of a ratio (or any value) over the settings it was measured at, with the
/// fraction of settings at which `holds` is true.
#[derive(Debug, Clone, PartialEq)]
pub struct OverSettings {
    /// `(setting, value)` in the order measured; NaN values are left out.
    pub points: Vec<(f64, f64)>,
    /// The median value.
    pub median: f64,
    /// The largest value and its setting.
    pub worst: (f64, f64),
    /// The smallest value and its setting.
    pub best: (f64, f64),
    /// The fraction of settings at which the property holds.
    pub holds_fraction: f64,
    /// The settings at which it does not hold.
    pub fails_at: Vec<f64>,
}

impl OverSettings {
    /// The statistic of `points` (`(setting, value)`), with `holds` judging each value; `None`
    /// when no value is finite.
    pub fn new(points: &[(f64, f64)], holds: impl Fn(f64) -> bool) -> Option<Self> {
        let points: Vec<(f64, f64)> = points
            .iter()
            .copied()
            .filter(|(_, v)| v.is_finite())
            .collect();
        if points.is_empty() {
            return None;
        }
        let mut values: Vec<f64> = points.iter().map(|p| p.1).collect();
        values.sort_by(f64::total_cmp);
        let n = values.len();
        let median = if n % 2 == 1 {
            values[n / 2]
        } else {
            0.5 * (values[n / 2 - 1] + values[n / 2])
        };
        let pick = |better: fn(f64, f64) -> bool| {
            points
                .iter()
                .copied()
                .reduce(|a, b| if better(b.1, a.1) { b } else { a })
                .map(|(s, v)| (v, s))
                .expect("not empty")
        };
        let fails_at: Vec<f64> = points
            .iter()
            .filter(|(_, v)| !holds(*v))
            .map(|p| p.0)
            .collect();
        Some(Self {
            median,
            worst: pick(|b, a| b > a),
            best: pick(|b, a| b < a),
            holds_fraction: 1.0 - fails_at.len() as f64 / n as f64,
            fails_at,
            points,
        })
    }

    /// Record `key.median`, `key.worst`, `key.best`, `key.holds_fraction` and
    /// `key.settings` (the names of [`OverSettings::names`]).
    pub fn record(&self, r: &mut Report, key: &str) {
        let values = [
            self.median,
            self.worst.0,
            self.best.0,
            self.holds_fraction,
            self.points.len() as f64,
        ];
        for (name, value) in Self::names(key).into_iter().zip(values) {
            r.metric(name, value);
        }
    }

    /// The names [`OverSettings::record`] writes under `key`.
    pub fn names(key: &str) -> [String; 5] {
        ["median", "worst", "best", "holds_fraction", "settings"].map(|s| format!("{key}.{s}"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn median_worst_and_fraction_by_hand() {
        let pts = [
            (4.0, 0.5),
            (5.0, 1.6),
            (6.0, f64::NAN),
            (7.0, 0.2),
            (8.0, 0.9),
        ];
        let s = OverSettings::new(&pts, |v| v < 1.0).unwrap();
        // finite values 0.5, 1.6, 0.2, 0.9: sorted 0.2 0.5 0.9 1.6, median (0.5 + 0.9) / 2
        assert!((s.median - 0.7).abs() < 1e-15);
        assert_eq!(s.worst, (1.6, 5.0));
        assert_eq!(s.best, (0.2, 7.0));
        assert_eq!(s.holds_fraction, 0.75);
        assert_eq!(s.fails_at, vec![5.0]);
        assert!(OverSettings::new(&[(1.0, f64::NAN)], |_| true).is_none());
        let odd = OverSettings::new(&[(1.0, 3.0), (2.0, 1.0), (3.0, 2.0)], |_| true).unwrap();
        assert_eq!((odd.median, odd.holds_fraction), (2.0, 1.0));
    }
}
