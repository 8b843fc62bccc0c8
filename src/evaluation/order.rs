//! Observed orders: a fit recorded with its 95 % interval and pairwise orders, the order-table
//! row that shows it, and an order target judged by the interval rule.
//!
//! The fit itself is a measurement ([`crate::measure::order::observed_order`]); this file
//! records it under the keys the gates, claims and readings quote (`key`, `key.ci_low`,
//! `key.ci_high`, `key.pairwise.k`) and judges it.

use super::verdict::{Limits, Verdict};
use crate::measure::order::{OrderError, OrderFit};
use crate::report::{Report, ci_high_key, ci_low_key, pairwise_key, round6};

/// Record an order fit under `key` in the report `r`: the slope and its 95 % interval in the
/// metrics (`key`, `key.ci_low`, `key.ci_high`) with the pairwise orders (`key.pairwise.0`,
/// coarse to fine), the rounded triple in the golden values; returns the interval
/// (NaN when there are too few points for one).
pub fn record(r: &mut Report, key: String, fit: &OrderFit) -> (f64, f64) {
    let (lo, hi) = fit.ci95.unwrap_or((f64::NAN, f64::NAN));
    let metrics = &mut r.metrics;
    metrics.insert(ci_low_key(&key), lo);
    metrics.insert(ci_high_key(&key), hi);
    for (k, o) in fit.pairwise.iter().enumerate() {
        metrics.insert(pairwise_key(&key, k), *o);
    }
    metrics.insert(key.clone(), fit.slope);
    r.golden.insert(
        key,
        serde_json::json!([round6(fit.slope), round6(lo), round6(hi)]),
    );
    (lo, hi)
}

/// How an order-table row shows a fit (see [`fitted_row`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OrderCells {
    /// Slope and 95 % interval to 3 decimals, then the pairwise orders to 2.
    WithPairwise,
    /// Slope and 95 % interval to 2 decimals.
    Brief,
}

/// Record the fit made in evaluation, `fit`, under `key` in `r` ([`record`]) and return its
/// order-table row: `lead`, the fit's cells (`cells`), `tail`; without a fit, `lead`,
/// `no fit: <why>` and blanks for the rest. Only formatting: the fit is not redone.
pub fn fitted_row(
    r: &mut Report,
    key: String,
    fit: &Result<OrderFit, OrderError>,
    cells: OrderCells,
    lead: Vec<String>,
    tail: Vec<String>,
) -> Vec<String> {
    let mut row = lead;
    match fit {
        Ok(fit) => {
            let (lo, hi) = record(r, key, fit);
            match cells {
                OrderCells::WithPairwise => {
                    row.push(format!("{:.3}", fit.slope));
                    row.push(format!("[{lo:.3}, {hi:.3}]"));
                    row.push(pairwise_text(fit));
                }
                OrderCells::Brief => {
                    row.push(format!("{:.2}", fit.slope));
                    row.push(format!("[{lo:.2}, {hi:.2}]"));
                }
            }
            row.extend(tail);
        }
        Err(e) => {
            let blanks = match cells {
                OrderCells::WithPairwise => 2,
                OrderCells::Brief => 1,
            } + tail.len();
            row.push(format!("no fit: {e}"));
            row.extend(std::iter::repeat_n(String::new(), blanks));
        }
    }
    row
}

/// The fit's pairwise orders to 2 decimals, coarse to fine, joined by `", "`.
pub fn pairwise_text(fit: &OrderFit) -> String {
    crate::report::joined(&fit.pairwise, |o| format!("{o:.2}"))
}

/// What an order must reach: at least `order`, over at least `refinements` refinements.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrderTarget {
    /// Least observed order.
    pub order: f64,
    /// Fewest refinements (halvings of dx) the order is fitted over.
    pub refinements: usize,
}

