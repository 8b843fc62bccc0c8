//! What the index takes from the stability maps: per problem, variant and sweep, where the
//! variant first breaks down scanning from the base setting ([`FirstFailing`]), typed as a
//! [`FailingSetting`] for the index to set beside the method it recommends.

use super::problems::Sweep;
use super::results::{Failing, FirstFailing, Results, Scan};
use crate::report::finding::{AxisFailure, FailingSetting, Finding};

/// Every problem's, variant's and sweep's first failing setting.
pub(super) fn findings(study: &str, results: &Results) -> Vec<Finding> {
    let mut out = Vec::new();
    for (pi, problem) in results.problems.iter().enumerate() {
        for (vi, variant) in results.variants.iter().enumerate() {
            for sweep in Sweep::ALL {
                out.push(Finding::Failing(FailingSetting {
                    study: study.into(),
                    scene: problem.name.clone(),
                    variant: variant.name.clone(),
                    particles: problem.particles,
                    axis: sweep.symbol().into(),
                    failure: axis_failure(&results.pairs[pi][vi].sweeps[&sweep].first_failing),
                }));
            }
        }
    }
    out
}

fn breakdown(scan: &Scan) -> Option<(f64, String)> {
    scan.breakdown.as_ref().map(|f| (f.value, f.cause()))
}

fn axis_failure(first: &FirstFailing) -> AxisFailure {
    match first {
        FirstFailing::AtBase(f) => AxisFailure::AtBase(Failing::cause(f)),
        FirstFailing::BothWays {
            smaller,
            larger,
            lo,
            hi,
        } => AxisFailure::Swept {
            lower: breakdown(smaller),
            upper: breakdown(larger),
            range: (*lo, *hi),
        },
        FirstFailing::Upwards { scan, lo, hi, .. } => AxisFailure::Swept {
            lower: None,
            upper: breakdown(scan),
            range: (*lo, *hi),
        },
    }
}
