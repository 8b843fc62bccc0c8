//! The sensitivity sections: the `h` and the `eta` of every variant on the paper's
//! layout.

use super::params::Params;
use super::runs::{Case, case, cases};
use crate::methods::Method;
use crate::problems::riemann_tube::RiemannScene;
use crate::report::{Report, sci};
use crate::verify::studies::StudyRuns;
use crate::verify::studies::{MetricNames, StudyError};

/// The metric of L1(rho) of variant `v` at smoothing length `h`.
fn h_key(v: &Method, h: f64) -> String {
    format!("{v}.h{h}.l1.rho")
}

/// The metric of L1(rho) of the adaptive-h variant `v` at `eta`.
fn eta_key(v: &Method, eta: f64) -> String {
    format!("{v}.eta{eta}.l1.rho")
}

/// The metrics of both sensitivity tables: L1(rho) of each run that reached the end.
pub(super) fn sensitivity_metrics(m: &mut MetricNames, p: &Params) {
    if !p.h_variants.is_empty() {
        m.extend_measured(h_jobs(p).iter().map(|(v, h)| h_key(v, *h)));
    }
    m.extend_measured(eta_jobs(p).iter().map(|(v, eta, _)| eta_key(v, *eta)));
}

/// L1(rho) and the TV excess for each smoothing length and variant.
/// The runs of the `h` sensitivity: each variant at each `h`.
pub(super) fn h_jobs(p: &Params) -> Vec<(Method, f64)> {
    p.h_variants
        .iter()
        .flat_map(|v| p.h_values.iter().map(move |&h| (*v, h)))
        .collect()
}

/// `scene` with smoothing length `h`.
pub(super) fn h_scene(scene: &RiemannScene, h: f64) -> RiemannScene {
    RiemannScene { h, ..scene.clone() }
}

/// The runs of the `eta` sensitivity: each listed variant, each `eta`, and the variant at
/// that `eta`.
pub(super) fn eta_jobs(p: &Params) -> Vec<(Method, f64, Method)> {
    if p.eta_variants.is_empty() || p.eta_values.is_empty() {
        return vec![];
    }
    p.eta_variants
        .iter()
        .flat_map(|v| {
            p.eta_values.iter().map(move |&eta| {
                let mut m = *v;
                m.adaptive_h.as_mut().expect("validated").eta = eta;
                (*v, eta, m)
            })
        })
        .collect()
}

/// A sensitivity table: a row per value of `h` or `eta`, a cell per variant.
pub(super) struct Sensitivity {
    pub(super) rows: Vec<SensitivityRow>,
}

/// One value of a sensitivity table and each variant's cell at it.
pub(super) struct SensitivityRow {
    /// The value (`h` or `eta`).
    pub(super) value: f64,
    /// `h / dx` on the left and the right of the layout (the `h` table only).
    pub(super) h_over_dx: Option<(f64, f64)>,
    /// Each variant's cell, in the table's column order.
    pub(super) cells: Vec<(Method, Cell)>,
}

/// A run of a sensitivity table.
pub(super) enum Cell {
    /// It reached the end: L1(rho) in the window and the TV excess of rho.
    Reached { l1_rho: f64, tv_excess_rho: f64 },
    /// It broke down: the failure's cause.
    Failed(String),
}

impl Cell {
    fn of(c: &Case) -> Cell {
        match &c.metrics {
            Some(m) => Cell::Reached {
                l1_rho: m.errors["rho"].l1,
                tv_excess_rho: m.tv_excess_rho,
            },
            None => Cell::Failed(
                c.record
                    .failure
                    .map(|f| f.cause.name())
                    .unwrap_or("?")
                    .to_string(),
            ),
        }
    }
}

/// The `h` sensitivity: each variant at each `h`.
pub(super) fn h_sensitivity(
    p: &Params,
    scene: &RiemannScene,
    runs: &StudyRuns,
) -> Result<Sensitivity, StudyError> {
    let jobs = h_jobs(p);
    let results = cases(p, &jobs, |h| h_scene(scene, *h), runs);
    let mut rows: Vec<SensitivityRow> = p
        .h_values
        .iter()
        .map(|&h| SensitivityRow {
            value: h,
            h_over_dx: Some((h / 0.001875, h / 0.0075)),
            cells: vec![],
        })
        .collect();
    for ((v, h), result) in jobs.iter().zip(results) {
        let c = result?;
        let k = p
            .h_values
            .iter()
            .position(|x| x == h)
            .expect("h from the list");
        rows[k].cells.push((*v, Cell::of(&c)));
    }
    Ok(Sensitivity { rows })
}

