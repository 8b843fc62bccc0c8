//! The four properties issue 14 asks of one TNT-slab scheme, judged for every family of the
//! particle-number study (one method and one parameter set at every N):
//!
//! 1. **converges**: L1(p) behind the front at `t_end` falls with an observed order whose
//!    whole 95 % interval is at least [`Targets::order`], over at least
//!    [`Targets::refinements`] refinements;
//! 2. **reaches the C-J peak**: `max p` at the late snapshot of the finest N within
//!    [`Targets::peak`] of `p_cj`, and the plateau within [`Targets::plateau`] of its exact
//!    value at every N;
//! 3. **conserves energy**: the largest relative drift of the total at most [`Targets::drift`]
//!    at every N;
//! 4. **does not oscillate**: the oscillation (the excess variation of p behind the fronts,
//!    summed over both sides, over `p_cj - p_plateau`) at most [`Targets::oscillation`] at the
//!    late snapshot at every N.
//!
//! [`judge`] computes a [`Judgement`]; [`record`], [`row`] and [`shortfalls`] only write it.
//!
//! An order whose interval straddles its threshold is *not established*, as is one fitted over
//! fewer refinements than required: the one interval rule,
//! [`crate::evaluation::order::order_verdict`]; the other properties are judged by
//! [`Verdict::at_most`].

use crate::evaluation::order::{OrderTarget, order_verdict};
use crate::evaluation::verdict::Verdict;
use crate::report::{Report, fixed, sci};
use serde::Deserialize;

/// The thresholds of the four properties (issue 14's targets).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Targets {
    /// Least observed order of L1(p) behind the front: the whole 95 % interval must reach it.
    pub order: f64,
    /// Fewest refinements (halvings of dx) the order is fitted over.
    pub refinements: usize,
    /// Largest `|max p / p_cj - 1|` at the late snapshot of the finest N.
    pub peak: f64,
    /// Largest `|plateau p error|` at any N.
    pub plateau: f64,
    /// Largest relative energy drift at any N.
    pub drift: f64,
    /// Largest oscillation at any N.
    pub oscillation: f64,
}

impl Targets {
    /// The order target of property 1.
    pub fn order_target(&self) -> OrderTarget {
        OrderTarget {
            order: self.order,
            refinements: self.refinements,
        }
    }
}

impl Default for Targets {
    fn default() -> Self {
        Self {
            order: 0.6,
            refinements: 4,
            peak: 0.01,
            plateau: 0.005,
            drift: 1e-4,
            oscillation: 0.02,
        }
    }
}

/// What one family measured at each of its N (the late snapshot; the drift over the run).
#[derive(Debug, Clone, Default)]
pub struct PerN {
    /// Particle counts, coarse to fine.
    pub n: Vec<usize>,
    /// `max p / p_cj`.
    pub peak_over_cj: Vec<f64>,
    /// Signed relative plateau-pressure error.
    pub plateau_error: Vec<f64>,
    /// Largest relative energy drift.
    pub drift: Vec<f64>,
    /// The oscillation of p.
    pub oscillation: Vec<f64>,
}

fn largest(v: &[f64], f: impl Fn(f64) -> f64) -> f64 {
    v.iter().map(|&x| f(x)).fold(
        f64::NEG_INFINITY,
        |a, b| if b.is_nan() { b } else { a.max(b) },
    )
}

/// The verdicts [`judge`] records, in the order of the table's columns.
const VERDICTS: [&str; 5] = ["order", "peak", "plateau", "drift", "oscillation"];

/// The values [`judge`] records beside the verdicts, in the order it writes them.
const JUDGED_VALUES: [&str; 6] = [
    "refinements",
    "finest_peak_error_over_cj",
    "max_abs_plateau_p_error",
    "max_energy_drift",
    "max_oscillation",
    "held",
];

/// The metric `name` that [`judge`] records for family `key`.
fn judged_key(key: &str, name: &str) -> String {
    format!("{key}.four.{name}")
}

/// Every metric [`judge`] records for family `key`.
pub fn judged_names(key: &str) -> Vec<String> {
    VERDICTS
        .iter()
        .chain(&JUDGED_VALUES)
        .map(|name| judged_key(key, name))
        .collect()
}

