//! A [`PlannedRun`] of the integrator: a [`RunSpec`] with its material (and forcing), its
//! description built from the spec itself, so that nothing that decides the record is left out
//! of the identity.

use super::planned_run::{PlannedRun, RunDescription};
use super::shared_run::Shareable;
use super::timing::Timing;
use crate::integrator::run::{RunRecord, RunSpec};
use crate::integrator::{Forcing, TimeStep};
use crate::material::Material;
use crate::methods::Method;
use crate::neighbors::SearchMethod;
use crate::particles::Particles;
use crate::problems::Problem;
use crate::run::checksum::Sha256;

/// A guess of the steps of an adaptive-step run (its step is known only as it runs).
const ADAPTIVE_STEPS_GUESS: f64 = 1000.0;

/// The steps `time_step` takes to `t_end` (a guess for an adaptive step).
pub(super) fn steps(time_step: TimeStep, t_end: f64) -> f64 {
    match time_step {
        TimeStep::Fixed(dt) if dt > 0.0 => (t_end / dt).ceil(),
        _ => ADAPTIVE_STEPS_GUESS,
    }
}

fn step_text(time_step: TimeStep) -> String {
    match time_step {
        TimeStep::Fixed(dt) => format!("dt = {dt}"),
        TimeStep::Cfl { number, max } => format!("cfl = {number} (dt <= {max})"),
    }
}

/// The SHA-256 of every field of `state`, bit for bit.
fn digest(state: &Particles) -> String {
    let mut bytes = Vec::with_capacity(8 * 9 * (state.len() + 1));
    for field in [
        &state.x,
        &state.v,
        &state.m,
        &state.rho,
        &state.e,
        &state.p,
        &state.c,
        &state.h,
        &state.alpha,
    ] {
        bytes.extend_from_slice(&(field.len() as u64).to_le_bytes());
        for value in field {
            bytes.extend_from_slice(&value.to_bits().to_le_bytes());
        }
    }
    let mut hash = Sha256::default();
    hash.update(&bytes);
    hash.hex()
}

/// What an integrator run is, besides its spec: the scene's name and settings, and the
/// runner's name (the code path that makes its record).
pub struct RunOf<'a> {
    /// The runner (`scene`, `timed`, `jittered`, ...).
    pub runner: &'static str,
    /// The scene's name.
    pub problem: &'a str,
    /// The scene's full settings and the runner's own parameters, as exact text.
    pub settings: String,
}

impl PlannedRun {
    /// The run of `spec` with `material` and `forcing` (built when it runs, from `setup`),
    /// carried out by `then` (which may, for example, repeat it for timing).
    pub fn integrator<M, F>(
        of: RunOf<'_>,
        spec: RunSpec,
        setup: impl Fn() -> (M, Option<F>) + Send + Sync + 'static,
        then: impl Fn(&RunSpec, &dyn Material, Option<&dyn Forcing>) -> RunRecord
        + Send
        + Sync
        + 'static,
    ) -> Self
    where
        M: Material + 'static,
        F: Forcing + 'static,
    {
        let description = describe(&of, &spec);
        let estimate = steps(spec.time_step, spec.t_end);
        PlannedRun::new(description, estimate, move || {
            let (material, forcing) = setup();
            then(
                &spec,
                &material,
                forcing.as_ref().map(|f| f as &dyn Forcing),
            )
        })
    }

    /// [`Self::integrator`] for a plain run: no forcing, run once. A fixed-step one may serve
    /// other runs of its trajectory ([`super::shared_run`]).
    pub fn plain<M: Material + 'static>(
        of: RunOf<'_>,
        spec: RunSpec,
        material: impl Fn() -> M + Send + Sync + 'static,
    ) -> Self {
        let share = shareable(&of, &spec, None, unforced(material));
        member(describe(&of, &spec), share)
    }

    /// A run without forcing repeated for its wall time under `timing` (its settings are
    /// `of`'s and the policy's). A fixed-step one may serve other runs of its trajectory.
    pub fn timed<M: Material + 'static>(
        of: RunOf<'_>,
        spec: RunSpec,
        material: impl Fn() -> M + Send + Sync + 'static,
        timing: Timing,
    ) -> Self {
        let share = shareable(&of, &spec, Some(timing), unforced(material));
        let described = RunOf {
            settings: timing.settings(&of.settings),
            ..of
        };
        member(describe(&described, &spec), share)
    }
}

