//! Checks of a state's values before anything is measured: density, mass and smoothing length
//! positive, pressure not negative (a programmed burn's unreacted explosive is at `p = 0`),
//! and the particles spanning the region the scene measures. (Finiteness is checked as the
//! numbers are read, distinct positions as they are sorted.)

use super::columns::Field;
use super::error::AssessError;
use super::state::ReadState;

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
