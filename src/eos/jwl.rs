//! Jones-Wilkins-Lee (JWL) equation of state for detonation products, eq. (27) of the paper.
//!
//! ```text
//! p = A (1 - omega/(R1 V)) exp(-R1 V) + B (1 - omega/(R2 V)) exp(-R2 V) + omega rho e
//! ```
//!
//! with `V = rho0 / rho` the relative volume and `e` the internal energy **per unit mass**
//! (J/kg). The paper writes the last term as `omega E / V` with `E` the internal energy per
//! unit *initial* volume (J/m^3); since `E = rho0 e`, `omega E / V = omega rho e`, which is the
//! form used here (equivalently `omega e / v` with `v = 1/rho` the specific volume).
//!
//! The isentropes of this form are known in closed form (used by the detonation reference,
//! `crate::problems::tnt_slab::reference`): along `de = -p dv`,
//! `rho0 e_s(V) = (A/R1) exp(-R1 V) + (B/R2) exp(-R2 V) + C V^(-omega) / omega` and
//! `p_s(V) = A exp(-R1 V) + B exp(-R2 V) + C V^(-(1+omega))`.
//!
//! The exponentials here are [`super::exp::exp`], a branch-free `exp` within an ulp or so of the
//! C library's, so that the burn's per-particle loop runs in SIMD lanes.

use super::exp::exp;
use super::{Eos, EosParameterError, require_positive};

/// JWL equation of state, eq. (27); all parameters in SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Jwl {
    /// `A` (Pa).
    pub a: f64,
    /// `B` (Pa).
    pub b: f64,
    /// `R1` (dimensionless).
    pub r1: f64,
    /// `R2` (dimensionless).
    pub r2: f64,
    /// Grüneisen coefficient `omega` (dimensionless).
    pub omega: f64,
    /// Reference (unreacted explosive) density `rho0` (kg/m^3) defining `V = rho0 / rho`.
    pub rho0: f64,
}

impl Jwl {
    /// Detonation energy of TNT per unit mass, `e0 = 4.29e6` J/kg.
    ///
    /// Per unit initial volume this is `rho0 e0 = 6.9927e9` J/m^3 (about 7.0 GPa): the paper's
    /// "6.9927" is `rho0 e0` in GJ/m^3 (equivalently kJ/cm^3), not a specific energy.
    pub const TNT_E0: f64 = 4.29e6;

    /// Detonation speed of TNT used by the paper for the programmed burn, `D = 6930` m/s.
    pub const TNT_DETONATION_SPEED: f64 = 6930.0;

    /// A JWL equation of state; every parameter must be finite and strictly positive.
    pub fn new(
        a: f64,
        b: f64,
        r1: f64,
        r2: f64,
        omega: f64,
        rho0: f64,
    ) -> Result<Self, EosParameterError> {
        Ok(Self {
            a: require_positive("A", a)?,
            b: require_positive("B", b)?,
            r1: require_positive("R1", r1)?,
            r2: require_positive("R2", r2)?,
            omega: require_positive("omega", omega)?,
            rho0: require_positive("rho0", rho0)?,
        })
    }

    /// The LLNL parameter set for TNT used by the paper with eq. (27):
    /// `A = 3.712e11` Pa, `B = 3.231e9` Pa, `R1 = 4.15`, `R2 = 0.95`, `omega = 0.30`,
    /// `rho0 = 1630` kg/m^3. Use with [`Jwl::TNT_E0`] and [`Jwl::TNT_DETONATION_SPEED`].
    pub fn tnt_llnl() -> Self {
        Self {
            a: 3.712e11,
            b: 3.231e9,
            r1: 4.15,
            r2: 0.95,
            omega: 0.30,
            rho0: 1630.0,
        }
    }

    /// Relative volume `V = rho0 / rho`.
    pub fn relative_volume(&self, rho: f64) -> f64 {
        self.rho0 / rho
    }

    /// The energy-independent ("cold") part of eq. (27):
    /// `A (1 - omega/(R1 V)) exp(-R1 V) + B (1 - omega/(R2 V)) exp(-R2 V)` (Pa).
    pub fn cold_pressure(&self, rho: f64) -> f64 {
        let v = self.relative_volume(rho);
        let w = self.omega;
        self.a * (1.0 - w / (self.r1 * v)) * exp(-self.r1 * v)
            + self.b * (1.0 - w / (self.r2 * v)) * exp(-self.r2 * v)
    }

    /// Specific internal energy (J/kg) at density `rho` and pressure `p`, inverting eq. (27):
    /// `e = (p - cold_pressure(rho)) / (omega rho)`.
    pub fn energy(&self, rho: f64, p: f64) -> f64 {
        (p - self.cold_pressure(rho)) / (self.omega * rho)
    }

