//! The observed orders on a smooth field, where SPH's error sits there, and the reading.

use super::{ORDER_SERIES, Params, Results, domain_text, order_key};
use crate::evaluation::order::{self, pairwise_text};
use crate::measure::order::{OrderError, OrderFit, observed_order};
use crate::methods::Scheme;
use crate::problems::discontinuous_function::{Field, FunctionScene};
use crate::report::{Report, sci};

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
    /// Those resolutions' particle counts.
    pub particles: Vec<usize>,
    /// Those estimates' interacting pairs (the cost of an estimate).
    pub pairs: Vec<usize>,
    /// The fit of `l1` against `dx`.
    pub fit: Result<OrderFit, OrderError>,
}

/// Every scheme's L1 errors on the smooth field over the refinement, and their fits.
pub(super) fn smooth_orders(p: &Params) -> Vec<SmoothOrder> {
    let mut out = Vec::new();
    for scheme in Scheme::PAPER {
        for (region, q) in ORDER_SERIES {
            let (mut hs, mut l1, mut particles, mut pairs) = (vec![], vec![], vec![], vec![]);
            for &n in &p.refinement {
                let s = FunctionScene {
                    field: Field::Sine,
                    particles: n,
                    h_ratio: p.h_ratio,
                };
                if let Ok(res) = s.run(scheme) {
                    let e = res.errors(s.field);
                    let re = if region == "overall" {
                        e.overall
                    } else {
                        e.interior
                    };
                    hs.push(s.dx());
                    l1.push(if q == "f" { re.f.l1 } else { re.fx.l1 });
                    particles.push(n);
                    pairs.push(res.pairs);
                }
            }
            out.push(SmoothOrder {
                scheme,
                region,
                q,
                fit: observed_order(&hs, &l1),
                l1,
                particles,
                pairs,
            });
        }
    }
    out
}

/// Observed orders of every scheme on the smooth field, overall and in the interior.
pub(super) fn smooth_orders_section(r: &mut Report, p: &Params, results: &Results) {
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
            order::fitted_row(
                r,
                order_key(o.scheme, o.region, o.q),
                &o.fit,
                order::OrderCells::WithPairwise,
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

pub(super) fn sph_error_split(p: &Params) -> Option<ErrorSplit> {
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

pub(super) fn reading(p: &Params, results: &Results) -> String {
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
