//! A per-particle memo of a JWL's density-only terms ([`ColdTerms`]), so that an update in
//! which only `e` (and the time) changed does not evaluate the two exponentials again.
//!
//! The TNT slab updates its burn twice a step: inside the rate evaluation and after the
//! step, for the breakdown checks. With summation density (SPH's paper form) the second
//! update sees the densities of the first, only `e` having moved. Every entry holds the
//! density it was formed at and the terms [`Jwl::cold_terms`] gave for it, so an entry is
//! reused only for a density with the same bits: the result is the one a fresh evaluation
//! gives, bit for bit, however the updates are called (another state, a copy, a changed `e`).

use super::jwl::{ColdTerms, Jwl};
use std::sync::{Mutex, MutexGuard};

/// The entries, one per particle: the density and its [`ColdTerms`].
#[derive(Debug, Default)]
pub struct ColdTable {
    /// The equation of state the entries belong to (`None`: no entries yet).
    jwl: Option<Jwl>,
    /// The density each entry was formed at.
    pub rho: Vec<f64>,
    /// [`ColdTerms::p`] at `rho`.
    pub p: Vec<f64>,
    /// [`ColdTerms::dp_drho`] at `rho`.
    pub dp_drho: Vec<f64>,
}

impl ColdTable {
    /// Make the table hold entries of `jwl` for `rho.len()` particles: kept as they are if it
    /// already does, else formed for `rho` (allocates only then).
    pub fn ready(&mut self, jwl: &Jwl, rho: &[f64]) {
        if self.jwl == Some(*jwl) && self.rho.len() == rho.len() {
            return;
        }
        let cold: Vec<ColdTerms> = rho.iter().map(|&r| jwl.cold_terms(r)).collect();
        self.rho = rho.to_vec();
        self.p = cold.iter().map(|t| t.p).collect();
        self.dp_drho = cold.iter().map(|t| t.dp_drho).collect();
        self.jwl = Some(*jwl);
    }
}

/// The memo a material holds: one update uses it at a time (an update of the same material
/// running meanwhile on another thread works on a table of its own). A clone starts empty,
/// and the memo takes no part in comparisons: it never changes a result.
#[derive(Debug, Default)]
pub struct ColdMemo(Mutex<ColdTable>);

impl ColdMemo {
    /// The table, if no other update holds it.
    pub fn table(&self) -> Option<MutexGuard<'_, ColdTable>> {
        self.0.try_lock().ok()
    }
}

impl Clone for ColdMemo {
    fn clone(&self) -> Self {
        Self::default()
    }
}

impl PartialEq for ColdMemo {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn entries_are_formed_once_per_equation_of_state_and_length() {
        let (tnt, rho) = (Jwl::tnt_llnl(), [1630.0, 1700.0, 2000.0]);
        let memo = ColdMemo::default();
        let mut table = memo.table().expect("free");
        table.ready(&tnt, &rho);
        for (k, &r) in rho.iter().enumerate() {
            let cold = tnt.cold_terms(r);
            assert_eq!(
                (table.rho[k], table.p[k], table.dp_drho[k]),
                (r, cold.p, cold.dp_drho)
            );
        }
        // kept for the same set and length, whatever the densities now are
        table.rho[0] = 1.0;
        table.ready(&tnt, &rho);
        assert_eq!(table.rho[0], 1.0);
        // formed again for another set
        let other = Jwl {
            a: 2.0 * tnt.a,
            ..tnt
        };
        table.ready(&other, &rho);
        assert_eq!(table.p[1], other.cold_terms(1700.0).p);
        // another update meanwhile does without it; a clone has no entries
        assert!(memo.table().is_none());
        drop(table);
        assert!(memo.clone().table().expect("free").rho.is_empty());
    }
}
