//! The index's opening: the answer first (issue 33). Per scene and accuracy level, the method
//! to use with its cost and where it breaks down, from the studies' typed findings
//! ([`Finding`]); then what holds of the paper's claims, counted from their verdicts. It
//! formats what the studies and the verdicts found and computes nothing else.

use super::{CheckResult, Verdict, VerifyOutcome};
use crate::measure::stability::short;
use crate::report::finding::{AxisFailure, EstimateChoice, FailingSetting};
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

/// The opening sections: the method choices (if any study gave some), where the chosen
/// methods fail on the stability maps, and the claims.
pub(super) fn findings(outcome: &VerifyOutcome) -> String {
    let (mut choices, mut failing, mut estimates) = (vec![], vec![], vec![]);
    for finding in outcome.results.iter().flat_map(|(_, r)| &r.findings) {
        match finding {
            Finding::Choice(c) => choices.push(c),
            Finding::Failing(s) => failing.push(s),
            Finding::Estimate(e) => estimates.push(e),
        }
    }
    let mut md = String::new();
    if !choices.is_empty() {
        md.push_str(&choices_section(&choices));
        md.push_str(&failing_section(&choices, &failing));
    }
    if !estimates.is_empty() {
        md.push_str(&estimates_section(&estimates));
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

fn estimates_section(estimates: &[&EstimateChoice]) -> String {
    let rows: Vec<Vec<String>> = estimates
        .iter()
        .map(|e| {
            let scene = format!("{} ([{}]({}.md)): {}", e.scene, e.study, e.study, e.field);
            let level = format!("{} ≤ {:.1e}", e.measure, e.level);
            let Some((scheme, n, pairs, error)) = &e.method else {
                return vec![
                    scene,
                    level,
                    format!("none to N = {}", e.finest),
                    String::new(),
                    String::new(),
                ];
            };
            vec![
                scene,
                level,
                format!("`{scheme}`"),
                format!("N = {n}, {pairs} pairs: {} = {}", e.measure, sci(*error)),
                e.next.as_ref().map_or_else(
                    || "none".into(),
                    |(s, n, pairs)| format!("`{s}` (N = {n}, {pairs} pairs)"),
                ),
            ]
        })
        .collect();
    format!(
        "\n### Static estimates\n\nA scene without time steps: per accuracy level, the scheme \
         whose first resolution meeting it has the fewest interacting pairs (the estimate's \
         cost), the smaller error breaking a tie. Eq. (24) itself is estimated at one \
         resolution only, so the levels are read on the study's refinement of a smooth field; \
         its report gives eq. (24)'s errors by region.\n\n{}",
        table(
            &[
                "scene (study)",
                "level",
                "scheme",
                "first resolution meeting it",
                "next cheapest"
            ],
            &rows,
        )
    )
}

/// Each chosen method's (scene, variant), once, in the choices' order.
fn chosen(choices: &[&MethodChoice]) -> Vec<(String, String)> {
    let mut out: Vec<(String, String)> = Vec::new();
    for c in choices {
        if let Some(m) = &c.method
            && !out.iter().any(|(s, v)| s == &c.scene && v == m)
        {
            out.push((c.scene.clone(), m.clone()));
        }
    }
    out
}

fn failing_section(choices: &[&MethodChoice], failing: &[&FailingSetting]) -> String {
    let chosen = chosen(choices);
    let mut axes: Vec<&str> = Vec::new();
    for f in failing {
        if !axes.contains(&f.axis.as_str()) {
            axes.push(&f.axis);
        }
    }
    let rows: Vec<Vec<String>> = chosen
        .iter()
        .map(|(scene, variant)| {
            let on_map: Vec<&&FailingSetting> = failing
                .iter()
                .filter(|f| &f.scene == scene && &f.variant == variant)
                .collect();
            failing_row(scene, variant, &axes, &on_map)
        })
        .collect();
    let mut header = vec!["scene", "method", "map"];
    header.extend(axes.iter().copied());
    format!(
        "\n### Where the chosen methods fail\n\nEach method above, on the stability maps: each \
         setting swept one at a time from the scene's base setting (at the map's N), the first \
         value at which a run broke down with its cause and simulated time, scanning up from \
         the smallest value (and, for h/dx, down from the base too). A method or scene the maps \
         do not cover is said so.\n\n{}",
        table(&header, &rows)
    )
}

fn failing_row(
    scene: &str,
    variant: &str,
    axes: &[&str],
    on_map: &[&&FailingSetting],
) -> Vec<String> {
    let mut row = vec![scene.to_string(), format!("`{variant}`")];
    let Some(first) = on_map.first() else {
        row.push("not on a stability map".into());
        row.extend(axes.iter().map(|_| String::new()));
        return row;
    };
    row.push(format!(
        "[{}]({}.md), N = {}",
        first.study, first.study, first.particles
    ));
    row.extend(axes.iter().map(|axis| {
        on_map
            .iter()
            .find(|f| f.axis == *axis)
            .map_or_else(String::new, |f| axis_text(axis, &f.failure))
    }));
    row
}

/// `fails at C ≥ 0.8: tangled-particles at t = 0.1`, or no failure on the range.
fn axis_text(axis: &str, failure: &AxisFailure) -> String {
    match failure {
        AxisFailure::AtBase(cause) => format!("**fails at the base setting**: {cause}"),
        AxisFailure::Swept {
            lower,
            upper,
            range,
        } => {
            let parts: Vec<String> = [("≤", lower), ("≥", upper)]
                .into_iter()
                .filter_map(|(rel, b)| {
                    b.as_ref()
                        .map(|(v, cause)| format!("fails at {axis} {rel} {}: {cause}", short(*v)))
                })
                .collect();
            if parts.is_empty() {
                format!(
                    "no failure on the map's range ({} to {})",
                    short(range.0),
                    short(range.1)
                )
            } else {
                parts.join("; ")
            }
        }
    }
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

    fn choice(scene: &str, method: &str) -> MethodChoice {
        MethodChoice {
            study: "wp".into(),
            scene: scene.into(),
            measure: "L1(rho)".into(),
            level: 0.01,
            method: Some(method.into()),
            pairs: 1e5,
            first_meeting: None,
            next: None,
            fails: None,
            finest: 800,
        }
    }

    fn failing(variant: &str, axis: &str, failure: AxisFailure) -> FailingSetting {
        FailingSetting {
            study: "stability".into(),
            scene: "shock-tube".into(),
            variant: variant.into(),
            particles: 400,
            axis: axis.into(),
            failure,
        }
    }

    /// Each chosen method appears once with its map's first failing setting per axis, a
    /// breakdown at the base, no failure on the range, or that no map covers it.
    #[test]
    fn the_chosen_methods_fail_where_the_maps_say() {
        let choices = [
            choice("shock-tube", "sph"),
            choice("shock-tube", "sph"),
            choice("shock-tube", "gspm"),
            choice("tnt-slab", "sph"),
        ];
        let refs: Vec<&MethodChoice> = choices.iter().collect();
        let settings = [
            failing(
                "sph",
                "C",
                AxisFailure::Swept {
                    lower: None,
                    upper: Some((0.8, "tangled-particles at t = 0.1".into())),
                    range: (0.05, 1.25),
                },
            ),
            failing(
                "sph",
                "h/dx",
                AxisFailure::Swept {
                    lower: Some((0.75, "negative-density at t = 0.02".into())),
                    upper: None,
                    range: (0.6, 4.0),
                },
            ),
            failing(
                "sph",
                "δ",
                AxisFailure::Swept {
                    lower: None,
                    upper: None,
                    range: (0.0, 0.9),
                },
            ),
            failing("gspm", "C", AxisFailure::AtBase("tangled-particles".into())),
        ];
        let refs_f: Vec<&FailingSetting> = settings.iter().collect();
        let md = failing_section(&refs, &refs_f);
        assert_eq!(md.matches("| shock-tube | `sph` |").count(), 1, "{md}");
        assert!(
            md.contains("| scene | method | map | C | h/dx | δ |"),
            "{md}"
        );
        assert!(
            md.contains("fails at C ≥ 0.8: tangled-particles at t = 0.1"),
            "{md}"
        );
        assert!(
            md.contains("fails at h/dx ≤ 0.75: negative-density at t = 0.02"),
            "{md}"
        );
        assert!(
            md.contains("no failure on the map's range (0 to 0.9)"),
            "{md}"
        );
        assert!(
            md.contains("**fails at the base setting**: tangled-particles"),
            "{md}"
        );
        assert!(
            md.contains("| tnt-slab | `sph` | not on a stability map |"),
            "{md}"
        );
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