/// How a family fares on the four properties: the measured values and their verdicts.
#[derive(Debug, Clone, PartialEq)]
pub struct Judgement {
    /// The observed order of L1(p) behind the front: `(slope, ci_low, ci_high)`, NaN where
    /// not fitted.
    pub order: (f64, f64, f64),
    /// The family's particle counts, coarse to fine.
    pub n: Vec<usize>,
    /// Refinements the order is fitted over.
    pub refinements: usize,
    /// `|max p / p_cj - 1|` at the finest N.
    pub peak: f64,
    /// The largest `|plateau p error|` over N.
    pub plateau: f64,
    /// The largest energy drift over N.
    pub drift: f64,
    /// The largest oscillation over N.
    pub oscillation: f64,
    /// The verdicts, in the order of [`VERDICTS`] (the table's columns).
    pub verdicts: [Verdict; 5],
}

impl Judgement {
    /// How many properties hold.
    pub fn held(&self) -> usize {
        self.verdicts
            .iter()
            .filter(|v| **v == Verdict::Pass)
            .count()
    }

    /// The order's verdict.
    pub fn order_verdict(&self) -> Verdict {
        self.verdicts[0]
    }
}

/// Judge a family on its per-N measurements `m` and the observed order of its L1(p),
/// `(slope, ci_low, ci_high)` (NaN where not fitted), against the targets `t`.
pub fn judge(order: (f64, f64, f64), m: &PerN, t: &Targets) -> Judgement {
    let refinements = m.n.len().saturating_sub(1);
    let peak = m.peak_over_cj.last().map_or(f64::NAN, |p| (p - 1.0).abs());
    let plateau = largest(&m.plateau_error, f64::abs);
    let drift = largest(&m.drift, |x| x);
    let osc = largest(&m.oscillation, |x| x);
    Judgement {
        order,
        n: m.n.clone(),
        refinements,
        peak,
        plateau,
        drift,
        oscillation: osc,
        verdicts: [
            order_verdict(order, refinements, &t.order_target()),
            Verdict::at_most(peak, t.peak),
            Verdict::at_most(plateau, t.plateau),
            Verdict::at_most(drift, t.drift),
            Verdict::at_most(osc, t.oscillation),
        ],
    }
}

/// Record a family's judgement under `key`: `{key}.four.{order,peak,plateau,drift,oscillation}`
/// (1 holds, 0 misses, 0.5 not established), the largest values over N and `{key}.four.held`
/// (the number that hold).
pub fn record(r: &mut Report, key: &str, j: &Judgement) {
    for (name, v) in VERDICTS.iter().zip(j.verdicts) {
        r.metric(judged_key(key, name), v.code());
    }
    let values = [
        j.refinements as f64,
        j.peak,
        j.plateau,
        j.drift,
        j.oscillation,
        j.held() as f64,
    ];
    for (name, value) in JUDGED_VALUES.iter().zip(values) {
        r.metric(judged_key(key, name), value);
    }
}

/// The judged values in words with their numbers, in the order of [`VERDICTS`].
fn values_text(j: &Judgement) -> [String; 5] {
    let (slope, low, high) = j.order;
    let finest = j.n.last().copied().unwrap_or(0);
    [
        format!(
            "order {slope:.3} [{low:.3}, {high:.3}] over {} refinements (N = {:?})",
            j.refinements, j.n
        ),
        format!("peak off p_cj by {} at N = {finest}", fixed(j.peak, 4)),
        format!("largest plateau p error (magnitude) {}", sci(j.plateau)),
        format!("largest energy drift {}", sci(j.drift)),
        format!("largest oscillation {}", fixed(j.oscillation, 4)),
    ]
}

/// What the family misses or leaves unestablished, in words with its numbers.
pub fn shortfalls(j: &Judgement) -> Vec<String> {
    VERDICTS
        .iter()
        .zip(j.verdicts)
        .zip(&values_text(j))
        .filter(|((_, v), _)| *v != Verdict::Pass)
        .map(|((name, v), value)| format!("{name} {} ({value})", v.property_text()))
        .collect()
}

