//! The index's opening: the answer first (issue 33). Per scene and accuracy level, the method
//! to use with its cost and where it breaks down, from the studies' typed findings
//! ([`Finding`]); then what holds of the paper's claims, counted from their verdicts. It
//! formats what the studies and the verdicts found and computes nothing else.

use super::{CheckResult, Verdict, VerifyOutcome};
use crate::report::{sci, table};
use crate::verify::studies::{Finding, MethodChoice};

/// The claims' verdicts, counted.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub(super) struct ClaimCounts {
    /// Claims that hold (the whole interval, if any, inside the limit).
    pub holds: usize,
    /// Claims that do not hold.
    pub does_not_hold: usize,
    /// Claims whose interval straddles the limit.
    pub not_established: usize,
}

impl ClaimCounts {
    /// The counts of `claims`' verdicts.
    pub fn of<'a>(claims: impl IntoIterator<Item = &'a CheckResult>) -> Self {
        claims.into_iter().fold(Self::default(), |mut c, claim| {
            match claim.verdict {
                Verdict::Pass => c.holds += 1,
                Verdict::Fail => c.does_not_hold += 1,
                Verdict::NotEstablished => c.not_established += 1,
            }
            c
        })
    }
}

/// The opening sections: the method choices (if any study gave some) and the claims.
pub(super) fn findings(outcome: &VerifyOutcome) -> String {
    let choices: Vec<&MethodChoice> = outcome
        .results
        .iter()
        .flat_map(|(_, r)| &r.findings)
        .map(|Finding::Choice(c)| c)
        .collect();
    let mut md = String::new();
    if !choices.is_empty() {
        md.push_str(&choices_section(&choices));
    }
    md.push_str(&claims_section(&outcome.claims));
    md
}

fn choices_section(choices: &[&MethodChoice]) -> String {
    let rows: Vec<Vec<String>> = choices.iter().map(|c| choice_row(c)).collect();
    format!(
        "## Which method, at what cost\n\nPer scene and accuracy level, the cheapest variant \
         whose cost is measured there: its pair interactions interpolated between the two runs \
         that bracket the level, its first run that meets it, the next cheapest, and its finer \
         runs (to one refinement beyond the studied range). From the work-precision studies' \
         rankings; their reports rank every variant and show the wall time. A variant that \
         meets a level already at its coarsest run has only a bound on its cost, is not \
         ranked, and is listed apart in the study's report.\n\n{}",
        table(
            &[
                "scene (study)",
                "level",
                "method",
                "pair interactions",
                "first run meeting it",
                "next cheapest",
                "finer runs",
            ],
            &rows,
        )
    )
}

fn choice_row(c: &MethodChoice) -> Vec<String> {
    let Some(method) = &c.method else {
        return vec![
            format!("{} ([{}]({}.md))", c.scene, c.study, c.study),
            format!("{} ≤ {:.1e}", c.measure, c.level),
            "no measured cost (see the report)".into(),
            String::new(),
            String::new(),
            String::new(),
            String::new(),
        ];
    };
    vec![
        format!("{} ([{}]({}.md))", c.scene, c.study, c.study),
        format!("{} ≤ {:.1e}", c.measure, c.level),
        format!("`{method}`"),
        sci(c.pairs),
        c.first_meeting.map_or_else(String::new, |(n, steps, e)| {
            format!("N = {n}, {steps} steps: {} = {}", c.measure, sci(e))
        }),
        c.next
            .as_ref()
            .map_or_else(|| "none".into(), |(v, f)| format!("`{v}` ({f:.2}×)")),
        match &c.fails {
            Some((n, why)) => format!("**breaks down at N = {n}**: {why}"),
            None => format!("all reached t_end, to N = {}", c.finest),
        },
    ]
}

fn claims_section(claims: &[CheckResult]) -> String {
    let counts = ClaimCounts::of(claims);
    let mut md = format!(
        "\n## The paper's claims\n\nOf {} claims checked: {} hold, {} do not hold, {} are not \
         established (a 95 % interval that straddles the limit). A claim that does not hold is \
         a finding about the paper, not a defect of the harness; `**FAIL**` below is for gates \
         only.\n\n",
        claims.len(),
        counts.holds,
        counts.does_not_hold,
        counts.not_established
    );
    let not_holding: Vec<Vec<String>> = claims
        .iter()
        .filter(|c| c.verdict == Verdict::Fail)
        .map(|c| {
            vec![
                format!("[{}]({}.md)", c.study, c.study),
                format!("`{}`", c.metric),
                c.value.map_or_else(|| "NaN".into(), sci),
                c.limit_text.clone(),
            ]
        })
        .collect();
    if !not_holding.is_empty() {
        md.push_str("Those that do not hold:\n\n");
        md.push_str(&table(&["study", "metric", "value", "limit"], &not_holding));
    }
    md
}

#[cfg(test)]
mod tests {
    use super::*;

    fn claim(metric: &str, verdict: Verdict) -> CheckResult {
        CheckResult {
            study: "s".into(),
            metric: metric.into(),
            value: Some(2.0),
            limit: 1.0,
            limit_text: "<= 1".into(),
            passed: verdict == Verdict::Pass,
            verdict,
            reason: "r".into(),
        }
    }

    /// Claims are counted by verdict and written as holding or not, never as `**FAIL**`; only
    /// the claims that do not hold are listed.
    #[test]
    fn claims_are_counted_and_worded_as_claims() {
        let claims = [
            claim("a", Verdict::Pass),
            claim("b", Verdict::Fail),
            claim("c", Verdict::NotEstablished),
            claim("d", Verdict::Fail),
        ];
        let counts = ClaimCounts::of(&claims);
        assert_eq!(
            (counts.holds, counts.does_not_hold, counts.not_established),
            (1, 2, 1)
        );
        let md = claims_section(&claims);
        assert!(md.contains("Of 4 claims checked: 1 hold, 2 do not hold, 1 are not established"));
        assert!(md.contains("`b`") && md.contains("`d`"));
        assert!(!md.contains("`a`") && !md.contains("`c`"));
        assert!(!md.contains("| **FAIL** |"));
    }
}
