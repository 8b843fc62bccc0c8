//! The section every report ends with (before its gates): each method's runs that broke down,
//! with their setting and cause, whatever the study's own tables show (issue 29, item 6: no
//! failure left out). Built from the study's declared runs ([`StudyRuns::failed`]).

use crate::pipeline::{FailedRun, StudyRuns};
use crate::report::sci;
use std::collections::BTreeMap;

/// Above this many failures the list is folded (`<details>`), so that the report's own
/// sections stay in view.
const FOLD_ABOVE: usize = 12;

/// The distinct values of `f` over `fs`, in first-seen order, joined by `, `.
fn distinct(fs: &[&FailedRun], f: impl Fn(&FailedRun) -> String) -> String {
    let mut seen: Vec<String> = Vec::new();
    for x in fs {
        let v = f(x);
        if !seen.contains(&v) {
            seen.push(v);
        }
    }
    seen.join(", ")
}

/// One method's failures on one problem with one cause: their count, particle counts, step
/// rules and the range of times they broke down at.
fn group(problem: &str, cause: &str, fs: &[&FailedRun]) -> String {
    let times: Vec<f64> = fs.iter().filter_map(|f| f.time).collect();
    let when = match (
        times.iter().copied().reduce(f64::min),
        times.iter().copied().reduce(f64::max),
    ) {
        (Some(a), Some(b)) if a == b => format!(", at t = {}", sci(a)),
        (Some(a), Some(b)) => format!(", at t = {} to {}", sci(a), sci(b)),
        _ => String::new(),
    };
    format!(
        "{problem}, {cause} x{} (N = {}; {}{when})",
        fs.len(),
        distinct(fs, |f| f.description.particles.to_string()),
        distinct(fs, |f| f.description.step.clone()),
    )
}

/// The section for the study whose runs are `runs`: per method, its failed runs; a line saying
/// none failed when none did.
pub fn section(runs: &StudyRuns) -> String {
    let failed = runs.failed();
    let mut out = String::from(
        "\n## Runs that broke down\n\nEvery run this study declared that did not reach its end, by method, problem \
         and cause, with the particle counts, step rules and simulated times at which they broke down (the rest \
         of each run's settings, such as h/dx or a seed: `gspm verify --plan`).\n\n",
    );
    if failed.is_empty() {
        out.push_str("None: every declared run reached its end.\n");
        return out;
    }
    let mut by_method: BTreeMap<&str, Vec<&FailedRun>> = BTreeMap::new();
    for f in &failed {
        by_method.entry(&f.description.method).or_default().push(f);
    }
    let body: String = by_method
        .iter()
        .map(|(method, fs)| {
            let mut groups: BTreeMap<(&str, &str), Vec<&FailedRun>> = BTreeMap::new();
            for f in fs {
                groups
                    .entry((&f.description.problem, &f.cause))
                    .or_default()
                    .push(f);
            }
            let items: Vec<String> = groups
                .iter()
                .map(|((problem, cause), g)| group(problem, cause, g))
                .collect();
            format!("- `{method}` ({} runs): {}.\n", fs.len(), items.join("; "))
        })
        .collect();
    if failed.len() > FOLD_ABOVE {
        out.push_str(&format!(
            "<details><summary>{} runs of {} methods broke down</summary>\n\n{body}\n</details>\n",
            failed.len(),
            by_method.len()
        ));
    } else {
        out.push_str(&body);
    }
    out
}
