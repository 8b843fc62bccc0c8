//! `gspm assess`: another program's particle state measured exactly as `gspm run` measures
//! its own.
//!
//! The pipeline, one file per step: [`read`] the files' columns (CSV with a header, or
//! whitespace columns in Fortran notation, NumPy `.npy`/`.npz` arrays ([`numpy`]); each file capped by [`input_limit`]); find each field ([`columns`], `--columns`) and
//! join a state split over several files by particle index ([`state`]); lay out the scene the
//! state is compared on and its exact solution ([`scene`]); check the values ([`validate`]);
//! complete the state as the scene's measurements take it ([`assessed`]); [`measure`] it
//! through the problems' own measurement code; write `summary.json` (the schema of `gspm
//! run`'s with the costs it cannot know `null` ([`unknowns`]), plus a `source` block: files, SHA-256 checksums ([`crate::run::checksum`]), columns used) and a markdown
//! [`report`] with charts. Assessing a run's own `final.csv` reproduces that run's
//! measurements bit for bit.
//!
//! The [`problem`] is a scene of the harness or the user's own Riemann problem; a Riemann state
//! the harness has no layout for is measured on its own extent, in the [`window`] of the exact
//! waves. Several states (one per `--input`) are a [`series`]: each measured, then the observed
//! orders of L1 over N ([`series_report`] formats them).
//!
//! [`peer`] holds the peer data of the catalog (Liu & Liu's Fortran SPH on the shock tube).

pub mod arrays;
pub mod assessed;
pub mod builtin_row;
pub mod columns;
pub mod error;
#[cfg(feature = "hdf5")]
pub mod hdf5;
pub mod input_file;
pub mod input_limit;
pub mod measure;
pub mod numpy;
pub mod peer;
pub mod problem;
pub mod problem_options;
pub mod rank;
pub mod ranked;
pub mod read;
pub mod record;
pub mod regions;
pub mod report;
pub mod scene;
pub mod series;
pub mod series_report;
pub mod state;
pub mod states;
pub mod unknowns;
pub mod validate;
pub mod window;

pub use arrays::StateArrays;
pub use error::{AssessError, Location};
pub use problem::{GivenRiemann, Problem};
pub use ranked::{RankAsked, assess_ranked};
pub use read::Format;

use crate::integrator::run::Outcome;
use crate::pipeline::{ExternalSource, Plan, PlannedRun, Runs};
use crate::problems::resources::available_memory;
use crate::problems::scene::{SceneKind, kind};
use crate::run::SceneName;
use crate::run::checksum;
use crate::run::summary::RunSummary;
use assessed::Assessed;
use columns::Field;
use read::Table;
use scene::Target;
use state::ReadState;
use std::path::PathBuf;
use window::MeasuredRegion;

/// What `gspm assess` is asked.
#[derive(Debug, Clone, PartialEq)]
pub struct AssessRequest {
    /// The problem to compare on: a scene, or the user's own Riemann problem.
    pub problem: Problem,
    /// The input files (several for a state split over files).
    pub inputs: Vec<PathBuf>,
    /// The time of the state (default: the scene's end time).
    pub t: Option<f64>,
    /// `--columns NAME=COL,...`.
    pub columns: Option<String>,
    /// The files' format (default: by extension, `.csv` or whitespace).
    pub format: Option<Format>,
    /// The name `summary.json` gives the assessed code (its `scheme`).
    pub label: Option<String>,
    /// `--window LO,HI`: the window a Riemann state is measured in, instead of the rule's.
    pub window: Option<(f64, f64)>,
    /// Measure a Riemann state in the window of the rule ([`window::by_rule`]) even where the
    /// harness has a layout of its count (a series is measured by one rule).
    pub by_rule: bool,
    /// The state as arrays in memory, read instead of `inputs` (which is then empty).
    pub arrays: Option<StateArrays>,
}

impl AssessRequest {
    /// A request for the state in `inputs` of `problem`, everything else by default.
    pub fn new(problem: Problem, inputs: Vec<PathBuf>) -> Self {
        Self {
            problem,
            inputs,
            t: None,
            columns: None,
            format: None,
            label: None,
            window: None,
            by_rule: false,
            arrays: None,
        }
    }

    /// A request for the state `arrays` holds of `problem`, everything else by default.
    pub fn of_arrays(problem: Problem, arrays: StateArrays) -> Self {
        Self {
            arrays: Some(arrays),
            ..Self::new(problem, Vec::new())
        }
    }
}

