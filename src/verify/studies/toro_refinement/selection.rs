//! The rule that picks each family's best form, on the paper's shock tube and never on
//! Toro's tests: among the family's candidates whose run on the shock tube at the selection
//! resolution (the finest of the shock-tube study's refinement) reached `t_end`, the one of
//! lowest L1(rho) in the window (equal errors: the first listed). The catalog names the form
//! it refines; the study checks that it is the rule's pick.

use super::jobs::selection_scene;
use super::params::{Family, Params};
use super::results::{Candidate, FamilyPick};
use crate::evaluation::classification::classify;
use crate::report::{Report, sci};
use crate::verify::studies::riemann_case::case;
use crate::verify::studies::{StudyError, StudyRuns};

/// The metric: 1 when every family's refined form is the rule's pick, else 0.
pub(super) const AGREES: &str = "selection.agrees";

/// The rule's pick in every family.
pub(super) fn select(p: &Params, runs: &StudyRuns) -> Result<Vec<FamilyPick>, StudyError> {
    p.families.iter().map(|f| pick(p, f, runs)).collect()
}

fn pick(p: &Params, family: &Family, runs: &StudyRuns) -> Result<FamilyPick, StudyError> {
    let scene = selection_scene(p);
    let candidates: Vec<Candidate> = family
        .candidates
        .iter()
        .map(|m| {
            let c = case(m, &scene, p.step_divisors.of(m), runs)?;
            let class = classify(
                &c.record,
                c.metrics.as_ref().map(|m| m.tv_excess_rho),
                p.tv_limit,
            );
            Ok(Candidate {
                method: c.variant,
                l1_rho: match class.breakdown {
                    None => c.metrics.map(|m| m.errors["rho"].l1),
                    Some(_) => None,
                },
                breakdown: class.breakdown,
            })
        })
        .collect::<Result<_, StudyError>>()?;
    let pick = candidates
        .iter()
        .filter_map(|c| c.l1_rho.filter(|e| e.is_finite()).map(|e| (e, &c.method)))
        .reduce(|best, c| if c.0 < best.0 { c } else { best })
        .map(|(_, m)| m.clone());
    let refined = family.refined.to_string();
    Ok(FamilyPick {
        family: family.name.clone(),
        candidates,
        agrees: pick.as_deref() == Some(refined.as_str()),
        pick,
        refined,
    })
}

/// The rule, each family's candidates with their L1(rho), and the pick.
/// `all_agree`: whether every family refines its pick.
pub(super) fn selection_section(r: &mut Report, p: &Params, picks: &[FamilyPick], all_agree: bool) {
    if picks.is_empty() {
        return;
    }
    let n = selection_scene(p).particle_count();
    r.push(&format!(
        "\n## The best forms, chosen on the shock tube\n\nRule: in each family, the candidate of lowest L1(rho) on the paper's shock tube at N = {n} (`gspm run shock-tube --particles {n}`, the finest N of the shock-tube study's refinement, reports/shock-tube.md), among those that reached t_end there. The choice is made on the shock tube, never on Toro's tests; the catalog names the form it refines and the study checks that it is the rule's pick (metric `{AGREES}`).\n\n"
    ));
    let rows: Vec<Vec<String>> = picks
        .iter()
        .flat_map(|f| {
            f.candidates.iter().map(move |c| {
                vec![
                    f.family.clone(),
                    format!("`{}`", c.method),
                    match (&c.l1_rho, &c.breakdown) {
                        (Some(e), _) => sci(*e),
                        (None, Some(b)) => format!("broke down: {}", b.describe()),
                        (None, None) => "not measured".into(),
                    },
                    if f.pick.as_deref() == Some(c.method.as_str()) {
                        "picked".into()
                    } else {
                        String::new()
                    },
                    if f.refined == c.method {
                        "refined".into()
                    } else {
                        String::new()
                    },
                ]
            })
        })
        .collect();
    r.table(
        &[
            "family",
            "candidate",
            &format!("L1(rho) at N = {n}"),
            "rule",
            "catalog",
        ],
        &rows,
    );
    for f in picks {
        r.golden(
            format!("selection.{}", f.family),
            serde_json::json!(f.pick.as_deref().unwrap_or("none")),
        );
        if !f.agrees {
            r.push(&format!(
                "\n**The catalog refines `{}` as the best {} form, but the rule picks {}.**\n",
                f.refined,
                f.family,
                f.pick
                    .as_deref()
                    .map_or("none (no candidate completed)".to_string(), |m| format!(
                        "`{m}`"
                    ))
            ));
        }
    }
    r.metric(AGREES, if all_agree { 1.0 } else { 0.0 });
    r.push("\n");
}
