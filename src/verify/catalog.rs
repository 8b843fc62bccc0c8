//! The verification catalog: one TOML file per study in `verification/`.
//!
//! ```toml
//! [study]
//! name = "discontinuous-function"   # also the report's file name
//! kind = "discontinuous-function"   # which study runner
//! title = "..."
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
//! Errors name the file and, from the TOML parser, the line and key.

use serde::Deserialize;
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
    /// Whether `value` satisfies the limits (NaN never does).
    pub fn passes(&self, value: f64) -> bool {
        !value.is_nan()
            && self.max.is_none_or(|m| value <= m)
            && self.min.is_none_or(|m| value >= m)
    }

    /// The limit as text, e.g. `<= 0.05`.
    pub fn limit_text(&self) -> String {
        let f = |v: f64| {
            if v != 0.0 && (v.abs() < 1e-3 || v.abs() >= 1e5) {
                format!("{v:e}")
            } else {
                format!("{v}")
            }
        };
        match (self.min, self.max) {
            (Some(lo), Some(hi)) => format!("in [{}, {}]", f(lo), f(hi)),
            (Some(lo), None) => format!(">= {}", f(lo)),
            (None, Some(hi)) => format!("<= {}", f(hi)),
            (None, None) => "(no limit)".into(),
        }
    }

    /// The limit as a number for `summary.json` (the bound that applies).
    pub fn limit_value(&self) -> f64 {
        self.max.or(self.min).unwrap_or(f64::NAN)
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
    /// A file is well formed but inconsistent.
    #[error("{path}: {message}")]
    Inconsistent {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
}

/// Read every `*.toml` directly in `dir`, sorted by file name.
pub fn load(dir: &Path) -> Result<Vec<StudyFile>, CatalogError> {
    let io = |source| CatalogError::Io {
        path: dir.to_path_buf(),
        source,
    };
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(io)?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml") && p.is_file())
        .collect();
    files.sort();
    if files.is_empty() {
        return Err(CatalogError::Empty {
            dir: dir.to_path_buf(),
        });
    }
    files.iter().map(|f| load_file(f)).collect()
}

/// Read one study file.
pub fn load_file(path: &Path) -> Result<StudyFile, CatalogError> {
    let text = std::fs::read_to_string(path).map_err(|source| CatalogError::Io {
        path: path.into(),
        source,
    })?;
    let mut study: StudyFile = toml::from_str(&text).map_err(|e| CatalogError::Malformed {
        path: path.into(),
        message: e.to_string(),
    })?;
    study.file = path.to_path_buf();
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
