//! Run one simulation to its end time, taking snapshots, timing it and classifying its outcome.

pub use super::outcome::Outcome;
use crate::failure::SimulationFailure;
use crate::integrator::{
    Budget, Crossings, Forcing, PhysicalBounds, REACHED, Simulation, TimeStep,
};
use crate::material::Material;
use crate::methods::Method;
use crate::neighbors::SearchMethod;
use crate::particles::Particles;
use std::time::Instant;

/// A process-wide progress hook for long runs, installed by the command line only.
pub mod progress {
    use std::sync::OnceLock;
    use std::sync::atomic::{AtomicBool, Ordering};

    type Hook = Box<dyn Fn(f64, f64) + Send + Sync>;
    static HOOK: OnceLock<Hook> = OnceLock::new();

    /// Install `hook(t, t_end)`, called after every step of every run (at most once per process).
    pub fn install(hook: impl Fn(f64, f64) + Send + Sync + 'static) {
        let _ = HOOK.set(Box::new(hook));
    }

    /// Report that a run reached `t` of `t_end` (no-op without a hook).
    pub fn report(t: f64, t_end: f64) {
        if let Some(hook) = HOOK.get() {
            hook(t, t_end);
        }
    }

    /// Set by [`request_cancel`]: every run of the process stops after its current step.
    static CANCEL: AtomicBool = AtomicBool::new(false);

    /// Ask every run under way to stop after its current step, as broken down with
    /// [`crate::failure::FailureCause::Interrupted`] (the Python package's Ctrl-C).
    pub fn request_cancel() {
        CANCEL.store(true, Ordering::SeqCst);
    }

    /// Withdraw [`request_cancel`], before the next run.
    pub fn clear_cancel() {
        CANCEL.store(false, Ordering::SeqCst);
    }

    /// Whether [`request_cancel`] was called (and not withdrawn).
    pub fn cancel_requested() -> bool {
        CANCEL.load(Ordering::SeqCst)
    }
}

/// What one run needs.
#[derive(Debug, Clone)]
pub struct RunSpec {
    /// Initial particles.
    pub initial: Particles,
    /// Scheme and its options.
    pub options: Method,
    /// Step control.
    pub time_step: TimeStep,
    /// End time.
    pub t_end: f64,
    /// Snapshot times in `(0, t_end]`, ascending.
    pub snapshots: Vec<f64>,
    /// Pair search.
    pub search: SearchMethod,
    /// Record the mass/momentum/energy budget every step.
    pub record_budgets: bool,
    /// The scene's physical bounds, checked after every step (`None`: no bounds, as for a
    /// manufactured solution whose forcing can put anything anywhere).
    pub bounds: Option<PhysicalBounds>,
}

impl RunSpec {
    /// A fixed-step run that records its budget every step (what the scene runners use).
    pub fn fixed_step(
        initial: Particles,
        options: Method,
        dt: f64,
        t_end: f64,
        snapshots: &[f64],
        search: SearchMethod,
    ) -> Self {
        Self {
            initial,
            options,
            time_step: TimeStep::Fixed(dt),
            t_end,
            snapshots: snapshots.to_vec(),
            search,
            record_budgets: true,
            bounds: None,
        }
    }
}

/// The result of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct RunRecord {
    /// The synchronised state at `t_end` (`None` if the run failed).
    pub final_state: Option<Particles>,
    /// Synchronised snapshots taken, with their times: at the first step boundary at or after
    /// each requested time (the requested time itself when the boundary lands on it).
    pub snapshots: Vec<(f64, Particles)>,
    /// The requested snapshot times, ascending, that `snapshots` answers in order.
    pub requested: Vec<f64>,
    /// The pair visits of each snapshot's synchronisation, in the order of `snapshots`
    /// (counted in `pair_interactions` too; a plan's shared run takes them off for a run that
    /// did not ask for that snapshot: [`crate::pipeline::Plan`]).
    pub snapshot_pairs: Vec<u64>,
    /// Steps taken.
    pub steps: usize,
    /// Wall-clock seconds of the time loop (the least of its repeats, for a timed run).
    pub wall_seconds: f64,
    /// How many times the time loop ran for `wall_seconds`: 1, unless a timing runner
    /// repeated the run (every repeat must make the same record).
    pub timing_repeats: usize,
    /// Pairs visited by the rate evaluations.
    pub pair_interactions: u64,
    /// Budgets at every whole time level (if recorded): one per rate evaluation (at `0, dt,
    /// ..., t_end - dt`), then, for a run that finished, one of the final state itself (what
    /// `final.csv` holds).
    pub budgets: Vec<Budget>,
    /// The failure, if any.
    pub failure: Option<SimulationFailure>,
    /// The local swaps of particles the run went on through (the tangled-particle policy,
    /// [`crate::integrator::crossings`]).
    pub crossings: Crossings,
    /// When the run failed: the last healthy (raw leapfrog) state and its time; for a run
    /// that finished, its raw state at the end, if its runner keeps it ([`run_keeping_raw`]).
    pub last_good: Option<(f64, Particles)>,
}

