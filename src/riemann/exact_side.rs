//! One side of the exact Riemann problem, in that side's own dimensionless variables.
//!
//! Everything a side contributes (its branch of the pressure function, its star density, its
//! wave, its fan) depends on the trial pressure `p` only through the ratio `y = p / p_K`, on
//! velocities only in units of its sound speed `c_K = sqrt(gamma p_K / rho_K)`, and on densities
//! only through `rho / rho_K`: Toro's formulas (4.6)-(4.7), (4.50)-(4.56) are written below in
//! these variables. So scaling all densities by `a` and all pressures by `b` scales every
//! velocity by `sqrt(b / a)` and changes nothing else, and no intermediate value leaves the range
//! of `f64` unless the quantity itself does: a ratio `y` beyond that range (states 1e600 apart)
//! is never formed, only its powers `y^e` with `0 < e <= 1/2` (as `p^e / p_K^e`) and `1 / y`.

use super::{GasState, Primitive, RiemannError, Wave};

/// One side's gas, validated, in the frame where it is the left side: the right side is stored
/// mirrored (`u -> -u`), so Toro's left-side formulas serve both sides.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Side {
    pub(super) rho: f64,
    pub(super) u: f64,
    pub(super) p: f64,
    pub(super) gamma: f64,
    /// Sound speed `c = sqrt(gamma p / rho)`, `0` for vacuum.
    pub(super) c: f64,
    /// `2 c / (gamma - 1)`: the velocity gained by a rarefaction to zero pressure, i.e. the
    /// distance from `u` to the vacuum front (Toro section 4.6).
    pub(super) escape: f64,
}

/// `sqrt(gamma p / rho)`: the rounded square root of `gamma p / rho` where that is a normal
/// number, else `sqrt(gamma) sqrt(p) / sqrt(rho)`, which stays in range for any `p / rho`.
pub(super) fn sound_speed(gamma: f64, p: f64, rho: f64) -> f64 {
    let squared = gamma * p / rho;
    if squared.is_normal() {
        squared.sqrt()
    } else {
        gamma.sqrt() * (p.sqrt() / rho.sqrt())
    }
}

impl Side {
    /// Validate `state` (named `side` in errors) and store it, mirrored if `mirrored`.
    pub(super) fn validated(
        state: GasState,
        side: &'static str,
        mirrored: bool,
    ) -> Result<Self, RiemannError> {
        const POSITIVE: &str = "finite and > 0, or rho = p = 0 together for a vacuum side";
        let invalid = |quantity, value, requirement| RiemannError::InvalidState {
            side,
            quantity,
            value,
            requirement,
        };
        let GasState { rho, u, p, gamma } = state;
        if !(gamma.is_finite() && gamma > 1.0) {
            return Err(invalid("gamma", gamma, "finite and > 1"));
        }
        if !u.is_finite() {
            return Err(invalid("u", u, "finite"));
        }
        if !(rho.is_finite() && rho >= 0.0) || (rho == 0.0 && p != 0.0) {
            return Err(invalid("rho", rho, POSITIVE));
        }
        if !(p.is_finite() && p >= 0.0) || (p == 0.0 && rho != 0.0) {
            return Err(invalid("p", p, POSITIVE));
        }
        let c = state.sound_speed();
        if !c.is_finite() {
            return Err(invalid(
                "sound speed",
                c,
                "finite (gamma p / rho is out of range)",
            ));
        }
        let escape = 2.0 * c / (gamma - 1.0);
        if !escape.is_finite() {
            return Err(invalid(
                "escape speed 2c / (gamma - 1)",
                escape,
                "finite (c is too large for this gamma)",
            ));
        }
        Ok(Self {
            rho,
            u: if mirrored { -u } else { u },
            p,
            gamma,
            c,
            escape,
        })
    }

    pub(super) fn is_vacuum(&self) -> bool {
        self.rho == 0.0
    }

    /// The state as primitive values (in this side's frame).
    pub(super) fn primitive(&self) -> Primitive {
        Primitive {
            rho: self.rho,
            u: self.u,
            p: self.p,
        }
    }

    /// Exponent `z = (gamma - 1) / (2 gamma)` of the isentropic pressure ratio (formed without
    /// `2 gamma`, which overflows for `gamma` near `f64::MAX`).
    pub(super) fn z(&self) -> f64 {
        0.5 * ((self.gamma - 1.0) / self.gamma)
    }

    /// `beta = (gamma - 1) / (gamma + 1)`, Toro's `B_K / p_K` of eq. (4.8).
    fn beta(&self) -> f64 {
        (self.gamma - 1.0) / (self.gamma + 1.0)
    }

    /// `ln y = ln(p / p_K)`; from the difference of logarithms where `p / p_K` is not a normal
    /// number (only there, as the quotient is the more accurate).
    fn log_ratio(&self, p: f64) -> f64 {
        let y = p / self.p;
        if y.is_normal() {
            y.ln()
        } else {
            p.ln() - self.p.ln()
        }
    }

    /// `y^e = (p / p_K)^e` for `e > 0`: `powf` of the quotient where that is a normal number,
    /// else `exp(e ln y)` with [`Self::log_ratio`].
    fn ratio_power(&self, p: f64, e: f64) -> f64 {
        let y = p / self.p;
        if y.is_normal() {
            y.powf(e)
        } else {
            (e * self.log_ratio(p)).exp()
        }
    }

    /// `sqrt(y) = sqrt(p / p_K)`, always in range for normal `p` and `p_K`.
    fn sqrt_ratio(&self, p: f64) -> f64 {
        p.sqrt() / self.p.sqrt()
    }

