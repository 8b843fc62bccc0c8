//! Classified breakdowns of a simulation: what went wrong, where and when.

use serde::{Deserialize, Serialize};

/// Smallest CSPM gradient denominator `|sum_j V_j (x_j - x_i) W_ij,x|` accepted.
///
/// The denominator is 1 for a particle with a full, evenly sampled support and about 1/2 at a
/// free boundary; below 0.01 the correction would amplify the numerator's errors a hundredfold,
/// so it is classified as a vanishing denominator instead.
pub const MIN_CSPM_DENOMINATOR: f64 = 1e-2;

/// Why a simulation stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FailureCause {
    /// A position, velocity, density, energy or pressure became NaN or infinite.
    NonFinite,
    /// A density became zero or negative.
    NegativeDensity,
    /// A pressure became negative.
    NegativePressure,
    /// Two particles crossed: the left-to-right order of the initial layout was lost.
    TangledParticles,
    /// A CSPM/GSPM gradient denominator fell below [`MIN_CSPM_DENOMINATOR`].
    VanishingDenominator,
    /// The Newton-Raphson iteration of an adaptive smoothing length (`rho h = eta m`) did not
    /// converge within its iterations, left the reach of the pair search, or gave a grad-h
    /// factor `Omega <= 0` (the value is the offending `h` step, `h` ratio or `Omega`).
    SmoothingLength,
    /// A pair's Riemann problem was refused or not solved by the solver (GSPH).
    RiemannSolver,
    /// A particle's speed exceeded the scene's physical bound
    /// ([`crate::integrator::bounds::PhysicalBounds`]; the value is the speed).
    UnphysicalSpeed,
    /// A particle's specific internal energy exceeded the scene's physical bound.
    UnphysicalInternalEnergy,
    /// A particle's pressure exceeded the scene's physical bound.
    UnphysicalPressure,
    /// The total energy drifted beyond the scene's bound (the value is the relative drift).
    UnphysicalEnergyDrift,
    /// The run was asked to stop ([`crate::integrator::run::progress::request_cancel`]): not a
    /// breakdown of the method, and never a result.
    Interrupted,
}

impl FailureCause {
    /// Every cause.
    pub const ALL: [FailureCause; 12] = [
        FailureCause::NonFinite,
        FailureCause::NegativeDensity,
        FailureCause::NegativePressure,
        FailureCause::TangledParticles,
        FailureCause::VanishingDenominator,
        FailureCause::SmoothingLength,
        FailureCause::RiemannSolver,
        FailureCause::UnphysicalSpeed,
        FailureCause::UnphysicalInternalEnergy,
        FailureCause::UnphysicalPressure,
        FailureCause::UnphysicalEnergyDrift,
        FailureCause::Interrupted,
    ];

    /// The cause of this [`Self::name`], if any.
    pub fn named(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|c| c.name() == name)
    }

    /// The name written to `summary.json`.
    pub fn name(self) -> &'static str {
        match self {
            FailureCause::NonFinite => "non-finite",
            FailureCause::NegativeDensity => "negative-density",
            FailureCause::NegativePressure => "negative-pressure",
            FailureCause::TangledParticles => "tangled-particles",
            FailureCause::VanishingDenominator => "vanishing-cspm-denominator",
            FailureCause::SmoothingLength => "smoothing-length-not-converged",
            FailureCause::RiemannSolver => "riemann-solver",
            FailureCause::UnphysicalSpeed => "unphysical-speed",
            FailureCause::UnphysicalInternalEnergy => "unphysical-internal-energy",
            FailureCause::UnphysicalPressure => "unphysical-pressure",
            FailureCause::UnphysicalEnergyDrift => "unphysical-energy-drift",
            FailureCause::Interrupted => "interrupted",
        }
    }

    /// Whether the cause is a physically impossible state (a bound of the scene's exact
    /// solution exceeded) rather than a numerical breakdown.
    pub fn is_unphysical(self) -> bool {
        matches!(
            self,
            FailureCause::UnphysicalSpeed
                | FailureCause::UnphysicalInternalEnergy
                | FailureCause::UnphysicalPressure
                | FailureCause::UnphysicalEnergyDrift
        )
    }
}

/// A breakdown: its cause, the simulated time, and the first particle where it showed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, thiserror::Error)]
#[error("{} at t = {time:.6e} s, particle {particle} (x = {x:.6e}, value {value:.6e})", cause.name())]
pub struct SimulationFailure {
    /// What went wrong.
    pub cause: FailureCause,
    /// Simulated time of the step that broke down.
    pub time: f64,
    /// Index of the first offending particle.
    pub particle: usize,
    /// Its position.
    pub x: f64,
    /// The offending value (density, pressure, denominator, or position gap).
    pub value: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `ALL` holds every cause once: the match below stops compiling when a cause is added,
    /// and the index it gives must be the cause's place in `ALL`.
    #[test]
    fn every_cause_is_listed_once_and_found_by_its_name() {
        let place = |c: FailureCause| match c {
            FailureCause::NonFinite => 0,
            FailureCause::NegativeDensity => 1,
            FailureCause::NegativePressure => 2,
            FailureCause::TangledParticles => 3,
            FailureCause::VanishingDenominator => 4,
            FailureCause::SmoothingLength => 5,
            FailureCause::RiemannSolver => 6,
            FailureCause::UnphysicalSpeed => 7,
            FailureCause::UnphysicalInternalEnergy => 8,
            FailureCause::UnphysicalPressure => 9,
            FailureCause::UnphysicalEnergyDrift => 10,
            FailureCause::Interrupted => 11,
        };
        for (i, c) in FailureCause::ALL.into_iter().enumerate() {
            assert_eq!(place(c), i);
            assert_eq!(FailureCause::named(c.name()), Some(c));
        }
        assert_eq!(FailureCause::named("vanishing-denominator"), None);
    }
}
