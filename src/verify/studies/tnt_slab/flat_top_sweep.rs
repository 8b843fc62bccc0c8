//! The flat top's figures (u + c - D and the density's spacing ratio at its middle) of each
//! method at every N of the particle-number study and every peak time from the late one on:
//! the sweep that the main comparison's one N and one snapshot leave out (issue 29, item 3).

use super::params::label;
use super::particle_number::ParticleNumber;
use crate::methods::registry::MethodName;
use crate::report::joined;

/// One method's flat top at each run and peak time.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct FlatTopSweep {
    /// The method (the family's key).
    pub(super) variant: String,
    /// `(N, t, u + c - D, density over spacing)` at each run and peak time with a flat top.
    pub(super) points: Vec<(usize, f64, f64, f64)>,
}

/// The flat tops of the families `variants` over the particle-number study's runs, at their
/// peak times from `from` (s) on; a method without such a family is left out.
pub(super) fn flat_tops(
    variants: &[MethodName],
    pn: &ParticleNumber,
    from: f64,
) -> Vec<FlatTopSweep> {
    variants
        .iter()
        .filter_map(|v| pn.family(v))
        .map(|f| FlatTopSweep {
            variant: f.key.clone(),
            points: f
                .histories
                .iter()
                .flat_map(|(n, h)| h.iter().map(move |m| (*n, m)))
                .filter(|(_, m)| m.time >= from * (1.0 - 1e-9))
                .filter_map(|(n, m)| {
                    let top = m.flat_top.as_ref()?;
                    Some((n, m.time, top.sonic_excess, top.density_over_spacing))
                })
                .collect(),
        })
        .filter(|s| !s.points.is_empty())
        .collect()
}

impl FlatTopSweep {
    /// The runs and times at which the flow behind the front is not supersonic
    /// (`u + c - D >= 0`, or not finite).
    pub(super) fn not_supersonic(&self) -> Vec<(usize, f64)> {
        self.points
            .iter()
            .filter(|p| p.2.is_nan() || p.2 >= 0.0)
            .map(|p| (p.0, p.1))
            .collect()
    }

    /// The smallest and largest of one figure over the points.
    fn range(&self, value: fn(&(usize, f64, f64, f64)) -> f64) -> (f64, f64) {
        self.points
            .iter()
            .map(value)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                (lo.min(v), hi.max(v))
            })
    }

    /// The range of `u + c - D` (m/s).
    pub(super) fn sonic_range(&self) -> (f64, f64) {
        self.range(|p| p.2)
    }

    /// The range of the density over its spacing.
    pub(super) fn density_range(&self) -> (f64, f64) {
        self.range(|p| p.3)
    }

    /// The particle counts the points cover, ascending.
    pub(super) fn ns(&self) -> Vec<usize> {
        let mut ns: Vec<usize> = self.points.iter().map(|p| p.0).collect();
        ns.sort_unstable();
        ns.dedup();
        ns
    }
}

/// The sentence on the sign of `u + c - D` over the sweeps, from `from_us` (us) on.
pub(super) fn supersonic_text(sweeps: &[FlatTopSweep], from_us: &str) -> String {
    if sweeps.is_empty() {
        return String::new();
    }
    let each = joined(sweeps, |s| {
        let (lo, hi) = s.sonic_range();
        let fails = s.not_supersonic();
        let verdict = if fails.is_empty() {
            "negative at every run and time".to_string()
        } else {
            format!(
                "not negative at {} of {} (first at N = {}, {} us)",
                fails.len(),
                s.points.len(),
                fails[0].0,
                super::us(fails[0].1)
            )
        };
        format!(
            "{} (N = {}) {verdict}, {lo:+.0} to {hi:+.0} m/s",
            label(&s.variant),
            joined(&s.ns(), |n| n.to_string())
        )
    });
    format!(
        " Over the particle-number study's N and its peak times from {from_us} us on, u + c - D at the flat top's \
         middle is: {each}."
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_point_at_or_above_zero_is_named_and_the_ranges_are_by_hand() {
        let s = FlatTopSweep {
            variant: "sph".into(),
            points: vec![
                (250, 12e-6, -300.0, 1.01),
                (500, 12e-6, -20.0, 0.99),
                (500, 13e-6, 0.0, 1.02),
                (1000, 12e-6, f64::NAN, 1.0),
            ],
        };
        assert_eq!(s.not_supersonic(), vec![(500, 13e-6), (1000, 12e-6)]);
        assert_eq!(s.density_range(), (0.99, 1.02));
        assert_eq!(s.ns(), vec![250, 500, 1000]);
        let text = supersonic_text(std::slice::from_ref(&s), "12");
        assert!(
            text.contains("not negative at 2 of 4 (first at N = 500, 13 us)"),
            "{text}"
        );
        let all_below = FlatTopSweep {
            points: vec![(250, 12e-6, -300.0, 1.0), (500, 14e-6, -10.0, 1.0)],
            ..s
        };
        let text = supersonic_text(&[all_below], "12");
        assert!(
            text.contains("negative at every run and time, -300 to -10 m/s"),
            "{text}"
        );
        assert!(supersonic_text(&[], "12").is_empty());
    }
}
