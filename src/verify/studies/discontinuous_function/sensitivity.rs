//! The errors' sensitivity to `h/dx` at the main resolution.

use super::{Params, Results, errors};
use crate::methods::Scheme;
use crate::problems::discontinuous_function::{FunctionErrors, FunctionScene};
use crate::report::{Report, sci};

/// The errors of every scheme at one `h/dx`.
pub struct SensitivityRow {
    /// `h / dx`.
    pub h_ratio: f64,
    /// Each paper scheme's errors, `None` when a denominator vanished.
    pub errors: Vec<Option<FunctionErrors>>,
}

/// The errors of every scheme at each `h/dx` of the sensitivity table.
pub(super) fn h_sensitivity(p: &Params, scene: &FunctionScene) -> Vec<SensitivityRow> {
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
pub(super) fn h_sensitivity_section(r: &mut Report, results: &Results) {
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
