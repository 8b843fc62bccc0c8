//! The artificial conductivity's pair terms of one rate evaluation, read by the schemes that
//! add them (SPH and its grad-h form) from the workspace the evaluation filled; its own file
//! so that the schemes need not import the evaluation that calls them.

use super::{Method, Workspace, conductivity};
use crate::particles::Particles;

/// The artificial conductivity's pair terms, if the method has it (its `k_ij` filled).
pub(super) fn conduction<'a>(
    options: &Method,
    state: &'a Particles,
    work: &'a Workspace,
) -> Option<conductivity::PairTerms<'a>> {
    options
        .active_conductivity()
        .map(|_| conductivity::PairTerms {
            state,
            k: &work.cond_k,
            dw: &work.dw,
            near: &work.near,
        })
}
