//! The Owen-scrambled Sobol sequence behind the `sobol` and `saltelli` designs, addressed by
//! point index: coordinate (i, dimension) is computed from i's bits alone, so any thread can
//! compute any point and the first points of a longer sequence are those of a shorter one.
//!
//! - Sobol points in natural (binary, not Gray-code) order on 32 bits: x = XOR of the direction
//!   numbers v_b over the set bits b of i, with Joe and Kuo's new-joe-kuo-6.21201 direction
//!   numbers (dimension 1 is van der Corput's). The first 2^m points are the same set in
//!   either order, a (t, m, s)-net.
//! - Nested uniform (Owen) scrambling keyed by (seed, dimension): digit k of x is flipped by a
//!   pseudo-random bit of (key, the k digits above it), which is Owen's random permutation of
//!   each digit given its prefix, drawn from a hash instead of stored. It keeps the net: at
//!   N = 2^m each of the 2^m elementary intervals of one dimension still holds one point.
//! - The 20 digits below 2^-32, which Owen's scramble makes independent uniform digits, are a
//!   hash of (key, all 32 digits); the 52 digits give the midpoint of a cell of width 2^-52,
//!   so a coordinate lies strictly inside (0, 1).

/// Dimensions with direction numbers: a saltelli design over every input needs two per input.
pub(crate) const DIMS: usize = 1 + JOE_KUO.len();

/// Bits of the Sobol construction: point indices below 2^32.
pub(crate) const INDEX_LIMIT: u64 = 1 << 32;