impl RunRecord {
    /// The snapshot taken for the requested time `t` (its actual time and state).
    pub fn snapshot_for(&self, t: f64) -> Option<&(f64, Particles)> {
        let k = self.requested.iter().position(|&r| r == t)?;
        self.snapshots.get(k)
    }

    /// The outcome block of `summary.json`.
    pub fn outcome(&self, t_end: f64) -> Outcome {
        match &self.failure {
            None => Outcome::Completed { time: t_end },
            Some(f) => Outcome::Failed {
                cause: f.cause,
                time: f.time,
            },
        }
    }
}

/// Run `spec` with `material`.
pub fn run(spec: &RunSpec, material: &dyn Material) -> RunRecord {
    run_forced(spec, material, None)
}

/// Run `spec` with `material` and an optional [`Forcing`] (prescribed particles, sources).
pub fn run_forced(
    spec: &RunSpec,
    material: &dyn Material,
    forcing: Option<&dyn Forcing>,
) -> RunRecord {
    run_inner(spec, material, forcing, false)
}

/// [`run_forced`], keeping [`RunRecord::last_good`] for a run that finished too: its raw
/// leapfrog state at the end, whose fields are at the leapfrog's own time levels.
pub fn run_keeping_raw(
    spec: &RunSpec,
    material: &dyn Material,
    forcing: Option<&dyn Forcing>,
) -> RunRecord {
    run_inner(spec, material, forcing, true)
}

fn run_inner(
    spec: &RunSpec,
    material: &dyn Material,
    forcing: Option<&dyn Forcing>,
    keep_raw: bool,
) -> RunRecord {
    let start = Instant::now();
    let mut sim = Simulation::new(
        spec.initial.clone(),
        material,
        spec.options,
        spec.time_step,
        spec.search,
    )
    .record_budgets(spec.record_budgets)
    .with_forcing(forcing)
    .with_bounds(spec.bounds);
    if let (true, TimeStep::Fixed(dt)) = (spec.record_budgets, spec.time_step)
        && dt > 0.0
    {
        // one record per step, plus the last shortened step and the final state
        sim.reserve_budgets((spec.t_end / dt).ceil() as usize + 3);
    }
    let mut snapshots = Vec::with_capacity(spec.snapshots.len());
    let mut snapshot_pairs = Vec::with_capacity(spec.snapshots.len());
    let mut failure = None;
    let report = |t: f64| progress::report(t, spec.t_end);
    for &t in &spec.snapshots {
        if let Err(f) = sim.run_past_with(t, spec.t_end, report) {
            failure = Some(f);
            break;
        }
        // labelled with the time asked for when the step boundary lands on it
        let at = if (sim.time() - t).abs() <= REACHED * t {
            t
        } else {
            sim.time()
        };
        let before = sim.pair_interactions();
        snapshots.push((at, sim.synchronized()));
        snapshot_pairs.push(sim.pair_interactions() - before);
    }
    let mut final_state = None;
    if failure.is_none() {
        match sim.run_until_with(spec.t_end, report) {
            Ok(()) => final_state = Some(sim.synchronized()),
            Err(f) => failure = Some(f),
        }
    }
    let last_good = (keep_raw || failure.is_some()).then(|| {
        let (t, state) = sim.last_good();
        (t, state.clone())
    });
    let mut budgets = sim.budgets().to_vec();
    if let (true, Some(state)) = (spec.record_budgets, &final_state) {
        budgets.push(Budget::of(state, sim.time()));
    }
    RunRecord {
        requested: spec.snapshots[..snapshots.len()].to_vec(),
        last_good,
        final_state,
        snapshots,
        snapshot_pairs,
        steps: sim.steps(),
        wall_seconds: start.elapsed().as_secs_f64(),
        timing_repeats: 1,
        pair_interactions: sim.pair_interactions(),
        crossings: sim.crossings(),
        budgets,
        failure,
    }
}
