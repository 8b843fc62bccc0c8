//! The base runs' section and the summary table: per variant the base outcome of every
//! problem and the causes of its failures ([`VariantSummary::of`], when the study is
//! evaluated).

use super::results::{Results, VariantSummary};
use super::{Outcomes, joined_by, variant_rows};
use crate::evaluation::classification::{ClassCounts, cause_counts};
use crate::measure::stability::{RunClass, short};
use crate::report::Report;

impl VariantSummary {
    /// The summary of variant `vi`.
    pub(super) fn of(o: &Outcomes, vi: usize) -> Self {
        let mine = || {
            o.results
                .iter()
                .filter(move |((_, v, _), _)| *v == vi)
                .map(|(_, outcome)| &outcome.class)
        };
        Self {
            counts: ClassCounts::of(mine()),
            causes: cause_counts(mine()),
            survived_base: o
                .problems
                .iter()
                .enumerate()
                .filter(|(pi, _)| o.base(*pi, vi).class.class != RunClass::BrokeDown)
                .map(|(_, (n, _))| n.clone())
                .collect(),
        }
    }
}

/// Each problem's base run per variant.
pub(super) fn base_section(r: &mut Report, results: &Results) {
    r.push("## Base settings\n\n");
    r.push(
        "Each problem at its own setting (the paper's for the shock tube): class, TV excess of rho \
         in the window and L1(rho) there (`failed` when the run broke down).\n\n",
    );
    let header: Vec<String> = std::iter::once("variant".to_string())
        .chain(results.problems.iter().map(|pr| pr.name.clone()))
        .collect();
    let rows = variant_rows(results, |pi, vi| {
        let o = &results.pairs[pi][vi].base;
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
    r.table(&header, &rows);
    r.push("\n");
}

/// Per variant, over every run: the classes and the causes of breakdown; then the totals.
pub(super) fn summary_section(r: &mut Report, results: &Results) {
    r.push("## Summary per variant\n\nOver every run of every sweep and problem.\n\n");
    let rows: Vec<Vec<String>> = results
        .variants
        .iter()
        .map(|v| summary_row(&v.name, &v.summary, results.problems.len()))
        .collect();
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
    let n = &results.counts;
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

/// The row of variant `name` with the summary `s`, of `problems` problems.
fn summary_row(name: &str, s: &VariantSummary, problems: usize) -> Vec<String> {
    let n = |c: RunClass| s.counts.of_class(c);
    vec![
        format!("`{name}`"),
        format!(
            "{}/{problems}{}",
            s.survived_base.len(),
            if s.survived_base.is_empty() {
                String::new()
            } else {
                format!(" ({})", s.survived_base.join(", "))
            }
        ),
        format!("{}/{}", n(RunClass::Ok), s.counts.total),
        n(RunClass::Oscillatory).to_string(),
        n(RunClass::BrokeDown).to_string(),
        joined_by(s.causes.iter().map(|(c, k)| format!("{c} {k}")), ", "),
    ]
}
