//! Writing what `gspm verify` found: one report per study (its body, gates and claims), the
//! index `README.md` with every gate and claim, and `summary.json`.

use super::catalog::StudyFile;
use super::studies::StudyResult;
use super::{
    BadCatalog, Catalog, CheckResult, EXIT_GATE_FAILED, RunSource, Verdict, VerifyOutcome,
    evaluate_from,
};
use crate::report::table;
use crate::run::owned_dir::{Command, OwnedDir};
use crate::run::provenance::BUILD;
use std::path::Path;
use std::time::Instant;

/// The command and version every report names.
struct Provenance {
    command: String,
    version: &'static str,
}

/// A markdown table of gates (`label` = [`Verdict::text`]) or claims ([`Verdict::claim_text`]).
fn checks_table(checks: &[&CheckResult], label: fn(Verdict) -> &'static str) -> String {
    let rows: Vec<Vec<String>> = checks
        .iter()
        .map(|c| {
            vec![
                format!("`{}`", c.metric),
                c.value
                    .map(|v| format!("{v:.4e}"))
                    .unwrap_or_else(|| "NaN".into()),
                c.limit_text.clone(),
                label(c.verdict).into(),
                c.reason.clone(),
            ]
        })
        .collect();
    table(&["metric", "value", "limit", "result", "reason"], &rows)
}

/// One study's report: its title and provenance, its body, its gates and its claims.
fn study_report(
    study: &StudyFile,
    result: &StudyResult,
    gates: &[&CheckResult],
    claims: &[&CheckResult],
    p: &Provenance,
) -> String {
    let mut md = format!("# {}\n\n", study.study.title);
    md.push_str(&format!(
        "Study `{}` of the catalog (`{}`), written by `{}` (gspm {}).\n\n",
        study.study.name,
        study
            .file
            .file_name()
            .map(|f| f.to_string_lossy().to_string())
            .unwrap_or_default(),
        p.command,
        p.version
    ));
    md.push_str(&BUILD.markdown_line());
    md.push_str(&longer_paragraph(&study.study.longer));
    md.push_str(&extends_paragraph(study));
    md.push_str(&result.markdown);
    md.push_str(&format!(
        "\n## Gates\n\nA gate failing makes `gspm verify` exit {EXIT_GATE_FAILED}.\n\n"
    ));
    md.push_str(&checks_table(gates, Verdict::text));
    if !claims.is_empty() {
        md.push_str("\n## Claims of the paper\n\nReported as found; a claim that does not hold is a result, not a defect of the harness. A claim on a metric with a 95 % interval holds only if the whole interval satisfies it; an interval that straddles the limit is *not established*.\n\n");
        md.push_str(&checks_table(claims, Verdict::claim_text));
    }
    md
}

/// The paragraph naming the extended catalog's studies that run this one over a longer
/// refinement (empty if none): every statement of this report rests on this catalog's runs.
fn longer_paragraph(longer: &[String]) -> String {
    if longer.is_empty() {
        return String::new();
    }
    let names: Vec<String> = longer
        .iter()
        .map(|n| format!("`{n}` (`reports/extended/{n}.md`)"))
        .collect();
    format!(
        "The extended catalog runs this study over a longer refinement: {}, written by \
         `gspm verify --catalog verification/extended --out reports/extended`. No statement of \
         this report rests on an extended run: each covers only the runs it names here.\n\n",
        names.join(", ")
    )
}

/// The paragraph naming the study this one extends and the parameters it changes (empty if it
/// extends none).
fn extends_paragraph(study: &StudyFile) -> String {
    let Some(base) = &study.base else {
        return String::new();
    };
    let changed: Vec<String> = study
        .parameters
        .iter()
        .filter(|(k, v)| base.parameters.get(*k) != Some(*v))
        .map(|(k, _)| format!("`{k}`"))
        .collect();
    format!(
        "This study is the default catalog's `{}` (`verification/{}.toml`, its gates and claims \
         included) with these parameters changed: {}.\n\n",
        base.study.name,
        study.study.extends.as_deref().unwrap_or_default(),
        changed.join(", ")
    )
}

/// The index's row of one study.
fn index_row(
    study: &StudyFile,
    gates: &[&CheckResult],
    claims: &[&CheckResult],
    seconds: f64,
) -> Vec<String> {
    let name = &study.study.name;
    let passed = |c: &[&CheckResult]| c.iter().filter(|g| g.passed).count();
    let counts = super::index_summary::ClaimCounts::of(claims.iter().copied());
    vec![
        study.study.title.clone(),
        format!("[{name}.md]({name}.md)"),
        format!("{}/{}", passed(gates), gates.len()),
        format!(
            "{} / {} / {}",
            counts.holds, counts.does_not_hold, counts.not_established
        ),
        format!("{seconds:.1}"),
    ]
}

