//! The problem of an assessment from its name and options, as `gspm assess` and the Python
//! package's `gspm.assess` are given them: a scene by name, or `riemann` with `left`, `right`,
//! `gamma` and `x0`. One set of checks and messages for both.

use super::error::AssessError;
use super::problem::{GIVEN_RIEMANN_NAME, GivenRiemann, Problem};
use crate::run::SceneName;

/// The problem named: a scene, or `riemann` (the user's own Riemann problem).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ProblemName {
    /// A scene of the harness.
    Scene(SceneName),
    /// `riemann`.
    Riemann,
}

/// `riemann` or a scene's name; otherwise a message listing them.
pub fn parse_problem_name(s: &str) -> Result<ProblemName, String> {
    use clap::ValueEnum;
    if s == GIVEN_RIEMANN_NAME {
        return Ok(ProblemName::Riemann);
    }
    SceneName::from_str(s, false)
        .map(ProblemName::Scene)
        .map_err(|_| {
            let names: Vec<String> = SceneName::value_variants()
                .iter()
                .map(|n| n.name().to_string())
                .collect();
            format!(
                "'{s}' is neither riemann nor a scene ({})",
                names.join(", ")
            )
        })
}

/// A Riemann state `RHO,V,P` as given: the command line's text, or numbers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum GivenState<'a> {
    /// `RHO,V,P` as text (checked to be three numbers).
    Text(&'a str),
    /// The three numbers.
    Values([f64; 3]),
}

/// The options that set a given Riemann problem (all `None` for a scene).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ProblemOptions<'a> {
    /// `--left`.
    pub left: Option<GivenState<'a>>,
    /// `--right`.
    pub right: Option<GivenState<'a>>,
    /// `--gamma` (default 1.4).
    pub gamma: Option<f64>,
    /// `--x0`.
    pub x0: Option<f64>,
}

/// `N` comma-separated numbers of `option`'s `text` (their values are checked later).
pub fn numbers<const N: usize>(
    option: &'static str,
    text: &str,
    what: &str,
) -> Result<[f64; N], AssessError> {
    let values: Result<Vec<f64>, _> = text.split(',').map(|v| v.trim().parse::<f64>()).collect();
    values
        .ok()
        .and_then(|v| <[f64; N]>::try_from(v).ok())
        .ok_or_else(|| AssessError::option(option, text, format!("{N} numbers {what}")))
}

/// The problem `name` with `options`, checked: a scene takes none of them; `riemann` needs
/// `left`, `right` and `x0`.
pub fn problem_of(name: ProblemName, options: &ProblemOptions) -> Result<Problem, AssessError> {
    let given = [
        ("--left", options.left.is_some()),
        ("--right", options.right.is_some()),
        ("--gamma", options.gamma.is_some()),
        ("--x0", options.x0.is_some()),
    ];
    match name {
        ProblemName::Scene(name) => match given.iter().find(|(_, set)| *set) {
            Some((option, _)) => Err(AssessError::option(
                option,
                name.name(),
                "the scene has its own problem: this option is for `gspm assess riemann`",
            )),
            None => Ok(Problem::Scene(name)),
        },
        ProblemName::Riemann => {
            let state = |option: &'static str, v: Option<GivenState>| match v {
                Some(GivenState::Text(text)) => numbers::<3>(option, text, "RHO,V,P"),
                Some(GivenState::Values(values)) => Ok(values),
                None => Err(AssessError::option(
                    option,
                    "(not given)",
                    "riemann needs RHO,V,P",
                )),
            };
            let left = state("--left", options.left)?;
            let right = state("--right", options.right)?;
            let x0 = options.x0.ok_or_else(|| {
                AssessError::option(
                    "--x0",
                    "(not given)",
                    "riemann needs the initial discontinuity's position",
                )
            })?;
            GivenRiemann::new(left, right, options.gamma.unwrap_or(1.4), x0).map(Problem::Riemann)
        }
    }
}
