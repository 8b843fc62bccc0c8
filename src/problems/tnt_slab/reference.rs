//! Exact reference for a planar slab of explosive detonated at `x = 0` at `t = 0`.
//!
//! Two detonation fronts run out symmetrically, to `x = +D t` and `x = -D t`. The products obey
//! the JWL equation of state, eq. (27) ([`Jwl`]), with specific internal energy `e`; the
//! unreacted explosive ahead of the fronts is at rest at `(rho0, u = 0, p = 0, e0)`, the
//! chemical energy being carried in `e0` ("programmed burn": the front turns explosive into
//! JWL products with the same `e`, no extra heat release). So the products' Hugoniot is the
//! one of eq. (27) centred on `(p0 = 0, v0 = 1/rho0, e0)`:
//!
//! ```text
//! e - e0 = (p + p0)/2 (v0 - v),  p0 = 0                              (Hugoniot)
//! p - p0 = rho0^2 D^2 (v0 - v),  u = D (1 - rho0/rho)                (Rayleigh line, mass)
//! ```
//!
//! Substituting eq. (27) into the Hugoniot gives it explicitly, with `V = rho0/rho`:
//! `p_H(V) = (p_cold(V) + omega rho e0) / (1 - omega (1 - V) / (2 V))`
//! (see [`hugoniot_pressure`]). The Chapman-Jouguet (CJ) point is where the Rayleigh line
//! through `(v0, 0)` is tangent to it: there `D_cj` is the least front speed
//! `D_H(V) = sqrt(p_H / (rho0 (1 - V)))` on the Hugoniot and, equivalently, the flow behind the
//! front is sonic, `u + c = D` ([`chapman_jouguet`]).
//!
//! Behind the right-going front the flow is the self-similar Taylor rarefaction: a centred
//! simple wave of the `C+` family, `x/t = u + c`, along which the products follow the JWL
//! isentrope through the CJ point (`de = -p dv`) and the `C-` Riemann invariant is constant,
//!
//! ```text
//! u(rho) = u_cj - integral_rho^rho_cj c(rho')/rho' drho'.
//! ```
//!
//! The wave ends where `u = 0`; a plateau at rest fills `|x| < c_plateau t`. The left half is
//! the mirror image (`u` odd in `x`, everything else even).
//!
//! JWL isentropes are known in closed form, which this module uses instead of integrating the
//! ODE numerically (the tests integrate `de/dv = -p` with RK4 and check the agreement): with
//! `E = rho0 e`, `E_s(V) = (A/R1) e^(-R1 V) + (B/R2) e^(-R2 V) + K V^(-omega)/omega`,
//! `p_s(V) = A e^(-R1 V) + B e^(-R2 V) + K V^(-(1+omega))`, `K` fixed by the CJ point. The
//! Riemann-invariant integral `integral c d(ln V)` is done with 8-point Gauss-Legendre on a
//! fine table in `ln V`, so the reference is exact to rounding.

use super::region::DetonationRegion;
use super::roots::{bisect, illinois};
use crate::eos::{Eos, Jwl};

/// Positive nodes of the 8-point Gauss-Legendre rule on `[-1, 1]`.
const GL_NODES: [f64; 4] = [
    0.183_434_642_495_649_8,
    0.525_532_409_916_329,
    0.796_666_477_413_626_7,
    0.960_289_856_497_536_3,
];
/// Weights matching [`GL_NODES`].
const GL_WEIGHTS: [f64; 4] = [
    0.362_683_783_378_362,
    0.313_706_645_877_887_3,
    0.222_381_034_453_374_5,
    0.101_228_536_290_376_3,
];
/// Step in `ln V` of the Taylor-wave table.
const LOG_V_STEP: f64 = 2e-3;
/// The wave must reach `u = 0` before `V` exceeds this relative volume.
const MAX_RELATIVE_VOLUME: f64 = 1e3;
/// Points of the coarse scan that brackets the CJ point on the Hugoniot.
const CJ_SCAN_POINTS: usize = 4000;

/// The Chapman-Jouguet state of the products' Hugoniot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CjState {
    /// CJ detonation speed `D_cj` (m/s): the tangent Rayleigh line's speed.
    pub d: f64,
    /// CJ pressure (Pa).
    pub p: f64,
    /// CJ density (kg/m^3).
    pub rho: f64,
    /// Particle velocity behind the front (m/s), `u = D (1 - rho0/rho)`.
    pub u: f64,
    /// Sound speed (m/s); `u + c = D` at the CJ point.
    pub c: f64,
    /// Specific internal energy (J/kg), `e = e0 + p/2 (v0 - v)`.
    pub e: f64,
}

/// The exact state at one point `(x, t)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DetonationSample {
    /// Density (kg/m^3).
    pub rho: f64,
    /// Velocity (m/s), odd in `x`.
    pub u: f64,
    /// Pressure (Pa): eq. (27) behind the fronts, 0 in the unreacted explosive.
    pub p: f64,
    /// Specific internal energy (J/kg).
    pub e: f64,
}

