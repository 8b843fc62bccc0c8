//! The cubic-spline smoothing kernel in one dimension.
//!
//! With `R = r / h` and support `2h`, the 1D cubic spline (Monaghan & Lattanzio 1985, the
//! kernel of Liu & Liu's book and of the paper) is
//!
//! ```text
//! W(r, h) = (1/h) (2/3 - R^2 + R^3/2)   for 0 <= R < 1
//!         = (1/h) (2 - R)^3 / 6          for 1 <= R < 2
//!         = 0                            for R >= 2
//! ```
//!
//! Every form below computes `R = r (1/h)` and the outer piece as `(2 - R)^3 (1/6)`: one
//! division per length, none per pair where the length is shared, and the same bits in the
//! branch-free forms as in the plain ones.
//!
//! Its integral over the line is 1. `dW/dx_i` for `W(x_i - x_j)` is `W'(r) (x_i - x_j) / r`,
//! which is the `nabla_i W_ij` of the paper's eq. (3); eq. (9)'s `W_ij,x = dW_ij/dx_j` is its
//! negative.

/// Support radius in units of `h`: `W(r, h) = 0` for `r >= 2h`.
pub const SUPPORT_RADIUS: f64 = 2.0;

/// `1/6`, the outer piece's factor (a multiplication where a division would cost a pair
/// several times as much).
const ONE_SIXTH: f64 = 1.0 / 6.0;

/// `W(r, h)` for a distance `r >= 0` and smoothing length `h > 0`.
#[inline]
pub fn w(r: f64, h: f64) -> f64 {
    let inv_h = 1.0 / h;
    let q = r.abs() * inv_h;
    if q < 1.0 {
        (2.0 / 3.0 - q * q + 0.5 * q * q * q) * inv_h
    } else if q < 2.0 {
        let s = 2.0 - q;
        s * s * s * ONE_SIXTH * inv_h
    } else {
        0.0
    }
}

/// `dW/dx_i` of `W(x_i - x_j, h)` for the separation `dx = x_i - x_j` (eq. 3 of the paper).
///
/// It is odd in `dx`, negative for `dx > 0` and zero at `dx = 0`.
#[inline]
pub fn dw_dx(dx: f64, h: f64) -> f64 {
    w_and_dw_dx(dx, h).1
}

/// `W` and `dW/dx_i` together for the separation `dx = x_i - x_j`, sharing the arithmetic.
#[inline]
pub fn w_and_dw_dx(dx: f64, h: f64) -> (f64, f64) {
    let inv_h = 1.0 / h;
    let q = dx.abs() * inv_h;
    let sign = if dx < 0.0 { -1.0 } else { 1.0 };
    if q < 1.0 {
        let w = (2.0 / 3.0 - q * q + 0.5 * q * q * q) * inv_h;
        let dwdq = -2.0 * q + 1.5 * q * q;
        (w, sign * dwdq * inv_h * inv_h)
    } else if q < 2.0 {
        let s = 2.0 - q;
        let w = s * s * s * ONE_SIXTH * inv_h;
        let dwdq = -0.5 * s * s;
        (w, sign * dwdq * inv_h * inv_h)
    } else {
        (0.0, 0.0)
    }
}

/// [`w_and_dw_dx`] without branches, bit for bit the same values.
///
/// Both polynomial pieces are evaluated with exactly the arithmetic of [`w_and_dw_dx`] and
/// the answer is selected, so a loop over pairs compiles to straight-line (vectorisable)
/// code instead of a hard-to-predict branch per pair. For the schemes' pair loops.
#[inline(always)]
pub fn w_and_dw_dx_select(dx: f64, h: f64) -> (f64, f64) {
    w_and_dw_dx_select_inv(dx, 1.0 / h)
}

