//! The function-approximation study (paper section 5.1, figures 3-4): SPH, CSPM and GSPM
//! estimates of eq. (24) and its derivative, errors at the boundaries and at the jump, the
//! sensitivity to `h/dx`, and observed orders on a smooth field.

use super::{StudyError, StudyResult};
use crate::methods::Scheme;
use crate::problems::discontinuous_function::{DOMAIN, Field, FunctionErrors, FunctionScene, JUMP};
use crate::report::Report;
pub use errors::{ExactCurves, LinfRatio, SchemeEstimate};
use errors::{errors_section, exact_curves, function_charts, linf_ratios};
pub use orders::{ErrorSplit, SmoothOrder};
use orders::{reading, smooth_orders, smooth_orders_section, sph_error_split};
pub use sensitivity::SensitivityRow;
use sensitivity::{h_sensitivity, h_sensitivity_section};
use serde::Deserialize;

mod errors;
mod findings;
mod orders;
mod sensitivity;

/// The study of kind `discontinuous-function`.
pub struct DiscontinuousFunction;

inventory::submit! { super::Kind::of::<DiscontinuousFunction>() }

impl super::Study for DiscontinuousFunction {
    const KIND: &'static str = "discontinuous-function";
    type Params = Params;

    fn validate(p: &Params) -> Result<(), StudyError> {
        super::need_two("refinement", p.refinement.len())
    }

    fn metrics(p: &Params, _name: &str) -> super::MetricNames {
        let mut m = super::MetricNames::new();
        for scheme in Scheme::PAPER {
            // a scheme whose estimate has a vanishing denominator writes no errors
            for region in REGIONS {
                for q in FIELDS {
                    for norm in NORMS {
                        m.measured(error_key(scheme, region, q, norm));
                    }
                }
            }
            for (region, q) in ORDER_SERIES {
                m.order(&order_key(scheme, region, q), p.refinement.len());
            }
        }
        for scheme in RATIO_SCHEMES {
            for (region, q) in RATIO_SERIES {
                m.measured(ratio_key(scheme, region, q));
            }
        }
        m
    }

    type Results = Results;

    fn evaluate(p: &Params, _name: &str, _runs: &super::StudyRuns) -> Result<Results, StudyError> {
        Ok(evaluate(p))
    }

    fn render(p: &Params, name: &str, results: &Results) -> StudyResult {
        let mut r = Report::starting_with(intro(p, results));
        errors_section(&mut r, results);
        function_charts(&mut r, name, results);
        h_sensitivity_section(&mut r, results);
        smooth_orders_section(&mut r, p, results);
        let reading = reading(p, results);
        r.push(&reading);
        r.finish()
    }

    fn findings(p: &Params, name: &str, results: &Results) -> Vec<super::Finding> {
        findings::findings(p, name, results)
    }
}

/// What the study finds: every scheme's estimate of eq. (24) at the main resolution, their
/// errors against SPH's, the exact curves of the charts, the sensitivity to `h/dx`, the
/// observed orders on the smooth field and where SPH's smooth-field error sits.
pub struct Results {
    /// The main comparison's scene.
    pub scene: FunctionScene,
    /// Its particle spacing.
    pub dx: f64,
    /// Each paper scheme at the main resolution, in [`Scheme::PAPER`]'s order.
    pub schemes: Vec<SchemeEstimate>,
    /// CSPM's and GSPM's L∞ errors over SPH's, where both were measured.
    pub ratios: Vec<LinfRatio>,
    /// The exact function and derivative the charts draw.
    pub exact: ExactCurves,
    /// The errors at each `h/dx` of the sensitivity table.
    pub sensitivity: Vec<SensitivityRow>,
    /// Each scheme's observed orders on the smooth field, [`ORDER_SERIES`] per scheme.
    pub orders: Vec<SmoothOrder>,
    /// Where SPH's smooth-field value error sits at the finest resolution.
    pub split: Option<ErrorSplit>,
}

impl Results {
    /// The smooth-field order of `scheme` for `(region, q)`.
    fn order(&self, scheme: Scheme, region: &str, q: &str) -> Option<&SmoothOrder> {
        self.orders
            .iter()
            .find(|o| o.scheme == scheme && o.region == region && o.q == q)
    }
}

/// The regions of the main comparison's errors.
const REGIONS: [&str; 4] = ["overall", "boundary", "jump", "interior"];
/// The estimated fields: the value and its derivative.
const FIELDS: [&str; 2] = ["f", "fx"];
/// The error norms.
const NORMS: [&str; 2] = ["l1", "linf"];
/// The schemes whose L∞ errors are compared with SPH's.
const RATIO_SCHEMES: [Scheme; 2] = [Scheme::Cspm, Scheme::Gspm];
/// The `(region, field)` of the L∞ errors compared with SPH's.
const RATIO_SERIES: [(&str, &str); 4] = [
    ("boundary", "f"),
    ("boundary", "fx"),
    ("jump", "f"),
    ("jump", "fx"),
];
/// The `(region, field)` of the observed orders on the smooth field.
const ORDER_SERIES: [(&str, &str); 4] = [
    ("overall", "f"),
    ("overall", "fx"),
    ("interior", "f"),
    ("interior", "fx"),
];