/// Why a [`DetonationReference`] could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DetonationError {
    /// A JWL parameter is not finite and strictly positive.
    #[error("JWL parameter {name} = {value} is not a finite number > 0")]
    InvalidJwl {
        /// Name of the parameter.
        name: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// The detonation energy `e0` is not finite and strictly positive.
    #[error("detonation energy e0 = {0} J/kg is not a finite number > 0")]
    InvalidEnergy(f64),
    /// The front speed is not finite, or not faster than the tail of the Taylor wave.
    #[error(
        "front speed D = {d} m/s must be finite and faster than the plateau's sound speed {c_plateau} m/s"
    )]
    InvalidFrontSpeed {
        /// The rejected front speed (m/s).
        d: f64,
        /// Sound speed of the plateau at rest, the tail of the Taylor wave (m/s).
        c_plateau: f64,
    },
    /// No Rayleigh line through `(v0, p0 = 0)` is tangent to the products' Hugoniot.
    #[error("no Chapman-Jouguet point on the products' Hugoniot for these JWL parameters and e0")]
    NoCjPoint,
    /// The isentrope through the CJ point never brings the products to rest.
    #[error("the Taylor wave does not reach u = 0 before V = {max_relative_volume}")]
    NoPlateau {
        /// The largest relative volume searched.
        max_relative_volume: f64,
    },
}

/// Pressure (Pa) on the products' Hugoniot centred on `(p0 = 0, v0 = 1/rho0, e0)` at density
/// `rho`: eq. (27) with `e = e0 + p/2 (v0 - v)` solved for `p`,
/// `p_H = (p_cold + omega rho e0) / (1 - omega (1 - V) / (2 V))`, `V = rho0 / rho`.
pub fn hugoniot_pressure(jwl: &Jwl, e0: f64, rho: f64) -> f64 {
    let v = jwl.rho0 / rho;
    let w = jwl.omega;
    (jwl.cold_pressure(rho) + w * rho * e0) / (1.0 - 0.5 * w * (1.0 - v) / v)
}

/// Specific internal energy (J/kg) at pressure `p` and density `rho` on the Hugoniot centred on
/// `(0, v0, e0)`: `e = e0 + p/2 (v0 - v)`.
pub fn hugoniot_energy(jwl: &Jwl, e0: f64, rho: f64, p: f64) -> f64 {
    e0 + 0.5 * p * (1.0 / jwl.rho0 - 1.0 / rho)
}

/// CJ pressure of the "gamma = 3" estimate, `rho0 D^2 / 4` (Pa); 19.57 GPa for TNT with
/// `D = 6930` m/s. For the report only: the reference itself uses [`chapman_jouguet`].
pub fn gamma3_cj_pressure(rho0: f64, d: f64) -> f64 {
    rho0 * d * d / (ESTIMATE_GAMMA + 1.0)
}

/// CJ density of the "gamma = 3" estimate, `4 rho0 / 3` (kg/m^3); 2173 kg/m^3 for TNT.
/// For the report only: the reference itself uses [`chapman_jouguet`].
pub fn gamma3_cj_density(rho0: f64) -> f64 {
    (ESTIMATE_GAMMA + 1.0) * rho0 / ESTIMATE_GAMMA
}

/// The polytropic exponent of the "gamma = 3" estimates, `p_cj = rho0 D^2 / (gamma + 1)` and
/// `rho_cj = (gamma + 1) rho0 / gamma`.
pub const ESTIMATE_GAMMA: f64 = 3.0;

/// The paper's C-J pressure (GPa), its gamma = 3 estimate.
pub const PAPER_P_CJ_GPA: f64 = 19.57;

/// The paper's C-J density (kg/m^3), its gamma = 3 estimate.
pub const PAPER_RHO_CJ: f64 = 2173.0;

/// State on the Hugoniot at relative volume `v` (`V < 1`), with the Rayleigh-line speed.
#[derive(Debug, Clone, Copy)]
struct HugoniotPoint {
    rho: f64,
    p: f64,
    e: f64,
    d: f64,
    u: f64,
    c: f64,
}

fn hugoniot_point(jwl: &Jwl, e0: f64, v: f64) -> HugoniotPoint {
    let rho = jwl.rho0 / v;
    let p = hugoniot_pressure(jwl, e0, rho);
    let e = hugoniot_energy(jwl, e0, rho, p);
    let d = (p / (jwl.rho0 * (1.0 - v))).sqrt();
    HugoniotPoint {
        rho,
        p,
        e,
        d,
        u: d * (1.0 - v),
        c: jwl.sound_speed(rho, e),
    }
}

/// Sonic residual `c - (D - u) = u + c - D` at relative volume `v` on the Hugoniot: positive
/// on the strong branch, negative on the weak one, zero at the CJ point. `NaN` where the
/// Hugoniot pressure is not positive.
fn sonic_residual(jwl: &Jwl, e0: f64, v: f64) -> f64 {
    let h = hugoniot_point(jwl, e0, v);
    if h.p > 0.0 && h.p.is_finite() {
        h.u + h.c - h.d
    } else {
        f64::NAN
    }
}

fn validate(jwl: &Jwl, e0: f64) -> Result<(), DetonationError> {
    Jwl::new(jwl.a, jwl.b, jwl.r1, jwl.r2, jwl.omega, jwl.rho0).map_err(|err| {
        DetonationError::InvalidJwl {
            name: err.name,
            value: err.value,
        }
    })?;
    if e0.is_finite() && e0 > 0.0 {
        Ok(())
    } else {
        Err(DetonationError::InvalidEnergy(e0))
    }
}

