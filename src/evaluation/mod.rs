//! Evaluation: every verdict, order fit, ranking and classification of the harness lives here,
//! and the studies only call it. A study measures and writes its report; whether a value
//! passes, how an observed order is recorded and judged, which variant is cheapest, and what
//! class a run falls in (and how many runs fall in each) are decided in this module. Each rule
//! is written once, here, and every study that judges by it calls it. A quantity with an
//! interval is judged by the one interval rule everywhere (gates, claims, the TNT-slab order
//! target, the performance targets): it holds only when the whole interval clears its
//! threshold, fails only when the whole interval is on the wrong side, and is otherwise not
//! established.
//!
//! - [`verdict`]: the one [`verdict::Verdict`] (pass, fail, not established) and its rules:
//!   the interval rule of gates, claims and `gspm performance`'s targets ([`verdict::Limits`])
//!   and the "at most" rule;
//! - [`order`]: an observed order recorded with its 95 % interval and pairwise orders, its
//!   table row, and the order target of the TNT-slab properties by the interval rule;
//! - [`over_settings`]: a property judged at every setting of a sweep, and how often it holds;
//! - [`paired`]: two settings of one method compared by the ratio of their errors over paired
//!   settings of a sweep, with its interval, by the interval rule;
//! - [`ranking`]: the cost at an accuracy level and the ranking of variants by cost (measured
//!   costs only: a bound from the coarsest run is listed apart, never ranked);
//! - [`classification`]: the class of one run (ok, oscillatory, broke down) and the counts of
//!   runs by class and by cause.

pub mod classification;
pub mod order;
pub mod over_settings;
pub mod paired;
pub mod ranking;
pub mod verdict;