    /// `(dp/drho)_e` of eq. (27), analytic:
    /// `sum_i (A_i exp(-R_i V) / rho) (R_i V - omega - omega/(R_i V)) + omega e`.
    pub fn dp_drho_at_e(&self, rho: f64, e: f64) -> f64 {
        let v = self.relative_volume(rho);
        let w = self.omega;
        let term = |amp: f64, r: f64| amp * exp(-r * v) / rho * (r * v - w - w / (r * v));
        term(self.a, self.r1) + term(self.b, self.r2) + w * e
    }

    /// Eq. (27) and `(dp/drho)_e` together, sharing the two exponentials:
    /// `(p, dp/drho at constant e)`, equal to `(pressure, dp_drho_at_e)` to round-off. The
    /// burn's form: [`Self::cold_terms`] (one division, `1/rho`, with
    /// `omega/(R V) = (omega / (R rho0)) rho`) completed by the energy's terms
    /// ([`Self::pressure_and_dp_drho_from`]).
    #[inline(always)]
    pub fn pressure_and_dp_drho(&self, rho: f64, e: f64) -> (f64, f64) {
        self.pressure_and_dp_drho_from(self.cold_terms(rho), rho, e)
    }

    /// The parts of [`Self::pressure_and_dp_drho`] that depend on `rho` alone: both
    /// exponentials and the division (what a burn can keep while only `e` changes,
    /// [`super::ColdMemo`]).
    #[inline(always)]
    pub fn cold_terms(&self, rho: f64) -> ColdTerms {
        let inv_rho = 1.0 / rho;
        let v = self.rho0 * inv_rho;
        let w = self.omega;
        let (x1, x2) = (self.r1 * v, self.r2 * v);
        let (w1, w2) = (
            w / (self.r1 * self.rho0) * rho,
            w / (self.r2 * self.rho0) * rho,
        );
        let (a1, a2) = (self.a * exp(-x1), self.b * exp(-x2));
        ColdTerms {
            p: a1 * (1.0 - w1) + a2 * (1.0 - w2),
            dp_drho: (a1 * (x1 - w - w1) + a2 * (x2 - w - w2)) * inv_rho,
        }
    }

    /// `(p, dp/drho at constant e)` at `(rho, e)` from the [`ColdTerms`] of `rho`: the
    /// energy's terms `omega rho e` and `omega e` added last, as [`Self::pressure_and_dp_drho`]
    /// adds them (the same bits).
    #[inline(always)]
    pub fn pressure_and_dp_drho_from(&self, cold: ColdTerms, rho: f64, e: f64) -> (f64, f64) {
        let w = self.omega;
        (cold.p + w * rho * e, cold.dp_drho + w * e)
    }

    /// `(dp/de)_rho = omega rho` of eq. (27).
    #[inline(always)]
    pub fn dp_de_at_rho(&self, rho: f64) -> f64 {
        self.omega * rho
    }
}

/// The parts of eq. (27) and of its `(dp/drho)_e` that depend on the density alone
/// ([`Jwl::cold_terms`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ColdTerms {
    /// `A (1 - omega/(R1 V)) exp(-R1 V) + B (1 - omega/(R2 V)) exp(-R2 V)` (Pa).
    pub p: f64,
    /// `sum_i A_i exp(-R_i V) (R_i V - omega - omega/(R_i V)) / rho` (Pa m^3/kg).
    pub dp_drho: f64,
}

impl Eos for Jwl {
    /// Eq. (27) with `e` per unit mass: the last term is `omega rho e`.
    fn pressure(&self, rho: f64, e: f64) -> f64 {
        self.cold_pressure(rho) + self.omega * rho * e
    }

