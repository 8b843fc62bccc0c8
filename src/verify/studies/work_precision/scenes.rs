//! The scenes of the study (a Riemann tube, the TNT slab) at each resolution, one run's
//! work-precision point and the peers' lines.

use super::WorkPoint;
use super::params::Params;
use super::results::{Curve, PeerLine, Setting};
use super::timed::{RUNNER, Timing, timed_record};
use crate::assess::peer::Peer;
use crate::integrator::TimeStep;
use crate::integrator::run::{RunRecord, RunSpec};
use crate::methods::Method;
use crate::neighbors::SearchMethod;
use crate::particles::Particles;
use crate::pipeline::{PlannedRun, RunOf, StudyRuns};
use crate::problems::Problem as _;
use crate::problems::riemann_tube::{PAPER_PARTICLES, RiemannScene};
use crate::problems::scene::{self, Built, SceneKind, Tube};
use crate::problems::tnt_slab::TntSlab;
use crate::problems::tnt_slab::reference::DetonationReference;
use crate::run::SceneName;
use crate::verify::studies::StudyError;

/// A scene of the study at refinement `k`, with its measurement.
pub(super) enum SceneCase {
    Riemann(RiemannScene),
    Tnt(Box<(TntSlab, DetonationReference)>),
}

/// The coarsest TNT slab of the study: refinement `k` runs `N = TNT_BASE_PARTICLES k`.
pub const TNT_BASE_PARTICLES: usize = 250;

/// The scene `name` at refinement `k` (the shock tube, `N = 400 k`, and the TNT slab,
/// `N = 250 k`; another scene is one more arm that builds it and its error against its exact
/// reference).
pub(super) fn scene_case(name: SceneName, k: usize) -> Result<SceneCase, StudyError> {
    let base = match scene::kind(name) {
        SceneKind::Riemann(Tube::Paper) => PAPER_PARTICLES,
        SceneKind::Tnt => TNT_BASE_PARTICLES,
        _ => {
            return Err(StudyError::parameter(format!(
                "scene '{}' is not in this study (known: shock-tube, tnt-slab)",
                name.name()
            )));
        }
    };
    match scene::build(name, base * k) {
        Ok(Built::Riemann(s, _)) => Ok(SceneCase::Riemann(*s)),
        Ok(Built::Tnt(s, reference)) => Ok(SceneCase::Tnt(Box::new((*s, *reference)))),
        Ok(Built::Function(_)) => unreachable!("the function scene has no base count"),
        Err(e) => Err(StudyError::parameter(format!(
            "{} at k = {k}: {e}",
            name.name()
        ))),
    }
}

impl SceneCase {
    /// The run of `options` at the scene's step over `divisor`, without snapshots or energy
    /// budgets (they would add to the timed work).
    fn spec(&self, options: Method, divisor: f64) -> RunSpec {
        use crate::problems::Problem as _;
        let (initial, options, dt, t_end, bounds) = match self {
            SceneCase::Riemann(s) => (s.particles(), options, s.dt, s.t_end, s.bounds()),
            SceneCase::Tnt(c) => (
                TntSlab::particles(&c.0),
                c.0.method(options),
                c.0.dt,
                c.0.t_end,
                c.0.bounds(),
            ),
        };
        RunSpec {
            initial,
            options,
            time_step: TimeStep::Fixed(dt / divisor),
            t_end,
            snapshots: vec![],
            search: SearchMethod::Sorted,
            record_budgets: false,
            bounds,
        }
    }

    fn particle_count(&self) -> usize {
        match self {
            SceneCase::Riemann(s) => s.particle_count(),
            SceneCase::Tnt(c) => c.0.particles,
        }
    }

    /// The scene's error of the final `state` (see [`accuracy`]); `None` if not finite.
    pub(super) fn error(&self, state: &Particles) -> Option<f64> {
        let value = match self {
            SceneCase::Riemann(scene) => {
                let sol = scene.exact().ok()?;
                scene
                    .measure_final(state, &sol)
                    .errors
                    .get("rho")
                    .map(|e| e.l1)
            }
            SceneCase::Tnt(c) => {
                let (scene, reference) = (&c.0, &c.1);
                crate::problems::tnt_slab::measure::measure(scene, reference, state, scene.t_end)
                    .errors
                    .get("p")
                    .map(|e| e.l1 / reference.cj().p)
            }
        };
        value.filter(|v| v.is_finite())
    }

