//! Riemann problems in a tube with free ends: the paper's shock tube (section 5.2) and
//! Toro's tests 1-5 on evenly spaced particles.
//!
//! **The paper's shock tube** (Liu & Liu's book and code): 320 particles at
//! `x = -0.6 + (i - 1) 0.001875` (`i = 1..320`) and 80 at `x = i 0.0075` (`i = 1..80`), every
//! mass `0.75/400`, left `rho = 1, p = 1, e = 2.5`, right `rho = 0.25, p = 0.1795, e = 1.795`,
//! `gamma = 1.4`, `h = 0.015` fixed, `dt = 0.005`, 40 steps to `t = 0.2`. Refinement `k`
//! (`N = 400 k`) keeps the 4:1 spacing split and scales spacing, mass, `h` and `dt` by `1/k`.
//! Masses are `rho dx` of each side, which for the paper's states is its equal `0.75/400`; a
//! scene file may change the states (and gamma), keeping the layout.
//! The paper's "h = the average distance between adjacent particles" is ambiguous; the
//! default is the book's `h = 0.015` (8 left spacings, 2 right ones). `h` can be overridden.
//!
//! **Free ends.** No boundary particles: each end expands into vacuum and sends a rarefaction
//! inward at the end state's sound speed. [`RiemannScene::window`] is the part of the tube
//! that those waves (plus one kernel support) have not reached by `t`; errors are measured
//! only there.

pub mod case;
pub mod cfl;
pub mod measure;
pub mod regions;

use crate::eos::IdealGas;
use crate::particles::Particles;
use crate::riemann::exact::{GasState, RiemannError, RiemannSolution, solve};

/// Particles of the paper's layout left of the diaphragm at `k = 1`.
pub const PAPER_LEFT_PARTICLES: usize = 320;
/// Particles of the paper's layout right of the diaphragm at `k = 1`.
pub const PAPER_RIGHT_PARTICLES: usize = 80;
/// Number of particles of the paper's layout at `k = 1`.
pub const PAPER_PARTICLES: usize = PAPER_LEFT_PARTICLES + PAPER_RIGHT_PARTICLES;
/// The paper's spacings `(left, right)` at `k = 1` (the 4:1 split; equal masses for its states).
pub const PAPER_SPACING: (f64, f64) = (0.001875, 0.0075);
/// The paper's layout split `left:right` in lowest terms (`4:1`): the particle counts of the
/// two halves, which are as long as each other, so it is also the spacing ratio.
pub fn paper_split_text() -> String {
    let gcd = |mut a: usize, mut b: usize| {
        while b != 0 {
            (a, b) = (b, a % b);
        }
        a
    };
    let g = gcd(PAPER_LEFT_PARTICLES, PAPER_RIGHT_PARTICLES);
    format!("{}:{}", PAPER_LEFT_PARTICLES / g, PAPER_RIGHT_PARTICLES / g)
}
/// `h / dx` of Toro's tests on evenly spaced particles.
pub const TORO_H_RATIO: f64 = 1.5;
/// The book's fixed smoothing length at `k = 1`.
pub const PAPER_H: f64 = 0.015;
/// The book's time step at `k = 1`.
pub const PAPER_DT: f64 = 0.005;

/// How particles are laid out.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Layout {
    /// The paper's uneven layout refined `k` times: `320 k` left, `80 k` right, equal masses.
    PaperUneven {
        /// Refinement factor.
        k: usize,
    },
    /// `n` particles at the centres of equal cells over the domain, mass `rho dx`.
    Even {
        /// Number of particles.
        n: usize,
    },
    /// Another program's state (`gspm assess`): `n` particles over [`RiemannScene::domain`],
    /// the state's own extent, measured in a `window` fixed when the state was read
    /// ([`crate::assess::window`]), with the nominal smoothing length `h0` that window's rule
    /// used. Nothing is run on it: its [`RiemannScene::particles`] are an even layout of the
    /// extent, a stand-in.
    External {
        /// Number of particles.
        n: usize,
        /// The nominal smoothing length (or spacing) of the state.
        h0: f64,
        /// The measurement window `[lo, hi]`.
        window: (f64, f64),
    },
}