/// The setup of a run without forcing.
fn unforced<M: Material + 'static>(
    material: impl Fn() -> M + Send + Sync + 'static,
) -> impl Fn() -> (Box<dyn Material>, Option<Box<dyn Forcing>>) + Send + Sync + 'static {
    move || (Box::new(material()) as Box<dyn Material>, None)
}

/// The run `description` names, carried out by `share`; the plan may merge it with others of
/// its trajectory when its step is fixed.
fn member(description: RunDescription, share: Shareable) -> PlannedRun {
    let fixed = matches!(share.spec.time_step, TimeStep::Fixed(_));
    let estimate = steps(share.spec.time_step, share.spec.t_end);
    let run = PlannedRun::new(description, estimate, {
        let share = share.clone();
        move || share.run()
    });
    if fixed { run.shareable_as(share) } else { run }
}

/// The description of the run of `spec` that `of` names: everything that decides its record.
fn describe(of: &RunOf<'_>, spec: &RunSpec) -> RunDescription {
    RunDescription {
        gspm: env!("CARGO_PKG_VERSION"),
        runner: of.runner,
        problem: of.problem.to_string(),
        method: spec.options.to_string(),
        particles: spec.initial.len(),
        step: step_text(spec.time_step),
        t_end: spec.t_end,
        snapshots: spec.snapshots.clone(),
        settings: format!(
            "{}; method {:?}; step {:?}; search {:?}; budgets {}; bounds {:?}; initial state {}",
            of.settings,
            spec.options,
            spec.time_step,
            spec.search,
            spec.record_budgets,
            spec.bounds,
            digest(&spec.initial)
        ),
        measure: String::new(),
    }
}

/// The run of `spec` as one member of a shared run: its trajectory's identity is its
/// description without the runner, the snapshots, the budgets and the timing.
fn shareable(
    of: &RunOf<'_>,
    spec: &RunSpec,
    timing: Option<Timing>,
    setup: impl Fn() -> (Box<dyn Material>, Option<Box<dyn Forcing>>) + Send + Sync + 'static,
) -> Shareable {
    let description = RunDescription {
        runner: "",
        snapshots: Vec::new(),
        settings: format!(
            "{}; method {:?}; step {:?}; search {:?}; bounds {:?}; initial state {}",
            of.settings,
            spec.options,
            spec.time_step,
            spec.search,
            spec.bounds,
            digest(&spec.initial)
        ),
        ..describe(of, spec)
    };
    Shareable {
        trajectory: description.key(),
        description,
        spec: spec.clone(),
        setup: std::sync::Arc::new(setup),
        timing,
    }
}

impl PlannedRun {
    /// The run [`Problem::run`] makes of `problem` with `method` (runner `scene`): the same
    /// spec, so that every study asking for this scene and method shares it.
    pub fn problem<P>(problem: &P, method: Method, snapshots: &[f64], search: SearchMethod) -> Self
    where
        P: Problem + Clone + std::fmt::Debug + Send + 'static,
        P::Material: 'static,
    {
        let spec = problem.run_spec(method, snapshots, search);
        let of = RunOf {
            runner: "scene",
            problem: problem.scene_name(),
            settings: format!("{problem:?}"),
        };
        let problem = problem.clone();
        Self::plain(of, spec, move || problem.material())
    }
}

/// The forcing of a run that has none.
pub struct NoForcing;

impl Forcing for NoForcing {
    fn impose(&self, _t: f64, _state: &mut Particles) {}
    fn add_sources(&self, _t: f64, _state: &Particles, _rates: &mut crate::methods::Rates) {}
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_digest_sees_every_bit_of_every_field() {
        let a = Particles::zeros(3);
        let mut b = a.clone();
        b.alpha[2] = f64::from_bits(1);
        assert_ne!(digest(&a), digest(&b));
        assert_eq!(digest(&a), digest(&a.clone()));
        assert_ne!(digest(&Particles::zeros(2)), digest(&a));
    }
}
