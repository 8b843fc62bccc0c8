//! `gspm verify` on malformed or inconsistent catalogs: exit 2, the file, line and key named,
//! nothing written.

use std::fs;
use std::path::PathBuf;
use std::process::Command;

struct Scratch(PathBuf);

impl Scratch {
    fn new(tag: &str) -> Self {
        let dir = std::env::temp_dir().join(format!("gspm-verify-{tag}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(dir.join("catalog")).unwrap();
        Self(dir)
    }

    fn study(&self, text: &str) {
        fs::write(self.0.join("catalog").join("bad.toml"), text).unwrap();
    }

    /// Run verify on this catalog; (exit code, stderr).
    fn verify(&self) -> (i32, String) {
        let out = Command::new(env!("CARGO_BIN_EXE_gspm"))
            .args(["verify", "--quick", "--catalog"])
            .arg(self.0.join("catalog"))
            .arg("--out")
            .arg(self.0.join("out"))
            .output()
            .unwrap();
        (
            out.status.code().unwrap_or(-1),
            String::from_utf8_lossy(&out.stderr).into_owned(),
        )
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = fs::remove_dir_all(&self.0);
    }
}

const HEADER: &str = "[study]\nname = \"bad\"\nkind = \"operators\"\ntitle = \"t\"\n";

fn expect_bad(tag: &str, text: &str, needles: &[&str]) {
    let s = Scratch::new(tag);
    s.study(text);
    let (code, stderr) = s.verify();
    assert_eq!(code, 2, "{tag}: exit code, stderr:\n{stderr}");
    assert!(!stderr.contains("panicked"), "{tag}: panic:\n{stderr}");
    assert!(
        stderr.contains("bad.toml"),
        "{tag}: the file is not named:\n{stderr}"
    );
    for needle in needles {
        assert!(
            stderr.contains(needle),
            "{tag}: '{needle}' missing from:\n{stderr}"
        );
    }
    assert!(
        !s.0.join("out").exists(),
        "{tag}: an output folder was left behind"
    );
}

#[test]
fn unknown_parameter_key_names_line_and_key() {
    expect_bad(
        "key",
        &format!("{HEADER}\n[parameters]\nresolutions = [20, 40]\nbogus = 3\n"),
        &["line 8", "bogus"],
    );
}

#[test]
fn unknown_top_level_table() {
    expect_bad(
        "table",
        &format!("{HEADER}\n[parametres]\nresolutions = [20, 40]\n"),
        &["parametres"],
    );
}

#[test]
fn malformed_toml() {
    expect_bad("syntax", &format!("{HEADER}\n[parameters\n"), &["line"]);
}

#[test]
fn unknown_study_kind() {
    expect_bad(
        "kind",
        "[study]\nname = \"bad\"\nkind = \"nonsense\"\ntitle = \"t\"\n",
        &["nonsense", "operators"],
    );
}

#[test]
fn fewer_than_two_resolutions_for_an_order() {
    expect_bad(
        "res",
        &format!("{HEADER}\n[parameters]\nresolutions = [20]\n"),
        &["resolutions", "two"],
    );
    expect_bad(
        "quickres",
        &format!("{HEADER}\n[parameters]\nresolutions = [20, 40]\n[quick]\nresolutions = [40]\n"),
        &["[quick]", "resolutions"],
    );
}

#[test]
fn gate_naming_a_missing_metric() {
    let text = format!(
        "{HEADER}\n[parameters]\nresolutions = [20, 40]\n\n[[gate]]\nmetric = \"no.such.metric\"\nmax = 1.0\nreason = \"r\"\n"
    );
    expect_bad("metric", &text, &["no.such.metric"]);
}

#[test]
fn a_misspelt_metric_is_refused_at_load_with_the_closest_declared_names() {
    let text = format!(
        "{HEADER}\n[parameters]\nresolutions = [20, 40]\n\n[[gate]]\nmetric = \"sph.uniform.linear_fx_linf\"\nmax = 1.0\nreason = \"r\"\n\n[[claim]]\nmetric = \"cspm.uniform.linear_fx_lin\"\nmax = 1.0\nreason = \"r\"\n"
    );
    expect_bad(
        "closest",
        &text,
        &[
            "[[claim]] #1 names metric 'cspm.uniform.linear_fx_lin'",
            "does not declare with its [parameters]",
            "the closest it declares: 'cspm.uniform.linear_fx_linf'",
        ],
    );
}

#[test]
fn a_reason_quoting_an_undeclared_metric_is_refused_at_load() {
    let text = format!(
        "{HEADER}\n[parameters]\nresolutions = [20, 40]\n\n[[gate]]\nmetric = \"sph.uniform.linear_fx_linf\"\nmax = 1.0\nreason = \"against {{sph.graded.linear_fx_linf}} and {{sph.nowhere}}\"\n"
    );
    expect_bad(
        "quoted",
        &text,
        &["the reason of [[gate]] #1 on 'sph.uniform.linear_fx_linf' quotes metric 'sph.nowhere'"],
    );
}

/// A gate on a metric that the study does not declare fails when the catalog loads: before
/// any of the study's runs starts (a shock tube's take minutes), not after they ran.
#[test]
fn a_missing_metric_fails_before_any_run() {
    let s = Scratch::new("before-runs");
    s.study(
        "[study]\nname = \"bad\"\nkind = \"shock-tube\"\ntitle = \"t\"\n\n[parameters]\nrefinement = [1, 2, 4, 8, 16, 32]\n\n[[gate]]\nmetric = \"sph.l1.rh\"\nmax = 1.0\nreason = \"r\"\n",
    );
    let started = std::time::Instant::now();
    let (code, stderr) = s.verify();
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains("metric 'sph.l1.rh'") && stderr.contains("'sph.l1.rho'"),
        "{stderr}"
    );
    assert!(
        !stderr.contains("runs declared"),
        "the runs were planned:\n{stderr}"
    );
    assert!(started.elapsed().as_secs_f64() < 10.0, "it ran: {stderr}");
    assert!(!s.0.join("out").exists());
}

#[test]
fn gate_without_limits() {
    let text = format!("{HEADER}\n[[gate]]\nmetric = \"x\"\nreason = \"r\"\n");
    expect_bad("limits", &text, &["neither min nor max"]);
}

#[test]
fn gate_with_unknown_key() {
    let text =
        format!("{HEADER}\n[[gate]]\nmetric = \"x\"\nmax = 1.0\nreason = \"r\"\nmaximum = 2\n");
    expect_bad("gatekey", &text, &["maximum"]);
}

#[test]
fn failing_gate_writes_reports_and_exits_1() {
    let s = Scratch::new("fail");
    s.study(&format!(
        "{HEADER}\n[parameters]\nresolutions = [20, 40]\n\n[[gate]]\nmetric = \"cspm.uniform.linear_fx_linf\"\nmin = 1.0\nreason = \"deliberately impossible\"\n"
    ));
    let (code, stderr) = s.verify();
    assert_eq!(code, 1, "stderr:\n{stderr}");
    let summary: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(s.0.join("out/summary.json")).unwrap()).unwrap();
    assert_eq!(summary["gates"][0]["passed"], false);
    assert!(s.0.join("out/bad.md").exists() && s.0.join("out/README.md").exists());
    let report = fs::read_to_string(s.0.join("out/bad.md")).unwrap();
    assert!(report.contains("**FAIL**"));
    // the reports name the command that wrote them, the catalog and the folder included
    let command = format!(
        "`cargo run --release -- verify --quick --catalog {} --out {}`",
        s.0.join("catalog").display(),
        s.0.join("out").display()
    );
    for file in ["out/bad.md", "out/README.md"] {
        let text = fs::read_to_string(s.0.join(file)).unwrap();
        assert!(text.contains(&command), "{file} does not name {command}");
    }
}