/// The primitive polynomial (degree s, coefficients a) and initial direction numbers m_1..m_s
/// of dimensions 2 to 100, from S. Joe and F. Y. Kuo, "Constructing Sobol sequences with better
/// two-dimensional projections", SIAM J. Sci. Comput. 30 (2008) 2635–2654, file
/// new-joe-kuo-6.21201 (https://web.maths.unsw.edu.au/~fkuo/sobol/), lines d = 2..100: a
/// saltelli design over every input takes two dimensions an input, so this leaves room for
/// inputs beyond today's table without moving any existing point.
///
/// Licence pertaining to the accompanying sets of direction numbers:
///
/// Copyright (c) 2008, Frances Y. Kuo and Stephen Joe. All rights reserved.
///
/// Redistribution and use in source and binary forms, with or without modification, are
/// permitted provided that the following conditions are met:
///
/// * Redistributions of source code must retain the above copyright notice, this list of
///   conditions and the following disclaimer.
/// * Redistributions in binary form must reproduce the above copyright notice, this list of
///   conditions and the following disclaimer in the documentation and/or other materials
///   provided with the distribution.
/// * Neither the names of the copyright holders nor the names of the University of New South
///   Wales and the University of Waikato and its contributors may be used to endorse or promote
///   products derived from this software without specific prior written permission.
///
/// THIS SOFTWARE IS PROVIDED BY THE COPYRIGHT HOLDERS "AS IS" AND ANY EXPRESS OR IMPLIED
/// WARRANTIES, INCLUDING, BUT NOT LIMITED TO, THE IMPLIED WARRANTIES OF MERCHANTABILITY AND
/// FITNESS FOR A PARTICULAR PURPOSE ARE DISCLAIMED. IN NO EVENT SHALL THE COPYRIGHT HOLDERS BE
/// LIABLE FOR ANY DIRECT, INDIRECT, INCIDENTAL, SPECIAL, EXEMPLARY, OR CONSEQUENTIAL DAMAGES
/// (INCLUDING, BUT NOT LIMITED TO, PROCUREMENT OF SUBSTITUTE GOODS OR SERVICES; LOSS OF USE,
/// DATA, OR PROFITS; OR BUSINESS INTERRUPTION) HOWEVER CAUSED AND ON ANY THEORY OF LIABILITY,
/// WHETHER IN CONTRACT, STRICT LIABILITY, OR TORT (INCLUDING NEGLIGENCE OR OTHERWISE) ARISING
/// IN ANY WAY OUT OF THE USE OF THIS SOFTWARE, EVEN IF ADVISED OF THE POSSIBILITY OF SUCH
/// DAMAGE.
#[rustfmt::skip]
const JOE_KUO: [(u32, u32, &[u32]); 99] = [
    (1, 0, &[1]),                               // d = 2
    (2, 1, &[1, 3]),                            // d = 3
    (3, 1, &[1, 3, 1]),                         // d = 4
    (3, 2, &[1, 1, 1]),                         // d = 5
    (4, 1, &[1, 1, 3, 3]),                      // d = 6
    (4, 4, &[1, 3, 5, 13]),                     // d = 7
    (5, 2, &[1, 1, 5, 5, 17]),                  // d = 8
    (5, 4, &[1, 1, 5, 5, 5]),                   // d = 9
    (5, 7, &[1, 1, 7, 11, 19]),                 // d = 10
    (5, 11, &[1, 1, 5, 1, 1]),                  // d = 11
    (5, 13, &[1, 1, 1, 3, 11]),                 // d = 12
    (5, 14, &[1, 3, 5, 5, 31]),                 // d = 13
    (6, 1, &[1, 3, 3, 9, 7, 49]),               // d = 14
    (6, 13, &[1, 1, 1, 15, 21, 21]),            // d = 15
    (6, 16, &[1, 3, 1, 13, 27, 49]),            // d = 16
    (6, 19, &[1, 1, 1, 15, 7, 5]),              // d = 17
    (6, 22, &[1, 3, 1, 15, 13, 25]),            // d = 18
    (6, 25, &[1, 1, 5, 5, 19, 61]),             // d = 19
    (7, 1, &[1, 3, 7, 11, 23, 15, 103]),        // d = 20
    (7, 4, &[1, 3, 7, 13, 13, 15, 69]),         // d = 21
    (7, 7, &[1, 1, 3, 13, 7, 35, 63]),          // d = 22
    (7, 8, &[1, 3, 5, 9, 1, 25, 53]),           // d = 23
    (7, 14, &[1, 3, 1, 13, 9, 35, 107]),        // d = 24
    (7, 19, &[1, 3, 1, 5, 27, 61, 31]),         // d = 25
    (7, 21, &[1, 1, 5, 11, 19, 41, 61]),        // d = 26
    (7, 28, &[1, 3, 5, 3, 3, 13, 69]),          // d = 27
    (7, 31, &[1, 1, 7, 13, 1, 19, 1]),          // d = 28
    (7, 32, &[1, 3, 7, 5, 13, 19, 59]),         // d = 29
    (7, 37, &[1, 1, 3, 9, 25, 29, 41]),         // d = 30
    (7, 41, &[1, 3, 5, 13, 23, 1, 55]),         // d = 31
    (7, 42, &[1, 3, 7, 3, 13, 59, 17]),         // d = 32
    (7, 50, &[1, 3, 1, 3, 5, 53, 69]),          // d = 33
    (7, 55, &[1, 1, 5, 5, 23, 33, 13]),         // d = 34
    (7, 56, &[1, 1, 7, 7, 1, 61, 123]),         // d = 35
    (7, 59, &[1, 1, 7, 9, 13, 61, 49]),         // d = 36
    (7, 62, &[1, 3, 3, 5, 3, 55, 33]),          // d = 37
    (8, 14, &[1, 3, 1, 15, 31, 13, 49, 245]),   // d = 38
    (8, 21, &[1, 3, 5, 15, 31, 59, 63, 97]),    // d = 39
    (8, 22, &[1, 3, 1, 11, 11, 11, 77, 249]),   // d = 40
    (8, 38, &[1, 3, 1, 11, 27, 43, 71, 9]),     // d = 41
    (8, 47, &[1, 1, 7, 15, 21, 11, 81, 45]),    // d = 42
    (8, 49, &[1, 3, 7, 3, 25, 31, 65, 79]),     // d = 43
    (8, 50, &[1, 3, 1, 1, 19, 11, 3, 205]),     // d = 44
    (8, 52, &[1, 1, 5, 9, 19, 21, 29, 157]),    // d = 45
    (8, 56, &[1, 3, 7, 11, 1, 33, 89, 185]),    // d = 46
    (8, 67, &[1, 3, 3, 3, 15, 9, 79, 71]),      // d = 47
    (8, 70, &[1, 3, 7, 11, 15, 39, 119, 27]),   // d = 48
    (8, 84, &[1, 1, 3, 1, 11, 31, 97, 225]),    // d = 49
    (8, 97, &[1, 1, 1, 3, 23, 43, 57, 177]),    // d = 50
    (8, 103, &[1, 3, 7, 7, 17, 17, 37, 71]),    // d = 51
    (8, 115, &[1, 3, 1, 5, 27, 63, 123, 213]),  // d = 52
    (8, 122, &[1, 1, 3, 5, 11, 43, 53, 133]),   // d = 53
    (9, 8, &[1, 3, 5, 5, 29, 17, 47, 173, 479]),// d = 54
    (9, 13, &[1, 3, 3, 11, 3, 1, 109, 9, 69]),  // d = 55
    (9, 16, &[1, 1, 1, 5, 17, 39, 23, 5, 343]), // d = 56
    (9, 22, &[1, 3, 1, 5, 25, 15, 31, 103, 499]),// d = 57
    (9, 25, &[1, 1, 1, 11, 11, 17, 63, 105, 183]),// d = 58
    (9, 44, &[1, 1, 5, 11, 9, 29, 97, 231, 363]),// d = 59
    (9, 47, &[1, 1, 5, 15, 19, 45, 41, 7, 383]),// d = 60
    (9, 52, &[1, 3, 7, 7, 31, 19, 83, 137, 221]),// d = 61
    (9, 55, &[1, 1, 1, 3, 23, 15, 111, 223, 83]),// d = 62
    (9, 59, &[1, 1, 5, 13, 31, 15, 55, 25, 161]),// d = 63
    (9, 62, &[1, 1, 3, 13, 25, 47, 39, 87, 257]),// d = 64
    (9, 67, &[1, 1, 1, 11, 21, 53, 125, 249, 293]),// d = 65
    (9, 74, &[1, 1, 7, 11, 11, 7, 57, 79, 323]),// d = 66
    (9, 81, &[1, 1, 5, 5, 17, 13, 81, 3, 131]), // d = 67
    (9, 82, &[1, 1, 7, 13, 23, 7, 65, 251, 475]),// d = 68
    (9, 87, &[1, 3, 5, 1, 9, 43, 3, 149, 11]),  // d = 69
    (9, 91, &[1, 1, 3, 13, 31, 13, 13, 255, 487]),// d = 70
    (9, 94, &[1, 3, 3, 1, 5, 63, 89, 91, 127]), // d = 71
    (9, 103, &[1, 1, 3, 3, 1, 19, 123, 127, 237]),// d = 72
    (9, 104, &[1, 1, 5, 7, 23, 31, 37, 243, 289]),// d = 73
    (9, 109, &[1, 1, 5, 11, 17, 53, 117, 183, 491]),// d = 74
    (9, 122, &[1, 1, 1, 5, 1, 13, 13, 209, 345]),// d = 75
    (9, 124, &[1, 1, 3, 15, 1, 57, 115, 7, 33]),// d = 76
    (9, 137, &[1, 3, 1, 11, 7, 43, 81, 207, 175]),// d = 77
    (9, 138, &[1, 3, 1, 1, 15, 27, 63, 255, 49]),// d = 78
    (9, 143, &[1, 3, 5, 3, 27, 61, 105, 171, 305]),// d = 79
    (9, 145, &[1, 1, 5, 3, 1, 3, 57, 249, 149]),// d = 80
    (9, 152, &[1, 1, 3, 5, 5, 57, 15, 13, 159]),// d = 81
    (9, 157, &[1, 1, 1, 11, 7, 11, 105, 141, 225]),// d = 82
    (9, 167, &[1, 3, 3, 5, 27, 59, 121, 101, 271]),// d = 83
    (9, 173, &[1, 3, 5, 9, 11, 49, 51, 59, 115]),// d = 84
    (9, 176, &[1, 1, 7, 1, 23, 45, 125, 71, 419]),// d = 85
    (9, 181, &[1, 1, 3, 5, 23, 5, 105, 109, 75]),// d = 86
    (9, 182, &[1, 1, 7, 15, 7, 11, 67, 121, 453]),// d = 87
    (9, 185, &[1, 3, 7, 3, 9, 13, 31, 27, 449]),// d = 88
    (9, 191, &[1, 3, 1, 15, 19, 39, 39, 89, 15]),// d = 89
    (9, 194, &[1, 1, 1, 1, 1, 33, 73, 145, 379]),// d = 90
    (9, 199, &[1, 3, 1, 15, 15, 43, 29, 13, 483]),// d = 91
    (9, 218, &[1, 1, 7, 3, 19, 27, 85, 131, 431]),// d = 92
    (9, 220, &[1, 3, 3, 3, 5, 35, 23, 195, 349]),// d = 93
    (9, 227, &[1, 3, 3, 7, 9, 27, 39, 59, 297]),// d = 94
    (9, 229, &[1, 1, 3, 9, 11, 17, 13, 241, 157]),// d = 95
    (9, 230, &[1, 3, 7, 15, 25, 57, 33, 189, 213]),// d = 96
    (9, 234, &[1, 1, 7, 1, 9, 55, 73, 83, 217]),// d = 97
    (9, 236, &[1, 3, 3, 13, 19, 27, 23, 113, 249]),// d = 98
    (9, 241, &[1, 3, 5, 3, 23, 43, 3, 253, 479]),// d = 99
    (9, 244, &[1, 1, 5, 5, 11, 5, 45, 117, 217]),// d = 100
];

