//! One built-in variant's row of a ranking ([`super::rank`]): the run `gspm run <scene>
//! --variant NAME --particles N --t-end T` makes, as the pipeline's planned run of that scene
//! ([`PlannedRun::problem`], the key `verify`'s studies give the same run). With a results
//! store (`--store`) its record is read from there when the store holds it (source `stored`)
//! and run and saved there otherwise (`computed`); without one it is run now (`computed`).
//! Its final state is measured as `gspm run` measures it, so a row equals that run's
//! `summary.json` errors either way.

use super::error::AssessError;
use crate::integrator::run::RunRecord;
use crate::measure::norms::ErrorNorms;
use crate::neighbors::SearchMethod;
use crate::pipeline::{PlannedRun, Recorded, Store};
use crate::problems::riemann_tube::case::measured as riemann_measured;
use crate::problems::scene::Case;
use crate::problems::tnt_slab::case::measured as tnt_measured;
use std::collections::BTreeMap;

/// The provenance a ranking gives the records it saves in a store.
const STORE_PROVENANCE: &str = "gspm assess --rank";

/// Where a row's run came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RowSource {
    /// Read from the results store.
    Stored,
    /// Run by this command.
    Computed,
}

impl RowSource {
    /// `stored` or `computed`, as `summary.json` writes it.
    pub fn name(self) -> &'static str {
        match self {
            RowSource::Stored => "stored",
            RowSource::Computed => "computed",
        }
    }
}

/// A built-in variant's run: its errors, or why it did not reach the end.
#[derive(Debug, Clone, PartialEq)]
pub enum BuiltinRun {
    /// It reached the end: its final state's errors, and where the run came from.
    Finished(BTreeMap<String, ErrorNorms>, RowSource),
    /// It broke down or panicked: the failure (cause, time, particle) or the panic.
    Failed(String),
}

/// The planned run of `case` (`None` for the function scene, whose schemes are not runs).
fn planned(case: &Case) -> Option<PlannedRun> {
    let search = SearchMethod::default();
    match case {
        Case::Riemann(scene, _, method) => {
            Some(PlannedRun::problem(scene.as_ref(), *method, &[], search))
        }
        Case::Tnt(scene, _, method) => {
            Some(PlannedRun::problem(scene.as_ref(), *method, &[], search))
        }
        Case::Function(..) => None,
    }
}

/// The errors of `record`'s final state, measured as `gspm run` measures it.
fn errors_of(case: &Case, record: &RunRecord) -> Option<BTreeMap<String, ErrorNorms>> {
    let state = record.final_state.as_ref()?;
    match case {
        Case::Riemann(scene, exact, _) => {
            Some(riemann_measured(scene, exact, Some(state), scene.t_end).0)
        }
        Case::Tnt(scene, reference, _) => {
            let mut details = serde_json::json!({});
            Some(tnt_measured(
                scene,
                reference,
                state,
                scene.t_end,
                &mut details,
            ))
        }
        Case::Function(..) => None,
    }
}

/// The record of `run`: from `store` when it holds it, run now (and saved there) otherwise.
fn recorded(run: &PlannedRun, store: Option<&Store>) -> Result<(Recorded, RowSource), AssessError> {
    let refused = |e: crate::pipeline::StoreError| {
        let dir = store.map_or(String::new(), |s| s.dir().display().to_string());
        AssessError::option("--store", dir, e.reason)
    };
    if let Some(r) = store
        .map(|s| s.load(run))
        .transpose()
        .map_err(refused)?
        .flatten()
    {
        return Ok((r, RowSource::Stored));
    }
    let r = run.execute();
    if let Some(store) = store {
        store.save(run, &r, STORE_PROVENANCE).map_err(refused)?;
    }
    Ok((r, RowSource::Computed))
}

/// The run of the variant `case` holds; `None` where the scene's cases are not runs.
pub fn builtin_run(case: &Case, store: Option<&Store>) -> Result<Option<BuiltinRun>, AssessError> {
    let Some(run) = planned(case) else {
        return Ok(None);
    };
    let (recorded, source) = recorded(&run, store)?;
    let record = match recorded {
        Recorded::Whole(Ok(record)) => record,
        Recorded::Whole(Err(panic)) => {
            return Ok(Some(BuiltinRun::Failed(format!("panicked: {panic}"))));
        }
        Recorded::Measured(_) | Recorded::External(_) => {
            unreachable!("a scene's planned run keeps its whole record")
        }
    };
    Ok(Some(match (&record.failure, errors_of(case, &record)) {
        (Some(f), _) => BuiltinRun::Failed(f.to_string()),
        (None, Some(errors)) => BuiltinRun::Finished(errors, source),
        (None, None) => BuiltinRun::Failed("it ended without a final state".into()),
    }))
}
