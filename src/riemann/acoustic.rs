//! The acoustic (linearised) interface solver of the paper, eqs (15)-(16).
//!
//! Two particles `i` and `j` form a Riemann problem along the line joining them. With acoustic
//! impedances `Z = rho c` the interface velocity and pressure are
//!
//! ```text
//! v*_ij = (Z_j v_j^R + Z_i v_i^R - (p_j - p_i)) / (Z_j + Z_i)                  eq. (15)
//! p*_ij = (Z_j p_i + Z_i p_j - Z_j Z_i (v_j^R - v_i^R)) / (Z_j + Z_i)          eq. (16)
//! ```
//!
//! where `v^R = v . e_ij` with `e_ij` the unit vector from `i` to `j`. In 1D `e_ij = sign(x_j -
//! x_i)`; this module returns the interface velocity back in the `x` direction, `v*_ij e_ij`,
//! which is the same for the pair seen from either side.

use crate::lanes::select;

/// The interface state of one particle pair.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InterfaceState {
    /// Interface velocity in the `x` direction (eq. 15 times `e_ij`).
    pub velocity: f64,
    /// Interface pressure (eq. 16; in 1D also the normal pressure `p*^RR` of eq. 22).
    pub pressure: f64,
}

/// One side of the pair: impedance, velocity and pressure.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Side {
    /// Acoustic impedance `rho c`.
    pub impedance: f64,
    /// Velocity along `x`.
    pub velocity: f64,
    /// Pressure.
    pub pressure: f64,
}

/// Eqs (15)-(16) for the pair (`i`, `j`) with `direction = sign(x_j - x_i)`.
///
/// When both impedances vanish (cold, pressureless matter) the solver returns the mean
/// velocity and pressure.
#[inline]
pub fn interface(i: Side, j: Side, direction: f64) -> InterfaceState {
    let z_sum = i.impedance + j.impedance;
    if z_sum <= 0.0 {
        return InterfaceState {
            velocity: 0.5 * (i.velocity + j.velocity),
            pressure: 0.5 * (i.pressure + j.pressure),
        };
    }
    let inv = 1.0 / z_sum;
    let (vi, vj) = (i.velocity * direction, j.velocity * direction);
    let v_star = (j.impedance * vj + i.impedance * vi - (j.pressure - i.pressure)) * inv;
    let p_star = (j.impedance * i.pressure + i.impedance * j.pressure
        - j.impedance * i.impedance * (vj - vi))
        * inv;
    InterfaceState {
        velocity: v_star * direction,
        pressure: p_star,
    }
}

/// [`interface`] without branches ([`select`]), bit for bit the same values (both answers are formed and
/// one is selected), so a loop over pairs runs in SIMD lanes.
#[inline(always)]
pub fn interface_select(i: Side, j: Side, direction: f64) -> InterfaceState {
    let z_sum = i.impedance + j.impedance;
    let cold = z_sum <= 0.0;
    let inv = 1.0 / z_sum;
    let (vi, vj) = (i.velocity * direction, j.velocity * direction);
    let v_star = (j.impedance * vj + i.impedance * vi - (j.pressure - i.pressure)) * inv;
    let p_star = (j.impedance * i.pressure + i.impedance * j.pressure
        - j.impedance * i.impedance * (vj - vi))
        * inv;
    let (mean_v, mean_p) = (
        0.5 * (i.velocity + j.velocity),
        0.5 * (i.pressure + j.pressure),
    );
    InterfaceState {
        velocity: select(cold, mean_v, v_star * direction),
        pressure: select(cold, mean_p, p_star),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn branch_free_solver_is_bit_identical() {
        let mut seed = 0x2545f4914f6cdd1du64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 4.0 - 2.0
        };
        for k in 0..20_000 {
            let side = |z: f64, v: f64, p: f64| Side {
                impedance: z,
                velocity: v,
                pressure: p,
            };
            // impedances of both signs and zero (cold matter), and a NaN now and then
            let z = |r: f64| {
                if k % 7 == 0 {
                    0.0
                } else if k % 101 == 0 {
                    f64::NAN
                } else {
                    r
                }
            };
            let (a, b) = (
                side(z(next()), next(), next()),
                side(z(next()), next(), next()),
            );
            let direction = if k % 2 == 0 { 1.0 } else { -1.0 };
            let (x, y) = (
                interface(a, b, direction),
                interface_select(a, b, direction),
            );
            assert_eq!(x.velocity.to_bits(), y.velocity.to_bits(), "{a:?} {b:?}");
            assert_eq!(x.pressure.to_bits(), y.pressure.to_bits(), "{a:?} {b:?}");
        }
    }

    #[test]
    fn symmetric_in_the_pair() {
        let a = Side {
            impedance: 2.0,
            velocity: 0.3,
            pressure: 1.0,
        };
        let b = Side {
            impedance: 0.7,
            velocity: -0.2,
            pressure: 0.4,
        };
        let ab = interface(a, b, 1.0);
        let ba = interface(b, a, -1.0);
        assert!((ab.velocity - ba.velocity).abs() < 1e-15);
        assert!((ab.pressure - ba.pressure).abs() < 1e-15);
    }

    #[test]
    fn uniform_state_is_unchanged() {
        let a = Side {
            impedance: 1.3,
            velocity: 0.5,
            pressure: 2.0,
        };
        let s = interface(a, a, 1.0);
        assert!((s.velocity - 0.5).abs() < 1e-15 && (s.pressure - 2.0).abs() < 1e-15);
    }

    #[test]
    fn compression_raises_the_interface_pressure() {
        // i on the left moving right, j on the right moving left: approaching.
        let i = Side {
            impedance: 1.0,
            velocity: 1.0,
            pressure: 1.0,
        };
        let j = Side {
            impedance: 1.0,
            velocity: -1.0,
            pressure: 1.0,
        };
        let s = interface(i, j, 1.0);
        assert!((s.pressure - 2.0).abs() < 1e-15);
        assert!(s.velocity.abs() < 1e-15);
    }

    #[test]
    fn matches_the_linearised_jump_conditions() {
        // Across each acoustic wave: p* - p_i = -Z_i (v* - v_i) ... left-going wave into i,
        // p* - p_j = Z_j (v* - v_j) for the right-going wave into j.
        let i = Side {
            impedance: 1.7,
            velocity: 0.1,
            pressure: 0.9,
        };
        let j = Side {
            impedance: 0.4,
            velocity: -0.3,
            pressure: 0.2,
        };
        let s = interface(i, j, 1.0);
        assert!((s.pressure - i.pressure + i.impedance * (s.velocity - i.velocity)).abs() < 1e-14);
        assert!((s.pressure - j.pressure - j.impedance * (s.velocity - j.velocity)).abs() < 1e-14);
    }
}
