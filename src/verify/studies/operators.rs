//! Static operator accuracy: SPH, CSPM and GSPM estimates of `f` and `f'` for smooth fields on
//! uniform, jittered and graded layouts, in the interior and at the boundary, with observed
//! orders; plus linear exactness on every layout.

use super::{StudyError, StudyResult};
use crate::evaluation::order;
use crate::measure::norms::error_norms;
use crate::measure::order::{OrderError, OrderFit, observed_order};
use crate::methods::Scheme;
use crate::methods::operators::estimate;
use crate::neighbors::{NeighborSearch, PairList, SearchMethod};
use crate::report::{Report, sci};
use serde::Deserialize;
use std::collections::BTreeMap;

/// The study of kind `operators`.
pub struct Operators;

inventory::submit! { super::Kind::of::<Operators>() }

impl super::Study for Operators {
    const KIND: &'static str = "operators";
    type Params = Params;

    fn validate(p: &Params) -> Result<(), StudyError> {
        super::need_two("resolutions", p.resolutions.len())
    }

    fn metrics(p: &Params, _name: &str) -> super::MetricNames {
        let mut m = super::MetricNames::new();
        for scheme in Scheme::PAPER {
            for kind in LAYOUTS {
                m.add(linear_key(scheme, kind));
                for series in SERIES.iter().flatten() {
                    m.order(&order_key(scheme, kind, series), p.resolutions.len());
                }
            }
        }
        m
    }

    type Results = Results;

    fn evaluate(p: &Params, _name: &str, _runs: &super::StudyRuns) -> Result<Results, StudyError> {
        Ok(evaluate(p))
    }

    fn render(p: &Params, _name: &str, results: &Results) -> StudyResult {
        render(p, results)
    }
}

/// What the study finds: per scheme and layout, the observed orders and the linear field's
/// largest derivative error.
#[derive(Debug, Clone)]
pub struct Results {
    /// Per scheme of [`Scheme::PAPER`] and layout of [`LAYOUTS`], in that order.
    cases: Vec<Case>,
    /// The graded layout's spacing ratio `(1 + a)/(1 - a)`.
    grading_ratio: f64,
}

/// One scheme on one layout.
#[derive(Debug, Clone)]
struct Case {
    scheme: Scheme,
    layout: &'static str,
    /// The largest `|f' - f'_exact|` on the linear field over every resolution.
    linear_worst: f64,
    /// Per error series (region and quantity, by name).
    series: Vec<SeriesFit>,
}

/// One error series over the resolutions and its observed order.
#[derive(Debug, Clone)]
struct SeriesFit {
    /// `interior.f`, ... (see [`SERIES`]).
    key: &'static str,
    fit: Result<OrderFit, OrderError>,
    /// The L1 error at the finest resolution (NaN without one).
    finest: f64,
}

/// Parameters of the study.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Params {
    /// Particle counts on [-1, 1].
    pub resolutions: Vec<usize>,
    /// `h` over the mean spacing.
    pub h_ratio: f64,
    /// Largest displacement of the jittered layout, in cells.
    pub jitter: f64,
    /// Grading strength `a` of `x = xi + a sin(pi xi) / pi` (spacing ratio `(1 + a)/(1 - a)`).
    pub grading: f64,
    /// Seed of the jitter.
    pub seed: u64,
}

impl Default for Params {
    fn default() -> Self {
        Self {
            resolutions: vec![20, 40, 80, 160, 320, 640],
            h_ratio: 1.5,
            jitter: 0.25,
            grading: 0.5,
            seed: 7,
        }
    }
}

/// The interval `[a, b]` the particles fill.
const DOMAIN: (f64, f64) = (-1.0, 1.0);

/// The smooth field's quadratic part is `x^2 / QUADRATIC_DIVISOR`.
const QUADRATIC_DIVISOR: f64 = 2.0;

/// The linear field `f = a + b x`, `(a, b)`, on which CSPM's derivative must be exact.
const LINEAR: (f64, f64) = (0.7, -1.3);

