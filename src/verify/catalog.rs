//! The verification catalog: one TOML file per study in `verification/`.
//!
//! ```toml
//! [study]
//! name = "discontinuous-function"   # also the report's file name
//! kind = "discontinuous-function"   # which study runner
//! title = "..."
//! longer = ["NAME-full"]              # the extended catalog's longer refinements of it
//! extends = "NAME"                    # (extended catalog) the default study ../NAME.toml,
//!                                     # whose parameters, quick table, gates and claims
//!                                     # this file's own go on top of
//!
//! [parameters]                        # the runner's parameters (unknown keys are errors)
//! [quick]                             # overrides of `parameters` for `gspm verify --quick`
//!
//! [[gate]]                            # a regression gate: failing it fails `gspm verify`
//! metric = "cspm.boundary.f.linf"
//! max = 0.05                          # or min = ...
//! reason = "why this limit"
//! quick = true                        # also checked in quick mode (default true)
//!
//! [[claim]]                           # a claim of the paper: reported pass/fail, never fatal
//! metric = "..."                      # same keys as a gate
//! ```
//!
//! A metric `m` that the study records with a 95 % interval (`m.ci_low`, `m.ci_high`, as an
//! observed order is) is judged on its interval: the check holds only if the whole interval
//! satisfies the limits, fails if none of it does, and is *not established* if the interval
//! straddles a limit ([`Verdict`], by the interval rule of [`crate::evaluation::verdict`]). A
//! reason may quote a metric as `{name}` (see [`Check::reason_text`]), so that it never states
//! a number typed in by hand.
//!
//! Errors name the file and, from the TOML parser, the line and key. Every `*.toml` of the
//! folder is read, at most [`MAX_STUDY_FILE_BYTES`] of it ([`load`]); a study's name is
//! checked by [`check_name`].

pub use crate::evaluation::verdict::{Limits, Verdict};
use crate::run::bounded_read::{BoundedReadError, read_bounded_text};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// A check on one metric: `value <= max` and/or `value >= min`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Check {
    /// The metric's name in the study's results.
    pub metric: String,
    /// Upper limit.
    pub max: Option<f64>,
    /// Lower limit.
    pub min: Option<f64>,
    /// Why this limit (shown in the report).
    pub reason: String,
    /// Also checked by `--quick`.
    #[serde(default = "yes")]
    pub quick: bool,
}

fn yes() -> bool {
    true
}

impl Check {
    /// The check's limits.
    pub fn limits(&self) -> Limits {
        Limits {
            min: self.min,
            max: self.max,
        }
    }

    /// The verdict on `value` with its 95 % interval `ci`, if it has one, by the interval
    /// rule ([`Limits::verdict`]).
    pub fn verdict(&self, value: f64, ci: Option<(f64, f64)>) -> Verdict {
        self.limits().verdict(value, ci)
    }

    /// The reason with every `{name}` replaced by the metric `name` (to 4 significant digits):
    /// a reason quotes what was measured rather than a number typed in. A name the study
    /// does not produce is an error naming it.
    pub fn reason_text(&self, metrics: &BTreeMap<String, f64>) -> Result<String, String> {
        let mut out = String::new();
        let mut rest = self.reason.as_str();
        while let Some(start) = rest.find('{') {
            out.push_str(&rest[..start]);
            let tail = &rest[start + 1..];
            let end = tail
                .find('}')
                .ok_or_else(|| format!("reason of '{}' has an unclosed '{{'", self.metric))?;
            let name = &tail[..end];
            let value = metrics.get(name).ok_or_else(|| {
                format!(
                    "the reason of '{}' quotes metric '{name}', which the study does not produce",
                    self.metric
                )
            })?;
            out.push_str(&crate::report::sci(*value));
            rest = &tail[end + 1..];
        }
        out.push_str(rest);
        Ok(out)
    }

    /// Whether `value` satisfies the limits (NaN never does; [`Limits::passes`]).
    pub fn passes(&self, value: f64) -> bool {
        self.limits().passes(value)
    }

    /// The limit as text, e.g. `<= 0.05` ([`Limits::text`]).
    pub fn limit_text(&self) -> String {
        self.limits().text()
    }

    /// The limit as a number for `summary.json` (the bound that applies).
    pub fn limit_value(&self) -> f64 {
        self.limits().value()
    }
}