    /// `sqrt(A / (p + B))` with `A = 2 / ((gamma + 1) rho)`, `B = (gamma - 1) p_K / (gamma + 1)`
    /// (Toro eq. 4.8; `g_K` of eq. 4.48), for the two-shock initial guess.
    pub(super) fn shock_coefficient(&self, p: f64) -> f64 {
        let a = 2.0 / ((self.gamma + 1.0) * self.rho);
        let b = self.beta() * self.p;
        (a / (p + b)).sqrt()
    }

    /// `F_K = f_K(p)` and its first two derivatives in `ln p`, `p f_K'` and `p (p f_K')'`
    /// (Toro eqs. 4.6-4.7 and 4.37). Shock branch for `p > p_K`, rarefaction branch otherwise.
    ///
    /// Rarefaction: `f = 2c/(gamma-1) (y^z - 1)`, written `escape * expm1(z ln y)` (exact as
    /// `gamma -> 1`, where `y^z - 1` cancels), `p f' = (c / gamma) y^z`, `(p f')' = z p f'`.
    ///
    /// Shock: `f = (p - p_K) sqrt(A / (p + B)) = w sqrt(y) (1 - v) / sqrt(1 + beta v)` with
    /// `v = 1 / y`, `w = c sqrt(2 / (gamma (gamma + 1)))`; differentiating in `ln y`,
    /// `p f' = w sqrt(y) (1/2 + (beta + 1/2) v) / (1 + beta v)^(3/2)` and
    /// `(p f')' = w sqrt(y) (1/4 + (beta/2 - 1/4) v + beta (beta + 1/2) v^2) / (1 + beta v)^(5/2)`.
    pub(super) fn pressure_function(&self, p: f64) -> (f64, f64, f64) {
        if p > self.p {
            let (beta, v) = (self.beta(), self.p / p);
            let s = 1.0 + beta * v;
            let w =
                self.c * std::f64::consts::SQRT_2 / (self.gamma.sqrt() * (self.gamma + 1.0).sqrt());
            let scale = w * self.sqrt_ratio(p) / s.sqrt();
            let first = scale * (0.5 + (beta + 0.5) * v) / s;
            let second =
                scale * (0.25 + (0.5 * beta - 0.25) * v + beta * (beta + 0.5) * v * v) / (s * s);
            (scale * ((p - self.p) / p), first, second)
        } else {
            let exponent = self.z() * self.log_ratio(p);
            let first = self.c / self.gamma * exponent.exp();
            (self.escape * exponent.exp_m1(), first, self.z() * first)
        }
    }

    /// Star density on this side: Toro eq. (4.50) behind a shock, written with `v = p_K / p*`
    /// as `rho_K (1 + beta v) / (beta + v)`, and (4.53) behind a rarefaction,
    /// `rho_K y^(1/gamma)`.
    pub(super) fn star_density(&self, p_star: f64) -> f64 {
        if p_star > self.p {
            let (beta, v) = (self.beta(), self.p / p_star);
            return self.rho * (1.0 + beta * v) / (beta + v);
        }
        let e = 1.0 / self.gamma;
        times_power(self.rho, self.ratio_power(p_star, e), || {
            e * self.log_ratio(p_star)
        })
    }

    /// The wave on this side: shock speed (4.52), `u - c M` with the shock Mach number
    /// `M = sqrt(y) sqrt((gamma + 1) / (2 gamma) + z v)`, or fan head and tail (4.54)-(4.55);
    /// with `p_star = 0` the tail is the vacuum front `u + 2c / (gamma - 1)` (Toro section 4.6).
    pub(super) fn wave(&self, p_star: f64, u_star: f64) -> Wave {
        if p_star > self.p {
            let v = self.p / p_star;
            let mach = self.sqrt_ratio(p_star)
                * (0.5 * ((self.gamma + 1.0) / self.gamma) + self.z() * v).sqrt();
            Wave::Shock {
                speed: self.u - self.c * mach,
            }
        } else {
            let tail = if p_star > 0.0 {
                u_star - self.c * self.ratio_power(p_star, self.z())
            } else {
                self.u + self.escape
            };
            Wave::Rarefaction {
                head: self.u - self.c,
                tail,
            }
        }
    }

    /// Inside the rarefaction fan: Toro eq. (4.56), with `c / c_K = 2/(gamma+1) + beta (u_K -
    /// xi) / c_K` and `u = xi + c` (the fan's rays are characteristics). Clamped at the vacuum
    /// front.
    pub(super) fn fan(&self, xi: f64) -> Primitive {
        let g = self.gamma;
        let base = (2.0 / (g + 1.0) + self.beta() * ((self.u - xi) / self.c)).max(0.0);
        let (rho_exponent, p_exponent) = (2.0 / (g - 1.0), 1.0 / self.z());
        Primitive {
            rho: times_power(self.rho, base.powf(rho_exponent), || {
                rho_exponent * base.ln()
            }),
            u: xi + self.c * base,
            p: times_power(self.p, base.powf(p_exponent), || p_exponent * base.ln()),
        }
    }
}

/// `value * power` for a `power` that may underflow (or lose digits as a subnormal) where the
/// product is normal (states more than 1e308 apart): then `exp(ln value + ln power)`, whose
/// relative accuracy is about `|ln value| + |ln power|` machine epsilons.
pub(super) fn times_power(value: f64, power: f64, ln_power: impl FnOnce() -> f64) -> f64 {
    if power.is_normal() {
        value * power
    } else {
        (value.ln() + ln_power()).exp()
    }
}