/// A state read, checked and ready to measure.
#[derive(Debug, Clone)]
pub struct Loaded {
    /// The scene it is compared on.
    pub target: Target,
    /// The time of the comparison.
    pub t: f64,
    /// The columns as read (sorted by `x`), with their origins.
    pub read: ReadState,
    /// The state as the measurements take it.
    pub state: Assessed,
    /// The `source` block of `summary.json`.
    pub source: serde_json::Value,
    /// The region measured in, and its rule.
    pub region: MeasuredRegion,
}

/// What an assessment hands back: its files in memory, for the caller to write.
#[derive(Debug, Clone)]
pub struct Assessment {
    /// `(file name, contents)`: `summary.json`, `report.md`, the charts.
    pub files: Vec<(String, String)>,
    /// The summary (without the source block, which is in `summary.json`).
    pub summary: RunSummary,
    /// The L1 split by region of a Riemann state ([`regions::split`]).
    pub regions: Option<regions::RegionSplit>,
}

/// Read, check and complete the state `req` names, without measuring it.
pub fn load(req: &AssessRequest) -> Result<Loaded, AssessError> {
    let mapping = match &req.columns {
        Some(text) => columns::parse_mapping(text)?,
        None => Vec::new(),
    };
    let Inputs {
        tables,
        formats,
        files,
    } = read_inputs(req)?;
    let mapping = numpy::pysph_velocity(mapping, &tables, &formats);
    let n = tables[0].rows.len();
    let laid_out = laid_out_target(req, n, &tables[0].file)?;
    let function = matches!(&laid_out, Some((Target::Function(_), _)));
    let (required, optional) = assessed::fields(function);
    let read = state::read_state(&tables, &mapping, required, optional)?;
    validate::check_signs(&read)?;
    let (target, t, region) = match in_layout_window(laid_out, &read)? {
        Some(chosen) => chosen,
        None => {
            let base = scene::riemann_problem(&req.problem).expect("only Riemann tubes fall back");
            scene::external(&base, &read, req.t, req.window)?
        }
    };
    let state = assessed::assessed(&read, &target, t);
    validate::check_measurable(&read, &state)?;
    let source = serde_json::json!({
        "files": files,
        "columns": read
            .origin
            .iter()
            .map(|(f, (file, col))| (f.name().to_string(), serde_json::json!(format!("{file} column {col}"))))
            .collect::<serde_json::Map<_, _>>(),
        "t": t,
    });
    Ok(Loaded {
        target,
        t,
        read,
        state,
        source,
        region,
    })
}

/// The tables of a request's state, their formats, and the `source` block's entries for them.
struct Inputs {
    tables: Vec<Table>,
    formats: Vec<Format>,
    files: Vec<serde_json::Value>,
}

/// Read the state of `req`: its files, each within the limit [`input_limit::next_limit`]
/// gives, or its arrays in memory (which have no file format: PySPH's names do not apply).
fn read_inputs(req: &AssessRequest) -> Result<Inputs, AssessError> {
    let entry = |name: &str, format: &str, input: &input_file::InputFile| {
        serde_json::json!({
            "file": name,
            "format": format,
            "rows": input.table.rows.len(),
            "sha256": checksum::sha256_hex(&input.bytes),
        })
    };
    if let Some(arrays) = &req.arrays {
        let input = arrays.input()?;
        return Ok(Inputs {
            files: vec![entry(&arrays.name, arrays::ARRAYS_FORMAT, &input)],
            tables: vec![input.table],
            formats: Vec::new(),
        });
    }
    if req.inputs.is_empty() {
        return Err(AssessError::option("--input", "", "at least one file"));
    }
    let mut inputs = Inputs {
        tables: Vec::new(),
        formats: Vec::new(),
        files: Vec::new(),
    };
    let available = available_memory();
    let mut read_bytes = 0;
    for path in &req.inputs {
        let name = path.display().to_string();
        let (limit, what) = input_limit::next_limit(available, read_bytes);
        let format = req.format.unwrap_or_else(|| Format::guess(path));
        let input = input_file::read_input(path, &name, format, limit, &what)?;
        read_bytes += input.counted;
        let format_name = serde_json::to_value(format).expect("a format is JSON");
        inputs
            .files
            .push(entry(&name, format_name.as_str().expect("a name"), &input));
        inputs.tables.push(input.table);
        inputs.formats.push(format);
    }
    Ok(inputs)
}