/// The Chapman-Jouguet state of the JWL products' Hugoniot centred on `(p0 = 0, v0, e0)`.
///
/// Scans the Hugoniot from `V -> 1` (weak branch, `u + c < D`) towards smaller `V` for the
/// first sign change of `u + c - D`, then bisects to rounding. The result is the point where
/// the Rayleigh line is tangent to the Hugoniot and `D_cj` is the least detonation speed.
pub fn chapman_jouguet(jwl: &Jwl, e0: f64) -> Result<CjState, DetonationError> {
    validate(jwl, e0)?;
    // The explicit Hugoniot's denominator vanishes at V = omega / (2 + omega).
    let v_min = jwl.omega / (2.0 + jwl.omega) * (1.0 + 1e-6);
    let v_max = 1.0 - 1e-9;
    let at = |k: usize| v_max - (v_max - v_min) * k as f64 / CJ_SCAN_POINTS as f64;
    let mut weak = at(0);
    let g_weak = sonic_residual(jwl, e0, weak);
    if g_weak.is_nan() || g_weak >= 0.0 {
        return Err(DetonationError::NoCjPoint);
    }
    let mut strong = None;
    for k in 1..=CJ_SCAN_POINTS {
        let v = at(k);
        let g = sonic_residual(jwl, e0, v);
        if g >= 0.0 {
            strong = Some(v);
            break;
        }
        if g.is_nan() {
            return Err(DetonationError::NoCjPoint);
        }
        weak = v;
    }
    let strong = strong.ok_or(DetonationError::NoCjPoint)?;
    let v = bisect(|v| sonic_residual(jwl, e0, v), strong, weak);
    let h = hugoniot_point(jwl, e0, v);
    if !(h.d.is_finite() && h.c.is_finite()) {
        return Err(DetonationError::NoCjPoint);
    }
    Ok(CjState {
        d: h.d,
        p: h.p,
        rho: h.rho,
        u: h.u,
        c: h.c,
        e: h.e,
    })
}

/// 8-point Gauss-Legendre quadrature of `f` over `[a, b]`.
fn gauss_legendre(f: impl Fn(f64) -> f64, a: f64, b: f64) -> f64 {
    let mid = 0.5 * (a + b);
    let half = 0.5 * (b - a);
    let sum: f64 = GL_NODES
        .iter()
        .zip(GL_WEIGHTS)
        .map(|(&x, w)| w * (f(mid - half * x) + f(mid + half * x)))
        .sum();
    sum * half
}

/// The exact solution of the symmetric planar detonation (CJ front plus Taylor wave).
#[derive(Debug, Clone)]
pub struct DetonationReference {
    jwl: Jwl,
    e0: f64,
    cj: CjState,
    front_speed: f64,
    /// `K` of the closed-form isentrope through the CJ point.
    isentrope_constant: f64,
    /// Table of the Taylor wave: `ln V` from the CJ point (index 0) to the plateau (last).
    log_v: Vec<f64>,
    /// `u` on the `C-` invariant at the table's nodes (last one exactly 0).
    u: Vec<f64>,
    /// `u + c` at the table's nodes, decreasing.
    lambda: Vec<f64>,
    plateau: DetonationSample,
    c_plateau: f64,
}

impl DetonationReference {
    /// The reference whose fronts run at the CJ speed `D_cj` of the JWL products' Hugoniot
    /// (see [`chapman_jouguet`]): CJ state right behind the front, then the Taylor wave.
    pub fn new(jwl: Jwl, e0: f64) -> Result<Self, DetonationError> {
        let cj = chapman_jouguet(&jwl, e0)?;
        Self::build(jwl, e0, cj, cj.d)
    }

    /// The same CJ state and Taylor wave, with the fronts placed at `|x| = d t` for a given
    /// front speed `d` (e.g. the paper's programmed-burn `D = 6930` m/s, [`Jwl::TNT_DETONATION_SPEED`]).
    ///
    /// Behind the front the solution is that of [`DetonationReference::new`] at the same
    /// `x/t`: for `d > D_cj` the CJ state fills `D_cj t < |x| <= d t`; for `d < D_cj` the front
    /// cuts into the Taylor wave, so the state just behind it is the wave's at `x/t = d`, below
    /// the CJ pressure. Only `d = D_cj` satisfies the jump conditions at the front; other
    /// speeds give a comparison profile for a programmed burn, not a solution of the Euler
    /// equations. `d` must be finite and larger than the plateau's sound speed.
    pub fn with_front_speed(jwl: Jwl, e0: f64, d: f64) -> Result<Self, DetonationError> {
        let cj = chapman_jouguet(&jwl, e0)?;
        Self::build(jwl, e0, cj, d)
    }

