//! `gspm.assess`: NumPy arrays measured by the command line's own code
//! ([`gspm::assess::states::assess_states`] over [`gspm::assess::StateArrays`]), so the
//! errors, orders and ranking are `gspm assess`'s bit for bit.

use crate::errors::invalid;
use crate::interrupt::interruptible;
use gspm::assess::problem_options::{GivenState, ProblemOptions, parse_problem_name, problem_of};
use gspm::assess::states::assess_states;
use gspm::assess::{AssessRequest, RankAsked, StateArrays};
use numpy::PyReadonlyArray1;
use pyo3::prelude::*;

/// One state: `(field name, values)` pairs.
type StateColumns<'py> = Vec<(String, PyReadonlyArray1<'py, f64>)>;

/// Assess `states` (one, or a series) of `problem`: `summary.json`'s text.
#[pyfunction]
#[pyo3(signature = (problem, states, *, t=None, window=None, left=None, right=None, gamma=None, x0=None, rank=None, label=None))]
#[allow(clippy::too_many_arguments)]
pub fn assess<'py>(
    py: Python<'py>,
    problem: &str,
    states: Vec<StateColumns<'py>>,
    t: Option<f64>,
    window: Option<(f64, f64)>,
    left: Option<[f64; 3]>,
    right: Option<[f64; 3]>,
    gamma: Option<f64>,
    x0: Option<f64>,
    rank: Option<bool>,
    label: Option<String>,
) -> PyResult<String> {
    let name = parse_problem_name(problem).map_err(|e| invalid(py, e))?;
    let options = ProblemOptions {
        left: left.map(GivenState::Values),
        right: right.map(GivenState::Values),
        gamma,
        x0,
    };
    let problem = problem_of(name, &options).map_err(|e| invalid(py, e))?;
    let count = states.len();
    let mut reqs = Vec::with_capacity(count);
    for (k, columns) in states.into_iter().enumerate() {
        let columns = columns
            .into_iter()
            .map(|(name, values)| Ok((name, values.as_slice()?.to_vec())))
            .collect::<PyResult<Vec<_>>>()?;
        let name = if count == 1 {
            "arrays".to_string()
        } else {
            format!("arrays of state {}", k + 1)
        };
        reqs.push(AssessRequest {
            t,
            window,
            label: label.clone(),
            ..AssessRequest::of_arrays(problem, StateArrays { name, columns })
        });
    }
    let asked = match rank {
        Some(true) => RankAsked::Yes,
        Some(false) => RankAsked::No,
        None => RankAsked::Default,
    };
    let assessed =
        interruptible(py, || assess_states(&reqs, asked, None))?.map_err(|e| invalid(py, e))?;
    Ok(assessed.summary_json().to_string())
}
