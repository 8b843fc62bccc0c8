//! Where the error lives: a Riemann state's L1 split over the regions of the exact solution
//! ([`crate::riemann::wave_regions`]), each wave's band reaching
//! [`WAVE_BAND_LENGTHS`] lengths on each side of it, a length being the one the window rule
//! uses (the scene's `h`: the state's largest `h`, or its largest spacing without `h`, on an
//! external tube).

use super::scene::Target;
use crate::particles::Particles;
use crate::problems::riemann_tube::regions::{RegionL1, l1_by_region};
use crate::riemann::wave_regions::{WAVE_BAND_LENGTHS, WaveRegions};
use std::collections::BTreeMap;

/// A state's L1 split by region, with the rule that set the regions.
#[derive(Debug, Clone, PartialEq)]
pub struct RegionSplit {
    /// The rule, in words, with its numbers.
    pub rule: String,
    /// Per field, its regions in order along `x` (they partition the window).
    pub fields: BTreeMap<String, Vec<RegionL1>>,
}

impl RegionSplit {
    /// `{"rule": ..., "fields": {field: [{region, lo, hi, l1, particles}]}}`.
    pub fn to_json(&self) -> serde_json::Value {
        serde_json::json!({"rule": self.rule, "fields": self.fields})
    }
}

/// The split of `p` on `target` at `t`; `None` for a target that is not a Riemann tube.
pub fn split(target: &Target, t: f64, p: &Particles) -> Option<RegionSplit> {
    let Target::Riemann(scene, sol) = target else {
        return None;
    };
    let reach = WAVE_BAND_LENGTHS * scene.h;
    let regions = WaveRegions::new(sol, scene.x0, t, reach);
    let window = scene.window(t);
    let rule = format!(
        "each exact wave's band holds the points within {WAVE_BAND_LENGTHS} lengths \
         ({reach}, a length being {}) of it (a rarefaction fan: of its span from head to \
         tail), a point within reach of two waves going to the nearest; the plateaus (left, \
         left star, right star, right) are what remains of the window [{}, {}]; each \
         region's L1 is its particles' part of the window's L1, so the parts sum to it",
        scene.h, window.0, window.1
    );
    let fields = l1_by_region(p, (sol, &scene.gas()), (scene.x0, t), window, &regions);
    Some(RegionSplit { rule, fields })
}
