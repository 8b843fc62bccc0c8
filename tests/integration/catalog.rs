//! The quick catalog as the accuracy gate, and golden snapshots of every study's summary.

use gspm::verify::catalog::default_dir;
use gspm::verify::{VerifyOutcome, evaluate_catalog};
use std::sync::OnceLock;

/// The quick catalog, evaluated once for all tests of this module.
fn quick() -> &'static VerifyOutcome {
    static OUTCOME: OnceLock<VerifyOutcome> = OnceLock::new();
    OUTCOME.get_or_init(|| {
        evaluate_catalog(&default_dir(), true).expect("the committed catalog is valid")
    })
}

#[test]
fn every_quick_gate_passes() {
    let failed: Vec<String> = quick()
        .gates
        .iter()
        .filter(|g| !g.passed)
        .map(|g| {
            format!(
                "{} / {} = {:?} (limit {}): {}",
                g.study, g.metric, g.value, g.limit_text, g.reason
            )
        })
        .collect();
    assert!(failed.is_empty(), "failed gates:\n{}", failed.join("\n"));
    assert!(quick().gates.len() >= 10, "the catalog lost its gates");
}

#[test]
fn claims_are_evaluated_not_dropped() {
    // every claim of the catalog yields a value (a claim naming a missing metric is an error)
    assert!(quick().claims.iter().all(|c| !c.metric.is_empty()));
    assert!(quick().claims.len() >= 10);
}

#[test]
fn golden_study_summaries() {
    for (name, result) in &quick().results {
        insta::with_settings!({
            snapshot_path => "../../golden",
            prepend_module_to_snapshot => false,
            omit_expression => true,
        }, {
            insta::assert_json_snapshot!(format!("{name}-quick"), result.golden);
        });
    }
}

#[test]
fn every_chart_axis_states_its_units() {
    use gspm::report::plot::unit_of;
    let axes: Vec<_> = quick()
        .results
        .iter()
        .flat_map(|(name, r)| r.axes.iter().map(move |a| (name, a)))
        .collect();
    let missing: Vec<String> = axes
        .iter()
        .flat_map(|(name, a)| {
            [("x", &a.x_label), ("y", &a.y_label)]
                .into_iter()
                .filter(|(_, l)| unit_of(l).is_none())
                .map(move |(which, l)| format!("{name} {}: {which} axis {l:?}", a.file))
        })
        .collect();
    assert!(
        missing.is_empty(),
        "axes without a ' (unit)' at the end:\n{}",
        missing.join("\n")
    );
    // Every study that draws charts is scanned: the catalog draws dozens of them.
    assert!(axes.len() >= 20, "only {} charts scanned", axes.len());
}

/// The extended catalog (`verification/extended/`, what the default one leaves out for cost)
/// runs in quick mode too: its gates pass and its summaries are snapshotted beside the rest.
#[test]
fn the_extended_catalog_passes_in_quick_mode() {
    let extended = evaluate_catalog(&default_dir().join("extended"), true)
        .expect("the committed extended catalog is valid");
    assert!(
        !extended.gates.is_empty(),
        "the extended catalog lost its gates"
    );
    let failed: Vec<&str> = extended
        .gates
        .iter()
        .filter(|g| !g.passed)
        .map(|g| g.metric.as_str())
        .collect();
    assert!(failed.is_empty(), "failed gates: {failed:?}");
    for (name, result) in &extended.results {
        insta::with_settings!({
            snapshot_path => "../../golden",
            prepend_module_to_snapshot => false,
            omit_expression => true,
        }, {
            insta::assert_json_snapshot!(format!("{name}-quick"), result.golden);
        });
    }
}