/// The index's header: one row per study.
const INDEX_HEADER: [&str; 5] = [
    "study",
    "report",
    "gates passed",
    "claims: holds / does not hold / not established",
    "seconds",
];

/// `summary.json`: every gate and claim, whether all gates passed, the mode.
fn summary_json(outcome: &VerifyOutcome, quick: bool) -> serde_json::Value {
    let rows = |checks: &[CheckResult]| {
        checks
            .iter()
            .map(|g| {
                serde_json::json!({
                    "study": g.study, "metric": g.metric, "value": g.value, "limit": g.limit, "passed": g.passed,
                    "verdict": g.verdict,
                })
            })
            .collect::<Vec<_>>()
    };
    serde_json::json!({
        "gates": rows(&outcome.gates),
        "claims": rows(&outcome.claims),
        "all_passed": outcome.all_passed,
        "quick": quick,
        "gspm": BUILD.to_value(),
    })
}

/// The checks of the study `name`.
fn of_study<'a>(checks: &'a [CheckResult], name: &str) -> Vec<&'a CheckResult> {
    checks.iter().filter(|g| g.study == name).collect()
}

/// Run a loaded catalog and write `out/*.md`, `out/*.svg`, `out/summary.json` as one set
/// ([`OwnedDir::commit`]: an earlier verify's files that this one does not write are removed;
/// a file verify did not write is never overwritten).
pub fn run(quick: bool, out: &Path, catalog: &Catalog) -> anyhow::Result<VerifyOutcome> {
    run_with_flags(quick, out, catalog, "")
}

/// [`run`] for a command line with `flags` besides `--quick` (such as `--catalog DIR --out
/// DIR`, each with its leading space), which the reports name so that they can be reproduced.
pub fn run_with_flags(
    quick: bool,
    out: &Path,
    catalog: &Catalog,
    flags: &str,
) -> anyhow::Result<VerifyOutcome> {
    run_from(quick, out, catalog, flags, &RunSource::Memory)
}

/// [`run_with_flags`] with the runs taken from `source` (the reports are the same whichever
/// it is, timings aside, so they do not name it).
pub fn run_from(
    quick: bool,
    out: &Path,
    catalog: &Catalog,
    flags: &str,
    source: &RunSource,
) -> anyhow::Result<VerifyOutcome> {
    let start = Instant::now();
    let outcome = evaluate_from(catalog, quick, source).map_err(|e| BadCatalog(e.to_string()))?;
    let p = Provenance {
        command: format!(
            "cargo run --release -- verify{}{flags}",
            if quick { " --quick" } else { "" }
        ),
        version: env!("CARGO_PKG_VERSION"),
    };
    let mut index = format!(
        "# gspm verification reports\n\nWritten by `{}` (gspm {}{}). Every number below is \
         recomputed by that command; each report says how to reproduce its figures one by one.\n\n",
        p.command,
        p.version,
        if quick { ", quick catalog" } else { "" }
    );
    index.push_str(&BUILD.markdown_line());
    index.push_str(&super::index_summary::findings(&outcome));
    index.push_str("\n## Studies\n\n");
    let mut files: Vec<(String, Vec<u8>)> = Vec::new();
    let mut index_rows = Vec::new();
    let studies = catalog.studies.iter().map(|s| &s.file);
    for (study, ((name, result), (_, seconds))) in
        studies.zip(outcome.results.iter().zip(&outcome.study_seconds))
    {
        let (gates, claims) = (
            of_study(&outcome.gates, name),
            of_study(&outcome.claims, name),
        );
        let md = study_report(study, result, &gates, &claims, &p);
        files.push((format!("{name}.md"), md.into_bytes()));
        for (file, svg) in &result.charts {
            files.push((file.clone(), svg.as_bytes().to_vec()));
        }
        index_rows.push(index_row(study, &gates, &claims, *seconds));
    }
    index.push_str(&table(&INDEX_HEADER, &index_rows));
    let all =
        |checks: &[CheckResult], label| checks_table(&checks.iter().collect::<Vec<_>>(), label);
    index.push_str("\n## Every gate\n\n");
    index.push_str(&all(&outcome.gates, Verdict::text));
    index.push_str("\n## Every claim of the paper\n\n");
    index.push_str(&all(&outcome.claims, Verdict::claim_text));
    index.push_str(&format!(
        "\nWhole run: {:.1} s wall on this machine.\n",
        start.elapsed().as_secs_f64()
    ));
    files.push(("README.md".into(), index.into_bytes()));
    let summary = summary_json(&outcome, quick);
    files.push((
        "summary.json".into(),
        (serde_json::to_string_pretty(&summary)? + "\n").into_bytes(),
    ));
    OwnedDir::new(out, Command::Verify).commit(&files)?;
    for g in outcome.gates.iter().filter(|g| !g.passed) {
        eprintln!(
            "verify: gate FAILED: {} {} = {:?} (limit {})",
            g.study, g.metric, g.value, g.limit_text
        );
    }
    Ok(outcome)
}