/// An order target by the one interval rule ([`super::verdict::Limits::verdict`]): passes when
/// the whole 95 % interval `[low, high]` is at or above `target.order` and the fit spans at
/// least `target.refinements` refinements; fails when the whole interval lies below it; an
/// interval straddling it, too few refinements, or a slope or interval that is not finite is
/// not established. The slope alone never decides.
pub fn order_verdict(
    (slope, low, high): (f64, f64, f64),
    refinements: usize,
    target: &OrderTarget,
) -> Verdict {
    if !(slope.is_finite() && low.is_finite() && high.is_finite()) {
        return Verdict::NotEstablished;
    }
    let at_least = Limits {
        min: Some(target.order),
        max: None,
    };
    match at_least.verdict(slope, Some((low, high))) {
        Verdict::Pass if refinements < target.refinements => Verdict::NotEstablished,
        v => v,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::measure::order::observed_order;

    /// Issue 14's order target: 0.6 over 4 refinements.
    const TARGET: OrderTarget = OrderTarget {
        order: 0.6,
        refinements: 4,
    };

    #[test]
    fn an_order_target_follows_the_interval_rule() {
        let v = |fit, n| order_verdict(fit, n, &TARGET);
        assert_eq!(v((0.66, 0.63, 0.68), 4), Verdict::Pass);
        assert_eq!(
            v((0.66, 0.60, 0.68), 4),
            Verdict::Pass,
            "at the threshold holds"
        );
        // the interval straddles the target: the slope does not decide, on either side
        assert_eq!(v((0.618, 0.551, 0.685), 4), Verdict::NotEstablished);
        assert_eq!(v((0.61, 0.45, 0.77), 4), Verdict::NotEstablished);
        assert_eq!(v((0.55, 0.45, 0.65), 4), Verdict::NotEstablished);
        // too few refinements cannot establish it, but a wholly low order still fails
        assert_eq!(v((0.66, 0.63, 0.68), 3), Verdict::NotEstablished);
        assert_eq!(v((0.3, 0.2, 0.4), 3), Verdict::Fail);
        // wholly below the target
        assert_eq!(v((-0.03, -0.09, 0.04), 4), Verdict::Fail);
        assert_eq!(v((0.59, 0.58, 0.599), 4), Verdict::Fail);
        // nothing fitted
        assert_eq!(v((f64::NAN, 0.0, 1.0), 4), Verdict::NotEstablished);
        assert_eq!(v((0.7, f64::NAN, f64::NAN), 4), Verdict::NotEstablished);
    }

    #[test]
    fn a_fit_is_recorded_with_its_interval_and_pairwise_orders() {
        // errors 1, 1/4, 1/16 at h 1, 1/2, 1/4: order 2 exactly, pairwise 2 and 2
        let fit = observed_order(&[1.0, 0.5, 0.25], &[1.0, 0.25, 0.0625]).unwrap();
        let mut r = Report::new();
        let (lo, hi) = record(&mut r, "q.order".into(), &fit);
        assert!((r.metrics["q.order"] - 2.0).abs() < 1e-12);
        assert!((r.metrics["q.order.pairwise.0"] - 2.0).abs() < 1e-12);
        assert!((r.metrics["q.order.pairwise.1"] - 2.0).abs() < 1e-12);
        assert!(!r.metrics.contains_key("q.order.pairwise.2"));
        assert_eq!(
            (
                r.metrics["q.order.ci_low"].to_bits(),
                r.metrics["q.order.ci_high"].to_bits()
            ),
            (lo.to_bits(), hi.to_bits())
        );
        assert_eq!(r.golden["q.order"][0], serde_json::json!(2.0));
    }

    #[test]
    fn a_row_without_a_fit_says_why_and_keeps_its_columns() {
        let mut r = Report::new();
        let row = fitted_row(
            &mut r,
            "k".into(),
            &observed_order(&[1.0], &[1.0]),
            OrderCells::WithPairwise,
            vec!["lead".into()],
            vec!["tail".into()],
        );
        assert_eq!(row.len(), 1 + 3 + 1);
        assert!(row[1].starts_with("no fit: "), "{row:?}");
        assert!(row[2..].iter().all(String::is_empty));
        assert!(r.metrics.is_empty());
        let row = fitted_row(
            &mut r,
            "k".into(),
            &observed_order(&[1.0, 0.5, 0.25], &[1.0, 0.25, 0.0625]),
            OrderCells::Brief,
            vec![],
            vec!["tail".into()],
        );
        assert_eq!(row[0], "2.00");
        assert_eq!(row.last().unwrap(), "tail");
        assert_eq!(row.len(), 3);
    }
}
