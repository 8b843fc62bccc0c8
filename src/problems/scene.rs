//! The scenes by name: what each one is and how it is built. [`kind`] is the one table from a
//! [`SceneName`] to its problem; `gspm run`, `gspm assess`, the `variants` filter and the
//! studies ask it (and the functions here) instead of dispatching on the name themselves.
//!
//! Adding a scene is one [`SceneName`] and one entry of [`kind`]; a new Riemann tube is one
//! more [`Tube`] (a later one may carry user-given states beside [`Tube::Toro`]'s).

use super::Problem as _;
use super::discontinuous_function::{self, FunctionScene};
use super::resources;
use super::riemann_tube::{self, PAPER_PARTICLES, RiemannScene};
use super::tnt_slab::reference::DetonationReference;
use super::tnt_slab::{self, MAX_PARTICLES as TNT_MAX, MIN_PARTICLES as TNT_MIN, TntSlab};
use crate::methods::{Method, Scheme};
use crate::riemann::exact::RiemannSolution;
use crate::run::request::{InputError, MAX_PARTICLES, RunRequest, SceneName};

/// A validated case of one scene.
#[derive(Debug, Clone)]
pub enum Case {
    /// The static function scene with its scheme.
    Function(FunctionScene, Scheme),
    /// A Riemann tube, its exact solution and the method.
    Riemann(Box<RiemannScene>, Box<RiemannSolution>, Method),
    /// The TNT slab, its exact reference and the method as it runs it (`h` by eq. 28).
    Tnt(Box<TntSlab>, Box<DetonationReference>, Method),
}

/// What a scene is: its kind of problem.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SceneKind {
    /// Eq. (24) sampled by particles, static (section 5.1).
    Function,
    /// A Riemann tube of ideal gas, from the initial states of its [`Tube`].
    Riemann(Tube),
    /// The TNT slab: JWL with a programmed burn (section 5.3).
    Tnt,
}

/// Which Riemann tube: its initial states and layout.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Tube {
    /// The paper's shock tube (section 5.2): its states on the uneven 4:1 layout, `N = 400 k`.
    Paper,
    /// Toro's test `n` (his Table 4.1) on the even layout ([`RiemannScene::toro`]).
    Toro(usize),
}

/// What scene `name` is: the one table of the scenes.
pub fn kind(name: SceneName) -> SceneKind {
    match name {
        SceneName::DiscontinuousFunction => SceneKind::Function,
        SceneName::ShockTube => SceneKind::Riemann(Tube::Paper),
        SceneName::Toro1 => SceneKind::Riemann(Tube::Toro(1)),
        SceneName::Toro2 => SceneKind::Riemann(Tube::Toro(2)),
        SceneName::Toro3 => SceneKind::Riemann(Tube::Toro(3)),
        SceneName::Toro4 => SceneKind::Riemann(Tube::Toro(4)),
        SceneName::Toro5 => SceneKind::Riemann(Tube::Toro(5)),
        SceneName::TntSlab => SceneKind::Tnt,
    }
}

/// Why scene `name` cannot run `method`, if it cannot (the rule `gspm run` applies).
pub fn refuses(name: SceneName, method: &Method) -> Option<String> {
    method.unsupported().or_else(|| kind(name).refuses(method))
}

/// Scene `name` as `gspm run` builds it from `req` (its counts and settings), validated; the
/// options that apply to no scene of its kind are refused before, by [`super::prepare`].
pub fn case(name: SceneName, req: &RunRequest) -> Result<Case, InputError> {
    Ok(match kind(name) {
        SceneKind::Function => {
            let (scene, scheme) = discontinuous_function::case::prepare(req)?;
            Case::Function(scene, scheme)
        }
        SceneKind::Riemann(tube) => {
            let (scene, exact) = riemann_tube::case::scene(name, tube, req)?;
            resources::check(&scene, req)?;
            Case::Riemann(Box::new(scene), Box::new(exact), req.method())
        }
        SceneKind::Tnt => {
            let (scene, reference, method) = tnt_slab::case::prepare(req)?;
            resources::check(&scene, req)?;
            Case::Tnt(Box::new(scene), Box::new(reference), method)
        }
    })
}