    fn build(jwl: Jwl, e0: f64, cj: CjState, front_speed: f64) -> Result<Self, DetonationError> {
        let w = jwl.omega;
        let v_cj = jwl.rho0 / cj.rho;
        let cold_energy =
            (jwl.a / jwl.r1) * (-jwl.r1 * v_cj).exp() + (jwl.b / jwl.r2) * (-jwl.r2 * v_cj).exp();
        let isentrope_constant = (jwl.rho0 * cj.e - cold_energy) * w * v_cj.powf(w);
        let mut reference = Self {
            jwl,
            e0,
            cj,
            front_speed,
            isentrope_constant,
            log_v: vec![v_cj.ln()],
            u: vec![cj.u],
            lambda: vec![cj.u + cj.c],
            plateau: DetonationSample {
                rho: cj.rho,
                u: 0.0,
                p: cj.p,
                e: cj.e,
            },
            c_plateau: cj.c,
        };
        reference.tabulate_taylor_wave()?;
        if !(front_speed.is_finite() && front_speed > reference.c_plateau) {
            return Err(DetonationError::InvalidFrontSpeed {
                d: front_speed,
                c_plateau: reference.c_plateau,
            });
        }
        Ok(reference)
    }

    /// March the `C-` invariant in `ln V` from the CJ point until `u = 0`.
    fn tabulate_taylor_wave(&mut self) -> Result<(), DetonationError> {
        let c_of = |s: f64| self.sound_speed_at_log_v(s);
        let s_max = MAX_RELATIVE_VOLUME.ln();
        let (mut s, mut u) = (self.log_v[0], self.cj.u);
        let mut log_v = vec![s];
        let mut velocity = vec![u];
        let mut lambda = vec![u + c_of(s)];
        loop {
            let next = s + LOG_V_STEP;
            if next > s_max {
                return Err(DetonationError::NoPlateau {
                    max_relative_volume: MAX_RELATIVE_VOLUME,
                });
            }
            let u_next = u - gauss_legendre(c_of, s, next);
            if !u_next.is_finite() {
                return Err(DetonationError::NoPlateau {
                    max_relative_volume: MAX_RELATIVE_VOLUME,
                });
            }
            if u_next > 0.0 {
                (s, u) = (next, u_next);
                log_v.push(s);
                velocity.push(u);
                lambda.push(u + c_of(s));
                continue;
            }
            let (s0, u0) = (s, u);
            let s_plateau = bisect(|x| u0 - gauss_legendre(c_of, s0, x), s0, next);
            let c_plateau = c_of(s_plateau);
            log_v.push(s_plateau);
            velocity.push(0.0);
            lambda.push(c_plateau);
            let rho = self.jwl.rho0 / s_plateau.exp();
            let e = self.energy_at_log_v(s_plateau);
            self.plateau = DetonationSample {
                rho,
                u: 0.0,
                p: self.jwl.pressure(rho, e),
                e,
            };
            self.c_plateau = c_plateau;
            break;
        }
        self.log_v = log_v;
        self.u = velocity;
        self.lambda = lambda;
        Ok(())
    }

    /// Specific internal energy on the isentrope through the CJ point at `ln V = s`.
    fn energy_at_log_v(&self, s: f64) -> f64 {
        let j = &self.jwl;
        let v = s.exp();
        ((j.a / j.r1) * (-j.r1 * v).exp()
            + (j.b / j.r2) * (-j.r2 * v).exp()
            + self.isentrope_constant * v.powf(-j.omega) / j.omega)
            / j.rho0
    }

    /// Isentropic sound speed at `ln V = s`: `c^2 = -(dp_s/dV) V^2 / rho0`, closed form.
    fn sound_speed_at_log_v(&self, s: f64) -> f64 {
        let j = &self.jwl;
        let v = s.exp();
        let minus_dp_dv = j.a * j.r1 * (-j.r1 * v).exp()
            + j.b * j.r2 * (-j.r2 * v).exp()
            + self.isentrope_constant * (1.0 + j.omega) * v.powf(-(2.0 + j.omega));
        (minus_dp_dv * v * v / j.rho0).max(0.0).sqrt()
    }

    /// `u` on the `C-` invariant at `ln V = s`, from the table where it covers `s`.
    fn velocity_at_log_v(&self, s: f64) -> f64 {
        let c_of = |x: f64| self.sound_speed_at_log_v(x);
        let (first, last) = (self.log_v[0], self.log_v[self.log_v.len() - 1]);
        if (first..=last).contains(&s) {
            let k = (self.log_v.partition_point(|&x| x <= s) - 1).min(self.log_v.len() - 2);
            return self.u[k] - gauss_legendre(c_of, self.log_v[k], s);
        }
        let n = ((s - first).abs() / LOG_V_STEP).ceil().max(1.0) as usize;
        let h = (s - first) / n as f64;
        let integral: f64 = (0..n)
            .map(|i| gauss_legendre(c_of, first + i as f64 * h, first + (i + 1) as f64 * h))
            .sum();
        self.cj.u - integral
    }

    /// The JWL equation of state of the products.
    pub fn jwl(&self) -> &Jwl {
        &self.jwl
    }

    /// Specific internal energy of the unreacted explosive (J/kg).
    pub fn e0(&self) -> f64 {
        self.e0
    }

    /// The Chapman-Jouguet state of the products' Hugoniot; `cj().d` is `D_cj`, which may
    /// differ from [`DetonationReference::front_speed`].
    pub fn cj(&self) -> CjState {
        self.cj
    }

