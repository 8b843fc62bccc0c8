//! What `gspm assess` cannot know about the program whose state it measures: the costs of the
//! computation that made the state. `summary.json` writes them as `null`, never as 0 (a 0
//! would read as "free"); `docs/summary.schema.json` requires the `null`.

use serde_json::Value;

/// The costs of `summary.json` that a state does not tell: steps taken, wall-clock seconds,
/// pair interactions.
pub const UNKNOWN_COSTS: [&str; 3] = ["steps", "wall_seconds", "pair_interactions"];

/// Write each of [`UNKNOWN_COSTS`] in `summary` as `null`.
pub fn null_unknown_costs(summary: &mut Value) {
    for key in UNKNOWN_COSTS {
        summary[key] = Value::Null;
    }
}
