//! Where an error lives: the regions of a Riemann solution at `t`, a partition of the line.
//!
//! **The rule.** Each exact wave has a band: the points within `reach` of it (for a
//! rarefaction fan, of the span from its head to its tail; for a shock or the contact, of its
//! position). A point within reach of several waves belongs to the nearest (to the first of
//! them, left to right, on a tie). The plateaus are what remains: the undisturbed left state,
//! the left star state, the right star state and the undisturbed right state. So the seven
//! regions, in order along `x`, are left, left wave, left star, contact, right star, right wave
//! and right; a band squeezed out by its neighbours, or a plateau the bands cover, is empty.
//!
//! Used by `gspm assess` (the L1 split by region) and by the peers study (its gap split, which
//! groups the four plateaus as "elsewhere").

use super::exact::{RiemannSolution, Wave};

/// The number of lengths a wave's band reaches on each side of the wave (the peers study's
/// "within 4 h of each exact wave"; `gspm assess` takes the same number of its state's length).
pub const WAVE_BAND_LENGTHS: f64 = 4.0;

/// One region of a Riemann solution, in order along `x`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Region {
    /// The undisturbed left state.
    Left,
    /// The band of the left wave.
    LeftWave,
    /// The left star state.
    LeftStar,
    /// The band of the contact.
    Contact,
    /// The right star state.
    RightStar,
    /// The band of the right wave.
    RightWave,
    /// The undisturbed right state.
    Right,
}

/// Every region, in order along `x`.
pub const REGIONS: [Region; 7] = [
    Region::Left,
    Region::LeftWave,
    Region::LeftStar,
    Region::Contact,
    Region::RightStar,
    Region::RightWave,
    Region::Right,
];

/// The regions of one solution at one time: seven consecutive intervals `[lo, hi)` that
/// partition the line (the first starts at `-inf`, the last ends at `+inf`).
#[derive(Debug, Clone, PartialEq)]
pub struct WaveRegions {
    /// The upper end of each region of [`REGIONS`] but the last.
    upper: [f64; 6],
    /// Whether the left and right waves are shocks (for the regions' names).
    shocks: (bool, bool),
}

impl WaveRegions {
    /// The regions of `sol` at `t` for a discontinuity at `x0`, each wave's band reaching
    /// `reach` on each side of it.
    pub fn new(sol: &RiemannSolution, x0: f64, t: f64, reach: f64) -> Self {
        let span = |w: Wave| {
            let (a, b) = (x0 + w.head() * t, x0 + w.tail() * t);
            (a.min(b), a.max(b))
        };
        let (left, right) = (span(sol.left_wave()), span(sol.right_wave()));
        let contact = x0 + sol.u_star() * t;
        let waves = [left, (contact, contact), right];
        // between two neighbouring waves: the end of the first's band and the start of the
        // second's, meeting half way when the bands overlap
        let between = |a: (f64, f64), b: (f64, f64)| {
            let mid = 0.5 * (a.1 + b.0);
            ((a.1 + reach).min(mid), (b.0 - reach).max(mid))
        };
        let (l_end, c_start) = between(waves[0], waves[1]);
        let (c_end, r_start) = between(waves[1], waves[2]);
        Self {
            upper: [
                left.0 - reach,
                l_end,
                c_start,
                c_end,
                r_start,
                right.1 + reach,
            ],
            shocks: (sol.left_wave().is_shock(), sol.right_wave().is_shock()),
        }
    }

    /// The region `x` lies in.
    pub fn of(&self, x: f64) -> Region {
        let k = self.upper.iter().take_while(|&&hi| x >= hi).count();
        REGIONS[k]
    }

    /// The extent `[lo, hi)` of `region`, clipped to `window` (empty regions have `lo == hi`).
    pub fn extent(&self, region: Region, window: (f64, f64)) -> (f64, f64) {
        let k = region as usize;
        let lo = if k == 0 { window.0 } else { self.upper[k - 1] };
        let hi = self.upper.get(k).copied().unwrap_or(window.1);
        let lo = lo.clamp(window.0, window.1);
        (lo, hi.clamp(lo, window.1))
    }

