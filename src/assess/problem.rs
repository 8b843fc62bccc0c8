//! The problem a state is assessed as: one of the harness's scenes by name, or the user's own
//! Riemann problem (`gspm assess riemann --left RHO,V,P --right RHO,V,P --gamma G --x0 X`),
//! its states checked before anything is read.

use super::error::AssessError;
use crate::riemann::exact::GasState;
use crate::run::SceneName;

/// What a state is a state of.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Problem {
    /// A scene of the harness (`shock-tube`, `toro-1` ... `toro-5`, `tnt-slab`,
    /// `discontinuous-function`).
    Scene(SceneName),
    /// A Riemann problem of ideal gas given on the command line.
    Riemann(GivenRiemann),
}

/// A Riemann problem of one ideal gas: the states left and right of `x0` at `t = 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GivenRiemann {
    /// Left state (`rho, u, p`; its `gamma` is the problem's).
    pub left: GasState,
    /// Right state.
    pub right: GasState,
    /// The ratio of specific heats, `> 1`.
    pub gamma: f64,
    /// The position of the initial discontinuity.
    pub x0: f64,
}

/// The name `summary.json` and the report give a given Riemann problem.
pub const GIVEN_RIEMANN_NAME: &str = "riemann";

impl GivenRiemann {
    /// The problem of `left` and `right` (`[rho, v, p]`, from `--left` and `--right`), `gamma`
    /// and `x0`, checked: densities and pressures finite and positive, velocities and `x0`
    /// finite, `gamma` finite and `> 1`.
    pub fn new(left: [f64; 3], right: [f64; 3], gamma: f64, x0: f64) -> Result<Self, AssessError> {
        if !(gamma.is_finite() && gamma > 1.0) {
            return Err(AssessError::option("--gamma", gamma, "a finite number > 1"));
        }
        if !x0.is_finite() {
            return Err(AssessError::option("--x0", x0, "a finite position"));
        }
        let state = |option: &'static str, [rho, u, p]: [f64; 3]| {
            let value = format!("{rho},{u},{p}");
            if !(rho.is_finite() && rho > 0.0) {
                return Err(AssessError::option(
                    option,
                    value,
                    format!("the density {rho} must be finite and > 0"),
                ));
            }
            if !u.is_finite() {
                return Err(AssessError::option(
                    option,
                    value,
                    format!("the velocity {u} must be finite"),
                ));
            }
            if !(p.is_finite() && p > 0.0) {
                return Err(AssessError::option(
                    option,
                    value,
                    format!("the pressure {p} must be finite and > 0"),
                ));
            }
            Ok(GasState { rho, u, p, gamma })
        };
        Ok(Self {
            left: state("--left", left)?,
            right: state("--right", right)?,
            gamma,
            x0,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_states_and_gammas_are_refused_naming_the_option() {
        let ok = [1.0, 0.0, 1.0];
        for (left, right, gamma, option) in [
            ([0.0, 0.0, 1.0], ok, 1.4, "--left"),
            (ok, [1.0, 0.0, -0.1], 1.4, "--right"),
            (ok, [1.0, f64::NAN, 1.0], 1.4, "--right"),
            (ok, ok, 1.0, "--gamma"),
        ] {
            let e = GivenRiemann::new(left, right, gamma, 0.5).unwrap_err();
            assert!(e.to_string().starts_with(option), "{e}");
        }
        assert!(GivenRiemann::new(ok, ok, 1.4, f64::INFINITY).is_err());
        let g = GivenRiemann::new(ok, [0.125, 0.0, 0.1], 1.4, 0.5).unwrap();
        assert_eq!(g.right.gamma, 1.4);
    }
}
