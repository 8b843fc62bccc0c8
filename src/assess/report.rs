//! The markdown report of an assessment: where the state came from, its errors and the
//! scene's measurements, conservation where masses are given, and one chart per quantity
//! against the exact solution. Every number in it is read from the measurements.

use super::assessed::Assessed;
use super::measure::{Measured, NO_MASSES};
use super::regions::RegionSplit;
use super::scene::Target;
use super::window::MeasuredRegion;
use crate::particles::Particles;
use crate::problems::riemann_tube::measure::QUANTITIES;
use crate::problems::riemann_tube::measure::exact_energy;
use crate::report::plot::{Band, Chart, Series, SeriesStyle};
use crate::report::{Report, sci};

/// The report's markdown and charts: `(file name, contents)`, the markdown first.
pub fn report(
    title: &str,
    source: &serde_json::Value,
    region: &MeasuredRegion,
    target: &Target,
    t: f64,
    state: &Assessed,
    m: &Measured,
) -> Vec<(String, String)> {
    let mut r = Report::starting_with(format!(
        "# {title}\n\n{}",
        crate::run::provenance::BUILD.markdown_line()
    ));
    source_section(&mut r, source);
    window_section(&mut r, region);
    errors_section(&mut r, m);
    metrics_section(&mut r, m);
    conservation_section(&mut r, m);
    regions_section(&mut r, m);
    for (q, x, values) in profiles(state) {
        r.chart(
            &profile_chart(target, t, q, x, values),
            &format!("profile-{q}.svg"),
        );
        if let Some(split) = &m.regions {
            r.chart(
                &error_chart(target, t, (q, x, values), split),
                &format!("error-{q}.svg"),
            );
        }
    }
    let result = r.finish();
    let mut files = vec![("report.md".to_string(), result.markdown)];
    files.extend(result.charts);
    files
}

fn source_section(r: &mut Report, source: &serde_json::Value) {
    r.push("## Source\n\n");
    let rows: Vec<Vec<String>> = source["files"]
        .as_array()
        .into_iter()
        .flatten()
        .map(|f| {
            vec![
                format!("`{}`", f["file"].as_str().unwrap_or("")),
                f["format"].as_str().unwrap_or("").into(),
                f["rows"].to_string(),
                format!("`{}`", f["sha256"].as_str().unwrap_or("")),
            ]
        })
        .collect();
    r.table(&["file", "format", "rows", "sha256"], &rows);
    let columns: Vec<Vec<String>> = source["columns"]
        .as_object()
        .into_iter()
        .flatten()
        .map(|(k, v)| vec![format!("`{k}`"), v.as_str().unwrap_or("").into()])
        .collect();
    r.push("\n");
    r.table(&["field", "read from"], &columns);
    r.push("\n");
}

fn window_section(r: &mut Report, region: &MeasuredRegion) {
    r.push(&format!(
        "## Where it is measured\n\n[{}, {}]: {}.\n\n",
        region.lo, region.hi, region.rule
    ));
}

fn errors_section(r: &mut Report, m: &Measured) {
    r.push("## Errors against the exact solution\n\n");
    let rows: Vec<Vec<String>> = m
        .errors
        .iter()
        .map(|(q, n)| vec![format!("`{q}`"), sci(n.l1), sci(n.linf)])
        .collect();
    r.table(&["quantity", "L1", "L∞"], &rows);
    r.push("\nL1 = sum |q - q_exact| V / sum V with V = m / rho, over the scene's measurement region (docs/conventions.md, section 3).\n\n");
}

/// The scalar measurements of `details.metrics` (everything but the error norms).
fn metrics_section(r: &mut Report, m: &Measured) {
    let Some(metrics) = m.details.get("metrics").and_then(|v| v.as_object()) else {
        return;
    };
    r.push("## Measurements\n\n");
    let mut rows = Vec::new();
    for (k, v) in metrics.iter().filter(|(k, _)| *k != "errors") {
        flatten(k, v, &mut rows);
    }
    r.table(&["measurement", "value"], &rows);
    r.push("\n");
}

fn flatten(key: &str, v: &serde_json::Value, rows: &mut Vec<Vec<String>>) {
    match v {
        serde_json::Value::Object(map) => {
            for (k, v) in map {
                flatten(&format!("{key}.{k}"), v, rows);
            }
        }
        serde_json::Value::Array(items) => {
            let cells: Vec<String> = items.iter().map(cell).collect();
            rows.push(vec![format!("`{key}`"), cells.join(", ")]);
        }
        _ => rows.push(vec![format!("`{key}`"), cell(v)]),
    }
}

fn cell(v: &serde_json::Value) -> String {
    match v.as_f64() {
        Some(x) if v.is_f64() => sci(x),
        _ if v.is_null() => "n/a".into(),
        _ => v.to_string(),
    }
}

