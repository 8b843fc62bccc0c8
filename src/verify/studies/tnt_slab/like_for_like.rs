//! Like for like (issue 29, item 5): the candidates that share their scene settings (`h0/dx`,
//! the ramp, the burn model) with another method, compared at those same settings, N by N,
//! with every failure. A candidate tuned on this scene is judged against its rivals run as it
//! is, not against rivals at the paper's settings.

use super::family::{FamilyOutcome, FamilyResult};
use super::params::Candidate;
use super::params::Params;
use super::sections::Sections;
use super::{Family, families};
use crate::report::{joined, round6, sci};

/// A set of candidates with the same settings and different methods.
#[derive(Debug, Clone)]
pub(super) struct Group {
    /// The settings in words (`h0 = 2 dx, w = 3 dx`).
    settings: String,
    /// The families (indices into the particle-number families), in catalog order.
    members: Vec<usize>,
}

/// The candidates' settings as a key: `h0/dx`, its exponent, the ramp and the burn model.
fn settings_key(c: &Candidate) -> String {
    format!(
        "{:?} {} {:?} {:?}",
        c.h_ratio.map(round6),
        round6(c.h_exponent),
        c.burn_cells.map(round6),
        c.burn_model
    )
}

/// The settings in words: the candidate's label less its method's.
fn settings_text(c: &Candidate) -> String {
    let full = c.label();
    let method = super::params::label(&c.variant.to_string());
    full.strip_prefix(&method)
        .unwrap_or(&full)
        .trim_start_matches(", ")
        .to_string()
}

/// The groups of candidates that share their settings, with more than one method each.
pub(super) fn evaluate(p: &Params) -> Vec<Group> {
    let fams: Vec<Family> = families(p);
    let mut groups: Vec<(String, Group)> = Vec::new();
    for (i, f) in fams.iter().enumerate() {
        let Some(c) = f.candidate else { continue };
        let key = settings_key(c);
        match groups.iter_mut().find(|(k, _)| *k == key) {
            Some((_, g)) => g.members.push(i),
            None => groups.push((
                key,
                Group {
                    settings: settings_text(c),
                    members: vec![i],
                },
            )),
        }
    }
    groups
        .into_iter()
        .map(|(_, g)| g)
        .filter(|g| g.members.len() > 1)
        .collect()
}

/// A family's L1(p) over `p_cj` at `t_end` at each N, or its failure.
fn per_n(f: &FamilyResult) -> String {
    joined(&f.runs, |r| match r {
        FamilyOutcome::Ran(run) => format!(
            "N = {} {}",
            run.n,
            run.l1_p_over_cj.map_or("not measured".into(), sci)
        ),
        FamilyOutcome::Failed(n, failure) => format!("N = {n} failed ({failure})"),
    })
}

/// The reading's bullet: per group, each member's L1(p) per N and failures, and its verdicts
/// on the four properties.
pub(super) fn reading(s: &Sections, groups: &[Group]) -> String {
    let fams = &s.particle_number.families;
    groups
        .iter()
        .map(|g| {
            let members: Vec<String> = g
                .members
                .iter()
                .map(|&i| {
                    let f = &fams[i];
                    format!(
                        "{}: L1(p)/p_cj at t_end {} ({} of 5 properties hold)",
                        f.label,
                        per_n(f),
                        f.judged.held()
                    )
                })
                .collect();
            format!(
                "- **Like for like** at the candidates' own settings ({}), every method run there: {}. These \
                 settings were chosen by looking at this scene's results (issue 14), so they are compared here with \
                 the rivals run at the same settings. Their h0 is checked on a second problem, Toro's tests 1-5 \
                 (reports/toro-refinement.md, \"The TNT candidate's h/dx validated on Toro's tests\", which says \
                 where it holds); the ramp w has no counterpart there (no burn), so it is validated only at the \
                 other snapshot times of this scene (the four-properties table judges every snapshot from the late \
                 one on), which with h0, w and dt scaled by dx are the same runs as other N, not on a second \
                 problem.\n",
                g.settings,
                members.join("; ")
            )
        })
        .collect()
}
