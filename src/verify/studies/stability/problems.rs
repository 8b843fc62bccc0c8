//! The problems of the study (the paper's shock tube, Toro's tests 1-5) with what their
//! sweeps need, the three sweeps and the setting of one run.

use crate::problems::riemann_tube::cfl::{dt_at_cfl, fastest_signal};
use crate::problems::riemann_tube::{Layout, PAPER_SPACING, RiemannScene};
use crate::problems::scene::{self, SceneKind, Tube};
use crate::riemann::exact::RiemannSolution;
use crate::run::SceneName;
use crate::verify::studies::StudyError;

/// A problem with what its sweeps need.
#[derive(Debug, Clone)]
pub(super) struct Problem {
    pub(super) scene: RiemannScene,
    pub(super) sol: RiemannSolution,
    /// Fastest signal of the exact solution.
    pub(super) c_max: f64,
    /// Reference spacing of `h/dx`.
    pub(super) dx: f64,
    /// The scene's own CFL number `dt c_max / h`.
    pub(super) base_cfl: f64,
    /// The scene's own `h / dx`.
    pub(super) base_h_over_dx: f64,
}

fn unknown_problem(name: &str) -> StudyError {
    StudyError::parameter(format!(
        "unknown problem '{name}' (shock-tube, toro-1 ... toro-5)"
    ))
}

/// Fewest particles per unit length accepted for a Toro test.
const MIN_TORO_PER_UNIT: usize = 20;

pub(super) fn problem(name: SceneName, per_unit: usize) -> Result<Problem, StudyError> {
    let scene = match scene::kind(name) {
        SceneKind::Riemann(Tube::Paper) => RiemannScene::paper(1),
        SceneKind::Riemann(Tube::Toro(number)) => {
            if per_unit < MIN_TORO_PER_UNIT {
                return Err(StudyError::parameter(format!(
                    "toro_per_unit = {per_unit} is below {MIN_TORO_PER_UNIT}"
                )));
            }
            RiemannScene::toro(number, per_unit).ok_or_else(|| unknown_problem(name.name()))?
        }
        _ => return Err(unknown_problem(name.name())),
    };
    let sol = scene.exact().map_err(|source| StudyError::Riemann {
        case: name.name().to_string(),
        source,
    })?;
    let dx = match scene.layout {
        // the coarse right side of the 4:1 layout
        Layout::PaperUneven { k } => PAPER_SPACING.1 / k as f64,
        Layout::Even { n } | Layout::External { n, .. } => {
            (scene.domain.1 - scene.domain.0) / n as f64
        }
    };
    let c_max = fastest_signal(&sol);
    Ok(Problem {
        base_cfl: scene.dt * c_max / scene.h,
        base_h_over_dx: scene.h / dx,
        scene,
        sol,
        c_max,
        dx,
    })
}

/// The three sweeps.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub(super) enum Sweep {
    Cfl,
    HOverDx,
    Disorder,
}

impl Sweep {
    pub(super) const ALL: [Sweep; 3] = [Sweep::Cfl, Sweep::HOverDx, Sweep::Disorder];

    pub(super) fn key(self) -> &'static str {
        match self {
            Sweep::Cfl => "cfl",
            Sweep::HOverDx => "h_over_dx",
            Sweep::Disorder => "disorder",
        }
    }

    /// The swept setting's symbol, as the index's failing settings write it.
    pub(super) fn symbol(self) -> &'static str {
        match self {
            Sweep::Cfl => "C",
            Sweep::HOverDx => "h/dx",
            Sweep::Disorder => "δ",
        }
    }

    pub(super) fn label(self) -> &'static str {
        match self {
            Sweep::Cfl => "CFL number C",
            Sweep::HOverDx => "h/dx",
            Sweep::Disorder => "disorder δ",
        }
    }
}

/// One point of a sweep.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Setting {
    pub(super) cfl: f64,
    pub(super) h_over_dx: f64,
    pub(super) disorder: f64,
    pub(super) seed: u64,
}

impl Setting {
    pub(super) fn key(&self) -> (u64, u64, u64, u64) {
        (
            self.cfl.to_bits(),
            self.h_over_dx.to_bits(),
            self.disorder.to_bits(),
            if self.disorder == 0.0 { 0 } else { self.seed },
        )
    }
}

/// The same value up to round-off (a swept value that is the base is the base run).
pub(super) fn same(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs())
}

impl Problem {
    pub(super) fn base(&self) -> Setting {
        Setting {
            cfl: self.base_cfl,
            h_over_dx: self.base_h_over_dx,
            disorder: 0.0,
            seed: 0,
        }
    }

    /// The setting of `sweep` at `value` (and `seed`), snapped to the base where it equals it.
    pub(super) fn setting(&self, sweep: Sweep, value: f64, seed: u64) -> Setting {
        let mut s = self.base();
        match sweep {
            Sweep::Cfl if !same(value, self.base_cfl) => s.cfl = value,
            Sweep::HOverDx if !same(value, self.base_h_over_dx) => s.h_over_dx = value,
            Sweep::Disorder if value > 0.0 => {
                s.disorder = value;
                s.seed = seed;
            }
            _ => {}
        }
        s
    }

    /// The scene of a setting: the base scene itself, or `h` and `dt` from the setting.
    pub(super) fn scene(&self, s: &Setting) -> RiemannScene {
        let mut scene = self.scene.clone();
        if s.h_over_dx.to_bits() != self.base_h_over_dx.to_bits() {
            scene.h = s.h_over_dx * self.dx;
        }
        if s.cfl.to_bits() != self.base_cfl.to_bits()
            || s.h_over_dx.to_bits() != self.base_h_over_dx.to_bits()
        {
            scene.dt = dt_at_cfl(scene.t_end, self.c_max, s.cfl, scene.h);
        }
        scene
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_base_setting_reproduces_the_scene() {
        let pr = problem(SceneName::ShockTube, 100).unwrap();
        let scene = pr.scene(&pr.base());
        assert_eq!(scene, RiemannScene::paper(1));
        // a swept value equal to the base is the base run
        assert_eq!(pr.setting(Sweep::HOverDx, 2.0, 0).key(), pr.base().key());
        assert_eq!(pr.setting(Sweep::Disorder, 0.0, 5).key(), pr.base().key());
        // another CFL number changes only dt, landing on t_end
        let s = pr.scene(&pr.setting(Sweep::Cfl, 0.1, 0));
        assert_eq!(s.h, 0.015);
        let steps = (s.t_end / s.dt).round();
        assert!((steps * s.dt - s.t_end).abs() < 1e-12);
        assert!(s.dt * pr.c_max / s.h <= 0.1 + 1e-12);
    }
}
