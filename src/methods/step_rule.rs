//! The step a method takes when a run asks for none: the scene's own fixed step, or, for the
//! adaptive-smoothing-length family, a Courant step.
//!
//! SPH with grad-h terms and GSPH with Inutsuka's variable `h` set `h = eta m / rho` (eta = 1):
//! on the paper's shock tube that is `h = dx` on the left, an eighth of the scene's fixed
//! `h = 8 dx`, and at the scene's step (`dt = 0.005` at N = 400) the leapfrog breaks down in
//! its first steps (`smoothing-length-not-converged`, `tangled-particles`). The stability study
//! (`reports/stability.md`, CFL sweep, these variants at dt / 8 so that its C is the Courant
//! number of `h = dx`) first sees them fail at C = 0.8 (the GSPH forms) and C = 1 (SPH); the
//! default C = 0.3 lies below every one of those by a factor above 2, for the whole family,
//! with one number and no tuning per scene.

use super::options::Method;

/// The Courant number `C` of the adaptive-h family's default step `dt = C min_i h_i / (c_i +
/// |v_i|)` (the rule of `gspm run --cfl`).
pub const ADAPTIVE_H_COURANT: f64 = 0.3;

impl Method {
    /// The Courant number of the step this method takes on a scene with a Courant step
    /// (the Riemann tubes) when the run gives neither a step nor a Courant number: `Some` for
    /// a method with an active adaptive smoothing length, `None` (the scene's fixed step) for
    /// the rest.
    pub fn default_courant(&self) -> Option<f64> {
        self.active_adaptive_h().map(|_| ADAPTIVE_H_COURANT)
    }

    /// The default step rule in words, as `gspm variants` states it.
    pub fn default_step_text(&self) -> String {
        match self.default_courant() {
            Some(c) => format!(
                "Courant step C = {c} on Riemann tubes (dt = C min h / (c + |v|)); the scene's fixed step elsewhere"
            ),
            None => "the scene's fixed step".into(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::methods::parse_method;

    #[test]
    fn only_the_adaptive_h_family_takes_a_courant_step() {
        let courant = |name: &str| parse_method(name).unwrap().default_courant();
        for name in ["sph+grad-h", "sph+switch+ac+grad-h", "gsph+adaptive-h"] {
            assert_eq!(courant(name), Some(ADAPTIVE_H_COURANT), "{name}");
        }
        for name in ["sph", "gspm", "gsph-hllc", "cspm+av"] {
            assert_eq!(courant(name), None, "{name}");
        }
    }
}