    /// The timed run of `options` on the scene at the scene's step over `divisor` (named by
    /// the scene at that step, as the scene studies name theirs, so that a scene study's run of
    /// the same trajectory serves it: [`crate::pipeline::Plan`]).
    pub(super) fn planned(&self, options: Method, divisor: f64, timing: Timing) -> PlannedRun {
        let spec = self.spec(options, divisor);
        match self {
            SceneCase::Riemann(s) => {
                let scene = RiemannScene {
                    dt: s.dt / divisor,
                    ..s.clone()
                };
                let of = RunOf {
                    runner: RUNNER,
                    problem: s.scene_name(),
                    settings: format!("{scene:?}"),
                };
                PlannedRun::timed(of, spec, move || scene.material(), timing)
            }
            SceneCase::Tnt(c) => {
                let slab = TntSlab {
                    dt: c.0.dt / divisor,
                    ..c.0.clone()
                };
                let of = RunOf {
                    runner: RUNNER,
                    problem: c.0.scene_name(),
                    settings: format!("{slab:?}"),
                };
                PlannedRun::timed(of, spec, move || TntSlab::material(&slab), timing)
            }
        }
    }
}

/// The timed run of `options` on `case` under the study's policy.
pub(super) fn planned_point(case: &SceneCase, options: Method, p: &Params) -> PlannedRun {
    let timing = Timing {
        min_seconds: p.min_timing_seconds,
        max_repeats: p.max_repeats,
    };
    case.planned(options, p.step_divisors.of(&options), timing)
}

/// The work-precision point of `case` at refinement `k` from its run's `record`.
pub(super) fn work_point(case: &SceneCase, k: usize, record: &RunRecord) -> WorkPoint {
    WorkPoint {
        k,
        particles: case.particle_count(),
        steps: record.steps,
        error: record.final_state.as_ref().and_then(|s| case.error(s)),
        pairs: record.pair_interactions,
        wall: record.wall_seconds,
        repeats: record.timing_repeats,
        failure: record.failure.as_ref().map(|f| {
            crate::measure::stability::Breakdown {
                cause: f.cause.name(),
                time: Some(f.time),
            }
            .describe()
        }),
    }
}

/// The setting of scene `name`, one of the study's ([`scene_case`]).
pub(super) fn setting(name: SceneName) -> Setting {
    match scene::kind(name) {
        SceneKind::Tnt => {
            let base = TntSlab::with_particles(TNT_BASE_PARTICLES);
            Setting::Tnt {
                base: TNT_BASE_PARTICLES,
                h0_over_dx: base.h0 / base.dx(),
                paper_dt: crate::problems::tnt_slab::PAPER_DT,
                paper_particles: crate::problems::tnt_slab::PAPER_PARTICLES,
            }
        }
        _ => Setting::Tube {
            base: crate::problems::riemann_tube::PAPER_PARTICLES,
        },
    }
}

/// A peer's runs on a scene: its harness twin's run at every refinement the peer has output
/// for, run once (its pair interactions only are read).
pub(super) struct PeerRuns {
    name: String,
    peer: &'static Peer,
    runs: Vec<(usize, PlannedRun)>,
}

impl PeerRuns {
    /// The runs, to declare.
    pub(super) fn runs(&self) -> impl Iterator<Item = &PlannedRun> {
        self.runs.iter().map(|(_, run)| run)
    }

    /// The peer's states at the same refinements, to declare: read and checked now, as the
    /// plan is made ([`Peer::planned_state`]).
    pub(super) fn states(&self) -> Result<Vec<PlannedRun>, StudyError> {
        self.runs
            .iter()
            .map(|(k, _)| {
                self.peer
                    .planned_state(400 * k)
                    .map_err(|e| StudyError::parameter(e.to_string()))
            })
            .collect()
    }
}

