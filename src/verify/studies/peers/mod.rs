//! The peers study: a peer code's output (`data/peers/<name>/`) assessed with `gspm assess`'s
//! measurements beside the harness's own run of the same scheme at every `N`, and the
//! difference between the two explained particle by particle.
//!
//! For Liu & Liu's Fortran SPH the harness's twin is `sph+book-c`. Three states are measured
//! with the same code ([`crate::problems::riemann_tube::case::measured`]) at each `N`:
//!
//! - **book**: the peer's files as written, assessed at the time of their positions;
//! - **run**: `sph+book-c` as `gspm run` measures it, its final state synchronised to one
//!   time level (`v`, `e` predicted forward half a step, the summation density recomputed at
//!   the final positions);
//! - **raw**: the same run's raw leapfrog state (`x` at `t`, `v` and `e` half a step behind,
//!   `rho` the summation at the previous positions): the levels the book's `output.f` writes
//!   after `time_integration.f`'s last step, where `x` has just been drifted and `rho` was
//!   summed, inside that step's `single_step`, at the positions before the drift.
//!
//! Book against raw measures how far the two programs' arithmetic differs; run against raw
//! what the output convention alone does. The L1(rho) gap between book and run is split
//! particle by particle (`results.rs`) over the neighbourhoods of the exact waves.
//!
//! The study evaluates (`level.rs`, `results.rs`: every number, split and profile, typed in
//! [`Results`]) and renders (`render.rs`: the tables, chart, findings, metrics and golden
//! values, formatted from the results).

use super::{StudyError, StudyResult, StudyRuns};
use crate::assess::peer::lookup;
use crate::methods::Method;
use crate::pipeline::PlannedRun;
use crate::problems::riemann_tube::measure::QUANTITIES;
use level::{level, planned};
pub use results::{BookVsRaw, Curve, Differences, LevelResults, Profile, Results};
use serde::Deserialize;

mod level;
mod render;
mod results;

/// Half-width, in smoothing lengths, of the band around each exact wave that the gap is
/// attributed to.
const WAVE_BAND_H: f64 = crate::riemann::wave_regions::WAVE_BAND_LENGTHS;

/// The study of kind `peers`.
pub struct Peers;

inventory::submit! { super::Kind::of::<Peers>() }

impl super::Study for Peers {
    const KIND: &'static str = "peers";
    type Params = Params;

    fn validate(p: &Params) -> Result<(), StudyError> {
        let peer = lookup(&p.peer).map_err(StudyError::parameter)?;
        if let Some(n) = p.particles.iter().find(|n| !peer.particles.contains(n)) {
            return Err(StudyError::parameter(format!(
                "particles: {} has no output at N = {n} (it has {:?})",
                peer.name, peer.particles
            )));
        }
        peer.twin
            .parse::<Method>()
            .map(|_| ())
            .map_err(|e| StudyError::parameter(format!("{}'s twin: {e}", peer.name)))
    }

    fn plan(p: &Params, _name: &str) -> Result<Vec<PlannedRun>, StudyError> {
        let peer = lookup(&p.peer).map_err(StudyError::parameter)?;
        let mut out = Vec::new();
        for &n in &p.particles {
            out.push(planned(peer, n)?);
            out.push(
                peer.planned_state(n)
                    .map_err(|e| StudyError::parameter(e.to_string()))?,
            );
        }
        Ok(out)
    }

    fn metrics(p: &Params, _name: &str) -> super::MetricNames {
        let mut m = super::MetricNames::new();
        for &n in &p.particles {
            for state in &STATES[..2] {
                m.extend(QUANTITIES.map(|q| l1_key(n, state, q)));
            }
            m.add(level_key(n, BOOK_OVER_RUN));
            m.extend(BOOK_VS_RAW.map(|what| level_key(n, what)));
            for against in ["book", "run"] {
                m.extend(DIFFERENCES.map(|d| difference_key(n, against, d)));
            }
            m.add(level_key(n, GAP));
            m.extend(REGIONS.map(|region| share_key(n, region)));
        }
        m
    }

    type Results = Results;

    fn evaluate(p: &Params, _name: &str, runs: &StudyRuns) -> Result<Results, StudyError> {
        evaluate(p, runs)
    }

    fn render(_: &Params, _name: &str, results: &Results) -> StudyResult {
        render::render(results)
    }
}

/// The metric `what` of the level `N = n`.
fn level_key(n: usize, what: &str) -> String {
    format!("n{n}.{what}")
}

/// The metric of L1(`q`) of one state at `N = n`.
fn l1_key(n: usize, state: &str, q: &str) -> String {
    level_key(n, &format!("{state}.l1.{q}"))
}

/// The metric of a largest particle-by-particle difference of a state from the raw state.
fn difference_key(n: usize, state: &str, difference: &str) -> String {
    level_key(n, &format!("{state}_vs_raw.{difference}"))
}

/// The metric of a region's share of the L1(rho) gap.
fn share_key(n: usize, region: &str) -> String {
    level_key(n, &format!("gap.share.{region}"))
}

/// L1(rho) of the book over the run's.
const BOOK_OVER_RUN: &str = "book_over_run.l1.rho";
/// The book against the raw state: L1(rho), the mass and the smoothing length, relative.
const BOOK_VS_RAW: [&str; 3] = [
    "book_vs_raw.l1_rho_rel",
    "book_vs_raw.mass_rel",
    "book_vs_raw.h_rel",
];
/// The L1(rho) gap between the book and the run.
const GAP: &str = "gap.l1_rho";

/// Parameters of the study.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Params {
    /// The peer (a folder of `data/peers/`).
    pub peer: String,
    /// The particle counts compared (the peer must have each).
    pub particles: Vec<usize>,
}

impl Default for Params {
    fn default() -> Self {
        Self {
            peer: "liu-book-fortran".into(),
            particles: vec![400, 800],
        }
    }
}

/// The names of the three states: the book's, the run's and the raw one.
const STATES: [&str; 3] = ["book", "run", "raw"];

/// Evaluate the study from its runs.
pub fn evaluate(p: &Params, runs: &StudyRuns) -> Result<Results, StudyError> {
    let peer = lookup(&p.peer).map_err(StudyError::parameter)?;
    let levels: Vec<level::Level> = p
        .particles
        .iter()
        .map(|&n| level(peer, n, runs))
        .collect::<Result<_, _>>()?;
    Ok(results::evaluate(peer, &levels))
}

/// The largest particle-by-particle differences, as metric names ([`results::Differences`]).
const DIFFERENCES: [&str; 5] = ["dx", "drho_rel", "dv", "dp_rel", "de_rel"];

/// The regions of the gap split: particles within `4h` of each exact wave (the nearest), and
/// the rest (the bands of [`crate::riemann::wave_regions`], its four plateaus grouped).
const REGIONS: [&str; 4] = ["rarefaction", "contact", "shock", "elsewhere"];
