//! The flat top and the fluctuation, pinned against states computed by hand.

use super::*;

/// Particles at `x` with pressures `p`, every other field 1.
fn state(x: &[f64], p: &[f64]) -> Particles {
    let mut s = Particles::zeros(x.len());
    s.x = x.to_vec();
    s.p = p.to_vec();
    for field in [&mut s.rho, &mut s.v, &mut s.c, &mut s.m] {
        field.iter_mut().for_each(|value| *value = 1.0);
    }
    s
}

/// Right of `x_d = 0` the pressures are 5, 6, 9.8, 9.9, 10, 2 at x = 0..5. The peak is 10 at
/// x = 4; 97 % of it is 9.7, and inward from the peak 9.9 and 9.8 stay above it while 6 does
/// not: the flat top runs from x = 2 to x = 4, width 2, with its middle particle at x = 3.
/// There `v = 1`, `c = 2` against `D = 4` give `u + c - D = -1`, `p = 9.9`, and `rho = 2`,
/// `m = 0.5` over the spacing `(x_4 - x_2) / 2 = 1` give `rho dx / m = 4`.
#[test]
fn flat_top_matches_the_hand_computed_case() {
    let mut s = state(
        &[-1.0, 0.0, 1.0, 2.0, 3.0, 4.0, 5.0],
        &[20.0, 5.0, 6.0, 9.8, 9.9, 10.0, 2.0],
    );
    (s.v[4], s.c[4], s.rho[4], s.m[4]) = (1.0, 2.0, 2.0, 0.5);
    let top = flat_top(&s, 0.0, 4.0).expect("particles right of x_d");
    assert_eq!(top.width, 2.0);
    assert_eq!(top.sonic_excess, -1.0);
    assert_eq!(top.p, 9.9);
    assert_eq!(top.density_over_spacing, 4.0);
}

/// Seven particles at x = -3..3, `x_d = 0`. Outward from `x_d` to the highest pressure, the
/// right side reads p = 1, 3, 2, 5: variation 2 + 1 + 3 = 6 against a net rise of 4, excess 2;
/// the left side reads 1, 2.5, 2, 4: variation 1.5 + 0.5 + 2 = 4 against 3, excess 1. With the
/// scale 2 (p) the mean is (2 / 2 + 1 / 2) / 2 = 0.75. The density (set equal to p) with the
/// scale 4 gives (2 / 4 + 1 / 4) / 2 = 0.375. The oscillation sums the sides: 2 / 2 + 1 / 2 =
/// 1.5.
#[test]
fn fluctuation_matches_the_hand_computed_case() {
    let p = [4.0, 2.0, 2.5, 1.0, 3.0, 2.0, 5.0];
    let mut s = state(&[-3.0, -2.0, -1.0, 0.0, 1.0, 2.0, 3.0], &p);
    s.rho = p.to_vec();
    let f = fluctuation(&s, 0.0, (2.0, 4.0)).expect("both sides long enough");
    assert_eq!((f.p, f.rho, f.oscillation), (0.75, 0.375, 1.5));
}

/// A side whose highest pressure is within two particles of `x_d` is not measured; with neither
/// side measured there is no fluctuation, and with one, that side alone is the mean. Three
/// particles up to the peak suffice: right p = 1, 0.5, 3 has variation 0.5 + 2.5 = 3 against a
/// net rise of 2, excess 1.
#[test]
fn fluctuation_needs_three_particles_up_to_the_peak() {
    let s = state(&[-1.0, 0.0, 1.0], &[2.0, 1.0, 3.0]);
    assert_eq!(fluctuation(&s, 0.0, (1.0, 1.0)), None);
    let s = state(&[-1.0, 0.0, 1.0, 2.0], &[2.0, 1.0, 0.5, 3.0]);
    let f = fluctuation(&s, 0.0, (1.0, 1.0)).expect("three particles up to the peak");
    assert_eq!((f.p, f.oscillation), (1.0, 1.0));
    let p = [9.0, 1.0, 3.0, 2.0, 5.0];
    let s = state(&[-1.0, 0.0, 1.0, 2.0, 3.0], &p);
    let f = fluctuation(&s, 0.0, (2.0, 1.0)).expect("the right side");
    assert_eq!(f.p, 1.0);
}
