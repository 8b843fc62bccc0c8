//! The function-approximation study (paper section 5.1, figures 3-4): SPH, CSPM and GSPM
//! estimates of eq. (24) and its derivative, errors at the boundaries and at the jump, the
//! sensitivity to `h/dx`, and observed orders on a smooth field.

use super::shock_tube::order_row::{order_row, pairwise_text};
use super::{StudyError, StudyResult};
use crate::measure::order::{OrderError, OrderFit, observed_order};
use crate::methods::Scheme;
use crate::problems::discontinuous_function::{
    DOMAIN, Field, FunctionErrors, FunctionResult, FunctionScene, JUMP, RegionErrors,
};
use crate::report::plot::{Chart, Series, SeriesStyle};
use crate::report::{Report, round6, sci};
use serde::Deserialize;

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

/// One scheme's estimate at the main resolution.
pub struct SchemeEstimate {
    /// The scheme.
    pub scheme: Scheme,
    /// Its estimate and errors, `None` when a denominator vanished.
    pub estimate: Option<(FunctionResult, FunctionErrors)>,
}

/// A scheme's L∞ error over SPH's in one region.
pub struct LinfRatio {
    /// The scheme.
    pub scheme: Scheme,
    /// The region ([`RATIO_SERIES`]).
    pub region: &'static str,
    /// The field (`f` or `fx`).
    pub q: &'static str,
    /// The ratio.
    pub value: f64,
}

/// The exact curves of eqs (24) and (25) on a dense grid (NaN at the jump).
pub struct ExactCurves {
    /// The grid.
    pub x: Vec<f64>,
    /// `f`, eq. (24).
    pub f: Vec<f64>,
    /// `f'`, eq. (25).
    pub fx: Vec<f64>,
}

/// The errors of every scheme at one `h/dx`.
pub struct SensitivityRow {
    /// `h / dx`.
    pub h_ratio: f64,
    /// Each paper scheme's errors, `None` when a denominator vanished.
    pub errors: Vec<Option<FunctionErrors>>,
}

/// One observed order on the smooth field.
pub struct SmoothOrder {
    /// The scheme.
    pub scheme: Scheme,
    /// `overall` or `interior`.
    pub region: &'static str,
    /// `f` or `fx`.
    pub q: &'static str,
    /// The L1 errors of the resolutions the scheme estimated, coarse to fine.
    pub l1: Vec<f64>,
    /// The fit of `l1` against `dx`.
    pub fit: Result<OrderFit, OrderError>,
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
}

