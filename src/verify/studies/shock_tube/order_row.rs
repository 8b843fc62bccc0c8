//! An order-table row from a fit made in evaluate: the formatting half of
//! [`crate::evaluation::order::fit_row`] (which fits as well), for renderers that compute
//! nothing. Used by this study's refinement and by the discontinuous-function study.

use crate::evaluation::order;
use crate::measure::order::{OrderError, OrderFit};
use crate::report::Report;

/// Record `fit` under `key` in `r` ([`order::record`]) and return its order-table row:
/// `lead`, the slope and its 95 % interval to 3 decimals, the pairwise orders to 2, `tail`;
/// without a fit, `lead`, `no fit: <why>` and blanks for the rest (as
/// [`order::fit_row`] with [`order::OrderCells::WithPairwise`]).
pub(in crate::verify::studies) fn order_row(
    r: &mut Report,
    key: String,
    fit: &Result<OrderFit, OrderError>,
    lead: Vec<String>,
    tail: Vec<String>,
) -> Vec<String> {
    let mut row = lead;
    match fit {
        Ok(fit) => {
            let (lo, hi) = order::record(r, key, fit);
            row.push(format!("{:.3}", fit.slope));
            row.push(format!("[{lo:.3}, {hi:.3}]"));
            row.push(pairwise_text(fit));
            row.extend(tail);
        }
        Err(e) => {
            let blanks = 2 + tail.len();
            row.push(format!("no fit: {e}"));
            row.extend(std::iter::repeat_n(String::new(), blanks));
        }
    }
    row
}

/// The fit's pairwise orders to 2 decimals, coarse to fine, joined by `", "`.
pub(in crate::verify::studies) fn pairwise_text(fit: &OrderFit) -> String {
    crate::report::joined(&fit.pairwise, |o| format!("{o:.2}"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::evaluation::order::{OrderCells, fit_row};
    use crate::measure::order::observed_order;

    /// The row and the recorded metrics are those of `fit_row`, with and without a fit.
    #[test]
    fn the_row_is_fit_rows() {
        for (h, e) in [
            (vec![1.0, 0.5, 0.25], vec![1.0, 0.3, 0.0625]),
            (vec![1.0], vec![1.0]),
        ] {
            let (mut a, mut b) = (Report::new(), Report::new());
            let lead = vec!["lead".to_string()];
            let tail = vec!["tail".to_string()];
            let old = fit_row(
                &mut a,
                "k".into(),
                &h,
                &e,
                OrderCells::WithPairwise,
                lead.clone(),
                tail.clone(),
            );
            let new = order_row(&mut b, "k".into(), &observed_order(&h, &e), lead, tail);
            assert_eq!(old, new);
            assert_eq!(a.metrics, b.metrics);
            assert_eq!(a.golden, b.golden);
        }
    }
}