/// A Riemann problem set up as a particle scene.
#[derive(Debug, Clone, PartialEq)]
pub struct RiemannScene {
    /// Name used on the command line.
    pub name: &'static str,
    /// Left state (density, velocity, pressure).
    pub left: GasState,
    /// Right state.
    pub right: GasState,
    /// Ratio of specific heats (both sides).
    pub gamma: f64,
    /// Position of the initial discontinuity.
    pub x0: f64,
    /// The tube, `[a, b]`.
    pub domain: (f64, f64),
    /// Particle layout.
    pub layout: Layout,
    /// Smoothing length.
    pub h: f64,
    /// Time step (the fixed one; with [`Self::cfl`] set, unused).
    pub dt: f64,
    /// End time.
    pub t_end: f64,
    /// The adaptive step's Courant number `C`, if the step is adaptive
    /// ([`crate::integrator::TimeStep::Cfl`]: `dt = C min_i h_i / (c_i + |v_i|)`).
    pub cfl: Option<f64>,
}

impl RiemannScene {
    /// The paper's shock tube, refined `k` times (`N = 400 k`).
    pub fn paper(k: usize) -> Self {
        let kf = k as f64;
        Self {
            name: "shock-tube",
            left: GasState {
                rho: 1.0,
                u: 0.0,
                p: 1.0,
                gamma: 1.4,
            },
            right: GasState {
                rho: 0.25,
                u: 0.0,
                p: 0.1795,
                gamma: 1.4,
            },
            gamma: 1.4,
            x0: 0.0,
            domain: (-0.6, 0.6),
            layout: Layout::PaperUneven { k },
            h: PAPER_H / kf,
            dt: PAPER_DT / kf,
            t_end: 0.2,
            cfl: None,
        }
    }

    /// Toro's test `number` (1-5, his Table 4.1, `x0 = 0.5`, the chapter-4 output times) on
    /// evenly spaced particles, `per_unit` per unit length, `h = 1.5 dx`, and the fixed step
    /// `dt = t_end / ceil(t_end / (0.2 h / c_max))`, `c_max` the largest of `|u| + c` of the
    /// two initial states and the speeds of the solution's extreme waves (shocks and
    /// rarefaction heads). Its Courant number with respect to that speed is at most 0.2 with
    /// respect to `h` (`dt c_max / h`), so at most 0.3 with respect to `dx` (`dt c_max / dx`).
    /// The star states can carry a faster signal: with respect to the exact solution's
    /// fastest signal `max |u| + c` over all four states
    /// ([`cfl::fastest_signal`], the speed the stability study's Courant numbers use), the
    /// step has Courant number `dt c / h` 0.2485 on test 1 at 100 per unit length (0.373 with
    /// respect to `dx`), 0.283 and 0.282 on tests 3 and 4 (0.425 and 0.423 with respect to
    /// `dx`), and stays below 0.2 (0.3 with respect to `dx`) on tests 2 and 5, whose fastest
    /// signal is an initial state's. The tube is `[0, 1]` extended at each
    /// end by the distance the free-end rarefaction travels by `t_end` plus two supports, so
    /// that `[0, 1]` is never reached by the end waves.
    pub fn toro(number: usize, per_unit: usize) -> Option<Self> {
        let s = |rho, u, p| GasState {
            rho,
            u,
            p,
            gamma: 1.4,
        };
        let (name, left, right, t_end) = match number {
            1 => ("toro-1", s(1.0, 0.0, 1.0), s(0.125, 0.0, 0.1), 0.25),
            2 => ("toro-2", s(1.0, -2.0, 0.4), s(1.0, 2.0, 0.4), 0.15),
            3 => ("toro-3", s(1.0, 0.0, 1000.0), s(1.0, 0.0, 0.01), 0.012),
            4 => ("toro-4", s(1.0, 0.0, 0.01), s(1.0, 0.0, 100.0), 0.035),
            5 => (
                "toro-5",
                s(5.99924, 19.5975, 460.894),
                s(5.99242, -6.19633, 46.0950),
                0.035,
            ),
            _ => return None,
        };
        let x0 = 0.5;
        let dx = 1.0 / per_unit as f64;
        let h = TORO_H_RATIO * dx;
        let solution = solve(left, right).ok()?;
        let (lo, hi) = solution.extreme_speeds();
        let left_reach = (left.u + left.sound_speed()).max(0.0) * t_end + 4.0 * h;
        let right_reach = (right.sound_speed() - right.u).max(0.0) * t_end + 4.0 * h;
        let n = ((1.0 + left_reach + right_reach) / dx).ceil() as usize;
        let a = -left_reach;
        let b = a + n as f64 * dx;
        let c_max = [
            left.sound_speed() + left.u.abs(),
            right.sound_speed() + right.u.abs(),
            lo.abs(),
            hi.abs(),
        ]
        .into_iter()
        .fold(0.0, f64::max);
        let steps = (t_end / (0.2 * h / c_max)).ceil();
        Some(Self {
            name,
            left,
            right,
            gamma: 1.4,
            x0,
            domain: (a, b),
            layout: Layout::Even { n },
            h,
            dt: t_end / steps,
            t_end,
            cfl: None,
        })
    }

