//! One `N`: the harness's run of the peer's twin, and the three states measured (the book's,
//! the run's synchronised state and its raw leapfrog state).

use super::StudyError;
use crate::assess::assessed::Assessed;
use crate::assess::peer::Peer;
use crate::assess::record;
use crate::integrator::run::run_keeping_raw;
use crate::measure::norms::ErrorNorms;
use crate::methods::Method;
use crate::neighbors::SearchMethod;
use crate::particles::Particles;
use crate::pipeline::{NoForcing, PlannedRun, RunOf, StudyRuns};
use crate::problems::Problem;
use crate::problems::riemann_tube::case::measured;
use crate::problems::riemann_tube::{PAPER_PARTICLES, RiemannScene};
use crate::riemann::exact::RiemannSolution;
use std::collections::BTreeMap;

/// The three states of one `N` and their measurements.
pub(super) struct Level {
    pub(super) n: usize,
    pub(super) scene: RiemannScene,
    pub(super) exact: RiemannSolution,
    pub(super) book: Particles,
    pub(super) run: Particles,
    pub(super) raw: Particles,
    /// The errors of the states, in the order of [`super::STATES`].
    pub(super) errors: [BTreeMap<String, ErrorNorms>; 3],
}

/// The harness's run of the peer's twin at `N = n`: `gspm run`'s run, keeping its raw end
/// state too.
pub(super) fn planned(peer: &Peer, n: usize) -> Result<PlannedRun, StudyError> {
    let scene = RiemannScene::paper(n / PAPER_PARTICLES);
    let method: Method = peer
        .twin
        .parse()
        .map_err(|e| StudyError::parameter(format!("{e}")))?;
    let spec = scene.run_spec(method, &[], SearchMethod::Sorted);
    let of = RunOf {
        runner: "scene-keeping-raw",
        problem: scene.name,
        settings: format!("{scene:?}"),
    };
    Ok(PlannedRun::integrator(
        of,
        spec,
        move || (scene.material(), None::<NoForcing>),
        run_keeping_raw,
    ))
}

/// The level at `N = n` from its declared run and the peer's declared state.
pub(super) fn level(peer: &Peer, n: usize, runs: &StudyRuns) -> Result<Level, StudyError> {
    let state = runs.external_of(peer.scene.name(), peer.name, n)?;
    let Assessed::Particles(book) = record::state(&state) else {
        return Err(StudyError::parameter("the peer's state is not particles"));
    };
    let scene = RiemannScene::paper(n / PAPER_PARTICLES);
    let exact = scene.exact().map_err(|source| StudyError::Riemann {
        case: scene.name.into(),
        source,
    })?;
    let record = runs.record(&planned(peer, n)?)?;
    let (Some(run), Some((_, raw))) = (&record.final_state, &record.last_good) else {
        let cause = record.failure.as_ref().map_or("none", |f| f.cause.name());
        return Err(StudyError::parameter(format!(
            "{} broke down: {cause}",
            peer.twin
        )));
    };
    let (run, raw) = (run.clone(), raw.clone());
    let errors = [&book, &run, &raw].map(|s| measured(&scene, &exact, Some(s), peer.t).0);
    Ok(Level {
        n,
        scene,
        exact,
        book,
        run,
        raw,
        errors,
    })
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;
    use crate::assess::peer::lookup;
    use crate::pipeline::{Plan, Runs};

    /// The level at `n`, its run and the peer's state planned and run on their own.
    pub(in super::super) fn alone(peer: &Peer, n: usize) -> Level {
        let declared = [planned(peer, n).unwrap(), peer.planned_state(n).unwrap()];
        let mut plan = Plan::new();
        plan.add("peers", &declared);
        let runs = Runs::execute(&plan);
        level(peer, n, &runs.for_study(&declared)).unwrap()
    }

    /// The harness's run as the study measures it is `gspm run`'s: the same errors.
    #[test]
    fn the_run_state_is_gspm_runs_final_state() {
        let peer = lookup("liu-book-fortran").unwrap();
        let l = alone(peer, 400);
        let record = l
            .scene
            .run(peer.twin.parse().unwrap(), &[], SearchMethod::Sorted);
        let state = record.final_state.unwrap();
        assert_eq!(state.rho, l.run.rho);
        assert_eq!(state.x, l.run.x);
        let (errors, _) = measured(&l.scene, &l.exact, Some(&state), peer.t);
        assert_eq!(errors, l.errors[1]);
    }

    #[test]
    fn assessing_the_peer_gives_the_studys_book_errors() {
        let peer = lookup("liu-book-fortran").unwrap();
        let l = alone(peer, 400);
        let a = crate::assess::assess(&peer.request(400)).unwrap();
        assert_eq!(a.summary.errors, l.errors[0]);
    }
}
