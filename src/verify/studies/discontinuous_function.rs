//! The function-approximation study (paper section 5.1, figures 3-4): SPH, CSPM and GSPM
//! estimates of eq. (24) and its derivative, errors at the boundaries and at the jump, the
//! sensitivity to `h/dx`, and observed orders on a smooth field.

use super::{StudyError, StudyResult};
use crate::evaluation::order::{self, OrderCells};
use crate::methods::Scheme;
use crate::problems::discontinuous_function::{
    DOMAIN, Field, FunctionErrors, FunctionResult, FunctionScene, JUMP,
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

    type Results = StudyResult;

    fn render(_: &Params, _: &str, results: &StudyResult) -> StudyResult {
        results.clone()
    }

    fn evaluate(
        p: &Params,
        name: &str,
        _runs: &super::StudyRuns,
    ) -> Result<StudyResult, StudyError> {
        Ok(run(p, name))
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

/// Run the study.
pub fn run(p: &Params, name: &str) -> StudyResult {
    let scene = FunctionScene {
        field: Field::Discontinuous,
        particles: p.particles,
        h_ratio: p.h_ratio,
    };
    let mut r = Report::starting_with(format!(
        "Eq. (24) sampled by {} particles at the centres of equal cells on {domain} (dx = {}), \
         h = {} dx (the paper gives no h for this test; {} dx is the ratio it uses for the TNT \
         scene). Regions: *boundary* = the two particles nearest each end; *jump* = particles \
         within 2h of x = {JUMP}; *interior* = the rest. GSPM here is the static reading documented \
         in `src/methods/operators.rs`: interface values and positions of eqs 18-20 without motion; on \
         this uniform layout its derivative is identical to CSPM's.\n\n\
         Reproduce one column: `gspm run discontinuous-function --scheme S --particles {} --h-ratio {} --out DIR`.\n\n",
        p.particles,
        scene.dx(),
        p.h_ratio,
        p.h_ratio,
        p.particles,
        p.h_ratio,
        domain = domain_text(),
    ));
    let results = errors_section(&mut r, &scene);
    function_charts(&mut r, name, &results);
    h_sensitivity_section(&mut r, p, &scene);
    smooth_orders_section(&mut r, p);
    let split = sph_error_split(p);
    let reading = reading(&r, p, &split);
    r.push(&reading);
    r.finish()
}

/// Errors of every scheme at the main resolution, by region; returns the estimates.
fn errors_section(r: &mut Report, scene: &FunctionScene) -> Vec<(Scheme, FunctionResult)> {
    let mut rows = Vec::new();
    let mut results = Vec::new();
    for scheme in Scheme::PAPER {
        let Ok(res) = scene.run(scheme) else {
            rows.push(vec![scheme.name().into(), "vanishing denominator".into()]);
            continue;
        };
        rows.push(scheme_errors(r, scene, scheme, &res));
        results.push((scheme, res));
    }
    for scheme in RATIO_SCHEMES {
        for (region, q) in RATIO_SERIES {
            let (a, b) = (
                r.get(&error_key(scheme, region, q, "linf")),
                r.get(&error_key(Scheme::Sph, region, q, "linf")),
            );
            if let (Some(a), Some(b)) = (a, b) {
                r.metric(ratio_key(scheme, region, q), a / b);
            }
        }
    }
    r.push(&format!("## Errors at {} particles\n\n", scene.particles));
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
    results
}

/// One scheme's errors: metrics, golden values and its table row.
fn scheme_errors(
    r: &mut Report,
    scene: &FunctionScene,
    scheme: Scheme,
    res: &FunctionResult,
) -> Vec<String> {
    let e = res.errors(scene.field);
    let jump = e.jump.expect("discontinuous field has a jump");
    for (region, re) in REGIONS
        .into_iter()
        .zip([e.overall, e.boundary, jump, e.interior])
    {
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

/// Charts like figures 3 and 4: the estimates against the exact function and derivative.
fn function_charts(r: &mut Report, name: &str, results: &[(Scheme, FunctionResult)]) {
    let dense: Vec<f64> = (0..=800).map(|k| -1.0 + 2.0 * k as f64 / 800.0).collect();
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
            x: dense.clone(),
            y: dense
                .iter()
                .map(|&x| {
                    if (x - JUMP).abs() < 1e-9 {
                        f64::NAN
                    } else if pick == 0 {
                        Field::Discontinuous.value(x)
                    } else {
                        Field::Discontinuous.derivative(x)
                    }
                })
                .collect(),
            style: SeriesStyle::Line,
        }];
        for (scheme, res) in results {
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

/// The errors' sensitivity to h/dx at the main resolution.
fn h_sensitivity_section(r: &mut Report, p: &Params, scene: &FunctionScene) {
    r.push(&format!(
        "## Sensitivity to h/dx ({} particles)\n\n",
        scene.particles
    ));
    let mut rows = Vec::new();
    for &ratio in &p.h_ratios {
        let s = FunctionScene {
            h_ratio: ratio,
            ..*scene
        };
        let mut row = vec![format!("{ratio}")];
        for scheme in Scheme::PAPER {
            match errors(&s, scheme) {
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

/// Observed orders of every scheme on the smooth field, overall and in the interior.
fn smooth_orders_section(r: &mut Report, p: &Params) {
    r.push(&format!(
        "\n## Observed orders on a smooth field\n\nf = sin(pi x) on {domain}, N = {:?}, h = {} dx. Order = least-squares \
         slope of log L1 against log dx with its 95 % confidence interval (Student t), and the pairwise orders. \
         *overall* includes the boundary particles; *interior* excludes those within 2h of an end.\n\n",
        p.refinement,
        p.h_ratio,
        domain = domain_text(),
    ));
    let mut rows = Vec::new();
    for scheme in Scheme::PAPER {
        for (region, q) in ORDER_SERIES {
            let mut hs = Vec::new();
            let mut errs = Vec::new();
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
                    errs.push(if q == "f" { re.f.l1 } else { re.fx.l1 });
                }
            }
            rows.push(order::fit_row(
                r,
                order_key(scheme, region, q),
                &hs,
                &errs,
                OrderCells::WithPairwise,
                vec![scheme.name().into(), format!("{region} {q}")],
                vec![sci(*errs.last().unwrap_or(&f64::NAN))],
            ));
        }
    }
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
struct ErrorSplit {
    overall: f64,
    near_ends: f64,
    interior: f64,
    predicted_interior: f64,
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
    Some(ErrorSplit {
        overall: e.overall.f.l1,
        near_ends: near / total,
        interior: e.interior.f.l1,
        predicted_interior: (crate::kernel::lattice_sum(p.h_ratio) - 1.0) * mean_f
            / interior_volume,
    })
}

/// The pairwise orders of the fit recorded under `key`, coarse to fine.
fn pairwise(r: &Report, key: &str) -> String {
    let orders: Vec<String> = (0..)
        .map_while(|k| r.get(&crate::report::pairwise_key(key, k)))
        .map(|o| format!("{o:.2}"))
        .collect();
    orders.join(", ")
}

/// The fit under `key` as `order [lo, hi]`.
fn fit(r: &Report, key: &str) -> String {
    format!(
        "{:.2} [{:.2}, {:.2}]",
        r.get_or_nan(key),
        r.get_or_nan(&crate::report::ci_low_key(key)),
        r.get_or_nan(&crate::report::ci_high_key(key))
    )
}

fn reading(r: &Report, p: &Params, split: &Option<ErrorSplit>) -> String {
    let mut out = format!(
        "\nReading (the smooth field, h = {} dx, N = {:?}): SPH's overall value error has the order {} with \
         pairwise orders {}, and its derivative {} with pairwise orders {}; ",
        p.h_ratio,
        p.refinement,
        fit(r, &order_key(Scheme::Sph, "overall", "f")),
        pairwise(r, &order_key(Scheme::Sph, "overall", "f")),
        fit(r, &order_key(Scheme::Sph, "overall", "fx")),
        pairwise(r, &order_key(Scheme::Sph, "overall", "fx")),
    );
    if let Some(s) = split {
        out.push_str(&format!(
            "at the finest N the particles within 2h of an end contribute {} of the overall L1(f) = {}, so the \
             error that stops falling is interior: the interior L1(f) = {} is the kernel's over-count on the \
             lattice (the excess of sum dx W over unity, {}) times the mean |f| there, {} (measured over predicted {:.3}). ",
            sci(s.near_ends),
            sci(s.overall),
            sci(s.interior),
            sci(crate::kernel::lattice_sum(p.h_ratio) - 1.0),
            sci(s.predicted_interior),
            s.interior / s.predicted_interior
        ));
    }
    out.push_str(&format!(
        "CSPM's normalisation removes the over-count: its overall orders are {} (f) and {} (f').\n",
        fit(r, &order_key(Scheme::Cspm, "overall", "f")),
        fit(r, &order_key(Scheme::Cspm, "overall", "fx")),
    ));
    out
}
