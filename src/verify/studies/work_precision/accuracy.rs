//! The error by which each scene's runs are judged (the accuracy axis of its work-precision
//! chart).

use crate::problems::scene::{self, SceneKind};
use crate::run::SceneName;

/// The error by which a scene's runs are judged.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Accuracy {
    /// The error's symbol in tables and titles.
    pub symbol: &'static str,
    /// Its metric and golden key.
    pub key: &'static str,
    /// Its chart axis: where it is measured and its unit.
    pub axis: &'static str,
}

/// Shock tube and Toro's tests: L1(rho) in the scene's window.
const L1_RHO: Accuracy = Accuracy {
    symbol: "L1(rho)",
    key: "l1_rho",
    axis: "L1(rho) in the window (kg/m^3)",
};

/// The TNT slab: L1(p) behind the fronts at t_end, over the C-J pressure (the TNT study's
/// measure, `src/problems/tnt_slab/measure.rs`).
const L1_P_OVER_CJ: Accuracy = Accuracy {
    symbol: "L1(p)/p_cj",
    key: "l1_p_over_cj",
    axis: "L1(p) behind the front at t_end, over p_cj (dimensionless)",
};

/// The accuracy measure of scene `name`.
pub fn accuracy(name: SceneName) -> Accuracy {
    match scene::kind(name) {
        SceneKind::Tnt => L1_P_OVER_CJ,
        _ => L1_RHO,
    }
}
