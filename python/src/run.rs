//! `gspm.run`: one scene with one method, asked as `gspm run` is (the same options, parsed
//! by the same parser, so the same messages), run with the GIL released and Ctrl-C honoured;
//! the files `gspm run` would write, in memory, with the CSV states as arrays.

use crate::errors::{invalid, json_value, raise};
use crate::interrupt::interruptible;
use crate::tables::csv_arrays;
use clap::Parser;
use gspm::failure::FailureCause;
use gspm::problems::prepare;
use gspm::run::{CaseOutput, RunRequest};
use pyo3::exceptions::PyKeyboardInterrupt;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// `gspm run`'s request, alone.
#[derive(Parser)]
#[command(name = "gspm.run", no_binary_name = true)]
struct RunOptions {
    #[command(flatten)]
    request: RunRequest,
}

/// Run the scene `gspm run ARGS` asks for: a dict of `final` (arrays), `snapshots` (time as
/// given -> arrays), `summary` (`summary.json`'s content) and `files` (name -> text).
#[pyfunction]
pub fn run<'py>(py: Python<'py>, args: Vec<String>) -> PyResult<Bound<'py, PyDict>> {
    let options =
        RunOptions::try_parse_from(&args).map_err(|e| invalid(py, e.to_string().trim_end()))?;
    let req = RunRequest::default().overlay(options.request);
    prepare(&req).map_err(|e| invalid(py, e))?;
    let output =
        interruptible(py, || prepare(&req).map(|p| p.run()))?.map_err(|e| invalid(py, e))?;
    let out = PyDict::new(py);
    let snapshots = PyDict::new(py);
    let files = PyDict::new(py);
    for (name, text) in &output.files {
        files.set_item(name, text)?;
        if let Some(time) = name.strip_prefix("t_").and_then(|n| n.strip_suffix(".csv")) {
            snapshots.set_item(time, csv_arrays(py, text)?)?;
        }
    }
    let summary = json_value(py, &output.summary.to_json())?;
    out.set_item("summary", &summary)?;
    out.set_item("snapshots", snapshots)?;
    out.set_item("files", &files)?;
    if output.failed() {
        return Err(failed(py, &output, &summary, &files));
    }
    let final_csv = file(&output, "final.csv");
    out.set_item("final", csv_arrays(py, final_csv)?)?;
    Ok(out)
}

fn file<'a>(output: &'a CaseOutput, name: &str) -> &'a str {
    output
        .files
        .iter()
        .find(|(n, _)| n == name)
        .map_or("", |(_, text)| text.as_str())
}

/// A run that broke down as `gspm.RunFailed` (its cause, time, last good state and summary),
/// or, stopped by Ctrl-C, as `KeyboardInterrupt`.
fn failed(
    py: Python<'_>,
    output: &CaseOutput,
    summary: &Bound<'_, PyAny>,
    files: &Bound<'_, PyDict>,
) -> PyErr {
    let outcome = output.summary.outcome;
    if outcome.cause() == Some(FailureCause::Interrupted) {
        return PyKeyboardInterrupt::new_err("gspm.run interrupted");
    }
    let cause = match output.summary.details.get("failure") {
        Some(serde_json::Value::String(why)) => why.clone(),
        Some(f) => f.to_string(),
        None => outcome.status().to_string(),
    };
    let kwargs = PyDict::new(py);
    let filled = (|| -> PyResult<()> {
        kwargs.set_item("cause", outcome.cause().map(FailureCause::name))?;
        kwargs.set_item("time", outcome.time())?;
        kwargs.set_item("last_good", csv_arrays(py, file(output, "last_good.csv"))?)?;
        kwargs.set_item("summary", summary)?;
        kwargs.set_item("files", files)?;
        Ok(())
    })();
    match filled {
        Ok(()) => raise(
            py,
            "RunFailed",
            &format!("simulation failed: {cause}"),
            Some(&kwargs),
        ),
        Err(e) => e,
    }
}
