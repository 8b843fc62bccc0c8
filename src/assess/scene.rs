//! The scene a state is compared on: the scene `gspm run` would lay out for the state's
//! particle count, its exact solution, and the time of the comparison.
//!
//! - `shock-tube`: `N = 400 k` particles, the paper's layout refined `k` times (`h = 0.015/k`),
//!   as `gspm run shock-tube --particles N`;
//! - `toro-1` ... `toro-5`: the even layout with `N` particles (`gspm run toro-K --particles P`
//!   for the `P` per unit length that lays out `N`);
//! - `tnt-slab`: `N` cells on the slab, as `gspm run tnt-slab --particles N`;
//! - `discontinuous-function`: `N` cell centres on `[-1, 1]`, no time.
//!
//! `t` defaults to the scene's end time. A Riemann tube is compared only while its Riemann
//! waves stay inside the window the free-end waves have not reached; the TNT slab's exact
//! reference holds until the fronts reach the ends.

use super::error::{AssessError, Location};
use crate::problems::discontinuous_function::FunctionScene;
use crate::problems::riemann_tube::{PAPER_PARTICLES, RiemannScene};
use crate::problems::tnt_slab::reference::DetonationReference;
use crate::problems::tnt_slab::{MAX_PARTICLES as TNT_MAX, MIN_PARTICLES as TNT_MIN, TntSlab};
use crate::riemann::exact::RiemannSolution;
use crate::run::request::{MAX_PARTICLES, SceneName};

/// A scene ready to compare a state on.
#[derive(Debug, Clone)]
pub enum Target {
    /// A Riemann tube and its exact solution.
    Riemann(Box<RiemannScene>, Box<RiemannSolution>),
    /// The TNT slab and its exact reference.
    Tnt(Box<TntSlab>, Box<DetonationReference>),
    /// The static function scene.
    Function(FunctionScene),
}

/// The scene `name` laid out for `n` particles, and the time `t` (or the scene's end time) it
/// is compared at. `file` is the input that fixed `n`, for messages.
pub fn target(
    name: SceneName,
    n: usize,
    t: Option<f64>,
    file: &str,
) -> Result<(Target, f64), AssessError> {
    let count = |rule: String| {
        AssessError::at(
            Location::file(file),
            format!("{n} particles: {} compares {rule}", name.name()),
        )
    };
    if let Some(t) = t.filter(|t| !(t.is_finite() && *t > 0.0)) {
        return Err(AssessError::option("--t", t, "a finite time > 0"));
    }
    match name {
        SceneName::DiscontinuousFunction => {
            if let Some(t) = t {
                return Err(AssessError::option(
                    "--t",
                    t,
                    "the function scene is static: no time applies",
                ));
            }
            if !(4..=MAX_PARTICLES as usize).contains(&n) {
                return Err(count(format!("4 to {MAX_PARTICLES} particles")));
            }
            let scene = FunctionScene {
                particles: n,
                ..FunctionScene::default()
            };
            Ok((Target::Function(scene), 0.0))
        }
        SceneName::TntSlab => {
            if !(TNT_MIN..=TNT_MAX).contains(&n) {
                return Err(count(format!("{TNT_MIN} to {TNT_MAX} particles")));
            }
            let scene = TntSlab::with_particles(n);
            let reference = scene
                .validate()
                .map_err(|e| AssessError::option("tnt-slab", n, e.to_string()))?;
            let (left, right) = scene.arrival_at_ends();
            let t = t.unwrap_or(scene.t_end);
            if t > left.min(right) {
                return Err(AssessError::option(
                    "--t",
                    t,
                    format!(
                        "the exact reference holds until the fronts reach the ends, at t = {}",
                        left.min(right)
                    ),
                ));
            }
            Ok((Target::Tnt(Box::new(scene), Box::new(reference)), t))
        }
        _ => {
            let scene = riemann_scene(name, n).ok_or_else(|| {
                count(match name {
                    SceneName::ShockTube => format!(
                        "N = 400 k particles (the paper's layout refined k times), up to {MAX_PARTICLES}"
                    ),
                    _ => "the particle counts of its even layout (gspm run writes them)".into(),
                })
            })?;
            let exact = scene
                .exact()
                .map_err(|e| AssessError::option(name.name(), n, e.to_string()))?;
            let t = t.unwrap_or(scene.t_end);
            let window = scene.window(t);
            if !(window.0 < window.1 && scene.waves_inside(&exact, t)) {
                return Err(AssessError::option(
                    "--t",
                    t,
                    format!(
                        "the exact solution of {} holds only while its waves stay inside the window the free-end waves have not reached (at this t: [{}, {}])",
                        name.name(),
                        window.0,
                        window.1
                    ),
                ));
            }
            Ok((Target::Riemann(Box::new(scene), Box::new(exact)), t))
        }
    }
}

/// The Riemann scene `gspm run` lays out with `n` particles, if it lays out any.
fn riemann_scene(name: SceneName, n: usize) -> Option<RiemannScene> {
    if name == SceneName::ShockTube {
        return (n > 0 && n.is_multiple_of(PAPER_PARTICLES) && n as i64 <= MAX_PARTICLES)
            .then(|| RiemannScene::paper(n / PAPER_PARTICLES));
    }
    let number = match name {
        SceneName::Toro1 => 1,
        SceneName::Toro2 => 2,
        SceneName::Toro3 => 3,
        SceneName::Toro4 => 4,
        _ => 5,
    };
    let count = |per_unit: usize| RiemannScene::toro(number, per_unit).map(|s| s.particle_count());
    // the count grows with the particles per unit length: bisect for the one that gives n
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

impl Target {
    /// The region the scene measures in at `t`, `(lo, hi, what)`, that a state must span.
    pub fn region(&self, t: f64) -> (f64, f64, String) {
        match self {
            Target::Riemann(scene, _) => {
                let (lo, hi) = scene.window(t);
                (lo, hi, format!("the window [{lo}, {hi}] at t = {t}"))
            }
            Target::Tnt(scene, _) => {
                let (a, b) = scene.domain;
                let h0 = scene.nominal_h0();
                let (lo, hi) = (a + 2.0 * h0, b - 2.0 * h0);
                (lo, hi, format!("the slab clear of its ends, [{lo}, {hi}]"))
            }
            Target::Function(scene) => {
                let (lo, hi) = (-1.0 + scene.dx(), 1.0 - scene.dx());
                (lo, hi, format!("[-1, 1] to within a spacing, [{lo}, {hi}]"))
            }
        }
    }
}
