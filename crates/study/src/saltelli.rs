//! The layout of a saltelli (pick–freeze) design. The layout itself (`SaltelliLayout`, which
//! the Sobol table reads the runs by) is splash-core's; what is the design's own is here:
//! which Sobol dimension each input of each block reads.
//!
//! Base sample j (0 <= j < N) is one 2d-dimensional scrambled Sobol point: its first d
//! coordinates are row j of matrix A, the next d row j of matrix B. The design lists, for each
//! j in turn, the d + 2 points A_j, B_j, AB_j^(0), ..., AB_j^(d-1), where AB_j^(k) is A_j with
//! input k taken from B_j. So point p = j (d + 2) + b, with b = 0 for A, 1 for B and 2 + k for
//! AB^(k), and the points of base samples below N are the same whatever N is.

pub(crate) use splash_core::saltelli::locate;
pub use splash_core::saltelli::{SaltelliBlock, SaltelliLayout};

/// The Sobol dimension (of 2d) that input `k` of a point in `block` reads: k from A, d + k
/// from B.
pub(crate) fn sobol_dimension(block: SaltelliBlock, k: usize, d: usize) -> usize {
    match block {
        SaltelliBlock::B => d + k,
        SaltelliBlock::AB(m) if m == k => d + k,
        _ => k,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ab_blocks_take_one_input_from_b() {
        let d = 3;
        for k in 0..d {
            assert_eq!(sobol_dimension(SaltelliBlock::A, k, d), k);
            assert_eq!(sobol_dimension(SaltelliBlock::B, k, d), d + k);
            for m in 0..d {
                let expect = if m == k { d + k } else { k };
                assert_eq!(sobol_dimension(SaltelliBlock::AB(m), k, d), expect);
            }
        }
    }
}