    /// The gas.
    pub fn gas(&self) -> IdealGas {
        IdealGas::new(self.gamma).expect("scene gammas are valid")
    }

    /// Number of particles.
    pub fn particle_count(&self) -> usize {
        match self.layout {
            Layout::PaperUneven { k } => PAPER_PARTICLES * k,
            Layout::Even { n } | Layout::External { n, .. } => n,
        }
    }

    /// Particles of the paper's uneven layout left of the diaphragm (`320 k`; 0 for an
    /// even layout).
    pub fn left_particles(&self) -> usize {
        match self.layout {
            Layout::PaperUneven { k } => PAPER_LEFT_PARTICLES * k,
            Layout::Even { .. } | Layout::External { .. } => 0,
        }
    }

    /// Initial particles (`p`, `c` are filled by the integrator from the material).
    pub fn particles(&self) -> Particles {
        let gas = self.gas();
        let mut s = Particles::zeros(self.particle_count());
        match self.layout {
            Layout::PaperUneven { k } => {
                let kf = k as f64;
                let (dx_left, dx_right) = (PAPER_SPACING.0 / kf, PAPER_SPACING.1 / kf);
                let left = self.left_particles();
                // m = rho dx on each side: the paper's equal masses 0.75/400 for its states
                for i in 0..left {
                    s.x[i] = -0.6 + i as f64 * dx_left;
                    s.m[i] = self.left.rho * dx_left;
                }
                for i in 0..PAPER_RIGHT_PARTICLES * k {
                    s.x[left + i] = (i + 1) as f64 * dx_right;
                    s.m[left + i] = self.right.rho * dx_right;
                }
            }
            Layout::Even { n } | Layout::External { n, .. } => {
                let (a, b) = self.domain;
                let dx = (b - a) / n as f64;
                for i in 0..n {
                    s.x[i] = a + (i as f64 + 0.5) * dx;
                    let rho = if s.x[i] <= self.x0 {
                        self.left.rho
                    } else {
                        self.right.rho
                    };
                    s.m[i] = rho * dx;
                }
            }
        }
        for i in 0..s.len() {
            let side = if s.x[i] <= self.x0 {
                self.left
            } else {
                self.right
            };
            s.rho[i] = side.rho;
            s.v[i] = side.u;
            s.e[i] = gas.energy(side.rho, side.p);
            s.h[i] = self.h;
        }
        s
    }

    /// The measurements of the final `state` (at `t_end`) against the exact solution `sol`,
    /// in the window of `t_end`.
    pub fn measure_final(&self, state: &Particles, sol: &RiemannSolution) -> measure::ShockMetrics {
        measure::measure(
            state,
            sol,
            &self.gas(),
            self.x0,
            self.t_end,
            (self.window(self.t_end), self.nominal_h()),
        )
    }

    /// The exact solution of the Riemann problem.
    pub fn exact(&self) -> Result<RiemannSolution, RiemannError> {
        solve(self.left, self.right)
    }

    /// The scene's nominal smoothing length `h0`, fixed by its layout: the book's
    /// `0.015 / k` for the paper's layout refined `k` times, `1.5 dx` for Toro's even layout.
    /// Every measurement region is built from it, never from the `h` a run is given
    /// ([`Self::h`], which `--h` overrides) or evolves, so that a method cannot move its own
    /// error region (issue 27).
    pub fn nominal_h(&self) -> f64 {
        match self.layout {
            Layout::PaperUneven { k } => PAPER_H / k as f64,
            Layout::Even { n } => TORO_H_RATIO * (self.domain.1 - self.domain.0) / n as f64,
            Layout::External { h0, .. } => h0,
        }
    }

    /// The window `[lo, hi]` that neither the free-end rarefactions nor the ends' kernel
    /// truncation have reached by time `t`: the left end's disturbance travels right at
    /// `u_L + c_L`, the right end's left at `u_R - c_R`, and one support `2 h0` of the
    /// scene's nominal smoothing length ([`Self::nominal_h`]) is kept clear. An external
    /// state's ([`Layout::External`]) is the window it was read with.
    pub fn window(&self, t: f64) -> (f64, f64) {
        self.window_for(self.nominal_h(), t)
    }

