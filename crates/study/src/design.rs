//! Design expansion: the values design point i takes, as a pure function of (study, i), in
//! O(1) memory except for the one design that needs a table (an optimised Latin hypercube),
//! so that any thread can compute any point in any order.
//!
//! - grid: i in mixed radix over the level counts, the first slot slowest (nested loops).
//! - lhs and mc: uniforms addressed by (seed, i, slot) in a counter-based generator — ChaCha8
//!   keyed by the seed's 8 little-endian bytes (zero-padded to 32), stream i, word pair
//!   (2d, 2d+1) for slot d — so a point's draws never depend on which points came before.
//!   Latin-hypercube strata come from a keyed bijection of [0, N) per slot, evaluated at i
//!   by cycle-walking instead of being stored as a shuffled table. A batched hypercube
//!   (`batch = B`) is one such hypercube of B points per batch, keyed by (seed, batch); an
//!   optimised one (`optimise = "phi-p"`) is a table of strata built once, on first use, from
//!   the same permutations by `crate::optimise`.
//! - sobol and saltelli: `crate::sobol`'s scrambled Sobol points, laid out for saltelli as
//!   `crate::saltelli` says.
//! - correlation: the uniforms of lhs, mc and sobol pass through `crate::copula`.
//! - list: row i of the file.
//!
//! Only mc, sobol, saltelli and batched lhs have the prefix property that lets a study grow:
//! the first points of a larger design are those of a smaller one.

use std::fmt;
use std::sync::{Arc, OnceLock};

use rand::{Rng, RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use splash_core::Case;

use crate::copula::Copula;
use crate::optimise;
use splash_core::{Input, N_INPUTS};

use crate::params::{Levels, Varied};
use crate::saltelli::{self, SaltelliLayout};
use crate::sobol::{Sobol, mix};

/// The largest f64 below 1: where `(stratum + jitter) / N` rounds up to 1, it is pulled back
/// so every uniform stays in (0, 1) and the inverse CDFs stay finite.
const BELOW_ONE: f64 = 1.0 - f64::EPSILON / 2.0;

/// The ChaCha stream that holds the permutation keys; point streams are the point indices,
/// which never reach it (n_points <= 1e10).
const KEY_STREAM: u64 = u64::MAX;

/// The ChaCha stream whose word d is the Owen-scramble key of Sobol dimension d.
const SOBOL_STREAM: u64 = u64::MAX - 1;

/// The ChaCha streams of the optimiser, one per batch: this tag with the batch index (below
/// 1e10 < 2^34) in the low bits, above every point stream and below the two key streams.
const OPTIMISE_STREAMS: u64 = 0xFFFF_0000_0000_0000;

// A saltelli design over every slot reads two Sobol dimensions per slot.
const _: () = assert!(crate::sobol::DIMS >= 2 * N_INPUTS);

/// The word of an input's uniform in a point's draws, and of its permutation key: the input
/// table's `draw`, which never changes, so a new input moves no existing design.
fn draw(input: Input) -> usize {
    input.spec().draw as usize
}

/// Mixing rounds of the permutation. One round already passes the correlation test below;
/// four cost a few nanoseconds and leave margin against structure a pairwise correlation
/// cannot see.
const ROUNDS: usize = 4;

/// How the points of a study are laid out.
#[derive(Clone, Debug)]
pub(crate) enum Design {
    Grid {
        n: u64,
        dims: Vec<(Input, Levels)>,
    },
    Random(Random),
    List {
        n: u64,
        columns: Vec<Input>,
        rows: Vec<f64>,
    },
}

/// A design drawn from uniforms: lhs, mc, sobol or saltelli.
#[derive(Clone, Debug)]
pub(crate) struct Random {
    /// Design points.
    n: u64,
    /// `design.samples`: n, or for saltelli the base samples N of its N (d + 2) points.
    samples: u64,
    method: Method,
    stream: Stream,
    dims: Vec<(Input, Varied)>,
    copula: Option<Copula>,
}

/// What a random design is asked for, as `[design]` gives it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Kind {
    Lhs { batch: Option<u64>, optimise: bool },
    Mc,
    Sobol,
    Saltelli,
}

#[derive(Clone, Debug)]
enum Method {
    Lhs(Lhs),
    Mc,
    Sobol(Sobol),
    /// Over 2d Sobol dimensions: A in the first d, B in the next d.
    Saltelli(Sobol),
}

#[derive(Clone, Debug)]
struct Lhs {
    /// Points per hypercube: the batch, or n for an unbatched design.
    size: u64,
    batched: bool,
    /// The permutation keys of each design dimension (its slot's keys, so that a slot's
    /// strata do not depend on which other slots vary).
    keys: Vec<[u64; ROUNDS]>,
    /// Strata of an optimised design, n rows of d, built on first use.
    table: Option<Arc<Table>>,
}

