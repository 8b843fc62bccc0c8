//! The report's introduction: the paper's uneven layout, its two states and the exact
//! solution's waves.

use crate::problems::riemann_tube::{PAPER_SPACING, RiemannScene};
use crate::report::round6;
use crate::riemann::exact::RiemannSolution;

/// The set-up the introduction describes: the scene, its window, its steps, its two states
/// and the exact solution's star states.
pub(super) struct Setup {
    pub(super) scene: RiemannScene,
    /// The error window at the end.
    pub(super) window: (f64, f64),
    /// Particles on the left and the right of the layout.
    pub(super) particles: (usize, usize),
    /// The fixed steps to `t_end`.
    pub(super) steps: f64,
    /// `e` of the left and right states.
    pub(super) energies: (f64, f64),
    /// `p*`, `u*`, `rho*L`, `rho*R`.
    pub(super) star: [f64; 4],
}

impl Setup {
    /// The set-up of `scene` with its exact solution `sol`.
    pub(super) fn of(scene: &RiemannScene, sol: &RiemannSolution) -> Setup {
        let gas = scene.gas();
        Setup {
            scene: scene.clone(),
            window: scene.window(scene.t_end),
            particles: (
                scene.left_particles(),
                scene.particle_count() - scene.left_particles(),
            ),
            steps: (scene.t_end / scene.dt).round(),
            energies: (
                gas.energy(scene.left.rho, scene.left.p),
                gas.energy(scene.right.rho, scene.right.p),
            ),
            star: [
                sol.p_star(),
                sol.u_star(),
                sol.rho_star_left(),
                sol.rho_star_right(),
            ],
        }
    }
}

/// `(rho, p, e)` of a side of the tube, as the intro writes it.
fn side_text(side: &crate::riemann::exact::GasState, e: f64) -> String {
    format!("({}, {}, {})", side.rho, side.p, round6(e))
}

pub(super) fn intro(setup: &Setup) -> String {
    let scene = &setup.scene;
    let window = setup.window;
    let (left, right) = setup.particles;
    let steps = setup.steps;
    let [p_star, u_star, rho_star_left, rho_star_right] = setup.star;
    format!(
        "The paper's shock tube: {left} particles spaced {} on the left, {right} spaced {} on the right, \
         equal masses {}, left (rho, p, e) = {}, right {}, gamma = {}, \
         h = {} fixed (Liu & Liu's value; the paper's 'average distance between adjacent particles' is \
         ambiguous, see the sensitivity table), dt = {}, {steps} steps to t = {}, free ends. Exact solution: \
         p* = {:.5}, u* = {:.5}, rho*L = {:.5}, rho*R = {:.5}. Errors are measured in the window \
         [{:.4}, {:.4}] that the free-end rarefactions (speed c of each end state) plus one support 2h \
         have not reached by t = {}; every wave of the Riemann problem is inside it.\n\n\
         Variants: `sph` = Liu & Liu's SPH (summation density, Monaghan viscosity {viscosity}, physical c); \
         `sph+book-c` = the same with the book's viscosity sound speed sqrt((gamma-1)e); `cspm` = eqs 11-13 \
         without viscosity; `cspm+av` = with SPH's viscosity; `gspm` = eqs 15-23 as written; `gspm-muscl` = \
         the same with limited linear reconstruction of the interface states; `gspm-interface-energy` = eq. 23 \
         with p* inside the sum; `gspm-conservative+summation` = pairwise antisymmetric exchange through p*, v* \
         with summation density; `gspm-conservative-muscl+summation` = that with the limited reconstruction \
         (see `src/methods/`).\n\n\
         Reproduce a row: `gspm run shock-tube --scheme <variant options> --out DIR` (e.g. \
         `--scheme gspm --reconstruction linear`, `--scheme gspm --gspm-form conservative --density summation`).\n\n",
        round6(PAPER_SPACING.0),
        round6(PAPER_SPACING.1),
        round6(scene.left.rho * PAPER_SPACING.0),
        side_text(&scene.left, setup.energies.0),
        side_text(&scene.right, setup.energies.1),
        scene.gamma,
        scene.h,
        scene.dt,
        scene.t_end,
        p_star,
        u_star,
        rho_star_left,
        rho_star_right,
        window.0,
        window.1,
        scene.t_end,
        viscosity = crate::verify::studies::prose::viscosity_coefficients(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_set_up_prose_follows_the_scene() {
        let paper = RiemannScene::paper(1);
        let text = intro(&Setup::of(&paper, &paper.exact().unwrap()));
        // the book's set-up, typed here from Liu & Liu, not from the scene
        assert!(text.contains("320 particles spaced 0.001875 on the left, 80 spaced 0.0075"));
        assert!(text.contains("left (rho, p, e) = (1, 1, 2.5), right (0.25, 0.1795, 1.795)"));
        assert!(text.contains("h = 0.015 fixed"), "{text}");
        assert!(text.contains("dt = 0.005, 40 steps to t = 0.2, free ends"));
        // a different h, step and end time change the sentence: 0.1 / 0.0025 = 40 steps again
        let changed = RiemannScene {
            h: 0.03,
            dt: 0.0025,
            t_end: 0.1,
            ..paper.clone()
        };
        let text = intro(&Setup::of(&changed, &changed.exact().unwrap()));
        assert!(text.contains("h = 0.03 fixed"), "{text}");
        assert!(text.contains("dt = 0.0025, 40 steps to t = 0.1, free ends"));
        assert!(text.contains("have not reached by t = 0.1;"));
        let longer = RiemannScene {
            t_end: 0.25,
            ..paper
        };
        let text = intro(&Setup::of(&longer, &longer.exact().unwrap()));
        assert!(text.contains("dt = 0.005, 50 steps to t = 0.25, free ends"));
    }
}
