//! The window a Riemann state is measured in when the harness's own layout does not apply
//! (the user's problem, another particle count, another domain, or `--window`).
//!
//! **The rule.** The state's length `l` is its largest smoothing length `h` when it gives `h`,
//! otherwise its largest spacing between neighbours. The exact waves at `t` span
//! `[x0 + s_min t, x0 + s_max t]` (`s_min`, `s_max` the solution's extreme wave speeds: the
//! heads of the outer waves). The window is that span widened by [`MARGIN_LENGTHS`] lengths
//! on each side (a smeared front's tail is counted), kept [`MARGIN_LENGTHS`] lengths clear of
//! the state's ends (its kernel truncation, and whatever boundary it had):
//!
//! `lo = max(x_first + K l, x0 + s_min t - K l)`, `hi = min(x_last - K l, x0 + s_max t + K l)`.
//!
//! The waves themselves must lie inside (`x_first + K l <= x0 + s_min t`, and at the right
//! end alike), and the fastest wave must have left `x0` by at least one spacing (the largest)
//! by `t`, otherwise there is nothing to compare. `--window LO,HI` replaces the rule; it must
//! lie within the state.

use super::columns::Field;
use super::error::AssessError;
use super::state::ReadState;
use crate::riemann::exact::RiemannSolution;

/// The number of lengths the window keeps from the state's ends and adds beside the waves.
pub const MARGIN_LENGTHS: f64 = 2.0;

/// The region a state is measured in, with the rule that gave it.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasuredRegion {
    /// Left end.
    pub lo: f64,
    /// Right end.
    pub hi: f64,
    /// The rule, in words with its numbers.
    pub rule: String,
}

impl MeasuredRegion {
    /// `{lo, hi, rule}` for `summary.json`.
    pub fn to_json(&self) -> serde_json::Value {
        serde_json::json!({"lo": self.lo, "hi": self.hi, "rule": self.rule})
    }
}

/// A window with the length it keeps clear: what a Riemann target is built with.
#[derive(Debug, Clone, PartialEq)]
pub struct StateWindow {
    /// The window and its rule.
    pub region: MeasuredRegion,
    /// The state's length `l` (its largest `h`, or its largest spacing).
    pub length: f64,
}

/// The state's length: its largest `h` if it gives `h`, else its largest spacing; and which.
pub fn length(read: &ReadState) -> (f64, &'static str) {
    let h = read.get(Field::H);
    if !h.is_empty() {
        return (h.iter().copied().fold(0.0, f64::max), "smoothing length h");
    }
    (largest_spacing(read), "spacing (no h given)")
}

fn largest_spacing(read: &ReadState) -> f64 {
    read.get(Field::X)
        .windows(2)
        .map(|w| w[1] - w[0])
        .fold(0.0, f64::max)
}

/// The window of the rule (module doc) for `read`, a state at `t` of the problem with
/// discontinuity at `x0` and exact solution `sol`.
pub fn by_rule(
    read: &ReadState,
    sol: &RiemannSolution,
    x0: f64,
    t: f64,
) -> Result<StateWindow, AssessError> {
    check_waves_separated(read, sol, x0, t)?;
    let (l, what) = length(read);
    let margin = MARGIN_LENGTHS * l;
    let x = read.get(Field::X);
    let (first, last) = (x[0], x[read.len - 1]);
    let (s_min, s_max) = sol.extreme_speeds();
    let (left_wave, right_wave) = (x0 + s_min * t, x0 + s_max * t);
    let rule = format!(
        "the exact waves at t = {t}, [{left_wave}, {right_wave}], widened by {MARGIN_LENGTHS} \
         lengths and kept {MARGIN_LENGTHS} lengths clear of the state's ends [{first}, {last}]; \
         a length is the state's largest {what}, {l}"
    );
    if first + margin > left_wave {
        return Err(AssessError::at(
            read.at(Field::X, 0),
            format!(
                "the leftmost particle, x = {first}, does not reach {}, the left end of the window \
                 the waves need ({rule})",
                left_wave - margin
            ),
        ));
    }
    if last - margin < right_wave {
        return Err(AssessError::at(
            read.at(Field::X, read.len - 1),
            format!(
                "the rightmost particle, x = {last}, does not reach {}, the right end of the \
                 window the waves need ({rule})",
                right_wave + margin
            ),
        ));
    }
    let lo = (first + margin).max(left_wave - margin);
    let hi = (last - margin).min(right_wave + margin);
    Ok(StateWindow {
        region: MeasuredRegion { lo, hi, rule },
        length: l,
    })
}

/// The fastest wave must have left `x0` by one spacing (the state's largest) by `t`.
fn check_waves_separated(
    read: &ReadState,
    sol: &RiemannSolution,
    x0: f64,
    t: f64,
) -> Result<(), AssessError> {
    let (s_min, s_max) = sol.extreme_speeds();
    let travelled = s_min.abs().max(s_max.abs()) * t;
    let spacing = largest_spacing(read);
    if travelled < spacing {
        return Err(AssessError::option(
            "--t",
            t,
            format!(
                "by this time the fastest wave has moved {travelled} from x0 = {x0}, less than \
                 one spacing of the state ({spacing}): the waves have not separated from the \
                 discontinuity"
            ),
        ));
    }
    Ok(())
}

/// `--window LO,HI` as given: `lo < hi`, both finite, within the state's extent.
pub fn given(read: &ReadState, (lo, hi): (f64, f64)) -> Result<StateWindow, AssessError> {
    let x = read.get(Field::X);
    let (first, last) = (x[0], x[read.len - 1]);
    let value = format!("{lo},{hi}");
    if !(lo.is_finite() && hi.is_finite() && lo < hi) {
        return Err(AssessError::option(
            "--window",
            value,
            "two finite positions LO < HI",
        ));
    }
    if lo < first || hi > last {
        return Err(AssessError::option(
            "--window",
            value,
            format!("the window lies outside the state, which spans [{first}, {last}]"),
        ));
    }
    Ok(StateWindow {
        region: MeasuredRegion {
            lo,
            hi,
            rule: format!("given by --window (the state spans [{first}, {last}])"),
        },
        length: length(read).0,
    })
}