/// [`w_and_dw_dx_select`] with `inv_h = 1 / h` given: where every pair has the same `h`, the
/// division is done once (the same value, so the same bits), and none is left per pair.
#[inline(always)]
pub fn w_and_dw_dx_select_inv(dx: f64, inv_h: f64) -> (f64, f64) {
    let q = dx.abs() * inv_h;
    let sign = if dx < 0.0 { -1.0 } else { 1.0 };
    let inner_w = (2.0 / 3.0 - q * q + 0.5 * q * q * q) * inv_h;
    let inner_dwdq = -2.0 * q + 1.5 * q * q;
    let s = 2.0 - q;
    let outer_w = s * s * s * ONE_SIXTH * inv_h;
    let outer_dwdq = -0.5 * s * s;
    let inner = q < 1.0;
    let inside = q < 2.0;
    let w = if inner { inner_w } else { outer_w };
    let dwdq = if inner { inner_dwdq } else { outer_dwdq };
    let dw = sign * dwdq * inv_h * inv_h;
    (if inside { w } else { 0.0 }, if inside { dw } else { 0.0 })
}

/// `W`, `dW/dx_i` and `dW/dh` at the separation `dx = x_i - x_j` and length `h`, branch-free
/// ([`w_and_dw_dx_select`] and its arithmetic): the grad-h terms need the kernel's change with
/// its own length. With `W = f(q) / h`, `dW/dh = -(f(q) + q f'(q)) / h^2
/// = -(W + dx dW/dx) / h`.
#[inline(always)]
pub fn w_dw_dh_select(dx: f64, h: f64) -> (f64, f64, f64) {
    let inv_h = 1.0 / h;
    let (w, dw) = w_and_dw_dx_select_inv(dx, inv_h);
    (w, dw, -(w + dx * dw) * inv_h)
}

