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
//!
//! A Riemann state the harness has no layout for (another count, another domain: a state that
//! does not span the layout's window), a state given `--window`, and a state of the user's
//! own problem ([`Problem::Riemann`]) are compared on an external tube ([`external`]): the
//! problem's states over the state's own extent, in the window of [`super::window`].

use super::error::{AssessError, Location};
use super::problem::{GIVEN_RIEMANN_NAME, GivenRiemann, Problem};
use super::state::ReadState;
use super::window::{self, MeasuredRegion};
use crate::problems::riemann_tube::Layout;
use crate::problems::riemann_tube::RiemannScene;
use crate::problems::scene::Tube;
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
    laid_out(name, n, t, file)?.ok_or_else(|| count_error(name, n, file))
}

/// [`target`], or `None` for a Riemann tube without a layout of `n` particles (it is then
/// compared on an [`external`] tube).
pub fn laid_out(
    name: SceneName,
    n: usize,
    t: Option<f64>,
    file: &str,
) -> Result<Option<(Target, f64)>, AssessError> {
    let count = |_: String| count_error(name, n, file);
    check_time(t)?;
    if matches!(scene::kind(name), SceneKind::Riemann(_))
        && matches!(scene::with_particles(name, n), Err(SceneError::Count(_)))
    {
        return Ok(None);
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
    Ok(Some((built, t)))
}

fn count_error(name: SceneName, n: usize, file: &str) -> AssessError {
    AssessError::at(
        Location::file(file),
        format!(
            "{n} particles: {} compares {}",
            name.name(),
            scene::kind(name).count_rule()
        ),
    )
}

/// A time given must be finite and `> 0`.
fn check_time(t: Option<f64>) -> Result<(), AssessError> {
    match t.filter(|t| !(t.is_finite() && *t > 0.0)) {
        Some(t) => Err(AssessError::option("--t", t, "a finite time > 0")),
        None => Ok(()),
    }
}

/// The Riemann problem `problem` is, as a tube carrying its states, `x0`, gamma and default
/// end time (its layout is not used); `None` for the TNT slab and the function scene.
pub fn riemann_problem(problem: &Problem) -> Option<RiemannScene> {
    match problem {
        Problem::Riemann(given) => Some(given_tube(given)),
        Problem::Scene(name) => match scene::kind(*name) {
            SceneKind::Riemann(Tube::Paper) => Some(RiemannScene::paper(1)),
            SceneKind::Riemann(Tube::Toro(number)) => RiemannScene::toro(number, 100),
            _ => None,
        },
    }
}

fn given_tube(g: &GivenRiemann) -> RiemannScene {
    RiemannScene {
        name: GIVEN_RIEMANN_NAME,
        left: g.left,
        right: g.right,
        gamma: g.gamma,
        x0: g.x0,
        domain: (g.x0, g.x0),
        layout: Layout::Even { n: 0 },
        h: 0.0,
        dt: 0.0,
        t_end: f64::NAN,
        cfl: None,
    }
}

/// The Riemann problem `base` compared on the state `read` itself: an external tube over the
/// state's extent, measured in `window` if given, else in the window of the rule
/// ([`window::by_rule`]), at `t` (default: `base`'s end time; a given problem has none).
pub fn external(
    base: &RiemannScene,
    read: &ReadState,
    t: Option<f64>,
    given_window: Option<(f64, f64)>,
) -> Result<(Target, f64, MeasuredRegion), AssessError> {
    check_time(t)?;
    let t = match t.or(Some(base.t_end).filter(|t| t.is_finite())) {
        Some(t) => t,
        None => {
            return Err(AssessError::option(
                "--t",
                "(not given)",
                "a Riemann problem given by --left and --right needs the state's time",
            ));
        }
    };
    let exact = base.exact().map_err(|e| {
        AssessError::option(
            "--left/--right",
            format!("{:?} / {:?}", base.left, base.right),
            format!("the exact Riemann solver cannot solve these states: {e}"),
        )
    })?;
    let w = match given_window {
        Some(w) => window::given(read, w)?,
        None => window::by_rule(read, &exact, base.x0, t)?,
    };
    let x = read.get(super::columns::Field::X);
    let scene = RiemannScene {
        domain: (x[0], x[read.len - 1]),
        layout: Layout::External {
            n: read.len,
            h0: w.length,
            window: (w.region.lo, w.region.hi),
        },
        h: w.length,
        dt: t,
        t_end: t,
        cfl: None,
        ..base.clone()
    };
    Ok((
        Target::Riemann(Box::new(scene), Box::new(exact)),
        t,
        w.region,
    ))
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
