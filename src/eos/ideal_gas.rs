//! Ideal (calorically perfect) gas: `p = (gamma - 1) rho e`.

use super::{Eos, EosParameterError};

/// Ideal gas with ratio of specific heats `gamma > 1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IdealGas {
    gamma: f64,
}

impl IdealGas {
    /// An ideal gas; `gamma` must be finite and greater than 1.
    pub fn new(gamma: f64) -> Result<Self, EosParameterError> {
        if gamma.is_finite() && gamma > 1.0 {
            Ok(Self { gamma })
        } else {
            Err(EosParameterError {
                name: "gamma",
                value: gamma,
                allowed: "a finite number > 1",
            })
        }
    }

    /// The ratio of specific heats.
    pub fn gamma(&self) -> f64 {
        self.gamma
    }

    /// Specific internal energy at density `rho` and pressure `p`: `e = p / ((gamma - 1) rho)`.
    pub fn energy(&self, rho: f64, p: f64) -> f64 {
        p / ((self.gamma - 1.0) * rho)
    }
}

impl Eos for IdealGas {
    fn pressure(&self, rho: f64, e: f64) -> f64 {
        (self.gamma - 1.0) * rho * e
    }

    /// Eq. (17) of the paper: `c = sqrt(gamma p / rho) = sqrt(gamma (gamma - 1) e)`.
    fn sound_speed(&self, rho: f64, e: f64) -> f64 {
        (self.gamma * self.pressure(rho, e).max(0.0) / rho).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pressure_and_sound_speed_of_air() {
        let gas = IdealGas::new(1.4).unwrap();
        assert!((gas.pressure(1.0, 2.5) - 1.0).abs() < 1e-15);
        assert!((gas.sound_speed(1.0, 2.5) - 1.4f64.sqrt()).abs() < 1e-15);
        assert!((gas.energy(0.25, 0.1795) - 1.795).abs() < 1e-12);
    }

    #[test]
    fn rejects_gamma_at_or_below_one() {
        assert!(IdealGas::new(1.0).is_err());
        assert!(IdealGas::new(f64::NAN).is_err());
        assert!(IdealGas::new(0.5).is_err());
    }
}