/// An optimised design's strata. Built at the first `point` rather than at parse time so that
/// `splash check` stays instant; every clone of the study shares the one table.
#[derive(Default)]
struct Table(OnceLock<Vec<u32>>);

impl fmt::Debug for Table {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.0.get() {
            Some(t) => write!(f, "Table({} strata)", t.len()),
            None => f.write_str("Table(not built)"),
        }
    }
}

impl Design {
    /// A full factorial design, or `None` if it has more than `max` points.
    pub fn grid(dims: Vec<(Input, Levels)>, max: u64) -> Option<Design> {
        let n = dims.iter().try_fold(1u64, |n, (_, levels)| {
            n.checked_mul(levels.len()).filter(|&n| n <= max)
        })?;
        Some(Design::Grid { n, dims })
    }

    /// A random design of `samples` (the caller has checked them against the kind's limits:
    /// batch divides samples, an optimised one within `optimise::MAX_SAMPLES`, Sobol indices
    /// below 2^32, saltelli's N (d + 2) points within the study limit, and its inputs
    /// continuous).
    pub fn random(
        kind: Kind,
        seed: u64,
        samples: u64,
        dims: Vec<(Input, Varied)>,
        copula: Option<Copula>,
    ) -> Design {
        let stream = Stream::new(seed);
        let d = dims.len();
        let sobol = |count: usize| Sobol::new(stream.words(SOBOL_STREAM, count));
        let (n, method) = match kind {
            Kind::Lhs { batch, optimise } => (
                samples,
                Method::Lhs(Lhs {
                    size: batch.unwrap_or(samples),
                    batched: batch.is_some(),
                    keys: {
                        let keys = stream.permutation_keys();
                        dims.iter().map(|(slot, _)| keys[draw(*slot)]).collect()
                    },
                    table: optimise.then(Default::default),
                }),
            ),
            Kind::Mc => (samples, Method::Mc),
            Kind::Sobol => (samples, Method::Sobol(sobol(d))),
            Kind::Saltelli => (samples * (d as u64 + 2), Method::Saltelli(sobol(2 * d))),
        };
        Design::Random(Random {
            n,
            samples,
            method,
            stream,
            dims,
            copula,
        })
    }

    /// `rows` holds `columns.len()` values per point, row after row.
    pub fn list(columns: Vec<Input>, rows: Vec<f64>) -> Design {
        let n = (rows.len() / columns.len().max(1)) as u64;
        Design::List { n, columns, rows }
    }

