//! The layout of a saltelli (pick–freeze) design: where each base sample's A, B and AB points
//! sit among the study's point indices. Here, at the bottom, because the study builds the
//! design from it, its provenance records it, and the Sobol table reads its runs by it.
//!
//! Base sample j (0 <= j < N) is one 2d-dimensional scrambled Sobol point: its first d
//! coordinates are row j of matrix A, the next d row j of matrix B. The design lists, for each
//! j in turn, the d + 2 points A_j, B_j, AB_j^(0), ..., AB_j^(d-1), where AB_j^(k) is A_j with
//! input k taken from B_j. So point p = j (d + 2) + b, with b = 0 for A, 1 for B and 2 + k for
//! AB^(k), and the points of base samples below N are the same whatever N is.

/// What one point of a saltelli design is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SaltelliBlock {
    /// Row j of A.
    A,
    /// Row j of B.
    B,
    /// Row j of A with input k (an index into `SaltelliLayout::columns`) from row j of B.
    AB(usize),
}

/// How the points of a saltelli design are laid out.
///
/// ```
/// use splash_core::{SaltelliBlock, SaltelliLayout};
/// let layout = SaltelliLayout { base: 1024, columns: vec!["velocity_m_s", "mass_kg"] };
/// assert_eq!(layout.n_points(), 1024 * 4);
/// assert_eq!(layout.index(3, SaltelliBlock::AB(1)), 3 * 4 + 3);
/// assert_eq!(layout.locate(15), (3, SaltelliBlock::AB(1)));
/// ```
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SaltelliLayout {
    /// N, the number of base samples: the design has N (d + 2) points.
    pub base: u64,
    /// The d varied inputs as runs.parquet column names (`Input::column`), in the order of
    /// their AB blocks (and of the study's input columns).
    pub columns: Vec<&'static str>,
}

impl SaltelliLayout {
    /// d + 2: the points per base sample.
    pub fn stride(&self) -> u64 {
        self.columns.len() as u64 + 2
    }

    /// N (d + 2).
    pub fn n_points(&self) -> u64 {
        self.base * self.stride()
    }

    /// The design-point index of base sample `j`'s point in `block`.
    ///
    /// # Panics
    /// If the block is `AB(k)` with k >= d.
    pub fn index(&self, j: u64, block: SaltelliBlock) -> u64 {
        j * self.stride() + block_offset(block, self.columns.len())
    }

    /// The base sample and block of design point `index`.
    pub fn locate(&self, index: u64) -> (u64, SaltelliBlock) {
        locate(index, self.columns.len())
    }
}

fn block_offset(block: SaltelliBlock, d: usize) -> u64 {
    match block {
        SaltelliBlock::A => 0,
        SaltelliBlock::B => 1,
        SaltelliBlock::AB(k) => {
            assert!(k < d, "AB block {k} of a design with {d} inputs");
            2 + k as u64
        }
    }
}

/// The base sample and block of point `index` of a design over `d` inputs: the one function
/// both the design and `SaltelliLayout` use.
pub fn locate(index: u64, d: usize) -> (u64, SaltelliBlock) {
    let stride = d as u64 + 2;
    let block = match index % stride {
        0 => SaltelliBlock::A,
        1 => SaltelliBlock::B,
        b => SaltelliBlock::AB(b as usize - 2),
    };
    (index / stride, block)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn index_and_locate_are_inverse() {
        let layout = SaltelliLayout {
            base: 5,
            columns: vec!["a", "b", "c"],
        };
        for p in 0..layout.n_points() {
            let (j, block) = layout.locate(p);
            assert!(j < 5);
            assert_eq!(layout.index(j, block), p);
        }
        assert_eq!(layout.locate(0), (0, SaltelliBlock::A));
        assert_eq!(layout.locate(6), (1, SaltelliBlock::B));
        assert_eq!(layout.locate(9), (1, SaltelliBlock::AB(3 - 1)));
    }
}
