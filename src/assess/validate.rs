//! Checks of a state's values before anything is measured: density, mass and smoothing length
//! positive, pressure not negative (a programmed burn's unreacted explosive is at `p = 0`),
//! and the particles spanning the region the scene measures. (Finiteness is checked as the
//! numbers are read, distinct positions as they are sorted.)

use super::assessed::Assessed;
use super::columns::Field;
use super::error::AssessError;
use super::state::ReadState;
use crate::particles::Particles;
use crate::run::number::shortest;

/// The first particle whose `rho`, `m` or `h` is not positive or whose `p` is negative.
pub fn check_signs(state: &ReadState) -> Result<(), AssessError> {
    for (field, rule, ok) in [
        (
            Field::Rho,
            "positive",
            (|v: f64| v > 0.0) as fn(f64) -> bool,
        ),
        (Field::M, "positive", |v| v > 0.0),
        (Field::H, "positive", |v| v > 0.0),
        (Field::P, "not negative", |v| v >= 0.0),
    ] {
        if let Some(i) = state.get(field).iter().position(|&v| !ok(v)) {
            return Err(AssessError::at(
                state.at(field, i),
                format!("{} = {} must be {rule}", field.name(), state.get(field)[i]),
            ));
        }
    }
    Ok(())
}

/// The particles must reach `lo` and `hi` (the scene's measurement region `what`): the
/// leftmost at or left of `lo`, the rightmost at or right of `hi`.
pub fn check_covers(state: &ReadState, lo: f64, hi: f64, what: &str) -> Result<(), AssessError> {
    let x = state.get(Field::X);
    let (first, last) = (0, state.len - 1);
    if x[first] > lo {
        return Err(AssessError::at(
            state.at(Field::X, first),
            format!(
                "the leftmost particle, x = {}, does not reach {lo}, the left end of {what}",
                x[first]
            ),
        ));
    }
    if x[last] < hi {
        return Err(AssessError::at(
            state.at(Field::X, last),
            format!(
                "the rightmost particle, x = {}, does not reach {hi}, the right end of {what}",
                x[last]
            ),
        ));
    }
    Ok(())
}

/// Every measure of `state` must be finite: the L1 norms weigh `|q_i - q_exact|` by the volume
/// `V_i = m_i / rho_i` and divide by `sum V_i`; the budgets sum `m_i`, `m_i v_i` and
/// `m_i (e_i + v_i^2 / 2)`. A value finite on its own can still make one of these infinite or
/// zero (a density of 1e-320 gives `V = inf`, so `L1 = NaN`; two masses of 1e308 overflow
/// `sum V`, so every `L1 = 0`). The first particle whose volume is not finite and positive,
/// whose term is not finite, or at which a running sum overflows, is named; nothing is
/// measured.
pub fn check_measurable(read: &ReadState, state: &Assessed) -> Result<(), AssessError> {
    match state {
        Assessed::Particles(p) => check_particles(read, p),
        Assessed::Samples(s) => {
            let terms = |i: usize| {
                vec![
                    (Field::F, "|f|", s.f[i].abs()),
                    (Field::Fx, "|df/dx|", s.fx[i].abs()),
                ]
            };
            match first_overflow(s.x.len(), terms) {
                Some((i, field, problem)) => Err(refusal(read, field, i, problem)),
                None => Ok(()),
            }
        }
    }
}

fn check_particles(read: &ReadState, p: &Particles) -> Result<(), AssessError> {
    let mass = if read.values.contains_key(&Field::M) {
        Field::M
    } else {
        Field::Rho
    };
    let volume = |i: usize| p.m[i] / p.rho[i];
    if let Some(i) = (0..p.len()).find(|&i| !(volume(i).is_finite() && volume(i) > 0.0)) {
        let problem = format!(
            "with m = {} it gives the volume m/rho = {}: no norm can weigh it (a volume must \
             be finite and positive)",
            shortest(p.m[i]),
            shortest(volume(i))
        );
        return Err(refusal(read, Field::Rho, i, problem));
    }
    let terms = |i: usize| {
        let v = volume(i);
        vec![
            (mass, "the volume m/rho", v),
            (mass, "m", p.m[i]),
            (Field::Rho, "rho m/rho", p.rho[i] * v),
            (Field::V, "|v| m/rho", p.v[i].abs() * v),
            (Field::P, "p m/rho", p.p[i] * v),
            (Field::E, "|e| m/rho", p.e[i].abs() * v),
            (Field::V, "|m v|", (p.m[i] * p.v[i]).abs()),
            (Field::E, "m |e|", p.m[i] * p.e[i].abs()),
            (Field::V, "m v^2 / 2", 0.5 * p.m[i] * p.v[i] * p.v[i]),
        ]
    };
    match first_overflow(p.len(), terms) {
        Some((i, field, problem)) => {
            let problem = format!(
                "{problem} (this particle's m = {}, m/rho = {})",
                shortest(p.m[i]),
                shortest(volume(i))
            );
            Err(refusal(read, field, i, problem))
        }
        None => Ok(()),
    }
}

/// The refusal of particle `i`'s `field`: its cell, its value and the `problem`.
fn refusal(read: &ReadState, field: Field, i: usize, problem: String) -> AssessError {
    AssessError::at(
        read.at(field, i),
        format!(
            "{} = {} {problem}",
            field.name(),
            shortest(read.get(field)[i])
        ),
    )
}

/// The first particle (with the field it is located by, and why) whose `terms`
/// (`(field, what, value)`) are not finite or whose running sums over the particles overflow.
fn first_overflow(
    n: usize,
    terms: impl Fn(usize) -> Vec<(Field, &'static str, f64)>,
) -> Option<(usize, Field, String)> {
    let mut sums: Vec<f64> = Vec::new();
    for i in 0..n {
        let row = terms(i);
        sums.resize(row.len(), 0.0);
        for (k, (field, what, value)) in row.into_iter().enumerate() {
            sums[k] += value;
            if !value.is_finite() {
                let why = format!("gives {what} = {}, not finite", shortest(value));
                return Some((i, field, why));
            }
            if !sums[k].is_finite() {
                let why = format!(
                    "makes the sum of {what} over the particles overflow ({} on top of the \
                     particles before it): no norm or budget over them is finite",
                    shortest(value)
                );
                return Some((i, field, why));
            }
        }
    }
    None
}
