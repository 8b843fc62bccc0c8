//! Transitional re-exports for the study runners (removed once they use the new paths).

use crate::integrator::run::RunRecord;
use crate::methods::SchemeOptions;
use crate::neighbors::SearchMethod;
use crate::problems::Problem;
use crate::problems::riemann_tube::RiemannScene;
pub use crate::run::output::budget_summaries;

/// The canonical name of a method.
pub fn variant_name(options: &SchemeOptions) -> String {
    options.to_string()
}

/// The method of a name; the error lists the registry.
pub fn parse_variant(name: &str) -> Result<SchemeOptions, String> {
    crate::methods::parse_method(name).map_err(|e| e.to_string())
}

/// Run a Riemann scene with `options` (see [`Problem::run`]).
pub fn run_riemann_scene(
    scene: &RiemannScene,
    options: SchemeOptions,
    snapshots: &[f64],
    search: SearchMethod,
) -> RunRecord {
    scene.run(options, snapshots, search)
}