    /// The region's name: `left`, `left rarefaction` (or `left shock`), `left star`,
    /// `contact`, `right star`, `right shock` (or `right rarefaction`), `right`.
    pub fn name(&self, region: Region) -> &'static str {
        let wave = |shock: bool, side: [&'static str; 2]| side[usize::from(shock)];
        match region {
            Region::Left => "left",
            Region::LeftWave => wave(self.shocks.0, ["left rarefaction", "left shock"]),
            Region::LeftStar => "left star",
            Region::Contact => "contact",
            Region::RightStar => "right star",
            Region::RightWave => wave(self.shocks.1, ["right rarefaction", "right shock"]),
            Region::Right => "right",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::riemann::exact::{GasState, RiemannSolution, solve};

    fn sod() -> RiemannSolution {
        let side = |rho, p| GasState {
            rho,
            u: 0.0,
            p,
            gamma: 1.4,
        };
        solve(side(1.0, 1.0), side(0.125, 0.1)).unwrap()
    }

    #[test]
    fn sod_s_regions_follow_its_waves() {
        let sol = sod();
        let (x0, t, reach) = (0.5, 0.2, 0.01);
        let r = WaveRegions::new(&sol, x0, t, reach);
        let head = x0 + sol.left_wave().head() * t;
        let tail = x0 + sol.left_wave().tail() * t;
        let contact = x0 + sol.u_star() * t;
        let shock = x0 + sol.right_wave().head() * t;
        assert_eq!(r.of(head - 1.01 * reach), Region::Left);
        assert_eq!(r.of(head - 0.99 * reach), Region::LeftWave);
        assert_eq!(r.of(0.5 * (head + tail)), Region::LeftWave);
        assert_eq!(r.of(tail + 0.99 * reach), Region::LeftWave);
        assert_eq!(r.of(tail + 1.01 * reach), Region::LeftStar);
        assert_eq!(r.of(contact), Region::Contact);
        assert_eq!(r.of(0.5 * (contact + shock)), Region::RightStar);
        assert_eq!(r.of(shock + 0.99 * reach), Region::RightWave);
        assert_eq!(r.of(shock + 1.01 * reach), Region::Right);
        assert_eq!(r.name(Region::LeftWave), "left rarefaction");
        assert_eq!(r.name(Region::RightWave), "right shock");
    }

    #[test]
    fn the_extents_partition_the_window_in_order() {
        let sol = sod();
        for reach in [0.001, 0.05, 0.3, 10.0] {
            let r = WaveRegions::new(&sol, 0.5, 0.2, reach);
            let window = (0.0, 1.0);
            let ext: Vec<(f64, f64)> = REGIONS.iter().map(|&k| r.extent(k, window)).collect();
            assert_eq!(ext[0].0, window.0);
            assert_eq!(ext[6].1, window.1);
            assert!(ext.windows(2).all(|w| w[0].1 == w[1].0), "{ext:?}");
            assert!(ext.iter().all(|e| e.0 <= e.1), "{ext:?}");
            for k in 0..=1000 {
                let x = k as f64 / 1000.0;
                let (lo, hi) = r.extent(r.of(x), window);
                assert!(lo <= x && (x < hi || hi == window.1), "{x} in [{lo}, {hi})");
            }
        }
    }

    #[test]
    fn overlapping_bands_meet_half_way() {
        let sol = sod();
        let r = WaveRegions::new(&sol, 0.5, 0.2, 1.0);
        let contact = 0.5 + sol.u_star() * 0.2;
        let shock = 0.5 + sol.right_wave().head() * 0.2;
        let mid = 0.5 * (contact + shock);
        assert_eq!(r.of(mid - 1e-9), Region::Contact);
        assert_eq!(r.of(mid + 1e-9), Region::RightWave);
        assert_eq!(r.extent(Region::RightStar, (0.0, 1.0)).0, mid);
        assert_eq!(
            r.extent(Region::RightStar, (0.0, 1.0)).0,
            r.extent(Region::RightStar, (0.0, 1.0)).1
        );
    }
}
