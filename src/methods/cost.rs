//! The arithmetic a method spends per pair interaction, counted by hand from its pair loops:
//! the compute limit that `gspm performance` holds the measured throughput against.

/// Counted double-precision work per pair interaction of one rate evaluation.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct PairCost {
    /// Additions, subtractions and multiplications (no fused multiply-adds).
    pub flops: f64,
    /// Divisions (and square roots), which run on a slower unit.
    pub divisions: f64,
}

impl std::ops::Add for PairCost {
    type Output = PairCost;

    /// The work of two parts of one pair interaction together.
    fn add(self, other: PairCost) -> PairCost {
        PairCost {
            flops: self.flops + other.flops,
            divisions: self.divisions + other.divisions,
        }
    }
}