    /// `c^2 = (dp/drho)_e + (p/rho^2) (dp/de)_rho = (dp/drho)_e + omega p / rho`, analytic;
    /// a negative `c^2` (far outside the products' range) is clamped to 0.
    fn sound_speed(&self, rho: f64, e: f64) -> f64 {
        let c2 = self.dp_drho_at_e(rho, e)
            + self.pressure(rho, e) / (rho * rho) * self.dp_de_at_rho(rho);
        c2.max(0.0).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use proptest::prelude::*;

    fn fd_dp_drho(jwl: &Jwl, rho: f64, e: f64) -> f64 {
        let h = 1e-5 * rho;
        (jwl.pressure(rho + h, e) - jwl.pressure(rho - h, e)) / (2.0 * h)
    }

    fn fd_dp_de(jwl: &Jwl, rho: f64, e: f64) -> f64 {
        let h = 1e-4 * e;
        (jwl.pressure(rho, e + h) - jwl.pressure(rho, e - h)) / (2.0 * h)
    }

    /// Sound speed from central finite differences of `p` alone.
    fn fd_sound_speed(jwl: &Jwl, rho: f64, e: f64) -> f64 {
        let p = jwl.pressure(rho, e);
        (fd_dp_drho(jwl, rho, e) + p / (rho * rho) * fd_dp_de(jwl, rho, e)).sqrt()
    }

    #[test]
    fn tnt_parameters_are_valid_and_match_the_paper() {
        let tnt = Jwl::tnt_llnl();
        let rebuilt = Jwl::new(tnt.a, tnt.b, tnt.r1, tnt.r2, tnt.omega, tnt.rho0).unwrap();
        assert_eq!(tnt, rebuilt);
        assert_relative_eq!(tnt.rho0 * Jwl::TNT_E0, 6.9927e9, max_relative = 1e-12);
    }

    #[test]
    fn pressure_matches_eq_27_by_hand_at_the_reference_density() {
        // V = 1: p = A (1 - w/R1) e^-R1 + B (1 - w/R2) e^-R2 + w rho0 e.
        let tnt = Jwl::tnt_llnl();
        let e = Jwl::TNT_E0;
        let by_hand = 3.712e11 * (1.0 - 0.30 / 4.15) * (-4.15f64).exp()
            + 3.231e9 * (1.0 - 0.30 / 0.95) * (-0.95f64).exp()
            + 0.30 * 1630.0 * e;
        assert_relative_eq!(tnt.pressure(1630.0, e), by_hand, max_relative = 1e-14);
        // The paper's form with E per unit initial volume: w E / V.
        let rho = 2000.0;
        let paper = tnt.cold_pressure(rho) + 0.30 * (tnt.rho0 * e) / (tnt.rho0 / rho);
        assert_relative_eq!(tnt.pressure(rho, e), paper, max_relative = 1e-14);
        assert_relative_eq!(
            tnt.energy(rho, tnt.pressure(rho, e)),
            e,
            max_relative = 1e-12
        );
    }

    #[test]
    fn analytic_derivatives_and_sound_speed_match_finite_differences() {
        let tnt = Jwl::tnt_llnl();
        for &ratio in &[0.2, 0.35, 0.5, 0.75, 1.0, 1.2, 1.333, 1.5] {
            for &e in &[1e6, 2.5e6, 4.29e6, 7e6, 1e7] {
                let rho = ratio * tnt.rho0;
                let dpdrho = tnt.dp_drho_at_e(rho, e);
                assert_relative_eq!(dpdrho, fd_dp_drho(&tnt, rho, e), max_relative = 1e-7);
                assert_relative_eq!(
                    tnt.dp_de_at_rho(rho),
                    fd_dp_de(&tnt, rho, e),
                    max_relative = 1e-7
                );
                let c = tnt.sound_speed(rho, e);
                assert!(c > 0.0, "c = {c} at rho = {rho}, e = {e}");
                assert_relative_eq!(c, fd_sound_speed(&tnt, rho, e), max_relative = 1e-7);
            }
        }
    }

    #[test]
    fn fused_pressure_and_derivative_match_the_separate_ones() {
        let tnt = Jwl::tnt_llnl();
        for &ratio in &[0.3, 0.8, 1.0, 1.37] {
            for &e in &[2e6, 4.29e6, 6e6] {
                let rho = ratio * tnt.rho0;
                let (p, dp) = tnt.pressure_and_dp_drho(rho, e);
                assert_relative_eq!(p, tnt.pressure(rho, e), max_relative = 1e-13);
                assert_relative_eq!(dp, tnt.dp_drho_at_e(rho, e), max_relative = 1e-13);
            }
        }
    }

    #[test]
    fn rejects_nan_zero_negative_and_infinite_parameters() {
        let good = [3.712e11, 3.231e9, 4.15, 0.95, 0.30, 1630.0];
        let names = ["A", "B", "R1", "R2", "omega", "rho0"];
        for (i, name) in names.iter().enumerate() {
            for bad in [f64::NAN, 0.0, -1.0, f64::INFINITY, f64::NEG_INFINITY] {
                let mut p = good;
                p[i] = bad;
                let err = Jwl::new(p[0], p[1], p[2], p[3], p[4], p[5]).unwrap_err();
                assert_eq!(err.name, *name);
                assert!(err.value.is_nan() || err.value == bad);
            }
        }
        assert!(Jwl::new(good[0], good[1], good[2], good[3], good[4], good[5]).is_ok());
    }

    proptest! {
        #[test]
        fn sound_speed_matches_finite_differences_anywhere_in_range(
            ratio in 0.2f64..1.5,
            e in 1e6f64..1e7,
        ) {
            let tnt = Jwl::tnt_llnl();
            let rho = ratio * tnt.rho0;
            let c = tnt.sound_speed(rho, e);
            let fd = fd_sound_speed(&tnt, rho, e);
            prop_assert!((c - fd).abs() <= 1e-7 * fd, "c = {}, fd = {}", c, fd);
        }
    }
}
