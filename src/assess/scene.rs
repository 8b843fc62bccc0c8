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
use crate::problems::riemann_tube::RiemannScene;
use crate::problems::scene::{self, SceneError, SceneKind};
use crate::problems::tnt_slab::TntSlab;
use crate::riemann::exact::RiemannSolution;
use crate::run::request::SceneName;

/// A scene ready to compare a state on: the scene as the factory builds it
/// ([`scene::Built`]: a Riemann tube, the TNT slab or the function scene, with its exact
/// reference).
pub use crate::problems::scene::Built as Target;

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
    if let (SceneKind::Function, Some(t)) = (scene::kind(name), t) {
        return Err(AssessError::option(
            "--t",
            t,
            "the function scene is static: no time applies",
        ));
    }
    let built = scene::with_particles(name, n).map_err(|e| match e {
        SceneError::Count(rule) => count(rule),
        SceneError::Reference(why) => AssessError::option(name.name(), n, why),
    })?;
    let t = match &built {
        Target::Function(_) => 0.0,
        Target::Tnt(scene, _) => tnt_time(scene, t)?,
        Target::Riemann(scene, exact) => riemann_time(name, scene, exact, t)?,
    };
    Ok((built, t))
}

/// The time a TNT-slab state is compared at: `t` (default `t_end`) while the fronts have not
/// reached the ends, where the exact reference stops holding.
fn tnt_time(scene: &TntSlab, t: Option<f64>) -> Result<f64, AssessError> {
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
    Ok(t)
}

/// The time a Riemann-tube state is compared at: `t` (default `t_end`) while its Riemann
/// waves stay inside the window the free-end waves have not reached.
fn riemann_time(
    name: SceneName,
    scene: &RiemannScene,
    exact: &RiemannSolution,
    t: Option<f64>,
) -> Result<f64, AssessError> {
    let t = t.unwrap_or(scene.t_end);
    let window = scene.window(t);
    if !(window.0 < window.1 && scene.waves_inside(exact, t)) {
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
    Ok(t)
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