/// The metric of one error norm of one scheme at the main resolution.
fn error_key(scheme: Scheme, region: &str, q: &str, norm: &str) -> String {
    format!("{scheme}.{region}.{q}.{norm}")
}

/// The metric of a scheme's L∞ error over SPH's.
fn ratio_key(scheme: Scheme, region: &str, q: &str) -> String {
    format!("{scheme}_over_sph.{region}.{q}.linf")
}

/// The metric of a scheme's observed order on the smooth field.
fn order_key(scheme: Scheme, region: &str, q: &str) -> String {
    format!("{scheme}.sine.{region}.{q}.order")
}

/// Parameters of the study.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Params {
    /// Particles of the main comparison (the paper's 40).
    pub particles: usize,
    /// `h / dx` of the main comparison.
    pub h_ratio: f64,
    /// `h / dx` values of the sensitivity table.
    pub h_ratios: Vec<f64>,
    /// Particle counts of the smooth-field refinement.
    pub refinement: Vec<usize>,
    /// The accuracy levels of the index's estimate choices (on the smooth field's overall
    /// L1 errors).
    pub levels: Vec<f64>,
}

impl Default for Params {
    fn default() -> Self {
        Self {
            particles: 40,
            h_ratio: 1.5,
            h_ratios: vec![1.0, 1.2, 1.5, 2.0],
            refinement: vec![20, 40, 80, 160, 320],
            levels: vec![],
        }
    }
}

fn errors(scene: &FunctionScene, scheme: Scheme) -> Option<FunctionErrors> {
    scene.run(scheme).ok().map(|r| r.errors(scene.field))
}

/// The scene's interval as the prose writes it, `[a, b]`.
fn domain_text() -> String {
    format!("[{}, {}]", DOMAIN.0, DOMAIN.1)
}

/// Estimate, measure and fit everything the report shows.
fn evaluate(p: &Params) -> Results {
    let scene = FunctionScene {
        field: Field::Discontinuous,
        particles: p.particles,
        h_ratio: p.h_ratio,
    };
    let schemes: Vec<SchemeEstimate> = Scheme::PAPER
        .into_iter()
        .map(|scheme| SchemeEstimate {
            scheme,
            estimate: scene
                .run(scheme)
                .ok()
                .map(|res| (res.clone(), res.errors(scene.field))),
        })
        .collect();
    Results {
        scene,
        dx: scene.dx(),
        ratios: linf_ratios(&schemes),
        schemes,
        exact: exact_curves(),
        sensitivity: h_sensitivity(p, &scene),
        orders: smooth_orders(p),
        split: sph_error_split(p),
    }
}

/// The report's introduction: the set-up and how to reproduce a column.
fn intro(p: &Params, results: &Results) -> String {
    format!(
        "Eq. (24) sampled by {} particles at the centres of equal cells on {domain} (dx = {}), \
         h = {} dx (the paper gives no h for this test; {} dx is the ratio it uses for the TNT \
         scene). Regions: *boundary* = the two particles nearest each end; *jump* = particles \
         within 2h of x = {JUMP}; *interior* = the rest. GSPM here is the static reading documented \
         in `src/methods/operators.rs`: interface values and positions of eqs 18-20 without motion; on \
         this uniform layout its derivative is identical to CSPM's.\n\n\
         Reproduce one column: `gspm run discontinuous-function --scheme S --particles {} --h-ratio {} --out DIR`.\n\n",
        p.particles,
        results.dx,
        p.h_ratio,
        p.h_ratio,
        p.particles,
        p.h_ratio,
        domain = domain_text(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The reading quotes the fits evaluate made, and render records them under their keys.
    #[test]
    fn the_reading_quotes_the_evaluated_fits() {
        let p = Params::default();
        let results = evaluate(&p);
        let sph = results.order(Scheme::Sph, "overall", "f").unwrap();
        let fit = sph.fit.as_ref().unwrap();
        let out = <DiscontinuousFunction as super::super::Study>::render(&p, "df", &results);
        let key = order_key(Scheme::Sph, "overall", "f");
        assert_eq!(out.metrics[&key], fit.slope);
        let (lo, hi) = fit.ci95.unwrap();
        let quoted = format!("{:.2} [{lo:.2}, {hi:.2}] with pairwise orders", fit.slope);
        assert!(out.markdown.contains(&quoted), "{quoted}");
        // every scheme estimates at the main resolution: each ratio to SPH's is there
        assert_eq!(
            results.ratios.len(),
            RATIO_SCHEMES.len() * RATIO_SERIES.len()
        );
    }
}