/// Direction numbers v_1..v_32 of every dimension, scaled by 2^32, from the recurrence of
/// Bratley and Fox (1988) as Joe and Kuo state it: v_i = m_i 2^(32-i) for i <= s, then
/// v_i = v_(i-s) ^ (v_(i-s) >> s) ^ XOR_k a_k v_(i-k). Evaluated at compile time, so the
/// table in the binary is exactly what the recurrence gives.
static DIRECTIONS: [[u32; 32]; DIMS] = directions();

const fn directions() -> [[u32; 32]; DIMS] {
    let mut v = [[0u32; 32]; DIMS];
    let mut i = 0;
    while i < 32 {
        v[0][i] = 1 << (31 - i);
        i += 1;
    }
    let mut dim = 1;
    while dim < DIMS {
        let (s, a, m) = JOE_KUO[dim - 1];
        let s = s as usize;
        let mut i = 0;
        while i < 32 {
            v[dim][i] = if i < s {
                m[i] << (31 - i)
            } else {
                let mut x = v[dim][i - s] ^ (v[dim][i - s] >> s);
                let mut k = 1;
                while k < s {
                    if (a >> (s - 1 - k)) & 1 == 1 {
                        x ^= v[dim][i - k];
                    }
                    k += 1;
                }
                x
            };
            i += 1;
        }
        dim += 1;
    }
    v
}

