//! The four properties issue 14 asks of one TNT-slab scheme, judged for every family of the
//! particle-number study (one method and one parameter set at every N):
//!
//! 1. **converges**: L1(p) behind the front falls with an observed order whose whole 95 %
//!    interval is at least [`Targets::order`], over at least [`Targets::refinements`]
//!    refinements, at `t_end` and at every snapshot from the late one on;
//! 2. **reaches the C-J peak**: `max p` of the finest N within [`Targets::peak`] of `p_cj` at
//!    every snapshot from the late one on, and the plateau within [`Targets::plateau`] of its
//!    exact value at every N and every such snapshot;
//! 3. **conserves energy**: the largest relative drift of the total at most [`Targets::drift`]
//!    at every N;
//! 4. **does not oscillate**: the oscillation (the excess variation of p behind the fronts,
//!    summed over both sides, over `p_cj - p_plateau`) at most [`Targets::oscillation`] at
//!    every N and every snapshot from the late one on.
//!
//! Each property is judged over every setting the study sweeps (N, and the snapshot times
//! from the late one to the last), not at one: the late snapshot alone once passed a peak that
//! leaves the band two microseconds later.
//!
//! [`judge`] computes a [`Judgement`]; [`record`], [`row`] and [`shortfalls`] only write it.
//!
//! An order whose interval straddles its threshold is *not established*, as is one fitted over
//! fewer refinements than required: the one interval rule,
//! [`crate::evaluation::order::order_verdict`]; the other properties are judged by
//! [`Verdict::at_most`].

use crate::evaluation::order::{OrderTarget, order_verdict};
use crate::evaluation::verdict::Verdict;
use crate::report::{Report, fixed, round6, sci};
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

/// What one run measured at one snapshot time from the late one on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Snapshot {
    /// The time (s).
    pub t: f64,
    /// `max p / p_cj`.
    pub peak_over_cj: f64,
    /// Signed relative plateau-pressure error.
    pub plateau_error: f64,
    /// The oscillation of p.
    pub oscillation: f64,
}

/// What one family measured at each of its N (the snapshots from the late one on; the drift
/// over the run).
#[derive(Debug, Clone, Default)]
pub struct PerN {
    /// Particle counts, coarse to fine.
    pub n: Vec<usize>,
    /// Per N, the snapshots from the late one on, in time order.
    pub snapshots: Vec<Vec<Snapshot>>,
    /// Largest relative energy drift.
    pub drift: Vec<f64>,
}

/// The largest `f` over `items` and the item it is at (NaN, the first NaN's, if any is NaN).
fn largest<T: Copy>(items: impl IntoIterator<Item = T>, f: impl Fn(T) -> f64) -> Option<(f64, T)> {
    items.into_iter().map(|x| (f(x), x)).reduce(|a, b| {
        if a.0.is_nan() || (!b.0.is_nan() && a.0 >= b.0) {
            a
        } else {
            b
        }
    })
}

/// The largest `f` over every N's snapshots, with the N and time it is at.
fn worst_over(m: &PerN, f: impl Fn(&Snapshot) -> f64) -> (f64, usize, f64) {
    let all =
        m.n.iter()
            .zip(&m.snapshots)
            .flat_map(|(&n, s)| s.iter().map(move |x| (n, x)));
    largest(all, |(_, x)| f(x)).map_or((f64::NAN, 0, f64::NAN), |(v, (n, x))| (v, n, x.t))
}

/// An observed order `(slope, ci_low, ci_high)` at a time (s; `t_end` first), NaN where not
/// fitted.
pub type TimedOrder = (f64, (f64, f64, f64));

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
    let verdicts = VERDICTS
        .iter()
        .flat_map(|name| Verdict::names(&judged_key(key, name)));
    verdicts
        .chain(JUDGED_VALUES.iter().map(|name| judged_key(key, name)))
        .collect()
}