    /// The plateau at rest behind the Taylor wave: `(rho, p, c, e)`; it fills
    /// `|x| < c t`.
    pub fn plateau(&self) -> (f64, f64, f64, f64) {
        let s = self.plateau;
        (s.rho, s.p, self.c_plateau, s.e)
    }

    /// Speed of the fronts (m/s): `D_cj` for [`DetonationReference::new`], the given one for
    /// [`DetonationReference::with_front_speed`].
    pub fn front_speed(&self) -> f64 {
        self.front_speed
    }

    /// Position of the right-going front at time `t` (the left one is at minus this):
    /// `front_speed() t` for `t >= 0`, 0 before.
    pub fn front_position(&self, t: f64) -> f64 {
        self.front_speed * t.max(0.0)
    }

    /// `x/t` of the head of the Taylor wave, `u_cj + c_cj` (equal to `D_cj` to rounding).
    pub fn fan_head_speed(&self) -> f64 {
        self.lambda[0]
    }

    /// `x/t` of the tail of the Taylor wave, the plateau's sound speed.
    pub fn fan_tail_speed(&self) -> f64 {
        self.c_plateau
    }

    /// Specific internal energy (J/kg) on the JWL isentrope through the CJ point, closed form.
    pub fn isentrope_energy(&self, rho: f64) -> f64 {
        self.energy_at_log_v((self.jwl.rho0 / rho).ln())
    }

    /// Pressure (Pa) on the JWL isentrope through the CJ point, eq. (27) at
    /// `(rho, isentrope_energy(rho))`.
    pub fn isentrope_pressure(&self, rho: f64) -> f64 {
        self.jwl.pressure(rho, self.isentrope_energy(rho))
    }

    /// Isentropic sound speed (m/s) on the isentrope through the CJ point, closed form.
    pub fn isentrope_sound_speed(&self, rho: f64) -> f64 {
        self.sound_speed_at_log_v((self.jwl.rho0 / rho).ln())
    }

    /// Velocity (m/s) on the `C-` Riemann invariant through the CJ point:
    /// `u(rho) = u_cj - integral_rho^rho_cj c/rho' drho'` along the isentrope.
    pub fn isentrope_velocity(&self, rho: f64) -> f64 {
        self.velocity_at_log_v((self.jwl.rho0 / rho).ln())
    }

    /// The exact state at `(x, t)`. Before `t > 0`, and ahead of the fronts (`|x| > D t`), the
    /// unreacted explosive `(rho0, u = 0, p = 0, e0)` (its `p = 0` is the Hugoniot's `p0`, not
    /// eq. (27) at `(rho0, e0)`); a point exactly on a front is burnt.
    pub fn sample(&self, x: f64, t: f64) -> DetonationSample {
        self.sample_by(x, t, |f: &dyn Fn(f64) -> f64, a, b| illinois(f, a, b))
    }