/// Unscrambled Sobol coordinate of point `index` (< 2^32) in `dim`, scaled by 2^32.
fn sobol_bits(index: u64, dim: usize) -> u32 {
    debug_assert!(index < INDEX_LIMIT && dim < DIMS);
    let v = &DIRECTIONS[dim];
    let mut bits = index;
    let mut x = 0;
    while bits != 0 {
        x ^= v[bits.trailing_zeros() as usize];
        bits &= bits - 1;
    }
    x
}

/// A 64-bit bijective mixer (the MurmurHash3 finaliser): each input bit reaches every output
/// bit, so the top bit of `mix(node ^ key)` is a fair coin for each node.
pub(crate) fn mix(mut x: u64) -> u64 {
    x ^= x >> 33;
    x = x.wrapping_mul(0xff51_afd7_ed55_8ccd);
    x ^= x >> 33;
    x = x.wrapping_mul(0xc4ce_b9fe_1a85_ec53);
    x ^ (x >> 33)
}

/// Owen's nested uniform scramble of the 32 digits of `x`, with the 20 digits below them, as
/// 52 bits: digit k (from the top) is flipped when the hash of the node (k, the k digits above
/// it) says so. The node is the prefix with a 1 bit above it, which tells prefixes of
/// different lengths apart.
fn owen52(x: u32, key: u64) -> u64 {
    let mut out = x;
    for k in 0..32 {
        let prefix = u64::from(x) >> (32 - k);
        let node = prefix | 1 << k;
        let flip = (mix(node ^ key) >> 63) as u32;
        out ^= flip << (31 - k);
    }
    let low = mix((u64::from(x) | 1 << 32) ^ key) >> 44;
    u64::from(out) << 20 | low
}