/// The `[study]` table.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudyHeader {
    /// Name (and report file stem).
    pub name: String,
    /// Runner.
    pub kind: String,
    /// Title of the report.
    pub title: String,
    /// The extended catalog's studies (`verification/extended/NAME.toml`) that run this one
    /// over a longer refinement: the report names them, and says that none of its own
    /// statements rests on their runs (issue 32, rule 2).
    #[serde(default)]
    pub longer: Vec<String>,
    /// The study of the parent folder's catalog (`../NAME.toml`) that this file extends: its
    /// kind, parameters, quick overrides, gates and claims are this file's, with this file's
    /// parameters and quick overrides on top and its gates and claims added. An extended
    /// catalog's long refinement of a default study is such a file ([`resolve_extends`]).
    #[serde(default)]
    pub extends: Option<String>,
}

/// One study file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudyFile {
    /// Header.
    pub study: StudyHeader,
    /// Parameters for the runner.
    #[serde(default)]
    pub parameters: toml::Table,
    /// Overrides in quick mode.
    #[serde(default)]
    pub quick: toml::Table,
    /// Gates.
    #[serde(default, rename = "gate")]
    pub gates: Vec<Check>,
    /// Claims of the paper.
    #[serde(default, rename = "claim")]
    pub claims: Vec<Check>,
    /// Where it was read from.
    #[serde(skip)]
    pub file: PathBuf,
    /// The file's text as read (the study's parameters are typed from it, with their lines).
    #[serde(skip)]
    pub text: String,
    /// The study this one extends, as read ([`StudyHeader::extends`]).
    #[serde(skip)]
    pub base: Option<Box<StudyFile>>,
}

impl StudyFile {
    /// Parameters with the quick overrides applied when `quick`.
    pub fn effective_parameters(&self, quick: bool) -> toml::Table {
        let mut p = self.parameters.clone();
        if quick {
            for (k, v) in &self.quick {
                p.insert(k.clone(), v.clone());
            }
        }
        p
    }
}