    /// [`Self::sample`] with the Taylor wave's `u(V) + c(V) = x/t` solved by `root` (a root
    /// of a function in a bracket).
    fn sample_by(
        &self,
        x: f64,
        t: f64,
        root: fn(&dyn Fn(f64) -> f64, f64, f64) -> f64,
    ) -> DetonationSample {
        let unreacted = DetonationSample {
            rho: self.jwl.rho0,
            u: 0.0,
            p: 0.0,
            e: self.e0,
        };
        let sign = if x < 0.0 { -1.0 } else { 1.0 };
        match self.region(x, t) {
            DetonationRegion::Unreacted => return unreacted,
            DetonationRegion::Plateau => return self.plateau,
            DetonationRegion::ChapmanJouguet => {
                let cj = self.cj;
                return DetonationSample {
                    rho: cj.rho,
                    u: sign * cj.u,
                    p: cj.p,
                    e: cj.e,
                };
            }
            DetonationRegion::TaylorWave => {}
        }
        let xi = x.abs() / t;
        // Inside the wave: solve u(V) + c(V) = x/t; lambda is decreasing along the table.
        let j = self
            .lambda
            .partition_point(|&l| l > xi)
            .clamp(1, self.lambda.len() - 1);
        let k = j - 1;
        let (s0, u0) = (self.log_v[k], self.u[k]);
        let c_of = |s: f64| self.sound_speed_at_log_v(s);
        let s = root(
            &|s| u0 - gauss_legendre(c_of, s0, s) + c_of(s) - xi,
            s0,
            self.log_v[j],
        );
        let u = u0 - gauss_legendre(c_of, s0, s);
        let rho = self.jwl.rho0 / s.exp();
        let e = self.energy_at_log_v(s);
        DetonationSample {
            rho,
            u: sign * u,
            p: self.jwl.pressure(rho, e),
            e,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use proptest::prelude::*;

    fn tnt() -> DetonationReference {
        DetonationReference::new(Jwl::tnt_llnl(), Jwl::TNT_E0).unwrap()
    }

    #[test]
    fn tnt_numbers() {
        let jwl = Jwl::tnt_llnl();
        let reference = tnt();
        let cj = reference.cj();
        let (rho_p, p_p, c_p, e_p) = reference.plateau();
        let paper =
            DetonationReference::with_front_speed(jwl, Jwl::TNT_E0, Jwl::TNT_DETONATION_SPEED)
                .unwrap();
        let t = 1e-6;
        let behind = paper.sample(paper.front_position(t), t);
        println!(
            "CJ: D = {:.3} m/s, p = {:.6} GPa, rho = {:.3} kg/m^3, u = {:.3} m/s, c = {:.3} m/s, e = {:.6e} J/kg",
            cj.d,
            cj.p / 1e9,
            cj.rho,
            cj.u,
            cj.c,
            cj.e
        );
        println!(
            "plateau: rho = {rho_p:.3} kg/m^3, p = {:.6} GPa, c = {c_p:.3} m/s, e = {e_p:.6e} J/kg",
            p_p / 1e9
        );
        println!(
            "gamma = 3: p = {:.4} GPa, rho = {:.2} kg/m^3",
            gamma3_cj_pressure(jwl.rho0, Jwl::TNT_DETONATION_SPEED) / 1e9,
            gamma3_cj_density(jwl.rho0)
        );
        println!(
            "D = 6930 front: rho = {:.3}, u = {:.3}, p = {:.6} GPa, e = {:.6e}",
            behind.rho,
            behind.u,
            behind.p / 1e9,
            behind.e
        );
        assert!((20e9..=22e9).contains(&cj.p), "p_cj = {} GPa", cj.p / 1e9);
        assert_relative_eq!(
            gamma3_cj_pressure(1630.0, 6930.0),
            19.57e9,
            max_relative = 1e-3
        );
        assert_relative_eq!(gamma3_cj_density(1630.0), 2173.3, max_relative = 1e-4);
    }

    #[test]
    fn cj_point_is_on_the_hugoniot_sonic_and_tangent() {
        let jwl = Jwl::tnt_llnl();
        let e0 = Jwl::TNT_E0;
        let cj = chapman_jouguet(&jwl, e0).unwrap();
        let (v0, v) = (1.0 / jwl.rho0, 1.0 / cj.rho);
        // Hugoniot with eq. (27): e - e0 = p/2 (v0 - v) and p = p(rho, e).
        assert!((cj.e - e0 - 0.5 * cj.p * (v0 - v)).abs() < 1e-10 * cj.e);
        assert!((jwl.pressure(cj.rho, cj.e) - cj.p).abs() < 1e-10 * cj.p);
        assert!((jwl.sound_speed(cj.rho, cj.e) - cj.c).abs() < 1e-12 * cj.c);
        // Sonic: u + c = D.
        assert!((cj.u + cj.c - cj.d).abs() < 1e-8 * cj.d);
        // Rayleigh line through (v0, 0) and the CJ point has slope -rho0^2 D^2; mass: u.
        let slope = (cj.p - 0.0) / (v - v0);
        assert_relative_eq!(
            slope,
            -jwl.rho0 * jwl.rho0 * cj.d * cj.d,
            max_relative = 1e-12
        );
        assert_relative_eq!(cj.u, cj.d * (1.0 - jwl.rho0 / cj.rho), max_relative = 1e-12);
        // Tangency: D_cj is the least Rayleigh speed on the Hugoniot, and the Hugoniot's slope
        // dp/dv equals the Rayleigh slope there.
        let v_cj = jwl.rho0 / cj.rho;
        for dv in [1e-4, 1e-3, 1e-2, 5e-2] {
            for v_rel in [v_cj - dv, v_cj + dv] {
                assert!(hugoniot_point(&jwl, e0, v_rel).d > cj.d, "V = {v_rel}");
            }
        }
        let h = 1e-6;
        let p_at = |v_rel: f64| hugoniot_pressure(&jwl, e0, jwl.rho0 / v_rel);
        let dp_dv = (p_at(v_cj + h) - p_at(v_cj - h)) / (2.0 * h) * jwl.rho0;
        assert_relative_eq!(dp_dv, slope, max_relative = 1e-6);
    }

    #[test]
    fn cj_state_is_the_minimum_of_the_rayleigh_speed() {
        // Independent route: golden-section minimisation of D_H(V) over the Hugoniot.
        let jwl = Jwl::tnt_llnl();
        let e0 = Jwl::TNT_E0;
        let cj = chapman_jouguet(&jwl, e0).unwrap();
        let d_at = |v: f64| hugoniot_point(&jwl, e0, v).d;
        let (mut a, mut b) = (0.5, 0.95);
        let g = 0.5 * (5f64.sqrt() - 1.0);
        for _ in 0..200 {
            let (c1, c2) = (b - g * (b - a), a + g * (b - a));
            if d_at(c1) < d_at(c2) {
                b = c2;
            } else {
                a = c1;
            }
        }
        let v_min = 0.5 * (a + b);
        assert_relative_eq!(d_at(v_min), cj.d, max_relative = 1e-10);
        assert_relative_eq!(v_min, jwl.rho0 / cj.rho, max_relative = 1e-6);
    }

    #[test]
    fn isentrope_matches_rk4_integration_of_de_dv_equals_minus_p() {
        let reference = tnt();
        let jwl = *reference.jwl();
        let cj = reference.cj();
        let (rho_p, ..) = reference.plateau();
        // de/dV = -p(rho0/V, e) / rho0, from the CJ point to well past the plateau.
        let (v_start, v_end) = (jwl.rho0 / cj.rho, 1.5 * jwl.rho0 / rho_p);
        let n = 4000;
        let h = (v_end - v_start) / n as f64;
        let f = |v: f64, e: f64| -jwl.pressure(jwl.rho0 / v, e) / jwl.rho0;
        let (mut v, mut e) = (v_start, cj.e);
        for i in 0..n {
            let k1 = f(v, e);
            let k2 = f(v + 0.5 * h, e + 0.5 * h * k1);
            let k3 = f(v + 0.5 * h, e + 0.5 * h * k2);
            let k4 = f(v + h, e + h * k3);
            e += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
            v = v_start + (i + 1) as f64 * h;
            if i % 500 == 499 {
                let rho = jwl.rho0 / v;
                assert_relative_eq!(reference.isentrope_energy(rho), e, max_relative = 1e-10);
                let p = jwl.pressure(rho, e);
                assert_relative_eq!(reference.isentrope_pressure(rho), p, max_relative = 1e-10);
            }
        }
        // The closed-form sound speed is eq. (27)'s at the isentrope's (rho, e).
        for k in 0..=20 {
            let rho = rho_p + (cj.rho - rho_p) * k as f64 / 20.0;
            let c = jwl.sound_speed(rho, reference.isentrope_energy(rho));
            assert_relative_eq!(
                reference.isentrope_sound_speed(rho),
                c,
                max_relative = 1e-12
            );
        }
        assert_relative_eq!(
            reference.isentrope_pressure(cj.rho),
            cj.p,
            max_relative = 1e-12
        );
    }

    #[test]
    fn riemann_invariant_holds_along_the_isentrope() {
        let reference = tnt();
        let jwl = *reference.jwl();
        let cj = reference.cj();
        let (rho_p, ..) = reference.plateau();
        // Independent quadrature in rho (composite Simpson) with c from eq. (27).
        let c_over_rho = |rho: f64| jwl.sound_speed(rho, reference.isentrope_energy(rho)) / rho;
        for k in 0..=10 {
            let rho = rho_p + (cj.rho - rho_p) * k as f64 / 10.0;
            let n = 2000;
            let h = (cj.rho - rho) / n as f64;
            let mut simpson = c_over_rho(rho) + c_over_rho(cj.rho);
            for i in 1..n {
                let weight = if i % 2 == 1 { 4.0 } else { 2.0 };
                simpson += weight * c_over_rho(rho + i as f64 * h);
            }
            let integral = simpson * h / 3.0;
            let u = reference.isentrope_velocity(rho);
            assert!(
                (u - (cj.u - integral)).abs() < 1e-9 * cj.u,
                "rho = {rho}: {u}"
            );
        }
        assert!(reference.isentrope_velocity(rho_p).abs() < 1e-9 * cj.u);
        // Outside the tabulated wave the invariant is integrated directly and stays smooth.
        let below = reference.isentrope_velocity(0.9 * rho_p);
        assert!(below < 0.0);
    }

    #[test]
    fn fan_states_lie_on_their_characteristics_and_the_invariant() {
        let reference = tnt();
        let t = 2e-6;
        let (head, tail) = (reference.fan_head_speed(), reference.fan_tail_speed());
        for k in 1..100 {
            let xi = tail + (head - tail) * k as f64 / 100.0;
            let s = reference.sample(xi * t, t);
            let c = reference.jwl().sound_speed(s.rho, s.e);
            assert!((s.u + c - xi).abs() < 1e-9 * xi, "xi = {xi}");
            assert!((s.u - reference.isentrope_velocity(s.rho)).abs() < 1e-9 * reference.cj().u);
            assert_relative_eq!(s.e, reference.isentrope_energy(s.rho), max_relative = 1e-12);
        }
    }

    /// The Taylor wave's states by the Illinois method are those by bisection to rounding
    /// (within a few floats of each quantity's scale: its own size, and the C-J speed for
    /// `u`, which falls to 0 at the wave's tail), over the whole wave and at two times.
    #[test]
    fn the_wave_by_false_position_is_the_wave_by_bisection() {
        let reference = tnt();
        let u_cj = reference.cj().u;
        let (head, tail) = (reference.fan_head_speed(), reference.fan_tail_speed());
        let bisection = |f: &dyn Fn(f64) -> f64, a, b| bisect(f, a, b);
        for t in [2e-6, 1.3e-5] {
            for k in 1..400 {
                let x = (tail + (head - tail) * k as f64 / 400.0) * t;
                let (fast, slow) = (reference.sample(x, t), reference.sample_by(x, t, bisection));
                for (q, a, b, scale) in [
                    ("rho", fast.rho, slow.rho, slow.rho),
                    ("u", fast.u, slow.u, u_cj),
                    ("p", fast.p, slow.p, slow.p),
                    ("e", fast.e, slow.e, slow.e),
                ] {
                    assert!(
                        (a - b).abs() <= 64.0 * f64::EPSILON * scale,
                        "{q} at x = {x}: {a} against {b}"
                    );
                }
            }
        }
    }

    #[test]
    fn profile_is_continuous_from_plateau_to_cj_and_at_rest_in_the_plateau() {
        let reference = tnt();
        let cj = reference.cj();
        let (rho_p, p_p, c_p, e_p) = reference.plateau();
        let t = 1e-5;
        // Edges of the wave: one-sided samples agree (the head is on the front, which is burnt).
        let tail = reference.fan_tail_speed() * t;
        let front = reference.front_position(t);
        for (inside, outside) in [
            (tail * (1.0 + 1e-9), tail * (1.0 - 1e-9)),
            (front * (1.0 - 1e-9), front),
        ] {
            let (left, right) = (reference.sample(inside, t), reference.sample(outside, t));
            assert!((left.p - right.p).abs() < 1e-6 * cj.p, "x = {inside}");
            assert!((left.rho - right.rho).abs() < 1e-6 * cj.rho, "x = {inside}");
            assert!((left.u - right.u).abs() < 1e-6 * cj.u, "x = {inside}");
        }
        // On a fine grid over the burnt region no jump exceeds a few times the mean slope.
        let n = 20_000;
        let x_front = reference.front_position(t);
        let dx = x_front / n as f64;
        let samples: Vec<_> = (0..=n)
            .map(|i| reference.sample(i as f64 * dx, t))
            .collect();
        let mean_jump_p = (cj.p - p_p) / ((reference.fan_head_speed() - c_p) * t / dx);
        let mean_jump_u = cj.u / ((reference.fan_head_speed() - c_p) * t / dx);
        for pair in samples.windows(2) {
            assert!((pair[1].p - pair[0].p).abs() < 4.0 * mean_jump_p);
            assert!((pair[1].u - pair[0].u).abs() < 4.0 * mean_jump_u);
            assert!(pair[1].p >= pair[0].p && pair[1].u >= pair[0].u && pair[1].rho >= pair[0].rho);
        }
        assert_eq!(samples[n].p, cj.p);
        assert_eq!(
            samples[0],
            DetonationSample {
                rho: rho_p,
                u: 0.0,
                p: p_p,
                e: e_p
            }
        );
        for s in samples.iter().take((0.99 * c_p * t / dx) as usize) {
            assert_eq!(s.u, 0.0);
            assert_eq!(s.p, p_p);
        }
        // Ahead of the front: unreacted explosive.
        let ahead = reference.sample(1.0001 * x_front, t);
        let jwl = reference.jwl();
        assert_eq!(
            ahead,
            DetonationSample {
                rho: jwl.rho0,
                u: 0.0,
                p: 0.0,
                e: Jwl::TNT_E0
            }
        );
        assert_eq!(reference.sample(0.0, 0.0), ahead);
    }

    #[test]
    fn user_front_speed_keeps_the_cj_wave() {
        let jwl = Jwl::tnt_llnl();
        let reference = tnt();
        let cj = reference.cj();
        let t = 1e-6;
        for d in [0.98 * cj.d, Jwl::TNT_DETONATION_SPEED, 1.02 * cj.d] {
            let user = DetonationReference::with_front_speed(jwl, Jwl::TNT_E0, d).unwrap();
            assert_eq!(user.cj(), cj);
            assert_eq!(user.front_position(t), d * t);
            // Behind both fronts the two references agree exactly.
            for k in 0..=50 {
                let x = d.min(cj.d) * t * k as f64 / 50.0;
                assert_eq!(user.sample(x, t), reference.sample(x, t));
            }
            let behind = user.sample(user.front_position(t), t);
            if d > cj.d {
                assert_eq!(behind.p, cj.p);
            } else {
                assert!(behind.p < cj.p);
            }
            assert_eq!(user.sample(1.0001 * d * t, t).p, 0.0);
        }
        let too_slow = DetonationReference::with_front_speed(jwl, Jwl::TNT_E0, 1000.0);
        assert!(matches!(
            too_slow,
            Err(DetonationError::InvalidFrontSpeed { .. })
        ));
        let nan = DetonationReference::with_front_speed(jwl, Jwl::TNT_E0, f64::NAN);
        assert!(matches!(
            nan,
            Err(DetonationError::InvalidFrontSpeed { .. })
        ));
    }

    #[test]
    fn rejects_bad_energy_and_parameters() {
        let jwl = Jwl::tnt_llnl();
        for e0 in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let err = DetonationReference::new(jwl, e0).unwrap_err();
            assert!(matches!(err, DetonationError::InvalidEnergy(_)));
        }
        let bad = Jwl { omega: -0.3, ..jwl };
        let err = DetonationReference::new(bad, Jwl::TNT_E0).unwrap_err();
        assert_eq!(
            err,
            DetonationError::InvalidJwl {
                name: "omega",
                value: -0.3
            }
        );
    }

    proptest! {
        #[test]
        fn sample_is_symmetric_in_x(xi in 0.0f64..1.2, t in 1e-7f64..1e-4) {
            let reference = tnt();
            let x = xi * reference.front_position(t);
            let (right, left) = (reference.sample(x, t), reference.sample(-x, t));
            prop_assert_eq!(right.rho, left.rho);
            prop_assert_eq!(right.p, left.p);
            prop_assert_eq!(right.e, left.e);
            prop_assert_eq!(right.u, -left.u);
            prop_assert!(right.u >= 0.0);
        }
    }
}