/// The table row of family `label`, in the order of [`HEADER`].
pub fn row(label: &str, j: &Judgement) -> Vec<String> {
    let mut row = vec![label.to_string()];
    row.extend(
        values_text(j)
            .iter()
            .zip(j.verdicts)
            .map(|(value, v)| format!("{value}: {}", v.property_text())),
    );
    row.push(format!("{} of {}", j.held(), j.verdicts.len()));
    row
}

/// The table's header.
pub const HEADER: [&str; 7] = [
    "method (one parameter set at every N)",
    "converges: L1(p) behind the front",
    "C-J peak at the finest N",
    "plateau at every N",
    "energy at every N",
    "oscillation at every N",
    "hold",
];

/// The section's opening: what the table judges, built from the targets.
pub fn reading_preamble(t: &Targets, late_us: &str) -> String {
    format!(
        "### The four properties\n\nFor every family of the particle-number study, one method and one \
         parameter set at every N: *converges* = L1(p) behind the front at t_end falls with an observed order of at \
         least {} over its whole 95 % interval, over at least {} refinements (an interval straddling the \
         threshold, or fewer refinements, is *not established*); *C-J peak* = max p at {late_us} us within {} of p_cj at \
         the finest N; *plateau* = the plateau pressure within {} of the exact one at every N; *energy* = the largest \
         relative drift of the total at most {} at every N; *oscillation* = the excess variation of p behind the \
         fronts at {late_us} us (summed over both sides, over p_cj - p_plateau) at most {} at every N.\n\n",
        t.order, t.refinements, t.peak, t.plateau, t.drift, t.oscillation
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn judged_by_hand() {
        let mut r = Report::new();
        let m = PerN {
            n: vec![250, 500, 1000, 2000, 4000],
            peak_over_cj: vec![0.8, 0.9, 0.95, 0.98, 0.995],
            plateau_error: vec![0.001, -0.006, 0.0],
            drift: vec![1e-6, 2e-6, 1e-5],
            oscillation: vec![0.01, 0.03],
        };
        let j = judge((0.7, 0.62, 0.78), &m, &Targets::default());
        record(&mut r, "x", &j);
        let (shortfalls, row) = (shortfalls(&j), row("X", &j));
        // order holds (its whole interval is above 0.6); the peak is 0.005 from p_cj (holds); the plateau's largest error 0.006
        // misses; the drift holds; the oscillation 0.03 misses
        assert_eq!(r.metrics["x.four.order"], 1.0);
        assert_eq!(r.metrics["x.four.peak"], 1.0);
        assert_eq!(r.metrics["x.four.plateau"], 0.0);
        assert_eq!(r.metrics["x.four.drift"], 1.0);
        assert_eq!(r.metrics["x.four.oscillation"], 0.0);
        assert_eq!(r.metrics["x.four.held"], 3.0);
        assert!((r.metrics["x.four.max_abs_plateau_p_error"] - 0.006).abs() < 1e-15);
        assert_eq!(shortfalls.len(), 2);
        assert!(
            shortfalls[0].starts_with("plateau misses"),
            "{shortfalls:?}"
        );
        assert_eq!(row.last().unwrap(), "3 of 5");
    }

    /// A planted interval straddling the order target: not established, and not counted as
    /// held, whatever the slope.
    #[test]
    fn a_straddling_order_is_not_established_nor_counted() {
        let m = PerN {
            n: vec![250, 500, 1000, 2000, 4000],
            peak_over_cj: vec![0.995],
            plateau_error: vec![0.0],
            drift: vec![0.0],
            oscillation: vec![0.0],
        };
        for slope in [0.55, 0.618, 0.7] {
            let j = judge((slope, 0.551, 0.685), &m, &Targets::default());
            let mut r = Report::new();
            record(&mut r, "x", &j);
            assert_eq!(r.metrics["x.four.order"], 0.5, "slope {slope}");
            assert_eq!(r.metrics["x.four.held"], 4.0, "slope {slope}");
            assert_eq!(row("X", &j).last().unwrap(), "4 of 5");
        }
    }
}