    /// [`Self::window`] with the support `2h` of a given `h` kept clear (the window a state's
    /// own `h` would leave, reported beside the scene's, never measured over).
    /// An external state's window is the one fixed when it was read, narrowed by `2 (h - h0)`
    /// at each end for another `h` (as the scene's rule would move it).
    pub fn window_for(&self, h: f64, t: f64) -> (f64, f64) {
        if let Layout::External { h0, window, .. } = self.layout {
            let shift = 2.0 * (h - h0);
            return (window.0 + shift, window.1 - shift);
        }
        let (a, b) = self.domain;
        let lo = a + (self.left.u + self.left.sound_speed()).max(0.0) * t + 2.0 * h;
        let hi = b + (self.right.u - self.right.sound_speed()).min(0.0) * t - 2.0 * h;
        (lo, hi)
    }

    /// Whether the Riemann waves themselves stay inside the window until `t`.
    pub fn waves_inside_window(&self, t: f64) -> bool {
        self.exact().is_ok_and(|sol| self.waves_inside(&sol, t))
    }

    /// [`Self::waves_inside_window`] with the exact solution at hand.
    pub fn waves_inside(&self, sol: &RiemannSolution, t: f64) -> bool {
        let (lo, hi) = self.window(t);
        let (s_min, s_max) = sol.extreme_speeds();
        self.x0 + s_min * t > lo && self.x0 + s_max * t < hi
    }
}

/// The physical bounds of a Riemann tube with free ends, from its exact solution `sol`
/// (docs/conventions.md, "Physically impossible states"): over the four constant states (left,
/// right and the two star states; a vacuum's zero-density states left out) the largest
/// `|u| + 2c/(gamma - 1)`, which bounds every flow speed of the solution and the escape speed
/// of gas released into vacuum at a free end (the end states expand into vacuum from `t = 0`),
/// the largest `e = p / ((gamma - 1) rho)` and the largest `p` (rarefactions lie between the
/// states they join, and a shock's post-shock state is a star state).
pub fn exact_bounds(sol: &RiemannSolution, gamma: f64) -> crate::integrator::PhysicalBounds {
    let (l, r) = (sol.left_state(), sol.right_state());
    let states = [
        (l.rho, l.u, l.p),
        (r.rho, r.u, r.p),
        (sol.rho_star_left(), sol.u_star(), sol.p_star()),
        (sol.rho_star_right(), sol.u_star(), sol.p_star()),
    ];
    let (mut speed, mut e, mut p) = (0.0f64, 0.0f64, 0.0f64);
    for (rho, u, pressure) in states.into_iter().filter(|s| s.0 > 0.0) {
        let c = (gamma * pressure / rho).sqrt();
        speed = speed.max(u.abs() + 2.0 * c / (gamma - 1.0));
        e = e.max(pressure / ((gamma - 1.0) * rho));
        p = p.max(pressure);
    }
    crate::integrator::PhysicalBounds::from_exact(speed, e, p)
}

impl crate::problems::Problem for RiemannScene {
    type Material = crate::material::GasMaterial;