/// L1(rho) of the peer's declared state at `n` particles, measured as `gspm assess` measures
/// it (the state's masses do not enter the errors).
fn peer_l1_rho(peer: &Peer, n: usize, runs: &StudyRuns) -> Result<f64, StudyError> {
    let kept = runs.external_of(peer.scene.name(), peer.name, n)?;
    let state = crate::assess::record::state(&kept);
    let (target, t) = crate::assess::scene::target(peer.scene, n, Some(peer.t), peer.name)
        .map_err(|e| StudyError::parameter(e.to_string()))?;
    Ok(crate::assess::measure::measure(&target, t, &state, true).errors["rho"].l1)
}

/// Every peer's runs on `scene` (see [`PeerRuns`]), in the order of `p.peers`.
pub(super) fn peer_runs(p: &Params, scene: SceneName) -> Result<Vec<PeerRuns>, StudyError> {
    let once = Timing {
        min_seconds: 0.0,
        max_repeats: p.max_repeats,
    };
    let mut out = Vec::new();
    for name in &p.peers {
        let peer = crate::assess::peer::lookup(name).map_err(StudyError::parameter)?;
        let twin: Method = peer
            .twin
            .parse()
            .map_err(|e| StudyError::parameter(format!("{e}")))?;
        let ks = p
            .refinement
            .iter()
            .filter(|&&k| peer.particles.contains(&(400 * k)));
        let runs = ks
            .filter(|_| peer.scene == scene)
            .map(|&k| {
                let case = scene_case(scene, k)?;
                Ok((k, case.planned(twin, p.step_divisors.of(&twin), once)))
            })
            .collect::<Result<_, StudyError>>()?;
        out.push(PeerRuns {
            name: name.clone(),
            peer,
            runs,
        });
    }
    Ok(out)
}

/// Each peer's line for the pair-interaction chart: its L1(rho) (assessed from its output,
/// `src/assess/`) at every refinement it has, placed at the pair interactions of its harness
/// twin's run at that `N`, since the peer's own cost is not measured here; a peer without
/// output on the scene has no line.
pub(super) fn peer_lines(
    peers: &[PeerRuns],
    runs: &StudyRuns,
) -> Result<Vec<PeerLine>, StudyError> {
    let mut out = Vec::new();
    for PeerRuns {
        name,
        peer,
        runs: twin_runs,
    } in peers
    {
        let (mut x, mut y) = (Vec::new(), Vec::new());
        for (k, run) in twin_runs {
            x.push(timed_record(runs, run)?.pair_interactions as f64);
            y.push(peer_l1_rho(peer, 400 * k, runs)?);
        }
        if !x.is_empty() {
            out.push(PeerLine {
                name: name.clone(),
                twin: peer.twin.to_string(),
                curve: Curve { x, y },
            });
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::super::accuracy::accuracy;
    use super::*;

    #[test]
    fn the_tnt_slab_is_refined_from_its_base_and_judged_by_l1_p() {
        let Ok(SceneCase::Tnt(c)) = scene_case(SceneName::TntSlab, 4) else {
            panic!("the TNT slab is a scene of the study")
        };
        let (scene, reference) = *c;
        assert_eq!(scene.particles, 4 * TNT_BASE_PARTICLES);
        assert_eq!(accuracy(SceneName::TntSlab).key, "l1_p_over_cj");
        assert_eq!(accuracy(SceneName::ShockTube).key, "l1_rho");
        // the exact state has no error; a state 1 % high in p behind the front has about 1 %
        // of the mean p there, which lies between the plateau and p_cj
        let case = SceneCase::Tnt(Box::new((scene.clone(), reference.clone())));
        let mut state = TntSlab::particles(&scene);
        let t = scene.t_end;
        for i in 0..state.len() {
            let x = state.x[i] - scene.detonation_point;
            let exact = reference.sample(x, t);
            (state.rho[i], state.v[i], state.p[i], state.e[i]) =
                (exact.rho, exact.u, exact.p, exact.e);
        }
        let exact = case.error(&state).expect("finite");
        assert!(exact < 1e-12, "{exact}");
        state.p.iter_mut().for_each(|p| *p *= 1.01);
        let off = case.error(&state).expect("finite");
        let (_, p_plateau, _, _) = reference.plateau();
        let p_cj = reference.cj().p;
        assert!(
            off > 0.01 * p_plateau / p_cj && off < 0.01,
            "{off} outside [{}, 0.01]",
            0.01 * p_plateau / p_cj
        );
    }
}