    pub fn kind(&self) -> &'static str {
        match self {
            Design::Grid { .. } => "grid",
            Design::Random(r) => match r.method {
                Method::Lhs(_) => "lhs",
                Method::Mc => "mc",
                Method::Sobol(_) => "sobol",
                Method::Saltelli(_) => "saltelli",
            },
            Design::List { .. } => "list",
        }
    }

    pub fn n_points(&self) -> u64 {
        match self {
            Design::Grid { n, .. } | Design::List { n, .. } => *n,
            Design::Random(r) => r.n,
        }
    }

    /// `design.samples` of a random design.
    pub fn samples(&self) -> Option<u64> {
        match self {
            Design::Random(r) => Some(r.samples),
            _ => None,
        }
    }

    /// Whether a design with other `samples` keeps this one's points as its first ones.
    pub fn extendable(&self) -> bool {
        match self {
            Design::Random(r) => match &r.method {
                Method::Lhs(lhs) => lhs.batched,
                Method::Mc | Method::Sobol(_) | Method::Saltelli(_) => true,
            },
            _ => false,
        }
    }

    /// The samples to add that keep the design balanced: see `Study::increment`.
    pub fn increment(&self) -> Option<u64> {
        let Design::Random(r) = self else {
            return None;
        };
        match &r.method {
            Method::Lhs(lhs) => lhs.batched.then_some(lhs.size),
            Method::Mc => Some(1),
            Method::Sobol(_) | Method::Saltelli(_) => {
                let next = r.samples.checked_next_power_of_two()?;
                Some(if next == r.samples {
                    next
                } else {
                    next - r.samples
                })
            }
        }
    }

    pub fn saltelli(&self) -> Option<SaltelliLayout> {
        match self {
            Design::Random(Random {
                method: Method::Saltelli(_),
                samples,
                dims,
                ..
            }) => Some(SaltelliLayout {
                base: *samples,
                columns: dims.iter().map(|d| d.0.column()).collect(),
            }),
            _ => None,
        }
    }

    /// How the random design's uniforms are addressed, for the output metadata (so that a
    /// point can be recomputed elsewhere).
    pub fn rng_description(&self) -> Option<String> {
        let Design::Random(r) = self else {
            return None;
        };
        let order = Input::ALL.map(|s| s.key()).join(", ");
        let chacha = format!(
            "ChaCha8 keyed by the seed (8 bytes little-endian, zero-padded to 32); stream = point index; \
             u64 word pair (2d, 2d+1) -> uniform of input d in the order {order}"
        );
        let sobol = "Sobol points in natural order, 32 bits, Joe-Kuo new-joe-kuo-6.21201 direction numbers; \
                     nested uniform (Owen) scramble keyed by (seed, dimension): key of dimension d = u64 word d \
                     of ChaCha8 stream 2^64-2, digit k flipped by the top bit of MurmurHash3 fmix64(key ^ node), \
                     node = (the k digits above it) | 1 << k; digits 33-52 = fmix64(key ^ (x | 1 << 32)) >> 44; \
                     uniform = (52 bits + 0.5) / 2^52; dimension = position of the input among the varied inputs";
        let mut text = match &r.method {
            Method::Mc => chacha,
            Method::Lhs(lhs) => {
                let mut t = format!(
                    "{chacha}; the jitter within the stratum is that uniform; strata from keyed permutations of [0, {}) (cycle-walking)",
                    lhs.size
                );
                if lhs.batched {
                    t.push_str(&format!(
                        ", one hypercube per batch of {} points, keyed by (seed, batch)",
                        lhs.size
                    ));
                }
                if lhs.table.is_some() {
                    t.push_str(&format!(
                        ", then optimised for phi_p (p = {}) by column swaps drawn from ChaCha8 stream 0xFFFF << 48 | batch",
                        optimise::P
                    ));
                }
                t
            }
            Method::Sobol(_) => sobol.to_owned(),
            Method::Saltelli(_) => format!(
                "{sobol}; point p = j (d + 2) + b of base sample j: A = dimensions 0..d, B = d..2d, block b = 0 A, 1 B, 2 + k A with input k from B"
            ),
        };
        if r.copula.is_some() {
            text.push_str(
                "; correlated inputs: z = Phi^-1(u), z' = L z (L the Cholesky factor of design.correlation.matrix), value = quantile at Phi(z')",
            );
        }
        Some(text)
    }

    /// The interval `slot` takes over the design: `Ok(None)` when the design does not vary it,
    /// `Err(dist name)` when it follows an unbounded distribution.
    pub fn support(&self, slot: Input) -> Result<Option<(f64, f64)>, &'static str> {
        match self {
            Design::Grid { dims, .. } => {
                Ok(dims.iter().find(|d| d.0 == slot).map(|d| d.1.bounds()))
            }
            Design::Random(r) => r
                .dims
                .iter()
                .find(|d| d.0 == slot)
                .map(|d| {
                    d.1.support().ok_or(match &d.1 {
                        Varied::Dist(d) => d.name(),
                        _ => "distribution",
                    })
                })
                .transpose(),
            Design::List { columns, rows, .. } => {
                Ok(columns.iter().position(|c| *c == slot).map(|k| {
                    rows.iter()
                        .skip(k)
                        .step_by(columns.len())
                        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                            (a.min(v), b.max(v))
                        })
                }))
            }
        }
    }

    /// Write point `index`'s varied values into `case`; `index < n_points()`.
    pub fn apply(&self, index: u64, case: &mut Case) {
        match self {
            Design::Grid { dims, .. } => {
                let mut rest = index;
                for (slot, levels) in dims.iter().rev() {
                    slot.set(case, levels.get(rest % levels.len()));
                    rest /= levels.len();
                }
            }
            Design::Random(r) => r.apply(index, case),
            Design::List { columns, rows, .. } => {
                let width = columns.len();
                let row = &rows[index as usize * width..][..width];
                for (slot, value) in columns.iter().zip(row) {
                    slot.set(case, *value);
                }
            }
        }
    }
}

impl Random {
    fn apply(&self, index: u64, case: &mut Case) {
        let d = self.dims.len();
        let mut u = [0.0; N_INPUTS];
        self.uniforms(index, &mut u[..d]);
        let mut z = [0.0; N_INPUTS];
        if let Some(copula) = &self.copula {
            copula.scores(&u[..d], &mut z[..d]);
        }
        for (pos, (slot, varied)) in self.dims.iter().enumerate() {
            let value = match &self.copula {
                Some(c) if c.is_member(pos) => varied.at_score(z[pos]),
                _ => varied.at(u[pos]),
            };
            slot.set(case, value);
        }
    }