    fn scene_name(&self) -> &'static str {
        self.name
    }

    fn particles(&self) -> Particles {
        RiemannScene::particles(self)
    }

    fn material(&self) -> Self::Material {
        crate::material::GasMaterial(self.gas())
    }

    fn dt(&self) -> f64 {
        self.dt
    }

    fn t_end(&self) -> f64 {
        self.t_end
    }

    fn bounds(&self) -> Option<crate::integrator::PhysicalBounds> {
        self.exact().ok().map(|sol| exact_bounds(&sol, self.gamma))
    }

    fn time_step(&self) -> crate::integrator::TimeStep {
        match self.cfl {
            Some(number) => crate::integrator::TimeStep::Cfl {
                number,
                max: self.t_end,
            },
            None => crate::integrator::TimeStep::Fixed(self.dt),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The shock tube's bounds by hand. Across the left rarefaction `u + 2c/(gamma - 1)` is
    /// invariant, so the left state (`5 sqrt(1.4) = 5.9161`) and the left star state give the
    /// same; the shock-heated right star state gives more: `u* + 5 sqrt(1.4 p*/rho*_R)` with
    /// `p* = 0.429346`, `u* = 0.673103`, `rho*_R = 0.457328` (the exact solver, tested on its
    /// own) `= 0.673103 + 5 * 1.146447 = 6.40534`. The largest `e` is the left's 2.5 (the right
    /// star's is `0.429346 / (0.4 * 0.457328) = 2.347`), the largest `p` the left's 1; each
    /// doubled.
    #[test]
    fn the_shock_tubes_bounds_match_the_hand_values() {
        let scene = RiemannScene::paper(1);
        let b = exact_bounds(&scene.exact().unwrap(), 1.4);
        assert!((b.max_speed - 2.0 * 6.40534).abs() < 2e-5, "{b:?}");
        assert!(b.max_speed > 2.0 * 5.0 * 1.4f64.sqrt());
        assert!(
            (b.max_e - 5.0).abs() < 1e-12 && (b.max_p - 2.0).abs() < 1e-12,
            "{b:?}"
        );
        assert_eq!(b.max_energy_drift, 0.5);
        // Toro 2 (u = -2, 2; rho = 1, p = 0.4): |u| + 2c/0.4 = 2 + 5 sqrt(0.56) = 5.7417
        let toro2 = RiemannScene::toro(2, 100).unwrap();
        let b = exact_bounds(&toro2.exact().unwrap(), 1.4);
        assert!(
            (b.max_speed - 2.0 * (2.0 + 5.0 * 0.56f64.sqrt())).abs() < 1e-9,
            "{b:?}"
        );
    }

    #[test]
    fn paper_layout_matches_the_book() {
        let scene = RiemannScene::paper(1);
        let s = scene.particles();
        assert_eq!(s.len(), 400);
        assert!((s.x[0] + 0.6).abs() < 1e-15);
        assert!((s.x[319] + 0.001875).abs() < 1e-12);
        assert!((s.x[320] - 0.0075).abs() < 1e-15);
        assert!((s.x[399] - 0.6).abs() < 1e-12);
        assert!((s.total_mass() - 0.75).abs() < 1e-12);
        assert!((s.e[0] - 2.5).abs() < 1e-12 && (s.e[399] - 1.795).abs() < 1e-12);
        assert!(s.x.iter().all(|&x| x != 0.0));
    }

    #[test]
    fn refinement_scales_everything() {
        let scene = RiemannScene::paper(4);
        let s = scene.particles();
        assert_eq!(s.len(), 1600);
        assert!((s.total_mass() - 0.75).abs() < 1e-12);
        assert!((scene.h - 0.015 / 4.0).abs() < 1e-15 && (scene.dt - 0.00125).abs() < 1e-15);
        assert!(s.x.windows(2).all(|w| w[1] > w[0]));
    }

    #[test]
    fn shock_tube_window_contains_all_waves() {
        let scene = RiemannScene::paper(1);
        let (lo, hi) = scene.window(0.2);
        assert!(lo > -0.4 && lo < -0.3, "lo = {lo}");
        assert!(hi > 0.35 && hi < 0.4, "hi = {hi}");
        assert!(scene.waves_inside_window(0.2));
    }

    /// The Courant numbers `RiemannScene::toro`'s doc states, at 100 particles per unit
    /// length, against the fastest signals computed by hand from Toro's star states (his
    /// Table 4.2: p*, u*, rho*_L, rho*_R) and the tests' initial states.
    #[test]
    fn toro_steps_have_the_documented_courant_numbers() {
        // max |u| + c over the four states, from Toro's tabulated star states
        let fastest = [2.19157, 2.74833, 53.09466, 16.78924, 29.96840];
        let with_respect_to_h = [0.2485, 0.1992, 0.2832, 0.2818, 0.1998];
        for (k, (c, expected)) in fastest.iter().zip(with_respect_to_h).enumerate() {
            let scene = RiemannScene::toro(k + 1, 100).unwrap();
            let dx = 1.0 / 100.0;
            let c_fast = cfl::fastest_signal(&scene.exact().unwrap());
            assert!((c_fast - c).abs() < 1e-3 * c, "toro-{}: {c_fast}", k + 1);
            let courant_h = scene.dt * c_fast / scene.h;
            assert!(
                (courant_h - expected).abs() < 5e-4,
                "toro-{}: {courant_h}",
                k + 1
            );
            assert!((scene.dt * c_fast / dx - 1.5 * expected).abs() < 1e-3);
        }
    }

    #[test]
    fn toro_scenes_exist_and_keep_their_waves_in_the_window() {
        for k in 1..=5 {
            let scene = RiemannScene::toro(k, 200).unwrap();
            assert!(scene.particles().len() >= 200);
            let (lo, hi) = scene.window(scene.t_end);
            assert!(
                lo <= 0.0 && hi >= 1.0,
                "{}: window [{lo}, {hi}] misses [0, 1]",
                scene.name
            );
        }
        assert!(RiemannScene::toro(6, 10).is_none());
    }
}