/// How a family fares on the four properties: the measured values and their verdicts.
#[derive(Debug, Clone, PartialEq)]
pub struct Judgement {
    /// The observed order of L1(p) behind the front at `t_end`: `(slope, ci_low, ci_high)`,
    /// NaN where not fitted.
    pub order: (f64, f64, f64),
    /// The same order at each snapshot time from the late one on.
    pub later_orders: Vec<TimedOrder>,
    /// The family's particle counts, coarse to fine.
    pub n: Vec<usize>,
    /// Refinements the order is fitted over.
    pub refinements: usize,
    /// The largest `|max p / p_cj - 1|` at the finest N over its snapshots, and its time.
    pub peak: f64,
    /// When the finest N's peak is farthest from `p_cj` (s).
    pub peak_at: f64,
    /// The finest N's `|max p / p_cj - 1|` at each of its snapshots: `(t, error)`.
    pub peaks: Vec<(f64, f64)>,
    /// The largest `|plateau p error|` over N and snapshots.
    pub plateau: f64,
    /// The largest energy drift over N.
    pub drift: f64,
    /// The largest oscillation over N and snapshots, with the N and time it is at.
    pub oscillation: f64,
    /// Where the largest oscillation is: `(N, t)`.
    pub oscillation_at: (usize, f64),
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

/// Judge a family on its per-N measurements `m` and the observed orders of its L1(p), at
/// `t_end` (`order`) and at each snapshot from the late one on (`later_orders`), against the
/// targets `t`. Every property must hold at every setting it was measured at
/// ([`Verdict::at_every`]).
pub fn judge(
    order: (f64, f64, f64),
    later_orders: Vec<TimedOrder>,
    m: &PerN,
    t: &Targets,
) -> Judgement {
    let refinements = m.n.len().saturating_sub(1);
    let peaks: Vec<(f64, f64)> = m.snapshots.last().map_or(vec![], |s| {
        s.iter()
            .map(|x| (x.t, (x.peak_over_cj - 1.0).abs()))
            .collect()
    });
    let (peak, peak_at) = largest(peaks.iter().copied(), |(_, e)| e)
        .map_or((f64::NAN, f64::NAN), |(e, (t, _))| (e, t));
    let (plateau, _, _) = worst_over(m, |x| x.plateau_error.abs());
    let (oscillation, osc_n, osc_t) = worst_over(m, |x| x.oscillation);
    let drift = largest(m.drift.iter().copied(), |x| x).map_or(f64::NAN, |(v, _)| v);
    let target = t.order_target();
    let orders = std::iter::once(order).chain(later_orders.iter().map(|o| o.1));
    Judgement {
        verdicts: [
            Verdict::at_every(orders.map(|o| order_verdict(o, refinements, &target))),
            Verdict::at_most(peak, t.peak),
            Verdict::at_most(plateau, t.plateau),
            Verdict::at_most(drift, t.drift),
            Verdict::at_most(oscillation, t.oscillation),
        ],
        order,
        later_orders,
        n: m.n.clone(),
        refinements,
        peak,
        peak_at,
        peaks,
        plateau,
        drift,
        oscillation,
        oscillation_at: (osc_n, osc_t),
    }
}

/// Record a family's judgement under `key`: `{key}.four.{order,peak,plateau,drift,oscillation}`
/// (1 holds, 0 misses, 0.5 not established, each with its interval: [`Verdict::record`]), the
/// largest values over N and `{key}.four.held`
/// (the number that hold).
pub fn record(r: &mut Report, key: &str, j: &Judgement) {
    for (name, v) in VERDICTS.iter().zip(j.verdicts) {
        v.record(r, &judged_key(key, name));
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

/// A time in microseconds as the tables write it.
fn us(t: f64) -> String {
    format!("{}", round6(t * 1e6))
}

/// The judged values in words with their numbers, in the order of [`VERDICTS`].
fn values_text(j: &Judgement) -> [String; 5] {
    let (slope, low, high) = j.order;
    let finest = j.n.last().copied().unwrap_or(0);
    let later = j
        .later_orders
        .iter()
        .map(|(t, (s, lo, hi))| format!("{} us {s:.3} [{lo:.3}, {hi:.3}]", us(*t)))
        .collect::<Vec<_>>()
        .join(", ");
    let peaks = j
        .peaks
        .iter()
        .map(|(t, e)| format!("{} us {}", us(*t), fixed(*e, 4)))
        .collect::<Vec<_>>()
        .join(", ");
    [
        format!(
            "order {slope:.3} [{low:.3}, {high:.3}] at t_end over {} refinements (N = {:?}); at {later}",
            j.refinements, j.n
        ),
        format!(
            "peak off p_cj by at most {} at N = {finest} (at {} us; {peaks})",
            fixed(j.peak, 4),
            us(j.peak_at)
        ),
        format!("largest plateau p error (magnitude) {}", sci(j.plateau)),
        format!("largest energy drift {}", sci(j.drift)),
        format!(
            "largest oscillation {} (N = {}, {} us)",
            fixed(j.oscillation, 4),
            j.oscillation_at.0,
            us(j.oscillation_at.1)
        ),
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
    "C-J peak at the finest N, every snapshot from the late one",
    "plateau at every N and snapshot",
    "energy at every N",
    "oscillation at every N and snapshot",
    "hold",
];

/// The section's opening: what the table judges, built from the targets.
pub fn reading_preamble(t: &Targets, late_us: &str, last_us: &str) -> String {
    format!(
        "### The four properties\n\nFor every family of the particle-number study, one method and one \
         parameter set at every N, each property judged at every setting the study sweeps (every N, and every \
         snapshot from {late_us} to {last_us} us): *converges* = L1(p) behind the front falls with an observed \
         order of at least {} over its whole 95 % interval, over at least {} refinements, at t_end and at every \
         such snapshot (an interval straddling the threshold at any of them, or fewer refinements, is *not \
         established*); *C-J peak* = max p within {} of p_cj at the finest N at every such snapshot; *plateau* = \
         the plateau pressure within {} of the exact one at every N and snapshot; *energy* = the largest relative \
         drift of the total at most {} at every N; *oscillation* = the excess variation of p behind the fronts \
         (summed over both sides, over p_cj - p_plateau) at most {} at every N and snapshot.\n\n",
        t.order, t.refinements, t.peak, t.plateau, t.drift, t.oscillation
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn snaps(peaks: &[f64], plateau: f64, oscillation: f64) -> Vec<Snapshot> {
        peaks
            .iter()
            .enumerate()
            .map(|(k, &p)| Snapshot {
                t: (12 + k) as f64 * 1e-6,
                peak_over_cj: p,
                plateau_error: plateau,
                oscillation,
            })
            .collect()
    }

    #[test]
    fn judged_by_hand() {
        let mut r = Report::new();
        let m = PerN {
            n: vec![250, 500, 1000, 2000, 4000],
            snapshots: vec![
                snaps(&[0.8], 0.001, 0.01),
                snaps(&[0.9], -0.006, 0.03),
                snaps(&[0.95], 0.0, 0.01),
                snaps(&[0.98], 0.0, 0.01),
                snaps(&[0.995, 0.993], 0.0, 0.01),
            ],
            drift: vec![1e-6, 2e-6, 1e-5],
        };
        let j = judge((0.7, 0.62, 0.78), vec![], &m, &Targets::default());
        record(&mut r, "x", &j);
        let (shortfalls, row) = (shortfalls(&j), row("X", &j));
        // order holds (its whole interval is above 0.6); the finest peak is at most 0.007 from p_cj
        // (holds); the plateau's largest error 0.006 misses; the drift holds; the oscillation 0.03 misses
        assert_eq!(r.metrics["x.four.order"], 1.0);
        assert_eq!(r.metrics["x.four.peak"], 1.0);
        assert!(
            (j.peak - 0.007).abs() < 1e-12 && j.peak_at == 13e-6,
            "{j:?}"
        );
        assert_eq!(r.metrics["x.four.plateau"], 0.0);
        assert_eq!(r.metrics["x.four.drift"], 1.0);
        assert_eq!(r.metrics["x.four.oscillation"], 0.0);
        assert_eq!(j.oscillation_at, (500, 12e-6));
        assert_eq!(r.metrics["x.four.held"], 3.0);
        assert!((r.metrics["x.four.max_abs_plateau_p_error"] - 0.006).abs() < 1e-15);
        assert_eq!(shortfalls.len(), 2);
        assert!(
            shortfalls[0].starts_with("plateau misses"),
            "{shortfalls:?}"
        );
        assert_eq!(row.last().unwrap(), "3 of 5");
    }

    fn settled() -> PerN {
        PerN {
            n: vec![250, 500, 1000, 2000, 4000],
            snapshots: vec![snaps(&[0.995, 0.996, 0.997], 0.0, 0.0)],
            drift: vec![0.0],
        }
    }

    /// A planted interval straddling the order target: not established, and not counted as
    /// held, whatever the slope.
    #[test]
    fn a_straddling_order_is_not_established_nor_counted() {
        for slope in [0.55, 0.618, 0.7] {
            let j = judge(
                (slope, 0.551, 0.685),
                vec![],
                &settled(),
                &Targets::default(),
            );
            let mut r = Report::new();
            record(&mut r, "x", &j);
            assert_eq!(r.metrics["x.four.order"], 0.5, "slope {slope}");
            assert_eq!(r.metrics["x.four.held"], 4.0, "slope {slope}");
            assert_eq!(row("X", &j).last().unwrap(), "4 of 5");
        }
    }

    /// The order holds at t_end but its interval straddles the target at one later snapshot
    /// (the 12 us order of issue 29: 0.598): not established; wholly below at one: misses.
    #[test]
    fn an_order_is_judged_at_every_snapshot() {
        let t_end = (0.7, 0.65, 0.75);
        let straddling = vec![(12e-6, (0.598, 0.55, 0.64)), (13e-6, t_end)];
        let j = judge(t_end, straddling, &settled(), &Targets::default());
        assert_eq!(j.verdicts[0], Verdict::NotEstablished);
        let below = vec![(12e-6, (0.4, 0.3, 0.5))];
        let j = judge(t_end, below, &settled(), &Targets::default());
        assert_eq!(j.verdicts[0], Verdict::Fail);
        assert!(row("X", &j)[1].contains("12 us 0.400 [0.300, 0.500]"));
    }

    /// A peak within the band at the late snapshot that leaves it later misses: the peak is
    /// judged at every snapshot of the finest N, not at one.
    #[test]
    fn a_peak_that_leaves_the_band_later_misses() {
        let mut m = settled();
        m.snapshots = vec![snaps(&[0.996, 1.004, 1.0107], 0.0, 0.0)];
        let j = judge((0.7, 0.65, 0.75), vec![], &m, &Targets::default());
        assert_eq!(j.verdicts[1], Verdict::Fail);
        assert!((j.peak - 0.0107).abs() < 1e-12 && j.peak_at == 14e-6);
    }
}