/// The scene of `req` as the harness lays it out for `n` particles, when that layout is
/// what the state is compared on; `None` for a Riemann state compared on an external tube
/// (the user's problem, no layout of `n`, `--window`, or a series measured by the rule).
fn laid_out_target(
    req: &AssessRequest,
    n: usize,
    file: &str,
) -> Result<Option<(Target, f64)>, AssessError> {
    let name = match req.problem {
        Problem::Riemann(_) => return Ok(None),
        Problem::Scene(name) => name,
    };
    let riemann = matches!(kind(name), SceneKind::Riemann(_));
    if let (Some((lo, hi)), false) = (req.window, riemann) {
        return Err(AssessError::option(
            "--window",
            format!("{lo},{hi}"),
            format!(
                "{} has its own regions: --window applies to Riemann problems",
                name.name()
            ),
        ));
    }
    if riemann && (req.window.is_some() || req.by_rule) {
        return Ok(None);
    }
    scene::laid_out(name, n, req.t, file)
}

/// The laid-out target with its region, if the state spans that region; a Riemann state that
/// does not is compared on an external tube instead (`None`), any other is refused.
fn in_layout_window(
    laid_out: Option<(Target, f64)>,
    read: &ReadState,
) -> Result<Option<(Target, f64, MeasuredRegion)>, AssessError> {
    let Some((target, t)) = laid_out else {
        return Ok(None);
    };
    let (lo, hi, what) = target.region(t);
    match validate::check_covers(read, lo, hi, &what) {
        Err(_) if matches!(target, Target::Riemann(..)) => Ok(None),
        Err(e) => Err(e),
        Ok(()) => {
            let rule = format!(
                "{what}: the scene's own region for its layout of {} particles",
                read.len
            );
            Ok(Some((target, t, MeasuredRegion { lo, hi, rule })))
        }
    }
}

/// Read, check and measure the state `req` names; its `summary.json` and report.
pub fn assess(req: &AssessRequest) -> Result<Assessment, AssessError> {
    let loaded = load(req)?;
    let label = req.label.clone().unwrap_or_else(|| "external".into());
    Ok(finish(&loaded, &label))
}

impl Loaded {
    /// The state as a record of the pipeline, reported under `label`: its identity is its
    /// source block (files with their SHA-256, columns, time).
    pub fn planned(&self, label: &str) -> PlannedRun {
        let source = ExternalSource {
            scene: scene_name(&self.target).into(),
            label: label.into(),
            particles: self.read.len,
            t: self.t,
            source: self.source.clone(),
        };
        PlannedRun::external(&source, record::columns(&self.state))
    }
}

/// The state of `loaded` as the pipeline hands it back from its record (the same state,
/// exactly): what is measured is what a plan of several states would measure.
fn through_the_pipeline(loaded: &Loaded, label: &str) -> Assessed {
    let planned = [loaded.planned(label)];
    let mut plan = Plan::new();
    plan.add("assess", &planned);
    let runs = Runs::execute(&plan);
    let state = runs
        .for_study(&planned)
        .external(&planned[0])
        .expect("the plan holds the state it was given");
    record::state(&state)
}

/// The summary and files of a loaded state, the assessed code named `label`.
pub fn finish(loaded: &Loaded, label: &str) -> Assessment {
    let state = through_the_pipeline(loaded, label);
    let m = measure::measure(
        &loaded.target,
        loaded.t,
        &state,
        loaded.read.values.contains_key(&Field::M),
    );
    let summary = RunSummary {
        scene: scene_name(&loaded.target).into(),
        scheme: label.into(),
        particles: loaded.read.len,
        steps: 0,
        t_end: loaded.t,
        wall_seconds: 0.0,
        pair_interactions: 0,
        errors: m.errors.clone(),
        unmeasured: m.unmeasured.clone(),
        energy: m.energy,
        conservation: m.conservation,
        outcome: Outcome::Completed { time: loaded.t },
        details: m.details.clone(),
    };
    let mut json = summary.to_value();
    unknowns::null_unknown_costs(&mut json);
    json["source"] = loaded.source.clone();
    json["window"] = loaded.region.to_json();
    if let Some(regions) = &m.regions {
        json["regions"] = regions.to_json();
    }
    let title = format!(
        "Assessment of `{label}` on {} at t = {}",
        summary.scene, loaded.t
    );
    let mut files = vec![(
        "summary.json".to_string(),
        serde_json::to_string_pretty(&json).expect("the summary is JSON") + "\n",
    )];
    files.extend(report::report(
        &title,
        &loaded.source,
        &loaded.region,
        &loaded.target,
        loaded.t,
        &state,
        &m,
    ));
    Assessment {
        files,
        summary,
        regions: m.regions.clone(),
    }
}

fn scene_name(target: &Target) -> &'static str {
    match target {
        Target::Riemann(scene, _) => scene.name,
        Target::Tnt(..) => "tnt-slab",
        Target::Function(_) => SceneName::DiscontinuousFunction.name(),
    }
}
