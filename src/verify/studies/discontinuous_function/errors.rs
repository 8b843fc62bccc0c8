//! The main comparison: every scheme's estimate of eq. (24) at the main resolution, its
//! errors by region, its L∞ errors over SPH's, and the charts of figures 3 and 4.

use super::{FIELDS, NORMS, RATIO_SCHEMES, RATIO_SERIES, REGIONS, Results, error_key, ratio_key};
use crate::methods::Scheme;
use crate::problems::discontinuous_function::{
    Field, FunctionErrors, FunctionResult, JUMP, RegionErrors,
};
use crate::report::plot::{Chart, Series, SeriesStyle};
use crate::report::{Report, round6, sci};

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

/// The errors of the four regions of [`REGIONS`], in its order.
fn regions(e: &FunctionErrors) -> [RegionErrors; 4] {
    let jump = e.jump.expect("discontinuous field has a jump");
    [e.overall, e.boundary, jump, e.interior]
}

/// CSPM's and GSPM's L∞ errors over SPH's ([`RATIO_SERIES`]), where both were measured.
pub(super) fn linf_ratios(schemes: &[SchemeEstimate]) -> Vec<LinfRatio> {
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

/// Errors of every scheme at the main resolution, by region, and their ratios to SPH's.
pub(super) fn errors_section(r: &mut Report, results: &Results) {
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
pub(super) fn exact_curves() -> ExactCurves {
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
pub(super) fn function_charts(r: &mut Report, name: &str, results: &Results) {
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
