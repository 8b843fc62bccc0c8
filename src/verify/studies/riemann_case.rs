//! One run of a method on a Riemann tube, shared by the studies that refine one (the shock
//! tube's refinement, the Toro refinement): its planned run ([`planned_case`]), the [`Case`]
//! read back from the pipeline with its measurements against the exact solution ([`case`]),
//! and the observed orders of L1 over a refinement's runs that reached the end
//! ([`l1_orders`]).

use crate::integrator::run::RunRecord;
use crate::measure::order::{OrderError, OrderFit, observed_order};
use crate::methods::Method;
use crate::neighbors::SearchMethod;
use crate::pipeline::PlannedRun;
use crate::problems::riemann_tube::RiemannScene;
use crate::problems::riemann_tube::measure::ShockMetrics;
use crate::verify::studies::{StudyError, StudyRuns};
use std::sync::Arc;

/// One run and its measurements.
pub struct Case {
    /// The method's name.
    pub variant: String,
    /// The run's record.
    pub record: Arc<RunRecord>,
    /// Its measurements at `t_end`; `None` when it ended without a final state.
    pub metrics: Option<ShockMetrics>,
}

/// `scene` at its step divided by `divisor`.
fn at_step(scene: &RiemannScene, divisor: f64) -> RiemannScene {
    RiemannScene {
        dt: scene.dt / divisor,
        ..scene.clone()
    }
}

/// The run of `variant` on `scene`, at the scene's step divided by `divisor` (`gspm run`'s
/// run of that scene: every study asking for it shares it).
pub fn planned_case(variant: &Method, scene: &RiemannScene, divisor: f64) -> PlannedRun {
    PlannedRun::problem(
        &at_step(scene, divisor),
        *variant,
        &[],
        SearchMethod::Sorted,
    )
}

/// The case of [`planned_case`], read from the runs and measured against the exact solution.
pub fn case(
    variant: &Method,
    scene: &RiemannScene,
    divisor: f64,
    runs: &StudyRuns,
) -> Result<Case, StudyError> {
    let record = runs.record(&planned_case(variant, scene, divisor))?;
    let scene = &at_step(scene, divisor);
    let metrics = match (&record.final_state, scene.exact()) {
        (Some(state), Ok(sol)) => Some(scene.measure_final(state, &sol)),
        _ => None,
    };
    Ok(Case {
        variant: variant.to_string(),
        record,
        metrics,
    })
}

/// The observed order of L1 of one quantity over a refinement.
pub struct QuantityOrder {
    /// The quantity (`rho`, `v`, `p` or `e`).
    pub q: &'static str,
    /// L1 of the runs that reached the end, coarse to fine.
    pub l1: Vec<f64>,
    /// The fit of `l1` against h ([`observed_order`]).
    pub fit: Result<OrderFit, OrderError>,
}

/// The observed order of L1 of each of `quantities` over `measured`, the runs of a refinement
/// that reached the end, each with its resolution `h`, coarse to fine.
pub fn l1_orders(
    measured: &[(f64, &ShockMetrics)],
    quantities: &[&'static str],
) -> Vec<QuantityOrder> {
    let hs: Vec<f64> = measured.iter().map(|(h, _)| *h).collect();
    quantities
        .iter()
        .map(|&q| {
            let l1: Vec<f64> = measured.iter().map(|(_, m)| m.errors[q].l1).collect();
            QuantityOrder {
                q,
                fit: observed_order(&hs, &l1),
                l1,
            }
        })
        .collect()
}