/// A scene built: its problem and the exact reference it is measured against.
#[derive(Debug, Clone)]
pub enum Built {
    /// The static function scene (its exact values are eq. 24 itself).
    Function(FunctionScene),
    /// A Riemann tube and its exact solution.
    Riemann(Box<RiemannScene>, Box<RiemannSolution>),
    /// The TNT slab and its exact C-J + Taylor-wave reference.
    Tnt(Box<TntSlab>, Box<DetonationReference>),
}

/// Why a scene cannot be built with a particle count.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SceneError {
    /// No layout of the scene has this count; the rule in words ([`SceneKind::count_rule`]).
    #[error("{0}")]
    Count(String),
    /// The layout exists but its exact reference cannot be built.
    #[error("{0}")]
    Reference(String),
}

/// Scene `name` as `gspm run` lays it out with `n` particles, with its exact reference; a
/// count outside those `gspm run` accepts is [`SceneError::Count`].
pub fn with_particles(name: SceneName, n: usize) -> Result<Built, SceneError> {
    let kind = kind(name);
    if !kind.accepts(n) {
        return Err(SceneError::Count(kind.count_rule()));
    }
    kind.build(n)
}

/// Scene `name` laid out with `n` particles as [`with_particles`], without `gspm run`'s upper
/// limits on `n` (a study may refine further; the TNT slab still checks its count).
pub fn build(name: SceneName, n: usize) -> Result<Built, SceneError> {
    kind(name).build(n)
}

impl SceneKind {
    /// Why this kind of scene cannot run `method` (besides [`Method::unsupported`]).
    pub fn refuses(self, method: &Method) -> Option<String> {
        match self {
            SceneKind::Function => discontinuous_function::case::refuses(method),
            SceneKind::Riemann(_) => None,
            SceneKind::Tnt => TntSlab::default().refuses(method),
        }
    }

    /// The particle counts the scene is laid out with, in words.
    pub fn count_rule(self) -> String {
        match self {
            SceneKind::Function => format!("4 to {MAX_PARTICLES} particles"),
            SceneKind::Riemann(Tube::Paper) => format!(
                "N = 400 k particles (the paper's layout refined k times), up to {MAX_PARTICLES}"
            ),
            SceneKind::Riemann(Tube::Toro(_)) => {
                "the particle counts of its even layout (gspm run writes them)".into()
            }
            SceneKind::Tnt => format!("{TNT_MIN} to {TNT_MAX} particles"),
        }
    }

    /// Whether `n` is within the counts `gspm run` accepts (the layout may still lack it).
    fn accepts(self, n: usize) -> bool {
        match self {
            SceneKind::Function => (4..=MAX_PARTICLES as usize).contains(&n),
            SceneKind::Riemann(Tube::Paper) => n as i64 <= MAX_PARTICLES,
            SceneKind::Riemann(Tube::Toro(_)) => true,
            SceneKind::Tnt => (TNT_MIN..=TNT_MAX).contains(&n),
        }
    }

    /// The scene laid out with `n` particles and its exact reference.
    fn build(self, n: usize) -> Result<Built, SceneError> {
        let no_layout = || SceneError::Count(self.count_rule());
        match self {
            SceneKind::Function => Ok(Built::Function(FunctionScene {
                particles: n,
                ..FunctionScene::default()
            })),
            SceneKind::Riemann(tube) => {
                let scene = tube.with_particles(n).ok_or_else(no_layout)?;
                let exact = scene
                    .exact()
                    .map_err(|e| SceneError::Reference(e.to_string()))?;
                Ok(Built::Riemann(Box::new(scene), Box::new(exact)))
            }
            SceneKind::Tnt => {
                let scene = TntSlab::with_particles(n);
                let reference = scene
                    .validate()
                    .map_err(|e| SceneError::Reference(e.to_string()))?;
                Ok(Built::Tnt(Box::new(scene), Box::new(reference)))
            }
        }
    }
}

impl Tube {
    /// The tube laid out with `n` particles in all, if its layout has that count.
    fn with_particles(self, n: usize) -> Option<RiemannScene> {
        match self {
            Tube::Paper => (n > 0 && n.is_multiple_of(PAPER_PARTICLES))
                .then(|| RiemannScene::paper(n / PAPER_PARTICLES)),
            Tube::Toro(number) => toro_with_particles(number, n),
        }
    }
}

