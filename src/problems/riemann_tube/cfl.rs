//! The time step of a Riemann tube at a given Courant number, from its exact solution.
//!
//! `c_max` ([`fastest_signal`]) is the exact solution's fastest signal, `max |u| + c` over the
//! left, right and both star states (which bounds every wave speed, shocks included); the step
//! of Courant number at most `C` that lands on `t_end` ([`dt_at_cfl`]) is
//! `dt = t_end / ceil(t_end c_max / (C h))`.

use crate::riemann::exact::RiemannSolution;

/// `max |u| + c` over the left, right and star states: no wave of the solution is faster.
pub fn fastest_signal(sol: &RiemannSolution) -> f64 {
    let (l, r) = (sol.left_state(), sol.right_state());
    let mut c = (l.u.abs() + l.sound_speed()).max(r.u.abs() + r.sound_speed());
    if !sol.has_vacuum() {
        for (rho, gamma) in [
            (sol.rho_star_left(), l.gamma),
            (sol.rho_star_right(), r.gamma),
        ] {
            if rho > 0.0 {
                c = c.max(sol.u_star().abs() + (gamma * sol.p_star() / rho).sqrt());
            }
        }
    }
    let (lo, hi) = sol.extreme_speeds();
    c.max(lo.abs()).max(hi.abs())
}

/// The largest step of Courant number at most `cfl` (`dt c_max / h`) that lands on `t_end`:
/// `t_end / ceil(t_end c_max / (cfl h))`.
pub fn dt_at_cfl(t_end: f64, c_max: f64, cfl: f64, h: f64) -> f64 {
    let steps = (t_end * c_max / (cfl * h) - 1e-9).ceil().max(1.0);
    t_end / steps
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::problems::riemann_tube::RiemannScene;

    #[test]
    fn the_fastest_signal_bounds_every_wave() {
        for k in 1..=5 {
            let scene = RiemannScene::toro(k, 50).unwrap();
            let sol = scene.exact().unwrap();
            let (lo, hi) = sol.extreme_speeds();
            let c = fastest_signal(&sol);
            assert!(c >= lo.abs() && c >= hi.abs(), "toro-{k}");
        }
        // the shock tube: left c = sqrt(1.4), the post-shock |u| + c is larger
        let sol = RiemannScene::paper(1).exact().unwrap();
        assert!(fastest_signal(&sol) > 1.4f64.sqrt());
    }
}