    /// Point `index`'s uniform in (0, 1) for each design dimension.
    fn uniforms(&self, index: u64, u: &mut [f64]) {
        match &self.method {
            Method::Mc => {
                let w = self.stream.uniforms(index);
                for (x, (slot, _)) in u.iter_mut().zip(&self.dims) {
                    *x = w[draw(*slot)];
                }
            }
            Method::Lhs(lhs) => {
                let jitter = self.stream.uniforms(index);
                let (batch, j) = (index / lhs.size, index % lhs.size);
                let table = lhs.table.as_ref().map(|t| {
                    let strata = t.0.get_or_init(|| self.optimised_strata(lhs));
                    &strata[index as usize * self.dims.len()..][..self.dims.len()]
                });
                for (pos, (x, (slot, _))) in u.iter_mut().zip(&self.dims).enumerate() {
                    let stratum = match table {
                        Some(row) => u64::from(row[pos]),
                        None => lhs.permutation(batch, pos).apply(j),
                    };
                    let value = (stratum as f64 + jitter[draw(*slot)]) / lhs.size as f64;
                    *x = value.min(BELOW_ONE);
                }
            }
            Method::Sobol(s) => {
                for (dim, x) in u.iter_mut().enumerate() {
                    *x = s.uniform(index, dim);
                }
            }
            Method::Saltelli(s) => {
                let d = self.dims.len();
                let (j, block) = saltelli::locate(index, d);
                for (k, x) in u.iter_mut().enumerate() {
                    *x = s.uniform(j, saltelli::sobol_dimension(block, k, d));
                }
            }
        }
    }

    /// The strata of an optimised hypercube: each batch (or the whole design) starts from the
    /// plain hypercube of the same seed and is optimised with its own generator, so a batch's
    /// table does not depend on how many batches follow it.
    fn optimised_strata(&self, lhs: &Lhs) -> Vec<u32> {
        let d = self.dims.len();
        let size = lhs.size as usize;
        let mut strata = vec![0u32; self.n as usize * d];
        for (batch, block) in strata.chunks_exact_mut(size * d.max(1)).enumerate() {
            let batch = batch as u64;
            for pos in 0..d {
                let perm = lhs.permutation(batch, pos);
                for (j, row) in block.chunks_exact_mut(d).enumerate() {
                    // Strata are below samples <= optimise::MAX_SAMPLES, so they fit.
                    row[pos] = perm.apply(j as u64) as u32;
                }
            }
            let mut rng = self.stream.rng(OPTIMISE_STREAMS | batch);
            optimise::optimise(block, d, &mut rng);
        }
        strata
    }
}

impl Lhs {
    /// The permutation of design dimension `pos`'s strata in hypercube `batch`: its slot's
    /// keys for an unbatched design (so its points are those of an lhs study before batches
    /// existed), the keys mixed with the batch index for a batched one.
    fn permutation(&self, batch: u64, pos: usize) -> Permutation {
        let keys = self.keys[pos];
        if self.batched {
            let salt = mix(batch.wrapping_add(0x9E37_79B9_7F4A_7C15));
            Permutation::new(self.size, keys.map(|k| mix(k ^ salt)))
        } else {
            Permutation::new(self.size, keys)
        }
    }
}

/// The study's random numbers: ChaCha8 keyed by the seed.
#[derive(Clone, Debug)]
pub(crate) struct Stream {
    key: [u8; 32],
}

impl Stream {
    fn new(seed: u64) -> Stream {
        let mut key = [0u8; 32];
        key[..8].copy_from_slice(&seed.to_le_bytes());
        Stream { key }
    }

    /// Point `index`'s uniform of every input, by its draw, each in (0, 1). One ChaCha8
    /// refill (four blocks, 64 words) covers the two words of each of up to 32 inputs.
    fn uniforms(&self, index: u64) -> [f64; N_INPUTS] {
        let mut rng = ChaCha8Rng::from_seed(self.key);
        rng.set_stream(index);
        // The words in one copy out of the generator's buffer: the next_u64 sequence, word
        // for word (two little-endian u32 outputs each).
        let mut words = [0u64; N_INPUTS];
        rng.fill(&mut words[..]);
        words.map(open01)
    }

    fn permutation_keys(&self) -> [[u64; ROUNDS]; N_INPUTS] {
        let mut rng = self.rng(KEY_STREAM);
        let mut keys = [[0; ROUNDS]; N_INPUTS];
        for key in keys.iter_mut().flatten() {
            *key = rng.next_u64();
        }
        keys
    }

    /// The generator of one stream.
    fn rng(&self, stream: u64) -> ChaCha8Rng {
        let mut rng = ChaCha8Rng::from_seed(self.key);
        rng.set_stream(stream);
        rng
    }

