//! Which part of the symmetric planar detonation a point `(x, t)` lies in: the plateau at rest,
//! the Taylor wave, the C-J state between the wave's head and a front placed ahead of `D_cj t`,
//! or the unreacted explosive ahead of the fronts ([`DetonationReference::region`]).

use super::reference::DetonationReference;

/// A part of the exact detonation profile, in the order met from the detonation point out.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DetonationRegion {
    /// `|x|/t <= c_plateau`: the products at rest behind the Taylor wave.
    Plateau,
    /// `c_plateau < |x|/t < u_cj + c_cj`: the centred simple wave along the isentrope through
    /// the C-J point.
    TaylorWave,
    /// `u_cj + c_cj <= |x|/t <= D`: the C-J state (a sliver when the front runs ahead of
    /// `D_cj`; a point on a front is burnt).
    ChapmanJouguet,
    /// `|x|/t > D`, or `t <= 0`: the explosive at rest, not yet reached by a front.
    Unreacted,
}

impl DetonationRegion {
    /// The region's name as `gspm exact detonation` prints it.
    pub fn name(self) -> &'static str {
        match self {
            Self::Plateau => "plateau",
            Self::TaylorWave => "taylor-wave",
            Self::ChapmanJouguet => "chapman-jouguet",
            Self::Unreacted => "unreacted",
        }
    }
}

impl DetonationReference {
    /// The region of the profile that `(x, t)` lies in (the one [`DetonationReference::sample`]
    /// evaluates there).
    pub fn region(&self, x: f64, t: f64) -> DetonationRegion {
        if t.is_nan() || t <= 0.0 {
            return DetonationRegion::Unreacted;
        }
        let xi = x.abs() / t;
        if xi > self.front_speed() {
            DetonationRegion::Unreacted
        } else if xi <= self.fan_tail_speed() {
            DetonationRegion::Plateau
        } else if xi >= self.fan_head_speed() {
            DetonationRegion::ChapmanJouguet
        } else {
            DetonationRegion::TaylorWave
        }
    }
}