/// A catalog that checks nothing must not pass (issue 12, item 1).
#[test]
fn a_catalog_without_study_files_is_bad_input() {
    let s = Scratch::new("empty");
    let (code, stderr) = s.verify();
    assert_eq!(code, 2, "stderr:\n{stderr}");
    assert!(
        stderr.contains("no study files") && stderr.contains("checks nothing"),
        "{stderr}"
    );
    assert!(
        !s.0.join("out").exists(),
        "an output folder was left behind"
    );
}

#[test]
fn a_study_without_gates_or_claims_is_bad_input() {
    expect_bad(
        "nochecks",
        &format!("{HEADER}\n[parameters]\nresolutions = [20, 40]\n"),
        &["neither a [[gate]] nor a [[claim]]"],
    );
}

#[test]
fn a_study_whose_every_check_is_full_only_fails_in_quick_mode() {
    let text = format!(
        "{HEADER}\n[parameters]\nresolutions = [20, 40]\n\n[[gate]]\nmetric = \"cspm.uniform.linear_fx_linf\"\nmax = 1.0\nreason = \"r\"\nquick = false\n"
    );
    expect_bad(
        "fullonly",
        &text,
        &["no gate or claim that applies in quick mode"],
    );
}

/// `gspm verify ARGS` on the committed catalog; (exit code, stdout, stderr).
fn verify_committed(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_gspm"))
        .current_dir(std::env::temp_dir())
        .arg("verify")
        .arg("--catalog")
        .arg(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("verification"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn list_prints_each_study_and_its_declared_metrics_running_nothing() {
    let (code, stdout, stderr) = verify_committed(&["--list", "--study", "peers,operators"]);
    assert_eq!(code, 0, "{stderr}");
    assert!(!stderr.contains("runs declared"), "it planned: {stderr}");
    assert!(
        stdout.starts_with("2 studies, metrics as declared"),
        "{stdout}"
    );
    assert!(stdout.contains("\noperators (operators): "), "{stdout}");
    assert!(stdout.contains("\npeers (peers): "), "{stdout}");
    let marked = |mark: &str, name: &str| {
        stdout
            .lines()
            .any(|l| l.starts_with(&format!("  {mark} ")) && l.ends_with(&format!(" {name}")))
    };
    assert!(marked("gate", "n400.book_vs_raw.dv"), "{stdout}");
    assert!(marked("claim", "n400.book_over_run.l1.rho"), "{stdout}");
    assert!(marked("gate", "cspm.graded.linear_fx_linf"), "{stdout}");
    // an order's interval is declared beside it, written only when there is a fit
    assert!(
        stdout
            .lines()
            .any(|l| l.ends_with("? sph.uniform.interior.f.order.ci_low")),
        "{stdout}"
    );

    let (code, stdout, stderr) =
        verify_committed(&["--list", "--quick", "--study", "peers", "--json"]);
    assert_eq!(code, 0, "{stderr}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(v["quick"], true);
    let studies = v["studies"].as_array().unwrap();
    assert_eq!(studies.len(), 1);
    assert_eq!(studies[0]["kind"], "peers");
    let metrics = studies[0]["metrics"].as_array().unwrap();
    assert!(metrics.iter().any(|m| m["gated"] == true));
    assert!(metrics.iter().all(|m| m["presence"] == "always"));

    // --list runs nothing, so it takes no output folder
    let (code, _, stderr) = verify_committed(&["--list", "--out", "x"]);
    assert_eq!(code, 2, "{stderr}");
}

/// The toro-refinement study's eta sweep (issue 29, item 4) refuses what cannot check the
/// catalog's eta: a variant without adaptive h, a list without the variant's own eta, a
/// repeated or non-positive eta, fewer than two resolutions.
#[test]
fn an_eta_sweep_that_cannot_check_the_choice_is_bad_input() {
    let toro = |params: &str| {
        format!(
            "[study]\nname = \"bad\"\nkind = \"toro-refinement\"\ntitle = \"t\"\n\n[parameters]\ntests = [1]\nper_unit = [50, 100]\nmethods = [\"sph\"]\n{params}\n[[claim]]\nmetric = \"toro-1.sph.converges.rho\"\nmin = 1\nreason = \"r\"\n"
        )
    };
    let sweep = |values: &str, variants: &str, per_unit: &str| {
        toro(&format!(
            "eta_values = {values}\neta_variants = {variants}\neta_per_unit = {per_unit}\n"
        ))
    };
    let cases: [(&str, &str, &str, &str, &[&str]); 5] = [
        (
            "eta-fixed-h",
            "[1.0, 1.2]",
            "[\"sph\"]",
            "[50, 100]",
            &["eta_variants", "'sph'", "no adaptive h"],
        ),
        (
            "eta-own",
            "[1.2, 1.5]",
            "[\"sph+grad-h\"]",
            "[50, 100]",
            &["eta_values", "[1.2, 1.5]", "sph+grad-h"],
        ),
        (
            "eta-repeated",
            "[1.0, 1.0]",
            "[\"sph+grad-h\"]",
            "[50, 100]",
            &["eta_values", "distinct", "[1.0, 1.0]"],
        ),
        (
            "eta-negative",
            "[1.0, -1.2]",
            "[\"sph+grad-h\"]",
            "[50, 100]",
            &["eta_values", "-1.2"],
        ),
        (
            "eta-one-resolution",
            "[1.0, 1.2]",
            "[\"sph+grad-h\"]",
            "[50]",
            &["eta_per_unit", "[50]"],
        ),
    ];
    for (tag, values, variants, per_unit, needles) in cases {
        expect_bad(tag, &sweep(values, variants, per_unit), needles);
    }
}

/// The toro-refinement study's h/dx sweep (issue 29, item 4) refuses what cannot check the TNT
/// candidate's h/dx: a variant with adaptive h, no value under test, a value under test or the
/// Toro scene's own 1.5 missing from the list, a repeated or non-positive h/dx, fewer than two
/// resolutions.
#[test]
fn an_h_ratio_sweep_that_cannot_check_the_choice_is_bad_input() {
    let sweep = |values: &str, choice: &str, variants: &str, per_unit: &str| {
        format!(
            "[study]\nname = \"bad\"\nkind = \"toro-refinement\"\ntitle = \"t\"\n\n[parameters]\ntests = [1]\nper_unit = [50, 100]\nmethods = [\"sph\"]\nh_ratio_values = {values}\n{choice}h_ratio_variants = {variants}\nh_ratio_per_unit = {per_unit}\n\n[[claim]]\nmetric = \"toro-1.sph.converges.rho\"\nmin = 1\nreason = \"r\"\n"
        )
    };
    let gcs = "[\"gspm-conservative+summation\"]";
    let two = "h_ratio_choice = 2.0\n";
    // tag, h_ratio_values, the h_ratio_choice line, h_ratio_variants, h_ratio_per_unit, needles
    type Case<'a> = (&'a str, &'a str, &'a str, &'a str, &'a str, &'a [&'a str]);
    let cases: [Case; 7] = [
        (
            "h-adaptive",
            "[1.5, 2.0]",
            two,
            "[\"sph+grad-h\"]",
            "[50, 100]",
            &["h_ratio_variants", "'sph+grad-h'", "adaptive h"],
        ),
        (
            "h-no-choice",
            "[1.5, 2.0]",
            "",
            gcs,
            "[50, 100]",
            &["h_ratio_choice", "None"],
        ),
        (
            "h-bad-choice",
            "[1.5, 2.0]",
            "h_ratio_choice = -2.0\n",
            gcs,
            "[50, 100]",
            &["h_ratio_choice", "-2.0"],
        ),
        (
            "h-choice-missing",
            "[1.5, 3.0]",
            two,
            gcs,
            "[50, 100]",
            &["h_ratio_values", "[1.5, 3.0]", "h/dx, 2"],
        ),
        (
            "h-scene-missing",
            "[2.0, 3.0]",
            two,
            gcs,
            "[50, 100]",
            &["h_ratio_values", "[2.0, 3.0]", "1.5"],
        ),
        (
            "h-repeated",
            "[2.0, 2.0, 1.5]",
            two,
            gcs,
            "[50, 100]",
            &["h_ratio_values", "distinct", "[2.0, 2.0, 1.5]"],
        ),
        (
            "h-one-resolution",
            "[1.5, 2.0]",
            two,
            gcs,
            "[50]",
            &["h_ratio_per_unit", "[50]"],
        ),
    ];
    for (tag, values, choice, variants, per_unit, needles) in cases {
        expect_bad(tag, &sweep(values, choice, variants, per_unit), needles);
    }
}