    /// The first `count` words of `stream`.
    fn words(&self, stream: u64, count: usize) -> Vec<u64> {
        let mut rng = self.rng(stream);
        (0..count).map(|_| rng.next_u64()).collect()
    }
}

/// The top 52 bits as the midpoint of one of 2^52 equal cells of (0, 1): never 0, never 1.
fn open01(bits: u64) -> f64 {
    ((bits >> 12) as f64 + 0.5) * (1.0 / (1u64 << 52) as f64)
}

/// A keyed pseudo-random permutation of [0, n).
///
/// `mix` is a bijection of the k-bit integers [0, 2^k), 2^k the next power of two >= n: each
/// step is one on its own (xor with a key, multiplication by an odd number mod 2^k, and
/// x ^= x >> s). Walking the cycle from i < n until it lands below n again (cycle-walking)
/// restricts it to a bijection of [0, n); as 2^k < 2n, that takes under two steps on average.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Permutation {
    n: u64,
    mask: u64,
    shift: u32,
    keys: [u64; ROUNDS],
}

impl Permutation {
    fn new(n: u64, keys: [u64; ROUNDS]) -> Permutation {
        let mask = n.max(1).next_power_of_two() - 1;
        let shift = (mask.count_ones() / 2).max(1);
        Permutation {
            n,
            mask,
            shift,
            keys,
        }
    }

    fn apply(&self, i: u64) -> u64 {
        debug_assert!(i < self.n, "cycle-walking from outside [0, n) need not end");
        let mut x = i;
        loop {
            x = self.mix(x);
            if x < self.n {
                return x;
            }
        }
    }