fn conservation_section(r: &mut Report, m: &Measured) {
    let (Some(e), Some(c)) = (&m.energy, &m.conservation) else {
        r.push(m.no_budget.unwrap_or(NO_MASSES));
        r.push("\n\n");
        return;
    };
    r.push("## Mass, momentum and energy against the scene's initial state\n\n");
    r.table(
        &[
            "total energy at t = 0",
            "at t",
            "relative change",
            "mass relative change",
            "momentum change",
        ],
        &[vec![
            sci(e.initial),
            sci(e.final_),
            sci(e.max_relative_drift),
            sci(c.mass_relative_drift),
            sci(c.momentum_max_abs_drift),
        ]],
    );
    r.push("\n");
}

/// The L1 split by region ([`super::regions`]): one row per region, its part of each
/// field's L1, and the whole L1 below.
fn regions_section(r: &mut Report, m: &Measured) {
    let Some(split) = &m.regions else {
        return;
    };
    r.push(
        "## Where the error lives

",
    );
    let fields: Vec<&str> = QUANTITIES
        .into_iter()
        .filter(|q| split.fields.contains_key(*q))
        .collect();
    let Some(first) = fields.first().map(|q| &split.fields[*q]) else {
        return;
    };
    let mut rows: Vec<Vec<String>> = first
        .iter()
        .enumerate()
        .map(|(k, part)| {
            let mut row = vec![
                part.region.to_string(),
                format!("[{}, {})", sci(part.lo), sci(part.hi)),
                part.particles.to_string(),
            ];
            row.extend(fields.iter().map(|q| sci(split.fields[*q][k].l1)));
            row
        })
        .collect();
    let mut whole = vec![
        "whole window (L1 above)".into(),
        String::new(),
        String::new(),
    ];
    whole.extend(
        fields
            .iter()
            .map(|q| m.errors.get(*q).map_or("n/a".into(), |n| sci(n.l1))),
    );
    rows.push(whole);
    let headers: Vec<String> = ["region", "extent", "particles"]
        .into_iter()
        .map(String::from)
        .chain(fields.iter().map(|q| format!("L1 part of `{q}`")))
        .collect();
    let headers: Vec<&str> = headers.iter().map(String::as_str).collect();
    r.table(&headers, &rows);
    r.push(&format!("\nThe regions: {}.\n\n", split.rule));
}

/// `|q - q_exact|` at each particle of the window against `x`, the waves' bands shaded.
fn error_chart(
    target: &Target,
    t: f64,
    (q, x, values): (&str, &[f64], &[f64]),
    split: &RegionSplit,
) -> Chart {
    let (lo, hi, _) = target.region(t);
    let keep: Vec<usize> = (0..x.len()).filter(|&i| x[i] >= lo && x[i] <= hi).collect();
    let bands = split.fields.get(q).into_iter().flatten();
    Chart {
        title: format!("{q}: the error against x, the waves' bands shaded"),
        x_label: "x".into(),
        y_label: format!("|{q} - {q}_exact|"),
        series: vec![Series {
            label: "assessed".into(),
            x: keep.iter().map(|&i| x[i]).collect(),
            y: keep
                .iter()
                .map(|&i| (values[i] - exact_value(target, t, q, x[i])).abs())
                .collect(),
            style: SeriesStyle::Points,
        }],
        bands: bands
            .filter(|b| b.hi > b.lo && !is_plateau(b.region))
            .map(|b| Band {
                x0: b.lo,
                x1: b.hi,
                label: b.region.into(),
            })
            .collect(),
        ..Chart::default()
    }
}

/// Whether a region of [`RegionSplit`] is a plateau (left, left star, right star, right).
fn is_plateau(region: &str) -> bool {
    matches!(region, "left" | "left star" | "right star" | "right")
}

/// `(quantity, x, values)` of every profile the state has.
fn profiles(state: &Assessed) -> Vec<(&'static str, &[f64], &[f64])> {
    match state {
        Assessed::Samples(s) => vec![("f", &s.x[..], &s.f[..]), ("fx", &s.x, &s.fx)],
        Assessed::Particles(p) => ["rho", "v", "p", "e"]
            .into_iter()
            .map(|q| (q, &p.x[..], field(p, q)))
            .collect(),
    }
}

fn field<'a>(p: &'a Particles, q: &str) -> &'a [f64] {
    match q {
        "rho" => &p.rho,
        "v" => &p.v,
        "p" => &p.p,
        _ => &p.e,
    }
}