/// The scrambled sequence of one study: a scramble key per dimension.
#[derive(Clone, Debug)]
pub(crate) struct Sobol {
    keys: Vec<u64>,
}

impl Sobol {
    /// `keys[d]` scrambles dimension d; at most `DIMS` of them.
    pub fn new(keys: Vec<u64>) -> Sobol {
        assert!(keys.len() <= DIMS, "{} Sobol dimensions", keys.len());
        Sobol { keys }
    }

    /// Coordinate `dim` of point `index` (< 2^32), strictly inside (0, 1).
    pub fn uniform(&self, index: u64, dim: usize) -> f64 {
        let bits = owen52(sobol_bits(index, dim), self.keys[dim]);
        (bits as f64 + 0.5) * (1.0 / (1u64 << 52) as f64)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Known answer: the unscrambled points against SciPy 1.17's `qmc.Sobol(d=46,
    /// scramble=False, bits=32)`, an independent reading of the same Joe–Kuo file. SciPy walks
    /// the sequence in Gray-code order, so its point i is our point i ^ (i >> 1); the
    /// indices below are those natural-order indices, the values x * 2^32 in dimensions
    /// 1, 2, 3, 23 and 46.
    #[test]
    fn unscrambled_points_match_an_independent_implementation() {
        let expected: [(u64, [u32; 5]); 7] = [
            (
                1,
                [2147483648, 2147483648, 2147483648, 2147483648, 2147483648],
            ),
            (
                3,
                [3221225472, 1073741824, 1073741824, 1073741824, 1073741824],
            ),
            (
                2,
                [1073741824, 3221225472, 3221225472, 3221225472, 3221225472],
            ),
            (
                7,
                [3758096384, 3758096384, 536870912, 3758096384, 2684354560],
            ),
            (
                86,
                [1778384896, 1107296256, 3321888768, 33554432, 2583691264],
            ),
            (
                540,
                [943718400, 415236096, 2227175424, 4081057792, 398458880],
            ),
            (
                32768,
                [65536, 4294901760, 2421489664, 188940288, 2343895040],
            ),
        ];
        for (index, values) in expected {
            for (value, dim) in values.into_iter().zip([0, 1, 2, 22, 45]) {
                assert_eq!(
                    sobol_bits(index, dim),
                    value,
                    "point {index}, dimension {dim}"
                );
            }
        }
    }

    /// Every direction number v_i has its top i bits ending in the 1 of an odd m_i: that is
    /// what makes each dimension's first 2^m points hit every interval of width 2^-m once.
    #[test]
    fn direction_numbers_are_well_formed() {
        for (dim, v) in DIRECTIONS.iter().enumerate() {
            for (i, &x) in v.iter().enumerate() {
                assert_eq!(x >> (31 - i) & 1, 1, "dimension {dim}, v_{}", i + 1);
                assert_eq!(x & ((1 << (31 - i)) - 1), 0, "dimension {dim}, v_{}", i + 1);
            }
        }
    }

    fn keys(seed: u64) -> Vec<u64> {
        (0..DIMS as u64).map(|d| mix(seed ^ mix(d + 1))).collect()
    }

    /// At N = 2^m each dimension of the scrambled points has one point in each of the 2^m
    /// intervals [k 2^-m, (k+1) 2^-m): the one-dimensional projection of a net, which a
    /// nested scramble keeps.
    #[test]
    fn one_point_per_elementary_interval_in_each_dimension() {
        let sobol = Sobol::new(keys(9));
        for m in [0u32, 1, 4, 10, 13] {
            let n = 1u64 << m;
            for dim in 0..DIMS {
                let mut seen = vec![false; n as usize];
                for i in 0..n {
                    let u = sobol.uniform(i, dim);
                    assert!(u > 0.0 && u < 1.0);
                    let cell = (u * n as f64) as usize;
                    assert!(!seen[cell], "m = {m}, dimension {dim}, point {i}");
                    seen[cell] = true;
                }
            }
        }
    }

    /// Dimensions 1 and 2 of Sobol's sequence form a (0, m, 2)-net: every box
    /// [a 2^-j, (a+1) 2^-j) x [b 2^-(m-j), (b+1) 2^-(m-j)) holds one of the first 2^m points.
    /// A scramble that broke the nesting of digits (flipping a digit by anything but the
    /// digits above it) would break this.
    #[test]
    fn first_two_dimensions_stay_a_zero_net_after_scrambling() {
        let m = 10;
        let n = 1usize << m;
        for seed in [0, 1, 77] {
            let sobol = Sobol::new(keys(seed));
            let pts: Vec<(u64, u64)> = (0..n as u64)
                .map(|i| (sobol.uniform(i, 0).to_bits(), sobol.uniform(i, 1).to_bits()))
                .map(|(a, b)| {
                    let cell = |bits| (f64::from_bits(bits) * n as f64) as u64;
                    (cell(a), cell(b))
                })
                .collect();
            for j in 0..=m {
                let mut seen = vec![false; n];
                for &(x, y) in &pts {
                    let box_index = ((x >> (m - j)) << (m - j)) | (y >> j);
                    assert!(!seen[box_index as usize], "seed {seed}, j = {j}");
                    seen[box_index as usize] = true;
                }
            }
        }
    }

    /// What makes the scramble nested (Owen's) and not a random digital shift: the first 2^m
    /// unscrambled points have all their digits below the first m zero, and the scramble
    /// flips each of those by a function of the digits above it, so that every point lies at
    /// its own uniform place within its elementary interval. A shift (or a scramble keyed by
    /// the wrong digits) would put them all at one place.
    #[test]
    fn points_are_uniform_within_their_elementary_intervals() {
        let sobol = Sobol::new(keys(3));
        let n = 1u64 << 10;
        for dim in [0, 7, 45] {
            let offsets: Vec<f64> = (0..n)
                .map(|i| (sobol.uniform(i, dim) * n as f64).fract())
                .collect();
            let mean = offsets.iter().sum::<f64>() / n as f64;
            assert!(
                (mean - 0.5).abs() < 4.0 / (12.0 * n as f64).sqrt(),
                "{mean}"
            );
            let mut cells: Vec<u64> = offsets.iter().map(|o| (o * 64.0) as u64).collect();
            cells.sort_unstable();
            cells.dedup();
            assert_eq!(cells.len(), 64, "dimension {dim}");
        }
    }

    #[test]
    fn scrambles_differ_by_key_and_repeat_for_the_same_key() {
        let (a, b) = (Sobol::new(keys(1)), Sobol::new(keys(2)));
        let same = Sobol::new(keys(1));
        for dim in [0, 5, 45] {
            let differ = (0..256).filter(|&i| a.uniform(i, dim) != b.uniform(i, dim));
            assert_eq!(differ.count(), 256, "dimension {dim}");
            assert!((0..256).all(|i| a.uniform(i, dim) == same.uniform(i, dim)));
        }
    }

    /// The scramble is a bijection of the 32 digits: distinct Sobol points stay distinct.
    #[test]
    fn owen_scramble_is_a_bijection_on_its_digits() {
        let key = 0x1234_5678_9abc_def0;
        let mut out: Vec<u64> = (0..1u32 << 16)
            .map(|x| owen52(x << 16, key) >> 36)
            .collect();
        out.sort_unstable();
        out.dedup();
        assert_eq!(out.len(), 1 << 16);
    }
}