/// `f = a + b x` as the report writes it.
fn linear_text() -> String {
    let (a, b) = LINEAR;
    let sign = if b < 0.0 { '-' } else { '+' };
    format!("f = {a} {sign} {} x", b.abs())
}

/// The layouts compared.
const LAYOUTS: [&str; 3] = ["uniform", "jittered", "graded"];

/// The error series of one scheme on one layout: `[f, f']` in the interior, then at the
/// boundary.
const SERIES: [[&str; 2]; 2] = [["interior.f", "interior.fx"], ["boundary.f", "boundary.fx"]];

/// The metric of the largest derivative error on a linear field.
fn linear_key(scheme: Scheme, kind: &str) -> String {
    format!("{scheme}.{kind}.linear_fx_linf")
}

/// The metric of the observed order of one error series.
fn order_key(scheme: Scheme, kind: &str, series: &str) -> String {
    format!("{scheme}.{kind}.{series}.order")
}

/// Positions and volumes (cells between midpoints) of `n` particles on [-1, 1].
fn layout(kind: &str, n: usize, p: &Params) -> (Vec<f64>, Vec<f64>) {
    let dxi = (DOMAIN.1 - DOMAIN.0) / n as f64;
    let mut state = p.seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ n as u64;
    let mut unit = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let x: Vec<f64> = (0..n)
        .map(|k| {
            let xi = DOMAIN.0 + (k as f64 + 0.5) * dxi;
            match kind {
                "uniform" => xi,
                "jittered" => xi + p.jitter * dxi * (2.0 * unit() - 1.0),
                _ => xi + p.grading * (std::f64::consts::PI * xi).sin() / std::f64::consts::PI,
            }
        })
        .collect();
    let vol = (0..n)
        .map(|k| {
            let left = if k == 0 {
                DOMAIN.0
            } else {
                0.5 * (x[k - 1] + x[k])
            };
            let right = if k == n - 1 {
                DOMAIN.1
            } else {
                0.5 * (x[k] + x[k + 1])
            };
            right - left
        })
        .collect();
    (x, vol)
}

/// Every scheme on every layout: its refinement series, their orders and the linear field.
fn evaluate(p: &Params) -> Results {
    let mut cases = Vec::new();
    for scheme in Scheme::PAPER {
        for layout in LAYOUTS {
            let (series, linear_worst) = refine(p, scheme, layout);
            cases.push(Case {
                scheme,
                layout,
                linear_worst,
                series: series
                    .iter()
                    .map(|(key, (hs, errs))| SeriesFit {
                        key,
                        fit: observed_order(hs, errs),
                        finest: *errs.last().unwrap_or(&f64::NAN),
                    })
                    .collect(),
            });
        }
    }
    Results {
        cases,
        grading_ratio: (1.0 + p.grading) / (1.0 - p.grading),
    }
}

