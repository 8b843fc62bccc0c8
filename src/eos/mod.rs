//! Equations of state: pressure and sound speed from density and specific internal energy.
//!
//! Every scheme asks an [`Eos`] for `p(rho, e)` and `c(rho, e)`; a scene decides which one.

mod cold_memo;
pub mod exp;
mod ideal_gas;
mod jwl;

pub use cold_memo::{ColdMemo, ColdTable};
pub use ideal_gas::IdealGas;
pub use jwl::{ColdTerms, Jwl};

/// An equation of state `p = p(rho, e)` with its adiabatic sound speed.
pub trait Eos: Sync {
    /// Pressure (Pa) at density `rho` (kg/m^3) and specific internal energy `e` (J/kg).
    fn pressure(&self, rho: f64, e: f64) -> f64;
    /// Adiabatic sound speed (m/s): `c^2 = (dp/drho)_e + (p/rho^2) (dp/de)_rho`.
    fn sound_speed(&self, rho: f64, e: f64) -> f64;
}

/// A parameter of an equation of state that is out of its allowed range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("equation of state: {name} = {value} is not allowed ({allowed})")]
pub struct EosParameterError {
    /// Name of the parameter as the user writes it.
    pub name: &'static str,
    /// The rejected value.
    pub value: f64,
    /// What is allowed, in words.
    pub allowed: &'static str,
}

/// Check that `value` is finite and strictly positive.
pub(crate) fn require_positive(name: &'static str, value: f64) -> Result<f64, EosParameterError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(EosParameterError {
            name,
            value,
            allowed: "a finite number > 0",
        })
    }
}