    fn mix(&self, mut x: u64) -> u64 {
        for key in self.keys {
            x = (x ^ key) & self.mask;
            x = x.wrapping_mul(key | 1) & self.mask;
            x ^= x >> self.shift;
            x = x.wrapping_mul(0x9E37_79B9_7F4A_7C15) & self.mask;
            x ^= x >> self.shift;
        }
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use splash_core::Body;

    fn lhs(seed: u64, n: u64, dims: Vec<(Input, Varied)>) -> Design {
        let kind = Kind::Lhs {
            batch: None,
            optimise: false,
        };
        Design::random(kind, seed, n, dims, None)
    }

    fn mc(seed: u64, n: u64, dims: Vec<(Input, Varied)>) -> Design {
        Design::random(Kind::Mc, seed, n, dims, None)
    }

    fn unit_dims(slots: &[Input]) -> Vec<(Input, Varied)> {
        slots
            .iter()
            .map(|&s| (s, Varied::Range { min: 0.0, max: 1.0 }))
            .collect()
    }

    fn get(case: &Case, slot: Input) -> f64 {
        case.get(slot).unwrap()
    }

    const SLOTS: [Input; 4] = [
        Input::Velocity,
        Input::Damping,
        Input::VmConstant,
        Input::WaterDensity,
    ];

    fn points(design: &Design) -> Vec<Vec<f64>> {
        points_of(design, &SLOTS)
    }

    /// The values of `slots` at every point of `design`.
    fn points_of(design: &Design, slots: &[Input]) -> Vec<Vec<f64>> {
        (0..design.n_points())
            .map(|i| {
                let mut case = Case::new(Body::Sphere { radius_m: 1.0 }, 0.0);
                design.apply(i, &mut case);
                slots.iter().map(|&s| get(&case, s)).collect()
            })
            .collect()
    }

    #[test]
    fn permutation_is_a_bijection() {
        let keys = Stream::new(3).permutation_keys()[0];
        for n in [1u64, 2, 3, 5, 7, 8, 9, 100, 1000, 1025] {
            let p = Permutation::new(n, keys);
            let mut seen = vec![false; n as usize];
            for i in 0..n {
                let j = p.apply(i);
                assert!(j < n && !seen[j as usize], "n = {n}: {i} -> {j}");
                seen[j as usize] = true;
            }
        }
    }

    /// The defining property of a Latin hypercube: for N points, each dimension has exactly
    /// one point in each stratum [k/N, (k+1)/N).
    #[test]
    fn lhs_has_one_point_per_stratum_in_every_dimension() {
        for n in [1u64, 2, 7, 64, 1000, 1023] {
            let design = lhs(42, n, unit_dims(&SLOTS));
            let pts = points(&design);
            for d in 0..SLOTS.len() {
                let mut count = vec![0; n as usize];
                for p in &pts {
                    assert!(p[d] > 0.0 && p[d] < 1.0);
                    count[(p[d] * n as f64) as usize] += 1;
                }
                assert!(count.iter().all(|&c| c == 1), "n = {n}, dimension {d}");
            }
        }
    }

    fn correlation(x: &[f64], y: &[f64]) -> f64 {
        let n = x.len() as f64;
        let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
        let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
        let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
        let syy: f64 = y.iter().map(|b| (b - my).powi(2)).sum();
        sxy / (sxx * syy).sqrt()
    }

    /// Keyed permutations must look independent: neither tied to the point index nor to
    /// each other.
    #[test]
    fn lhs_dimensions_are_uncorrelated() {
        let n = 2000;
        let pts = points(&lhs(7, n, unit_dims(&SLOTS)));
        let col = |d: usize| pts.iter().map(|p| p[d]).collect::<Vec<_>>();
        let index: Vec<f64> = (0..n).map(|i| i as f64).collect();
        for a in 0..SLOTS.len() {
            assert!(correlation(&col(a), &index).abs() < 0.08);
            for b in a + 1..SLOTS.len() {
                assert!(
                    correlation(&col(a), &col(b)).abs() < 0.08,
                    "dimensions {a}, {b}"
                );
            }
        }
    }

    #[test]
    fn mc_draws_are_uniform_and_seeded() {
        let n = 4000;
        let pts = points(&mc(1, n, unit_dims(&SLOTS)));
        for d in 0..SLOTS.len() {
            let mean = pts.iter().map(|p| p[d]).sum::<f64>() / n as f64;
            assert!((mean - 0.5).abs() < 0.02, "dimension {d}: mean {mean}");
            assert!(pts.iter().all(|p| p[d] > 0.0 && p[d] < 1.0));
        }
        let other = points(&mc(2, n, unit_dims(&SLOTS)));
        assert!(
            pts.iter()
                .zip(&other)
                .all(|(a, b)| a.iter().zip(b).all(|(x, y)| x != y))
        );
        assert_eq!(pts, points(&mc(1, n, unit_dims(&SLOTS))));
    }

    /// A slot's draws depend on (seed, point, slot) only: adding another varied slot leaves
    /// them alone.
    #[test]
    fn mc_draws_do_not_shift_when_a_dimension_is_added() {
        let one = points(&mc(5, 100, unit_dims(&SLOTS[1..2])));
        let all = points(&mc(5, 100, unit_dims(&SLOTS)));
        assert!(one.iter().zip(&all).all(|(a, b)| a[1] == b[1]));
    }

    #[test]
    fn open01_never_reaches_the_ends() {
        assert!(open01(0) > 0.0);
        assert!(open01(u64::MAX) < 1.0);
    }

    #[test]
    fn grid_varies_the_last_slot_fastest() {
        let dims = vec![
            (Input::Velocity, Levels::List(vec![1.0, 2.0])),
            (
                Input::Damping,
                Levels::Steps {
                    min: 0.0,
                    max: 0.2,
                    steps: 3,
                },
            ),
        ];
        let design = Design::grid(dims.clone(), 100).unwrap();
        assert_eq!(design.n_points(), 6);
        let pts = points(&design);
        let pairs: Vec<(f64, f64)> = pts.iter().map(|p| (p[0], p[1])).collect();
        assert_eq!(
            pairs,
            [
                (1.0, 0.0),
                (1.0, 0.1),
                (1.0, 0.2),
                (2.0, 0.0),
                (2.0, 0.1),
                (2.0, 0.2)
            ]
        );
        assert!(Design::grid(dims, 5).is_none());
    }

    /// The analytic inputs x1..x6: six unit-interval slots, x1..x8 being consecutive in
    /// `Input::ALL`.
    const XS: &[Input] = Input::ALL.split_at(Input::X1 as usize).1.split_at(6).0;

    #[test]
    fn xs_are_the_analytic_inputs() {
        assert!(XS.iter().enumerate().all(|(k, &s)| s == Input::x(k)));
    }

    fn design(kind: Kind, seed: u64, n: u64, slots: &[Input]) -> Design {
        Design::random(kind, seed, n, unit_dims(slots), None)
    }

    fn batched(batch: u64, optimise: bool) -> Kind {
        Kind::Lhs {
            batch: Some(batch),
            optimise,
        }
    }

    const OPTIMISED: Kind = Kind::Lhs {
        batch: None,
        optimise: true,
    };

    /// Whether the points, in blocks of `size`, have one point per stratum of width 1/size
    /// in every dimension.
    fn one_per_stratum(pts: &[Vec<f64>], size: usize) -> bool {
        pts.chunks(size).all(|block| {
            (0..block[0].len()).all(|d| {
                let mut count = vec![0; size];
                for p in block {
                    count[(p[d] * size as f64) as usize] += 1;
                }
                count.iter().all(|&c| c == 1)
            })
        })
    }

    /// Each batch of a batched hypercube is a Latin hypercube of its own: one point in each of
    /// its B strata, in every dimension.
    #[test]
    fn batched_lhs_is_a_hypercube_per_batch() {
        for (batch, optimise) in [(50, false), (64, false), (50, true)] {
            let pts = points_of(&design(batched(batch, optimise), 3, 5 * batch, XS), XS);
            assert!(one_per_stratum(&pts, batch as usize), "batch {batch}");
            assert!(!one_per_stratum(&pts, 5 * batch as usize));
        }
    }

    /// Growing a batched hypercube by whole batches keeps every earlier point: batch k is
    /// keyed by (seed, k) alone. The same holds for mc, sobol and saltelli, whose points are
    /// functions of their index.
    #[test]
    fn larger_designs_begin_with_the_smaller_ones() {
        let kinds = [
            batched(40, false),
            batched(40, true),
            Kind::Mc,
            Kind::Sobol,
            Kind::Saltelli,
        ];
        for kind in kinds {
            let small = design(kind, 8, 120, &XS[..3]);
            let large = design(kind, 8, 400, &XS[..3]);
            let (a, b) = (points_of(&small, &XS[..3]), points_of(&large, &XS[..3]));
            assert!(b.len() > a.len());
            assert_eq!(a[..], b[..a.len()], "{kind:?}");
            assert!(small.extendable() && large.extendable());
        }
        // Without batches a hypercube's strata are those of all N points: it cannot grow.
        let plain = |n| points_of(&lhs(8, n, unit_dims(&XS[..3])), &XS[..3]);
        assert_ne!(plain(120)[..], plain(400)[..120]);
        assert!(!lhs(8, 120, unit_dims(&XS[..3])).extendable());
    }

    /// Morris-Mitchell φ_p (p = 50) and the smallest distance, from the points themselves.
    fn phi_and_min_distance(pts: &[Vec<f64>]) -> (f64, f64) {
        let mut sum = 0.0;
        let mut min = f64::INFINITY;
        for (i, a) in pts.iter().enumerate() {
            for b in &pts[i + 1..] {
                let d = a
                    .iter()
                    .zip(b)
                    .map(|(x, y)| (x - y) * (x - y))
                    .sum::<f64>()
                    .sqrt();
                sum += d.powi(-optimise::P);
                min = min.min(d);
            }
        }
        (sum.powf(1.0 / f64::from(optimise::P)), min)
    }

    /// The optimised hypercube is still a Latin hypercube, and it fills space better than the
    /// plain hypercube it starts from (the same seed): lower φ_p, larger smallest distance.
    #[test]
    fn optimised_lhs_is_a_hypercube_with_better_phi_p() {
        for (n, slots) in [(200, &XS[..2]), (300, &XS[..4]), (100, XS)] {
            let opt = points_of(&design(OPTIMISED, 5, n, slots), slots);
            let plain = points_of(&lhs(5, n, unit_dims(slots)), slots);
            assert!(one_per_stratum(&opt, n as usize));
            let (phi_opt, min_opt) = phi_and_min_distance(&opt);
            let (phi_plain, min_plain) = phi_and_min_distance(&plain);
            assert!(
                phi_opt < 0.6 * phi_plain,
                "{n} x {}: φ_p {phi_opt} vs {phi_plain}",
                slots.len()
            );
            assert!(min_opt > 1.5 * min_plain, "{min_opt} vs {min_plain}");
        }
    }

    #[test]
    fn optimised_lhs_is_reproducible_and_seeded() {
        let pts = |seed| points_of(&design(OPTIMISED, seed, 150, &XS[..3]), &XS[..3]);
        assert_eq!(pts(1), pts(1));
        assert_ne!(pts(1), pts(2));
        // Clones share the table; the table is built once, whichever point asks first.
        let a = design(OPTIMISED, 1, 150, &XS[..3]);
        let b = a.clone();
        assert_eq!(points_of(&b, &XS[..3]), pts(1));
        let Design::Random(r) = &a else {
            unreachable!()
        };
        let Method::Lhs(l) = &r.method else {
            unreachable!()
        };
        assert!(l.table.as_ref().unwrap().0.get().is_some());
    }

    /// Hickernell's centred L2 discrepancy, squared: the mean-square difference between the
    /// points' share and the volume share of the boxes anchored at the cube's corners.
    fn centred_l2_discrepancy2(pts: &[Vec<f64>]) -> f64 {
        let n = pts.len() as f64;
        let d = pts[0].len() as i32;
        let single: f64 = pts
            .iter()
            .map(|p| {
                p.iter()
                    .map(|&x| {
                        let c = (x - 0.5).abs();
                        1.0 + 0.5 * c - 0.5 * c * c
                    })
                    .product::<f64>()
            })
            .sum();
        let mut double = 0.0;
        for a in pts {
            for b in pts {
                double += a
                    .iter()
                    .zip(b)
                    .map(|(&x, &y)| {
                        1.0 + 0.5 * (x - 0.5).abs() + 0.5 * (y - 0.5).abs() - 0.5 * (x - y).abs()
                    })
                    .product::<f64>();
            }
        }
        (13.0f64 / 12.0).powi(d) - 2.0 / n * single + double / (n * n)
    }

    /// At N = 2^10 in five dimensions the scrambled Sobol points are more uniform than a
    /// Latin hypercube: the centred L2 discrepancy, averaged over four seeds, is lower (the
    /// rate is ~(log N)^d / N against LHS's ~N^-1/2).
    #[test]
    fn sobol_discrepancy_is_below_lhs() {
        let slots = &XS[..5];
        let mean = |kind: Kind| {
            (0..4)
                .map(|seed| {
                    centred_l2_discrepancy2(&points_of(&design(kind, seed, 1024, slots), slots))
                })
                .sum::<f64>()
                / 4.0
        };
        let plain = Kind::Lhs {
            batch: None,
            optimise: false,
        };
        let (sobol, lhs) = (mean(Kind::Sobol).sqrt(), mean(plain).sqrt());
        assert!(sobol < 0.5 * lhs, "CD2 Sobol {sobol:.3e}, LHS {lhs:.3e}");
    }

    /// Sobol at N = 2^m: each input has one point in each of the 2^m intervals of width 2^-m.
    #[test]
    fn sobol_design_is_balanced_at_powers_of_two() {
        for m in [3, 8, 11] {
            let n = 1u64 << m;
            let pts = points_of(&design(Kind::Sobol, 21, n, XS), XS);
            assert!(one_per_stratum(&pts, n as usize), "m = {m}");
        }
    }

    #[test]
    fn sobol_scramble_is_seeded() {
        let pts = |seed| points_of(&design(Kind::Sobol, seed, 256, &XS[..3]), &XS[..3]);
        let (a, b) = (pts(4), pts(5));
        assert_eq!(a, pts(4));
        assert!(
            a.iter()
                .zip(&b)
                .all(|(p, q)| p.iter().zip(q).all(|(x, y)| x != y))
        );
    }

    /// The saltelli blocks are what their names say: A_j and B_j are the two halves of one
    /// 2d-dimensional Sobol point j, and AB_j^(k) equals A_j in every input but k, where it
    /// equals B_j. A is the sobol design of the same seed (the same scramble keys).
    #[test]
    fn saltelli_blocks_are_a_b_and_ab() {
        let slots = &XS[..4];
        let d = slots.len();
        let salt = design(Kind::Saltelli, 13, 64, slots);
        assert_eq!(salt.n_points(), 64 * (d as u64 + 2));
        let layout = salt.saltelli().unwrap();
        assert_eq!(layout.base, 64);
        assert_eq!(layout.columns, ["x1", "x2", "x3", "x4"]);
        let pts = points_of(&salt, slots);
        let sobol = points_of(&design(Kind::Sobol, 13, 64, slots), slots);
        let wide = points_of(&design(Kind::Sobol, 13, 64, XS), XS);
        use saltelli::SaltelliBlock::*;
        for j in 0..64u64 {
            let at = |block| &pts[layout.index(j, block) as usize];
            let (a, b) = (at(A), at(B));
            assert_eq!(a, &sobol[j as usize]);
            assert_eq!(a[..], wide[j as usize][..d]);
            assert!(a.iter().zip(b).all(|(x, y)| x != y));
            for k in 0..d {
                let ab = at(AB(k));
                for m in 0..d {
                    assert_eq!(
                        ab[m],
                        if m == k { b[m] } else { a[m] },
                        "j {j}, AB({k}), input {m}"
                    );
                }
            }
        }
        // A and B are balanced in every input (each 64 rows of a 2^6-point net).
        let rows = |block| {
            (0..64)
                .map(|j| pts[layout.index(j, block) as usize].clone())
                .collect::<Vec<_>>()
        };
        assert!(one_per_stratum(&rows(A), 64) && one_per_stratum(&rows(B), 64));
    }

    #[test]
    fn increments() {
        assert_eq!(design(Kind::Sobol, 0, 1000, XS).increment(), Some(24));
        assert_eq!(design(Kind::Sobol, 0, 1024, XS).increment(), Some(1024));
        assert_eq!(design(Kind::Saltelli, 0, 4096, XS).increment(), Some(4096));
        assert_eq!(design(Kind::Mc, 0, 10, XS).increment(), Some(1));
        assert_eq!(design(batched(25, false), 0, 100, XS).increment(), Some(25));
        assert_eq!(lhs(0, 100, unit_dims(XS)).increment(), None);
    }
}
