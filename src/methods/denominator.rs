//! The CSPM-type schemes' check of their denominators (CSPM's and GSPM's corrections divide by
//! a kernel-moment sum per particle): its own file so that the schemes need not import the
//! evaluation that calls them.

use crate::failure::{FailureCause, MIN_CSPM_DENOMINATOR, SimulationFailure};
use crate::particles::Particles;

/// Refuse a CSPM-type denominator that has (nearly) vanished (the first such particle).
pub(crate) fn check_denominators(
    state: &Particles,
    denominator: &[f64],
) -> Result<(), SimulationFailure> {
    match denominator
        .iter()
        .position(|d| d.abs() < MIN_CSPM_DENOMINATOR || !d.is_finite())
    {
        None => Ok(()),
        Some(i) => Err(SimulationFailure {
            cause: FailureCause::VanishingDenominator,
            time: f64::NAN,
            particle: i,
            x: state.x[i],
            value: denominator[i],
        }),
    }
}
