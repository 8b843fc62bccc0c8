//! The markdown report of an assessment: where the state came from, its errors and the
//! scene's measurements, conservation where masses are given, and one chart per quantity
//! against the exact solution. Every number in it is read from the measurements.

use super::assessed::Assessed;
use super::measure::{Measured, NO_MASSES};
use super::scene::Target;
use super::window::MeasuredRegion;
use crate::particles::Particles;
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
    for (q, x, values) in profiles(state) {
        r.chart(
            &profile_chart(target, t, q, x, values),
            &format!("profile-{q}.svg"),
        );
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

/// The state's `q` against the exact one over the scene's region, the region shaded.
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
                label: "exact".into(),
                x: dense,
                y: exact,
                style: SeriesStyle::Line,
            },
            Series {
                label: "assessed".into(),
                x: keep.iter().map(|&i| x[i]).collect(),
                y: keep.iter().map(|&i| values[i]).collect(),
                style: SeriesStyle::Points,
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
