//! Transitional re-export for the TNT study (removed once it uses the new paths).

use crate::integrator::run::RunRecord;
use crate::methods::SchemeOptions;
use crate::neighbors::SearchMethod;
use crate::problems::Problem;
use crate::problems::tnt_slab::TntSlab;

/// Run `scene` with `options`, recording the energy budget at every step.
pub fn run_record(
    scene: &TntSlab,
    options: SchemeOptions,
    snapshots: &[f64],
    search: SearchMethod,
) -> RunRecord {
    scene.run(options, snapshots, search)
}
