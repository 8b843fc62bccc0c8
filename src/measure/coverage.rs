//! A scene's measurement region against the one a state's own smoothing length would leave.
//!
//! Every error region is fixed by the scene: its nominal `h0`, its waves and its time (issue
//! 27). A method that runs with a larger `h` (a `--h`, a `--h-ratio`, an adaptive `h`) reaches
//! with its kernel into part of that region; the region is *not* shrunk to what the state's
//! own `h` leaves clear (that would score the method on a subset it chose). Instead the two
//! particle counts are reported side by side, and a state whose own region covers fewer
//! particles than the scene's is flagged ([`RegionCoverage::narrower`]) while it is scored over
//! the whole of the scene's region.

use serde::{Deserialize, Serialize};

/// The particles of a scene's region and of the same region rebuilt with the state's own `h`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RegionCoverage {
    /// The region, in words.
    pub region: String,
    /// The scene's nominal smoothing length, which fixes the region.
    pub h0: f64,
    /// The largest smoothing length of the state's particles in the region (`h0` when they
    /// are no larger).
    pub state_h: f64,
    /// Particles in the scene's region (all of them are scored).
    pub scene_particles: usize,
    /// Particles in the region rebuilt with [`Self::state_h`] in place of `h0`.
    pub state_h_particles: usize,
    /// Whether the state's own region covers fewer particles than the scene's.
    pub narrower: bool,
}

impl RegionCoverage {
    /// Count the particles `in_region(h, i)` selects with `h = h0` and with the state's own
    /// largest `h` over those particles (`h` holds each particle's smoothing length).
    pub fn count(region: &str, h0: f64, h: &[f64], in_region: impl Fn(f64, usize) -> bool) -> Self {
        let scene: Vec<usize> = (0..h.len()).filter(|&i| in_region(h0, i)).collect();
        // f64::max would drop a NaN smoothing length; a NaN state is refused before this
        let state_h = scene.iter().map(|&i| h[i]).fold(h0, f64::max);
        let own = (0..h.len()).filter(|&i| in_region(state_h, i)).count();
        Self {
            region: region.to_string(),
            h0,
            state_h,
            scene_particles: scene.len(),
            state_h_particles: own,
            narrower: own < scene.len(),
        }
    }

    /// The note a command prints for a narrower state region (`None` otherwise).
    pub fn note(&self) -> Option<String> {
        self.narrower.then(|| {
            format!(
                "the state's own h (up to {:.4e}; the scene's h0 is {:.4e}) would leave {} of the {} \
                 particles of the region clear of its kernel; all {} are scored (the region is \
                 the scene's)",
                self.state_h,
                self.h0,
                self.state_h_particles,
                self.scene_particles,
                self.scene_particles
            )
        })
    }
}

/// The notes of every narrower region in a summary's `details.region_coverage` (keyed by the
/// errors the region holds), for a command to print.
pub fn notes(details: &serde_json::Value) -> Vec<String> {
    let Some(regions) = details.get("region_coverage").and_then(|r| r.as_object()) else {
        return Vec::new();
    };
    regions
        .iter()
        .filter_map(|(key, value)| {
            let c: RegionCoverage = serde_json::from_value(value.clone()).ok()?;
            Some(format!("{key}: {}", c.note()?))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Ten particles at `x = 0.5, 1.5, ..., 9.5`; the region is `[2h, 10 - 2h]`. With
    /// `h0 = 1` it is `[2, 8]`: the six at 2.5 .. 7.5. A particle in it with `h = 1.5` makes
    /// the state's region `[3, 7]`: the four at 3.5 .. 6.5, by hand.
    #[test]
    fn counts_match_the_hand_case() {
        let x: Vec<f64> = (0..10).map(|i| i as f64 + 0.5).collect();
        let inside = |h: f64, i: usize| x[i] >= 2.0 * h && x[i] <= 10.0 - 2.0 * h;
        let mut h = vec![1.0; 10];
        let same = RegionCoverage::count("r", 1.0, &h, inside);
        assert_eq!((same.scene_particles, same.state_h_particles), (6, 6));
        assert!(!same.narrower && same.note().is_none());
        h[4] = 1.5;
        // a larger h outside the region (particle 0) does not count
        h[0] = 9.0;
        let wide = RegionCoverage::count("r", 1.0, &h, inside);
        assert_eq!((wide.scene_particles, wide.state_h_particles), (6, 4));
        assert_eq!(wide.state_h, 1.5);
        assert!(wide.narrower);
        assert!(
            wide.note()
                .unwrap()
                .contains("would leave 4 of the 6 particles")
        );
        // a smaller h never widens the region past the scene's
        let small = RegionCoverage::count("r", 1.0, &[0.1; 10], inside);
        assert_eq!((small.state_h, small.state_h_particles), (1.0, 6));
        let details = serde_json::json!({"region_coverage": {"a": wide, "b": same}});
        let notes = notes(&details);
        assert_eq!(notes.len(), 1);
        assert!(notes[0].starts_with("a: the state's own h"), "{notes:?}");
    }
}