pub(super) fn h_sensitivity_section(
    r: &mut Report,
    p: &Params,
    scene: &RiemannScene,
    table: &Sensitivity,
) {
    r.push(&format!(
        "## Sensitivity to h (N = {})\n\nL1(rho) in the window / TV excess of rho; the default is h = {}. The window shrinks as h grows (it keeps 2h clear of the end waves).\n\n",
        scene.particle_count(),
        scene.h
    ));
    let mut header = vec!["h".to_string(), "h/dx left".into(), "h/dx right".into()];
    header.extend(p.h_variants.iter().map(|v| format!("`{v}`")));
    sensitivity_table(r, &header, table, h_key);
}

/// A sensitivity table's rows (each cell's L1 recorded under `key(variant, value)`).
fn sensitivity_table(
    r: &mut Report,
    header: &[String],
    table: &Sensitivity,
    key: fn(&Method, f64) -> String,
) {
    let rows: Vec<Vec<String>> = table
        .rows
        .iter()
        .map(|row| {
            let mut cells = vec![format!("{}", row.value)];
            if let Some((left, right)) = row.h_over_dx {
                cells.push(format!("{left:.2}"));
                cells.push(format!("{right:.2}"));
            }
            cells.extend(
                row.cells
                    .iter()
                    .map(|(v, cell)| sensitivity_cell(r, key(v, row.value), cell)),
            );
            cells
        })
        .collect();
    r.table(header, &rows);
}

/// A sensitivity table's cell: L1(rho) / TV excess of rho (L1 recorded as `metric`), or the
/// failure's cause.
fn sensitivity_cell(r: &mut Report, metric: String, cell: &Cell) -> String {
    match cell {
        Cell::Reached {
            l1_rho,
            tv_excess_rho,
        } => {
            r.metric(metric, *l1_rho);
            format!("{} / {:.3}", sci(*l1_rho), tv_excess_rho)
        }
        Cell::Failed(cause) => format!("failed: {cause}"),
    }
}

/// The `eta` sensitivity of the adaptive-h variants (each at its step); `None` when it does
/// not run.
pub(super) fn eta_sensitivity(
    p: &Params,
    scene: &RiemannScene,
    runs: &StudyRuns,
) -> Result<Option<Sensitivity>, StudyError> {
    if p.eta_variants.is_empty() || p.eta_values.is_empty() {
        return Ok(None);
    }
    let mut rows: Vec<SensitivityRow> = p
        .eta_values
        .iter()
        .map(|&eta| SensitivityRow {
            value: eta,
            h_over_dx: None,
            cells: vec![],
        })
        .collect();
    for (v, eta, m) in &eta_jobs(p) {
        let c = case(m, scene, p.step_divisor(v), runs)?;
        let k = p
            .eta_values
            .iter()
            .position(|x| x == eta)
            .expect("eta from the list");
        rows[k].cells.push((*v, Cell::of(&c)));
    }
    Ok(Some(Sensitivity { rows }))
}

/// L1(rho) and the TV excess for each `eta` of the adaptive-h variants.
pub(super) fn eta_sensitivity_section(r: &mut Report, p: &Params, table: &Sensitivity) {
    r.push("## Sensitivity to eta (the base resolution)\n\nAdaptive h, `rho h = eta m`: L1(rho) in the window / TV excess of rho, each variant at its step; the catalog's variants use the default eta of `src/methods/grad_h.rs`, 1. That default was chosen with this table, on this same problem: its reasons (the cubic spline's lattice sums are exact at whole h/dx) are general, but its L1(rho) here is not an independent check. The toro-refinement study sweeps the same values for the same variants on Toro's tests 1-5, the check on a second problem (reports/toro-refinement.md, \"Eta validated on Toro's tests\"; to 800 per unit length in the extended reports/toro-refinement-long.md).\n\n");
    let mut header = vec!["eta".to_string()];
    header.extend(p.eta_variants.iter().map(|v| format!("`{v}`")));
    sensitivity_table(r, &header, table, eta_key);
}
