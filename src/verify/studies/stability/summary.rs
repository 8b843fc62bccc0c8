//! The base runs' section and the summary table: per variant the base outcome of every
//! problem and the causes of its failures.

use super::metrics::Counts;
use super::runs::Outcome;
use super::{Study, joined_by};
use crate::evaluation::classification::{ClassCounts, cause_counts};
use crate::measure::stability::{RunClass, short};
use crate::report::Report;

/// Each problem's base run per variant.
pub(super) fn base_section(r: &mut Report, s: &Study) {
    r.push("## Base settings\n\n");
    r.push(
        "Each problem at its own setting (the paper's for the shock tube): class, TV excess of rho \
         in the window and L1(rho) there (`failed` when the run broke down).\n\n",
    );
    let header: Vec<String> = std::iter::once("variant".to_string())
        .chain(s.problems.iter().map(|(n, _)| n.clone()))
        .collect();
    let rows = s.variant_rows(|pi, vi, _| {
        let o = s.base(pi, vi);
        match &o.class.breakdown {
            Some(b) => format!("broke down: {}", b.describe()),
            None => format!(
                "{}, TV {}, L1 {}",
                o.class.class.name(),
                o.class
                    .tv_excess
                    .map(short)
                    .unwrap_or_else(|| "failed".into()),
                o.l1_rho.map(short).unwrap_or_else(|| "failed".into())
            ),
        }
    });
    r.table_owned(&header, &rows);
    r.push("\n");
}

/// Per variant, over every run: the classes and the causes of breakdown; then the totals.
pub(super) fn summary_section(r: &mut Report, s: &Study, n: Counts) {
    r.push("## Summary per variant\n\nOver every run of every sweep and problem.\n\n");
    let rows: Vec<Vec<String>> = (0..s.variants.len()).map(|vi| summary_row(s, vi)).collect();
    r.table(
        &[
            "variant",
            "base settings survived",
            "ok",
            "oscillatory",
            "broke down",
            "causes",
        ],
        &rows,
    );
    r.push("\n");
    r.push(&format!(
        "{} runs: {} ok, {} oscillatory, {} broke down{}. {} of the runs that reached t_end went \
         on through local particle swaps (a particle passing only its neighbour: counted, not a \
         breakdown; see the tangled-particle policy in `docs/conventions.md`).\n",
        n.total,
        n.ok,
        n.oscillatory,
        n.broke_down,
        if n.panics > 0 {
            format!(" ({} of them panicked and were caught)", n.panics)
        } else {
            String::new()
        },
        n.swapped,
    ));
}

fn summary_row(s: &Study, vi: usize) -> Vec<String> {
    let mine: Vec<&Outcome> = s
        .results
        .iter()
        .filter(|((_, v, _), _)| *v == vi)
        .map(|(_, o)| o)
        .collect();
    let counts = ClassCounts::of(mine.iter().map(|o| &o.class));
    let n = |c: RunClass| counts.of_class(c);
    let causes = cause_counts(mine.iter().map(|o| &o.class));
    let survived_base = s
        .problems
        .iter()
        .enumerate()
        .filter(|(pi, _)| s.base(*pi, vi).class.class != RunClass::BrokeDown)
        .map(|(_, (n, _))| n.as_str())
        .collect::<Vec<_>>();
    vec![
        format!("`{}`", s.variants[vi].0),
        format!(
            "{}/{}{}",
            survived_base.len(),
            s.problems.len(),
            if survived_base.is_empty() {
                String::new()
            } else {
                format!(" ({})", survived_base.join(", "))
            }
        ),
        format!("{}/{}", n(RunClass::Ok), mine.len()),
        n(RunClass::Oscillatory).to_string(),
        n(RunClass::BrokeDown).to_string(),
        joined_by(causes.iter().map(|(c, k)| format!("{c} {k}")), ", "),
    ]
}