impl Default for Params {
    fn default() -> Self {
        Self {
            particles: 40,
            h_ratio: 1.5,
            h_ratios: vec![1.0, 1.2, 1.5, 2.0],
            refinement: vec![20, 40, 80, 160, 320],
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

/// The errors of the four regions of [`REGIONS`], in its order.
fn regions(e: &FunctionErrors) -> [RegionErrors; 4] {
    let jump = e.jump.expect("discontinuous field has a jump");
    [e.overall, e.boundary, jump, e.interior]
}

/// CSPM's and GSPM's L∞ errors over SPH's ([`RATIO_SERIES`]), where both were measured.
fn linf_ratios(schemes: &[SchemeEstimate]) -> Vec<LinfRatio> {
    let linf = |scheme: Scheme, region: &str, q: &str| -> Option<f64> {
        let (_, e) = schemes
            .iter()
            .find(|s| s.scheme == scheme)?
            .estimate
            .as_ref()?;
        let re = regions(e)[REGIONS.iter().position(|r| *r == region)?];
        Some(if q == "f" { re.f.linf } else { re.fx.linf })
    };
    let mut out = Vec::new();
    for scheme in RATIO_SCHEMES {
        for (region, q) in RATIO_SERIES {
            if let (Some(a), Some(b)) = (linf(scheme, region, q), linf(Scheme::Sph, region, q)) {
                out.push(LinfRatio {
                    scheme,
                    region,
                    q,
                    value: a / b,
                });
            }
        }
    }
    out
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

/// Errors of every scheme at the main resolution, by region, and their ratios to SPH's.
fn errors_section(r: &mut Report, results: &Results) {
    let rows: Vec<Vec<String>> = results
        .schemes
        .iter()
        .map(|s| match &s.estimate {
            Some((res, e)) => scheme_errors(r, s.scheme, res, e),
            None => vec![s.scheme.name().into(), "vanishing denominator".into()],
        })
        .collect();
    for ratio in &results.ratios {
        r.metric(ratio_key(ratio.scheme, ratio.region, ratio.q), ratio.value);
    }
    r.push(&format!(
        "## Errors at {} particles\n\n",
        results.scene.particles
    ));
    r.table(
        &[
            "scheme",
            "L1 f",
            "L∞ f",
            "L1 f'",
            "L∞ f'",
            "boundary L∞ f",
            "boundary L∞ f'",
            "jump L∞ f",
            "jump L∞ f'",
            "interior L∞ f",
            "interior L∞ f'",
        ],
        &rows,
    );
    r.push(
        "\nL1 is the volume-weighted mean |error| (docs/conventions.md, section 3). f' is compared with eq. (25) on \
         each side of the jump; near the jump no consistent estimate can match it, so the jump columns \
         measure how far the smearing reaches rather than a convergence error.\n\n",
    );
}

/// One scheme's errors: metrics, golden values and its table row.
fn scheme_errors(
    r: &mut Report,
    scheme: Scheme,
    res: &FunctionResult,
    e: &FunctionErrors,
) -> Vec<String> {
    let [_, _, jump, _] = regions(e);
    for (region, re) in REGIONS.into_iter().zip(regions(e)) {
        for (q, n) in FIELDS.into_iter().zip([re.f, re.fx]) {
            let [l1, linf] = NORMS;
            r.metric(error_key(scheme, region, q, l1), n.l1);
            r.metric(error_key(scheme, region, q, linf), n.linf);
        }
    }
    r.golden(
        scheme.name(),
        serde_json::json!({
            "overall": [round6(e.overall.f.l1), round6(e.overall.f.linf), round6(e.overall.fx.l1), round6(e.overall.fx.linf)],
            "boundary_linf": [round6(e.boundary.f.linf), round6(e.boundary.fx.linf)],
            "jump_linf": [round6(jump.f.linf), round6(jump.fx.linf)],
            "profile_f": res.estimate.f.iter().step_by((res.x.len() / 10).max(1)).map(|v| round6(*v)).collect::<Vec<_>>(),
        }),
    );
    vec![
        scheme.name().into(),
        sci(e.overall.f.l1),
        sci(e.overall.f.linf),
        sci(e.overall.fx.l1),
        sci(e.overall.fx.linf),
        sci(e.boundary.f.linf),
        sci(e.boundary.fx.linf),
        sci(jump.f.linf),
        sci(jump.fx.linf),
        sci(e.interior.f.linf),
        sci(e.interior.fx.linf),
    ]
}

/// Eqs (24) and (25) on the charts' dense grid, NaN at the jump.
fn exact_curves() -> ExactCurves {
    let x: Vec<f64> = (0..=800).map(|k| -1.0 + 2.0 * k as f64 / 800.0).collect();
    let exact = |g: fn(Field, f64) -> f64| -> Vec<f64> {
        x.iter()
            .map(|&x| {
                if (x - JUMP).abs() < 1e-9 {
                    f64::NAN
                } else {
                    g(Field::Discontinuous, x)
                }
            })
            .collect()
    };
    ExactCurves {
        f: exact(Field::value),
        fx: exact(Field::derivative),
        x,
    }
}

/// Charts like figures 3 and 4: the estimates against the exact function and derivative.
fn function_charts(r: &mut Report, name: &str, results: &Results) {
    let estimated: Vec<(Scheme, &FunctionResult)> = results
        .schemes
        .iter()
        .filter_map(|s| s.estimate.as_ref().map(|(res, _)| (s.scheme, res)))
        .collect();
    for (file, title, y_label, pick) in [
        (
            format!("{name}-f.svg"),
            "f(x), eq. (24): estimates against the exact function",
            "f (dimensionless)",
            0usize,
        ),
        (
            format!("{name}-fx.svg"),
            "f'(x), eq. (25): estimates against the exact derivative",
            "df/dx (dimensionless)",
            1,
        ),
    ] {
        let mut series = vec![Series {
            label: "exact".into(),
            x: results.exact.x.clone(),
            y: if pick == 0 {
                results.exact.f.clone()
            } else {
                results.exact.fx.clone()
            },
            style: SeriesStyle::Line,
        }];
        for (scheme, res) in &estimated {
            series.push(Series {
                label: scheme.name().to_uppercase(),
                x: res.x.clone(),
                y: if pick == 0 {
                    res.estimate.f.clone()
                } else {
                    res.estimate.fx.clone()
                },
                style: SeriesStyle::LineAndPoints,
            });
        }
        let chart = Chart {
            title: title.into(),
            x_label: "x (dimensionless)".into(),
            y_label: y_label.into(),
            series,
            ..Chart::default()
        };
        r.chart(&chart, &file);
    }
}

/// The errors of every scheme at each `h/dx` of the sensitivity table.
fn h_sensitivity(p: &Params, scene: &FunctionScene) -> Vec<SensitivityRow> {
    p.h_ratios
        .iter()
        .map(|&h_ratio| {
            let s = FunctionScene { h_ratio, ..*scene };
            SensitivityRow {
                h_ratio,
                errors: Scheme::PAPER.into_iter().map(|sc| errors(&s, sc)).collect(),
            }
        })
        .collect()
}

/// The errors' sensitivity to h/dx at the main resolution.
fn h_sensitivity_section(r: &mut Report, results: &Results) {
    r.push(&format!(
        "## Sensitivity to h/dx ({} particles)\n\n",
        results.scene.particles
    ));
    let mut rows = Vec::new();
    for s in &results.sensitivity {
        let mut row = vec![format!("{}", s.h_ratio)];
        for e in &s.errors {
            match e {
                Some(e) => {
                    let j = e.jump.expect("jump");
                    row.push(format!(
                        "{} / {} / {}",
                        sci(e.overall.f.l1),
                        sci(e.boundary.f.linf),
                        sci(j.f.linf)
                    ));
                    row.push(format!(
                        "{} / {} / {}",
                        sci(e.overall.fx.l1),
                        sci(e.boundary.fx.linf),
                        sci(e.interior.fx.linf)
                    ));
                }
                None => {
                    row.push("vanishing denominator".into());
                    row.push("-".into());
                }
            }
        }
        rows.push(row);
    }
    r.table(
        &[
            "h/dx",
            "SPH f: L1 / bnd L∞ / jump L∞",
            "SPH f': L1 / bnd L∞ / int L∞",
            "CSPM f",
            "CSPM f'",
            "GSPM f",
            "GSPM f'",
        ],
        &rows,
    );
}

/// Every scheme's L1 errors on the smooth field over the refinement, and their fits.
fn smooth_orders(p: &Params) -> Vec<SmoothOrder> {
    let mut out = Vec::new();
    for scheme in Scheme::PAPER {
        for (region, q) in ORDER_SERIES {
            let mut hs = Vec::new();
            let mut l1 = Vec::new();
            for &n in &p.refinement {
                let s = FunctionScene {
                    field: Field::Sine,
                    particles: n,
                    h_ratio: p.h_ratio,
                };
                if let Some(e) = errors(&s, scheme) {
                    let re = if region == "overall" {
                        e.overall
                    } else {
                        e.interior
                    };
                    hs.push(s.dx());
                    l1.push(if q == "f" { re.f.l1 } else { re.fx.l1 });
                }
            }
            out.push(SmoothOrder {
                scheme,
                region,
                q,
                fit: observed_order(&hs, &l1),
                l1,
            });
        }
    }
    out
}

/// Observed orders of every scheme on the smooth field, overall and in the interior.
fn smooth_orders_section(r: &mut Report, p: &Params, results: &Results) {
    r.push(&format!(
        "\n## Observed orders on a smooth field\n\nf = sin(pi x) on {domain}, N = {:?}, h = {} dx. Order = least-squares \
         slope of log L1 against log dx with its 95 % confidence interval (Student t), and the pairwise orders. \
         *overall* includes the boundary particles; *interior* excludes those within 2h of an end.\n\n",
        p.refinement,
        p.h_ratio,
        domain = domain_text(),
    ));
    let rows: Vec<Vec<String>> = results
        .orders
        .iter()
        .map(|o| {
            order_row(
                r,
                order_key(o.scheme, o.region, o.q),
                &o.fit,
                vec![o.scheme.name().into(), format!("{} {}", o.region, o.q)],
                vec![sci(*o.l1.last().unwrap_or(&f64::NAN))],
            )
        })
        .collect();
    r.table(
        &[
            "scheme",
            "quantity",
            "order",
            "95 % CI",
            "pairwise",
            "L1 at finest",
        ],
        &rows,
    );
}

/// Where SPH's value error on the smooth field sits at the finest resolution: the part the
/// particles within `2h` of an end contribute to the overall L1, the interior L1, and the
/// interior error the kernel's lattice over-count predicts, `(sum dx W - 1) mean |f|`.
pub struct ErrorSplit {
    /// The overall L1(f).
    pub overall: f64,
    /// The part of it from the particles within `2h` of an end.
    pub near_ends: f64,
    /// The interior L1(f).
    pub interior: f64,
    /// The excess of the kernel's lattice sum over unity, `sum dx W - 1`.
    pub lattice_excess: f64,
    /// The interior error the over-count predicts.
    pub predicted_interior: f64,
    /// `interior / predicted_interior`.
    pub measured_over_predicted: f64,
}

fn sph_error_split(p: &Params) -> Option<ErrorSplit> {
    let n = *p.refinement.iter().max()?;
    let scene = FunctionScene {
        field: Field::Sine,
        particles: n,
        h_ratio: p.h_ratio,
    };
    let res = scene.run(Scheme::Sph).ok()?;
    let e = res.errors(scene.field);
    let support = 2.0 * res.h;
    let near_end = |x: f64| x + 1.0 < support || 1.0 - x < support;
    let total: f64 = res.volume.iter().sum();
    let (mut near, mut mean_f, mut interior_volume) = (0.0, 0.0, 0.0);
    for i in 0..res.x.len() {
        if near_end(res.x[i]) {
            near += (res.estimate.f[i] - res.f_exact[i]).abs() * res.volume[i];
        } else {
            mean_f += res.f_exact[i].abs() * res.volume[i];
            interior_volume += res.volume[i];
        }
    }
    let lattice_excess = crate::kernel::lattice_sum(p.h_ratio) - 1.0;
    let predicted_interior = lattice_excess * mean_f / interior_volume;
    Some(ErrorSplit {
        overall: e.overall.f.l1,
        near_ends: near / total,
        interior: e.interior.f.l1,
        lattice_excess,
        predicted_interior,
        measured_over_predicted: e.interior.f.l1 / predicted_interior,
    })
}

/// The smooth-field fit of `scheme`'s overall `q` as `order [lo, hi]` (NaN without one),
/// and its pairwise orders.
fn fit_text(results: &Results, scheme: Scheme, q: &str) -> (String, String) {
    let fit = results
        .order(scheme, "overall", q)
        .and_then(|o| o.fit.as_ref().ok());
    let (slope, (lo, hi)) = fit.map_or((f64::NAN, (f64::NAN, f64::NAN)), |f| {
        (f.slope, f.ci95.unwrap_or((f64::NAN, f64::NAN)))
    });
    (
        format!("{slope:.2} [{lo:.2}, {hi:.2}]"),
        fit.map(pairwise_text).unwrap_or_default(),
    )
}

fn reading(p: &Params, results: &Results) -> String {
    let (sph_f, sph_f_pairwise) = fit_text(results, Scheme::Sph, "f");
    let (sph_fx, sph_fx_pairwise) = fit_text(results, Scheme::Sph, "fx");
    let mut out = format!(
        "\nReading (the smooth field, h = {} dx, N = {:?}): SPH's overall value error has the order {sph_f} with \
         pairwise orders {sph_f_pairwise}, and its derivative {sph_fx} with pairwise orders {sph_fx_pairwise}; ",
        p.h_ratio, p.refinement,
    );
    if let Some(s) = &results.split {
        out.push_str(&format!(
            "at the finest N the particles within 2h of an end contribute {} of the overall L1(f) = {}, so the \
             error that stops falling is interior: the interior L1(f) = {} is the kernel's over-count on the \
             lattice (the excess of sum dx W over unity, {}) times the mean |f| there, {} (measured over predicted {:.3}). ",
            sci(s.near_ends),
            sci(s.overall),
            sci(s.interior),
            sci(s.lattice_excess),
            sci(s.predicted_interior),
            s.measured_over_predicted
        ));
    }
    out.push_str(&format!(
        "CSPM's normalisation removes the over-count: its overall orders are {} (f) and {} (f').\n",
        fit_text(results, Scheme::Cspm, "f").0,
        fit_text(results, Scheme::Cspm, "fx").0,
    ));
    out
}
