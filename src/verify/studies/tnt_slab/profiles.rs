//! The profiles of figures 12-13: every variant against the exact solution at the snapshot
//! times.

use super::params::{Params, label};
use super::{Study, us};
use crate::particles::Particles;
use crate::problems::tnt_slab::reference::DetonationReference;
use crate::report::Report;
use crate::report::plot::{Chart, Series, SeriesStyle};

fn exact_profile(
    reference: &DetonationReference,
    t: f64,
    pick: impl Fn(&crate::problems::tnt_slab::reference::DetonationSample) -> f64,
) -> (Vec<f64>, Vec<f64>) {
    let x: Vec<f64> = (0..=2000).map(|k| 0.1 * k as f64 / 2000.0).collect();
    let y = x.iter().map(|&x| pick(&reference.sample(x, t))).collect();
    (x, y)
}

/// The fields of figures 12-13: name, axis label and scale.
const FIELDS: [(&str, &str, f64); 2] = [("p", "p (GPa)", 1e-9), ("rho", "rho (kg/m^3)", 1.0)];

/// One chart of figures 12-13: a field at a snapshot time, its lines.
#[derive(Debug, Clone)]
pub(super) struct Profile {
    /// The field's name and axis label.
    q: &'static str,
    unit: &'static str,
    /// The snapshot time.
    t: f64,
    /// The exact profile and every variant's but CSPM's.
    series: Vec<Series>,
}

/// Every field at every snapshot time.
pub(super) fn evaluate(s: &Study) -> Vec<Profile> {
    FIELDS
        .into_iter()
        .flat_map(|(q, unit, scale)| {
            s.p.snapshots.iter().map(move |&t| Profile {
                q,
                unit,
                t,
                series: profile_series(s, q, scale, t),
            })
        })
        .collect()
}

pub(super) fn profiles_section(p: &Params, name: &str, profiles: &[Profile], r: &mut Report) {
    r.push("## Profiles (figures 12-13)\n\nThe positive half of the slab (the negative half is its mirror image).\n\n");
    for f in profiles {
        let (q, t) = (f.q, f.t);
        let chart = Chart {
            title: format!("{q} at {} us, N = {}", us(t), p.particles),
            x_label: "x (cm)".into(),
            y_label: f.unit.into(),
            series: f.series.clone(),
            ..Chart::default()
        };
        r.chart(&chart, &format!("{}-{q}-{}us.svg", name, us(t)));
    }
}

/// The exact profile of `q` at `t` and every variant's but CSPM's, on the positive half.
fn profile_series(s: &Study, q: &str, scale: f64, t: f64) -> Vec<Series> {
    let pick = |st: &Particles, i: usize| if q == "p" { st.p[i] } else { st.rho[i] };
    let (ex, ey) = exact_profile(&s.reference, t, |e| if q == "p" { e.p } else { e.rho });
    let exact = Series {
        label: "exact".into(),
        x: ex.iter().map(|x| x * 100.0).collect(),
        y: ey.iter().map(|y| y * scale).collect(),
        style: SeriesStyle::Dashed,
    };
    let mut series = vec![];
    for v in s.p.variants.iter().filter(|v| v.as_str() != "cspm") {
        if let Some(st) = s.find(v, s.p.particles).and_then(|d| d.snapshot(t)) {
            let idx: Vec<usize> = (0..st.len()).filter(|&i| st.x[i] >= 0.0).collect();
            series.push(Series {
                label: label(v),
                x: idx.iter().map(|&i| st.x[i] * 100.0).collect(),
                y: idx.iter().map(|&i| pick(st, i) * scale).collect(),
                style: SeriesStyle::Line,
            });
        }
    }
    // the exact line last, on top of the particles' lines, so that it shows at every N
    series.push(exact);
    series
}