/// The report: the set-up, the order table and the linear fields' table.
fn render(p: &Params, results: &Results) -> StudyResult {
    let mut r = Report::starting_with(format!(
        "Static estimates (`src/methods/operators.rs`) of f = sin(pi x) + x^2 / {} and its derivative on [{}, {}]. Layouts: \
         *uniform* (cell centres), *jittered* (each particle moved by up to {} of its cell, seed {}), *graded* \
         (x = xi + {} sin(pi xi)/pi, spacing ratio {:.1}). Volumes are the cells between midpoints, h = {} times \
         the mean spacing {}/N. *boundary* = particles within 2h of an end, *interior* = the rest. Orders: \
         least-squares slope of log L1 against log(2/N) with 95 % confidence interval, N = {:?}.\n\n",
        QUADRATIC_DIVISOR,
        DOMAIN.0,
        DOMAIN.1,
        p.jitter,
        p.seed,
        p.grading,
        results.grading_ratio,
        p.h_ratio,
        DOMAIN.1 - DOMAIN.0,
        p.resolutions
    ));
    let mut rows = Vec::new();
    let mut linear_rows = Vec::new();
    for case in &results.cases {
        let (scheme, kind) = (case.scheme, case.layout);
        r.metric(linear_key(scheme, kind), case.linear_worst);
        linear_rows.push(vec![
            scheme.name().into(),
            kind.into(),
            sci(case.linear_worst),
        ]);
        for s in &case.series {
            rows.push(order::fitted_row(
                &mut r,
                order_key(scheme, kind, s.key),
                &s.fit,
                order::OrderCells::Brief,
                vec![scheme.name().into(), kind.into(), s.key.into()],
                vec![sci(s.finest)],
            ));
        }
    }
    r.push("## Observed L1 orders\n\n");
    r.table(
        &[
            "scheme",
            "layout",
            "quantity",
            "order",
            "95 % CI",
            "L1 at finest",
        ],
        &rows,
    );
    r.push(&format!("\n## Linear fields\n\nLargest |f' - f'_exact| for {} over all resolutions: CSPM's eq. (9) is exact for linear fields on any layout; SPH's is not (and not even at the boundary of a uniform layout); the static GSPM reading is exact only on equal volumes.\n\n", linear_text()));
    r.table(&["scheme", "layout", "max error of f'"], &linear_rows);
    r.finish()
}

/// L1 errors against the spacing per region and quantity.
type ErrorSeries = BTreeMap<&'static str, (Vec<f64>, Vec<f64>)>;

/// One scheme on one layout over the resolutions: the L1 errors of the smooth field against
/// the spacing per region and quantity, and the largest derivative error on a linear field.
fn refine(p: &Params, scheme: Scheme, kind: &str) -> (ErrorSeries, f64) {
    let pi = std::f64::consts::PI;
    let f = |x: f64| (pi * x).sin() + x * x / QUADRATIC_DIVISOR;
    let fx = |x: f64| pi * (pi * x).cos() + 2.0 * x / QUADRATIC_DIVISOR;
    let width = DOMAIN.1 - DOMAIN.0;
    let mut series = ErrorSeries::new();
    let mut linear_worst: f64 = 0.0;
    for &n in &p.resolutions {
        let (x, vol) = layout(kind, n, p);
        let h = vec![p.h_ratio * width / n as f64; n];
        let mut pairs = PairList::default();
        NeighborSearch::new(SearchMethod::Sorted).find(&x, &h, &mut pairs);
        let values: Vec<f64> = x.iter().map(|&x| f(x)).collect();
        let Ok(est) = estimate(scheme, &x, &vol, &h, &values, &pairs) else {
            continue;
        };
        let exact_fx: Vec<f64> = x.iter().map(|&x| fx(x)).collect();
        let near_end = |i: usize| x[i] - DOMAIN.0 < 2.0 * h[i] || DOMAIN.1 - x[i] < 2.0 * h[i];
        for sel in [false, true] {
            let pick = |i: usize| near_end(i) == sel;
            if let (Ok(ef), Ok(efx)) = (
                error_norms(&est.f, &values, &vol, pick),
                error_norms(&est.fx, &exact_fx, &vol, pick),
            ) {
                let [key_f, key_fx] = SERIES[usize::from(sel)];
                let e = series.entry(key_f).or_default();
                e.0.push(width / n as f64);
                e.1.push(ef.l1);
                let e = series.entry(key_fx).or_default();
                e.0.push(width / n as f64);
                e.1.push(efx.l1);
            }
        }
        // linear field: the derivative must be exact for CSPM on any layout
        let lin: Vec<f64> = x.iter().map(|&x| LINEAR.0 + LINEAR.1 * x).collect();
        if let Ok(e) = estimate(scheme, &x, &vol, &h, &lin, &pairs) {
            linear_worst = linear_worst.max(
                e.fx.iter()
                    .map(|d| (d - LINEAR.1).abs())
                    .fold(0.0, f64::max),
            );
        }
    }
    (series, linear_worst)
}
