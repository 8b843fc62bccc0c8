//! The setting every section reads: the main scene and what its exact reference says.

use super::params::Params;
use crate::problems::tnt_slab::TntSlab;
use crate::problems::tnt_slab::measure::{exact_flat_top_width, weak_detonation};
use crate::problems::tnt_slab::reference::{CjState, DetonationReference, gamma3_cj_pressure};
use crate::report::fixed;

/// The main scene and what its exact reference says, as every section quotes it.
#[derive(Debug, Clone)]
pub(super) struct Setting {
    /// The scene of the main comparison.
    pub(super) scene: TntSlab,
    /// The C-J state of the JWL set on its Hugoniot.
    pub(super) cj: CjState,
    /// The gamma = 3 estimate of the C-J pressure.
    pub(super) g3p: f64,
    /// The weak detonation a front forced at D would leave: `(p, rho, u)`, if there is one.
    pub(super) weak: Option<(f64, f64, f64)>,
    /// The last snapshot time.
    pub(super) late: f64,
    /// The exact profile's flat-top width at the late time (m).
    pub(super) flat_exact: f64,
}

impl Setting {
    /// The setting of the main scene `scene` with its reference.
    pub(super) fn new(p: &Params, scene: TntSlab, reference: &DetonationReference) -> Self {
        let cj = reference.cj();
        let g3p = gamma3_cj_pressure(scene.jwl.rho0, scene.detonation_speed);
        let weak = weak_detonation(
            &scene.jwl,
            scene.e0,
            scene.detonation_speed,
            scene.jwl.rho0 / cj.rho,
        );
        let late = super::late_time(p);
        let flat_exact = exact_flat_top_width(reference, late);
        Self {
            scene,
            cj,
            g3p,
            weak,
            late,
            flat_exact,
        }
    }

    /// The weak detonation's pressure in GPa, as the report writes it.
    pub(super) fn weak_p_gpa(&self) -> String {
        self.weak
            .map(|w| fixed(w.0 / 1e9, 3))
            .unwrap_or("n/a".into())
    }
}