/// `sum_k dx W(|k| dx, h)` over an infinite uniform lattice of spacing `dx`, with
/// `h = h_over_dx dx`: what SPH's summation gives for a uniform field, relative to it. The
/// cubic spline sums to exactly 1 at `h = dx` and `h = 2 dx` and over-counts between (1.0041
/// at `1.5 dx`; the test computes these by hand).
pub fn lattice_sum(h_over_dx: f64) -> f64 {
    let reach = (2.0 * h_over_dx).ceil() as i64;
    (-reach..=reach)
        .map(|k| w(k.unsigned_abs() as f64, h_over_dx))
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dw_dh_matches_a_central_difference() {
        // the analytic dW/dh against (W(h + e) - W(h - e)) / 2e, on both pieces and outside
        for dx in [-0.031, -0.012, -0.004, 0.0, 0.007, 0.015, 0.019, 0.05] {
            let h = 0.01;
            let e = 1e-7;
            let numeric = (w(dx, h + e) - w(dx, h - e)) / (2.0 * e);
            let (w0, dw0, dwdh) = w_dw_dh_select(dx, h);
            assert_eq!((w0, dw0), w_and_dw_dx(dx, h), "dx = {dx}");
            assert!(
                (dwdh - numeric).abs() <= 1e-6 * (1.0 + numeric.abs()),
                "dx = {dx}: {dwdh} against {numeric}"
            );
        }
        // at the centre, by hand: W(0) = 2 / (3 h), so dW/dh = -2 / (3 h^2)
        let h: f64 = 0.5;
        assert!((w_dw_dh_select(0.0, h).2 + 2.0 / (3.0 * h * h)).abs() < 1e-15);
    }

    #[test]
    fn lattice_sum_by_hand() {
        // h = dx: W(0) = 2/3, W(1 dx) = 1/6 on each side
        assert!((lattice_sum(1.0) - 1.0).abs() < 1e-15);
        // h = 1.5 dx: (2/3)/1.5 + 2 (2/3 - 4/9 + 4/27)/1.5 + 2 (2/3)^3/6/1.5 = 1.004115...
        let by_hand = (2.0 / 3.0) / 1.5
            + 2.0 * (2.0 / 3.0 - 4.0 / 9.0 + 4.0 / 27.0) / 1.5
            + 2.0 * (8.0 / 27.0) / 6.0 / 1.5;
        assert!((lattice_sum(1.5) - by_hand).abs() < 1e-15);
        assert!((by_hand - 1.004115).abs() < 1e-6);
        // h = 2 dx: 1/3 + 2 (0.4791667)/2 + 2 (1/6)/2 + 2 (1/48)/2 = 1
        assert!((lattice_sum(2.0) - 1.0).abs() < 1e-14);
    }

    /// Composite Simpson rule on [a, b] with n (even) panels.
    fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
        let dx = (b - a) / n as f64;
        let mut sum = f(a) + f(b);
        for k in 1..n {
            let x = a + k as f64 * dx;
            sum += if k % 2 == 1 { 4.0 } else { 2.0 } * f(x);
        }
        sum * dx / 3.0
    }

    /// Integrate piecewise over the kernel's polynomial pieces so Simpson is exact.
    fn integrate_pieces(f: impl Fn(f64) -> f64 + Copy, h: f64) -> f64 {
        let breaks = [-2.0 * h, -h, 0.0, h, 2.0 * h];
        breaks
            .windows(2)
            .map(|ab| simpson(f, ab[0], ab[1], 64))
            .sum()
    }

    #[test]
    fn kernel_integrates_to_one() {
        for h in [0.01, 0.3, 1.0, 7.5] {
            let integral = integrate_pieces(|x| w(x, h), h);
            assert!(
                (integral - 1.0).abs() < 1e-10,
                "h = {h}: integral of W = {integral}"
            );
        }
    }

    #[test]
    fn first_moment_of_gradient_is_minus_one() {
        // integral of (x - x_i) dW/dx over x, where W = W(x - x_i): -1 by parts.
        for h in [0.01, 0.3, 1.0, 7.5] {
            let integral = integrate_pieces(|x| x * dw_dx(x, h), h);
            assert!(
                (integral + 1.0).abs() < 1e-10,
                "h = {h}: integral = {integral}"
            );
        }
    }

    #[test]
    fn symmetric_and_compact() {
        let h = 0.7;
        for k in 0..200 {
            let x = k as f64 * 0.01;
            assert_eq!(w(x, h), w(-x, h));
            assert_eq!(dw_dx(x, h), -dw_dx(-x, h));
        }
        assert_eq!(w(2.0 * h, h), 0.0);
        assert_eq!(w(2.0 * h + 1e-12, h), 0.0);
        assert_eq!(dw_dx(2.0 * h, h), 0.0);
        assert_eq!(dw_dx(0.0, h), 0.0);
        assert!(w(2.0 * h - 1e-6, h) > 0.0);
    }

    #[test]
    fn continuous_at_piece_boundaries() {
        let h = 1.3;
        for q in [1.0, 2.0] {
            let below = q * h * (1.0 - 1e-12);
            let above = q * h * (1.0 + 1e-12);
            assert!(
                (w(below, h) - w(above, h)).abs() < 1e-10,
                "W jumps at R = {q}"
            );
            assert!(
                (dw_dx(below, h) - dw_dx(above, h)).abs() < 1e-10,
                "dW/dx jumps at R = {q}"
            );
        }
    }

    #[test]
    fn branch_free_evaluation_is_bit_identical() {
        let same = |dx: f64, h: f64| {
            let (a, b) = (w_and_dw_dx(dx, h), w_and_dw_dx_select(dx, h));
            assert!(
                a.0.to_bits() == b.0.to_bits() && a.1.to_bits() == b.1.to_bits(),
                "dx = {dx:e}, h = {h:e}: {a:?} vs {b:?}"
            );
        };
        for h in [1e-6, 0.0009375, 0.015, 0.3, 1.0, 7.5] {
            for k in -2100..=2100 {
                same(k as f64 * h / 1000.0, h);
            }
            for q in [0.0, 1.0, 2.0] {
                for dx in [q * h, -q * h, f64::from_bits((q * h).to_bits() + 1)] {
                    same(dx, h);
                    same(-dx, h);
                }
            }
        }
        same(0.0, 0.0);
        same(1.0, 0.0);
        same(f64::NAN, 1.0);
    }

    #[test]
    fn combined_evaluation_matches_separate() {
        let h = 0.4;
        for k in -100..100 {
            let dx = k as f64 * 0.0091;
            let (wv, dw) = w_and_dw_dx(dx, h);
            assert_eq!(wv, w(dx, h));
            // derivative against a central difference
            let eps = 1e-7;
            let fd = (w(dx + eps, h) - w(dx - eps, h)) / (2.0 * eps);
            assert!((dw - fd).abs() < 1e-5 / (h * h), "dx = {dx}: {dw} vs {fd}");
        }
    }
}