/// Toro's test `number` with `n` particles in all: the even layout's count grows with the
/// particles per unit length (`gspm run` accepts 20 to `MAX_PARTICLES / 4`), so bisect for
/// the one that gives `n`.
fn toro_with_particles(number: usize, n: usize) -> Option<RiemannScene> {
    let count = |per_unit: usize| RiemannScene::toro(number, per_unit).map(|s| s.particle_count());
    let (mut lo, mut hi) = (20usize, (MAX_PARTICLES / 4) as usize);
    while lo < hi {
        let mid = lo + (hi - lo) / 2;
        if count(mid)? < n {
            lo = mid + 1;
        } else {
            hi = mid;
        }
    }
    (count(lo)? == n)
        .then(|| RiemannScene::toro(number, lo))
        .flatten()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::methods::REGISTRY;
    use clap::ValueEnum;

    fn request(name: SceneName) -> RunRequest {
        RunRequest {
            scene: Some(name),
            ..RunRequest::default()
        }
    }

    /// The scene name and particle count of a `gspm run` case.
    fn laid_out(case: &Case) -> (&'static str, usize) {
        match case {
            Case::Function(s, _) => ("discontinuous-function", s.particles),
            Case::Riemann(s, _, _) => (s.name, s.particle_count()),
            Case::Tnt(s, _, _) => ("tnt-slab", s.particles),
        }
    }

    #[test]
    fn every_scene_builds_as_named_and_its_run_count_builds_the_same_scene_again() {
        for &name in SceneName::value_variants() {
            let case = case(name, &request(name)).unwrap();
            let (scene, n) = laid_out(&case);
            assert_eq!(scene, name.name());
            let same = match (with_particles(name, n).unwrap(), &case) {
                (Built::Function(a), Case::Function(b, _)) => a.particles == b.particles,
                (Built::Riemann(a, _), Case::Riemann(b, _, _)) => *a == **b,
                (Built::Tnt(a, _), Case::Tnt(b, _, _)) => a.particles == b.particles,
                _ => false,
            };
            assert!(same, "{}: {n} particles build another scene", name.name());
        }
    }

    #[test]
    fn counts_without_a_layout_are_refused_with_the_rule() {
        for (name, n) in [
            (SceneName::ShockTube, 401),
            (SceneName::ShockTube, 0),
            (SceneName::Toro1, 19),
            (SceneName::TntSlab, TNT_MIN - 1),
            (SceneName::TntSlab, TNT_MAX + 1),
            (SceneName::DiscontinuousFunction, 3),
        ] {
            let Err(SceneError::Count(rule)) = with_particles(name, n) else {
                panic!("{} lays out {n} particles", name.name())
            };
            assert_eq!(rule, kind(name).count_rule());
        }
        // a study may refine the paper's tube past gspm run's limit
        let k = MAX_PARTICLES as usize / PAPER_PARTICLES + 1;
        assert!(with_particles(SceneName::ShockTube, PAPER_PARTICLES * k).is_err());
        assert!(build(SceneName::ShockTube, PAPER_PARTICLES * k).is_ok());
        // past its limit the slab is refused by its own check, in the slab's words
        let Err(SceneError::Reference(why)) = build(SceneName::TntSlab, TNT_MAX + 1) else {
            panic!("the slab lays out at most {TNT_MAX} particles")
        };
        assert!(
            why.starts_with(&format!("particles = {} is not allowed", TNT_MAX + 1)),
            "{why}"
        );
        assert!(matches!(
            kind(SceneName::ShockTube),
            SceneKind::Riemann(Tube::Paper)
        ));
    }

    #[test]
    fn a_refused_variant_is_exactly_one_that_gspm_run_refuses() {
        for &name in SceneName::value_variants() {
            for v in REGISTRY {
                let req = RunRequest {
                    variant: Some(v.method()),
                    ..request(name)
                };
                let run_refuses = matches!(
                    super::super::prepare(&req),
                    Err(InputError::MethodNotApplicable { .. })
                );
                assert_eq!(
                    refuses(name, &v.method()).is_some(),
                    run_refuses,
                    "{} on {}",
                    v.name,
                    name.name()
                );
            }
        }
        let sph_book_c = "sph+book-c".parse().unwrap();
        assert!(refuses(SceneName::TntSlab, &sph_book_c).is_some());
        assert!(refuses(SceneName::Toro3, &sph_book_c).is_none());
    }
}