/// The state's `q` against the exact one over the scene's region, the region shaded. Series
/// are drawn in order, so the exact line comes last and stays visible above the markers at
/// any `N`; a state of many particles is drawn from a bounded number of them
/// ([`crate::report::plot::MAX_POINTS`]).
fn profile_chart(target: &Target, t: f64, q: &str, x: &[f64], values: &[f64]) -> Chart {
    let (lo, hi, _) = target.region(t);
    let (a, b) = match target {
        Target::Riemann(scene, _) => scene.domain,
        Target::Tnt(scene, _) => scene.domain,
        Target::Function(_) => (-1.0, 1.0),
    };
    let keep: Vec<usize> = (0..x.len()).filter(|&i| x[i] >= a && x[i] <= b).collect();
    let dense: Vec<f64> = (0..=1200)
        .map(|k| a + (b - a) * k as f64 / 1200.0)
        .collect();
    let exact: Vec<f64> = dense
        .iter()
        .map(|&x| exact_value(target, t, q, x))
        .collect();
    Chart {
        title: format!("{q}: the assessed state against the exact solution"),
        x_label: "x".into(),
        y_label: q.into(),
        series: vec![
            Series {
                label: "assessed".into(),
                x: keep.iter().map(|&i| x[i]).collect(),
                y: keep.iter().map(|&i| values[i]).collect(),
                style: SeriesStyle::Points,
            },
            Series {
                label: "exact".into(),
                x: dense,
                y: exact,
                style: SeriesStyle::Line,
            },
        ],
        bands: vec![Band {
            x0: lo,
            x1: hi,
            label: "measured region".into(),
        }],
        ..Chart::default()
    }
}

/// The exact `q` at `x`, `t`.
pub fn exact_value(target: &Target, t: f64, q: &str, x: f64) -> f64 {
    match target {
        Target::Riemann(scene, sol) => {
            let s = sol.sample_at(x, scene.x0, t);
            match q {
                "rho" => s.rho,
                "v" => s.u,
                "p" => s.p,
                _ => exact_energy(&scene.gas(), &s),
            }
        }
        Target::Tnt(scene, reference) => {
            let s = reference.sample(x - scene.detonation_point, t);
            match q {
                "rho" => s.rho,
                "v" => s.u,
                "p" => s.p,
                _ => s.e,
            }
        }
        Target::Function(scene) => match q {
            "f" => scene.field.value(x),
            _ => scene.field.derivative(x),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::assess::scene::target;
    use crate::report::plot::{MAX_POINTS, render_svg};
    use crate::run::request::SceneName;

    fn shock_tube() -> (Target, f64) {
        target(SceneName::ShockTube, 400, None, "test").expect("the 400-particle layout")
    }

    /// The profile of `n` particles spread evenly over the domain, each off the exact density
    /// by a small alternating amount (so that no two neighbours coincide).
    fn noisy_profile(target: &Target, t: f64, n: usize) -> (Vec<f64>, Vec<f64>) {
        let (a, b) = match target {
            Target::Riemann(scene, _) => scene.domain,
            _ => unreachable!("a Riemann tube"),
        };
        let x: Vec<f64> = (0..n)
            .map(|i| a + (b - a) * (i as f64 + 0.5) / n as f64)
            .collect();
        let rho = x
            .iter()
            .enumerate()
            .map(|(i, &x)| exact_value(target, t, "rho", x) + 1e-3 * (i % 7) as f64)
            .collect();
        (x, rho)
    }

    #[test]
    fn the_exact_line_is_drawn_after_the_markers() {
        let (target, t) = shock_tube();
        let (x, rho) = noisy_profile(&target, t, 400);
        let chart = profile_chart(&target, t, "rho", &x, &rho);
        let labels: Vec<&str> = chart.series.iter().map(|s| s.label.as_str()).collect();
        assert_eq!(labels, ["assessed", "exact"]);
        let svg = render_svg(&chart).unwrap();
        // the exact line is the chart's longest polyline (1 201 vertices): it follows every
        // marker in the SVG, so it is painted above them
        let line = svg.rfind("<polyline").unwrap();
        let last_marker = svg.rfind("<circle").unwrap();
        assert!(line > last_marker, "{line} <= {last_marker}");
    }

    #[test]
    fn a_profile_of_a_million_particles_gives_a_chart_of_bounded_size() {
        let (target, t) = shock_tube();
        let small = {
            let (x, rho) = noisy_profile(&target, t, 400);
            render_svg(&profile_chart(&target, t, "rho", &x, &rho)).unwrap()
        };
        let (x, rho) = noisy_profile(&target, t, 1_000_000);
        let svg = render_svg(&profile_chart(&target, t, "rho", &x, &rho)).unwrap();
        let markers = svg.matches("<circle").count();
        assert!(markers <= MAX_POINTS + 4, "{markers} markers");
        // about 90 bytes a marker: under a megabyte, against ~90 MB undecimated
        assert!(svg.len() < 1_000_000, "{} bytes", svg.len());
        assert!(svg.len() > small.len(), "{} <= {}", svg.len(), small.len());
    }
}