/// A catalog file that cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum CatalogError {
    /// The folder or a file could not be read.
    #[error("{path}: {source}")]
    Io {
        /// The path.
        path: PathBuf,
        /// The error.
        source: std::io::Error,
    },
    /// A file is not valid TOML or has unknown or missing keys.
    #[error("{path}: {message}")]
    Malformed {
        /// The file.
        path: PathBuf,
        /// The parser's message (with line and key).
        message: String,
    },
    /// The folder holds no study file: a catalog that checks nothing cannot pass.
    #[error("{}: no study files (*.toml) here; a catalog that checks nothing cannot pass", dir.display())]
    Empty {
        /// The folder.
        dir: PathBuf,
    },
    /// A study file that was not read (missing, dangling, not a regular file, too large).
    #[error(transparent)]
    Read(#[from] BoundedReadError),
    /// A file is well formed but inconsistent.
    #[error("{path}: {message}")]
    Inconsistent {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
}

/// The largest study file read (1 MiB): the largest committed one is about 15 KB.
pub const MAX_STUDY_FILE_BYTES: u64 = 1 << 20;

/// Study names that would collide with the files `gspm verify` writes beside the reports
/// (`README.md`, the index, and `summary.json`), compared without regard to case.
pub const RESERVED_NAMES: [&str; 2] = ["README", "summary"];

/// Read every `*.toml` directly in `dir`, sorted by file name. An entry that cannot be read
/// (a dangling symlink, a folder or device named `*.toml`, a file without permission) is an
/// error naming it, never skipped: a skipped study would turn a failing catalog into a
/// passing one. Study names are checked ([`check_name`]) and must be unique.
pub fn load(dir: &Path) -> Result<Vec<StudyFile>, CatalogError> {
    let files = study_paths(dir)?;
    if files.is_empty() {
        return Err(CatalogError::Empty {
            dir: dir.to_path_buf(),
        });
    }
    let studies = files
        .iter()
        .map(|f| load_file(f).and_then(|s| resolve_extends(dir, s)))
        .collect::<Result<Vec<_>, _>>()?;
    check_unique(&studies)?;
    Ok(studies)
}

/// A study file with its `extends` resolved: the base `NAME.toml` is read from the folder
/// above `dir` (bounded, as every study file; its name is checked, so it cannot leave that
/// folder), must be of the same kind and extend nothing itself. The result carries the base's
/// parameters, quick overrides, gates and claims, with this file's on top.
pub fn resolve_extends(dir: &Path, mut study: StudyFile) -> Result<StudyFile, CatalogError> {
    let Some(name) = study.study.extends.clone() else {
        return Ok(study);
    };
    let inconsistent = |message: String| CatalogError::Inconsistent {
        path: study.file.clone(),
        message,
    };
    check_name(&name).map_err(inconsistent)?;
    let base = load_file(&dir.join("..").join(format!("{name}.toml")))?;
    if let Some(further) = &base.study.extends {
        return Err(inconsistent(format!(
            "extends '{name}', which extends '{further}' in turn: a study extends a study \
             that extends nothing"
        )));
    }
    if base.study.kind != study.study.kind {
        return Err(inconsistent(format!(
            "is of kind '{}' but extends '{name}', of kind '{}': a study extends one of its own \
             kind",
            study.study.kind, base.study.kind
        )));
    }
    let on_top = |mut under: toml::Table, over: &toml::Table| {
        under.extend(over.iter().map(|(k, v)| (k.clone(), v.clone())));
        under
    };
    study.parameters = on_top(base.parameters.clone(), &study.parameters);
    study.quick = on_top(base.quick.clone(), &study.quick);
    study.gates = [base.gates.clone(), std::mem::take(&mut study.gates)].concat();
    study.claims = [base.claims.clone(), std::mem::take(&mut study.claims)].concat();
    study.base = Some(Box::new(base));
    Ok(study)
}

/// The `*.toml` entries of `dir`, of whatever type, sorted.
fn study_paths(dir: &Path) -> Result<Vec<PathBuf>, CatalogError> {
    let io = |source| CatalogError::Io {
        path: dir.to_path_buf(),
        source,
    };
    let mut files = Vec::new();
    for entry in std::fs::read_dir(dir).map_err(io)? {
        let path = entry.map_err(io)?.path();
        if path.extension().is_some_and(|x| x == "toml") {
            files.push(path);
        }
    }
    files.sort();
    Ok(files)
}

/// Two study files of one catalog with the same name (case-insensitively, as a
/// case-insensitive file system would see their reports) are an error naming both.
fn check_unique(studies: &[StudyFile]) -> Result<(), CatalogError> {
    let mut seen: BTreeMap<String, &StudyFile> = BTreeMap::new();
    for s in studies {
        if let Some(first) = seen.insert(s.study.name.to_ascii_lowercase(), s) {
            return Err(CatalogError::Inconsistent {
                path: s.file.clone(),
                message: format!(
                    "study name '{}' is also the name of {}: each study writes NAME.md, so \
                     names are unique within a catalog",
                    s.study.name,
                    first.file.display()
                ),
            });
        }
    }
    Ok(())
}

/// Why `name` cannot be a study's name, if it cannot: it becomes the report's file name
/// `NAME.md` (and the stem of its charts), so it is a plain name of ASCII letters, digits,
/// `-` and `_` that does not start with `-` (no path separator, no `.` or `..`, nothing
/// hidden or absolute), and not one of the [`RESERVED_NAMES`].
pub fn check_name(name: &str) -> Result<(), String> {
    let plain = |c: char| c.is_ascii_alphanumeric() || c == '-' || c == '_';
    if name.is_empty() {
        return Err("a study name is not empty".into());
    }
    if let Some(c) = name.chars().find(|&c| !plain(c)) {
        return Err(format!(
            "study name '{name}' holds '{c}': a study name becomes the report's file name \
             NAME.md, so it is made of ASCII letters, digits, '-' and '_' only"
        ));
    }
    if name.starts_with('-') {
        return Err(format!(
            "study name '{name}' starts with '-' (it would read as an option)"
        ));
    }
    if RESERVED_NAMES.iter().any(|r| r.eq_ignore_ascii_case(name)) {
        return Err(format!(
            "study name '{name}' is reserved: gspm verify writes README.md (the index) and \
             summary.json beside the reports"
        ));
    }
    Ok(())
}

/// Read one study file (a regular file of at most [`MAX_STUDY_FILE_BYTES`]).
pub fn load_file(path: &Path) -> Result<StudyFile, CatalogError> {
    let text = read_bounded_text(path, MAX_STUDY_FILE_BYTES, "a study file")?;
    let mut study: StudyFile = toml::from_str(&text).map_err(|e| CatalogError::Malformed {
        path: path.into(),
        message: e.to_string(),
    })?;
    study.file = path.to_path_buf();
    study.text = text;
    for name in std::iter::once(&study.study.name).chain(&study.study.longer) {
        check_name(name).map_err(|message| CatalogError::Inconsistent {
            path: path.into(),
            message,
        })?;
    }
    for check in study.gates.iter().chain(&study.claims) {
        if check.min.is_none() && check.max.is_none() {
            return Err(CatalogError::Inconsistent {
                path: path.into(),
                message: format!("check on '{}' has neither min nor max", check.metric),
            });
        }
    }
    Ok(study)
}

/// The catalog folder: `verification/` in the working directory, else the crate's own.
pub fn default_dir() -> PathBuf {
    let local = PathBuf::from("verification");
    if local.is_dir() {
        local
    } else {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("verification")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(min: Option<f64>, max: Option<f64>) -> Check {
        Check {
            metric: "m".into(),
            min,
            max,
            reason: "r".into(),
            quick: true,
        }
    }

    #[test]
    fn a_check_is_judged_by_the_interval_rule_of_its_limits() {
        // manufactured.md's SPH order with h ~ dx^1/2: 1.11 [0.49, 1.74] against >= 1
        let c = check(Some(1.0), None);
        assert_eq!(c.verdict(1.11, Some((0.49, 1.74))), Verdict::NotEstablished);
        assert_eq!(c.verdict(1.11, Some((1.02, 1.2))), Verdict::Pass);
        assert!(!c.passes(f64::NAN));
        assert_eq!(check(None, Some(0.05)).limit_text(), "<= 0.05");
    }

    #[test]
    fn a_reason_quotes_metrics_and_names_a_missing_one() {
        let mut c = check(Some(0.0), None);
        c.reason = "measured {a.b} against {c}".into();
        let metrics = BTreeMap::from([("a.b".to_string(), 1.121e-3), ("c".to_string(), 2.0)]);
        assert_eq!(
            c.reason_text(&metrics).unwrap(),
            "measured 1.121e-3 against 2.000e0"
        );
        c.reason = "a {nope} b".into();
        assert!(c.reason_text(&metrics).unwrap_err().contains("'nope'"));
        c.reason = "a {open".into();
        assert!(c.reason_text(&metrics).unwrap_err().contains("unclosed"));
    }

    /// A catalog folder `dir/extended` with `x.toml` (`extends = "base"`) and `dir/base.toml`.
    fn extending(base: &str, x: &str) -> (tempfile::TempDir, Result<Vec<StudyFile>, CatalogError>) {
        let dir = tempfile::tempdir().unwrap();
        std::fs::create_dir(dir.path().join("extended")).unwrap();
        std::fs::write(dir.path().join("base.toml"), base).unwrap();
        std::fs::write(dir.path().join("extended/x.toml"), x).unwrap();
        let loaded = load(&dir.path().join("extended"));
        (dir, loaded)
    }

    const BASE: &str = "[study]\nname = \"base\"\nkind = \"k\"\ntitle = \"t\"\n\
        [parameters]\na = 1\nb = [1, 2]\n[quick]\na = 0\n\
        [[gate]]\nmetric = \"m\"\nmax = 1\nreason = \"r\"\n";

    #[test]
    fn an_extending_study_takes_its_base_with_its_own_parameters_and_checks_on_top() {
        let x = "[study]\nname = \"x\"\nkind = \"k\"\ntitle = \"t2\"\nextends = \"base\"\n\
            [parameters]\nb = [1, 2, 4]\n[[claim]]\nmetric = \"c\"\nmin = 0\nreason = \"r\"\n";
        let (_dir, loaded) = extending(BASE, x);
        let s = &loaded.unwrap()[0];
        assert_eq!(s.study.name, "x");
        assert_eq!(s.parameters["a"].as_integer(), Some(1));
        assert_eq!(s.parameters["b"].as_array().unwrap().len(), 3);
        assert_eq!(s.effective_parameters(true)["a"].as_integer(), Some(0));
        assert_eq!((s.gates.len(), s.claims.len()), (1, 1));
        assert_eq!(s.base.as_ref().unwrap().study.name, "base");
    }

    #[test]
    fn an_extending_study_of_another_kind_a_chain_or_a_path_is_refused() {
        let of = |kind: &str, extends: &str| {
            format!(
                "[study]\nname = \"x\"\nkind = \"{kind}\"\ntitle = \"t\"\nextends = \"{extends}\"\n"
            )
        };
        let (_d, kind) = extending(BASE, &of("other", "base"));
        assert!(kind.unwrap_err().to_string().contains("of kind 'k'"));
        let (_d, path) = extending(BASE, &of("k", "../base"));
        assert!(path.unwrap_err().to_string().contains("holds '.'"));
        let (_d, missing) = extending(BASE, &of("k", "nothing"));
        assert!(missing.unwrap_err().to_string().contains("nothing.toml"));
        let chained = BASE.replace("title = \"t\"\n", "title = \"t\"\nextends = \"z\"\n");
        let (_d, chain) = extending(&chained, &of("k", "base"));
        assert!(
            chain
                .unwrap_err()
                .to_string()
                .contains("extends 'z' in turn")
        );
    }
}
