//! The statistics of one (model, output) of the summary: moments, extremes, quantiles and
//! their order-statistic intervals, and the probability of exceeding a limit with its Wilson
//! interval. Pure numbers: the reading and the writing are the summary's other modules.

use splash_stats::{order_statistic_ranks, wilson_interval};
use statrs::statistics::{Accumulate, Data, OnlineMoments, OrderStatistics, Statistics};

/// Confidence level of every interval of the summary.
const LEVEL: f64 = 0.95;

/// The quantiles reported, in column order (`p05`, `p50`, `p95`, `p99`).
const TAUS: [f64; 4] = [0.05, 0.50, 0.95, 0.99];

/// Statistics of one (model, output).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Stats {
    pub(super) n: u64,
    pub(super) mean: f64,
    pub(super) std: Option<f64>,
    pub(super) min: f64,
    pub(super) max: f64,
    /// p05, p50, p95, p99.
    pub(super) quantiles: [f64; 4],
    /// Their 95 % confidence intervals, where n is large enough.
    pub(super) quantile_cis: [Option<(f64, f64)>; 4],
    pub(super) exceedance: Option<Exceedance>,
}

/// P(value > limit) with its 95 % Wilson interval.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Exceedance {
    pub(super) limit: f64,
    pub(super) p: f64,
    pub(super) lo: f64,
    pub(super) hi: f64,
}

impl Stats {
    /// Statistics of `v` (non-empty; reordered in place).
    pub(super) fn of(v: &mut [f64], limit: Option<f64>) -> Stats {
        let n = v.len();
        // statrs' `mean` and `std_dev` are each this fold; one pass gives both, bit for bit.
        let moments = v
            .iter()
            .fold(OnlineMoments::<2>::default(), |m, &x| m.push(x));
        let mean = moments.mean().unwrap_or(f64::NAN);
        let std = (n >= 2).then(|| moments.std_dev().unwrap_or(f64::NAN));
        let min = Statistics::min(v.iter());
        let max = Statistics::max(v.iter());
        let exceedance = limit.map(|limit| {
            let k = v.iter().filter(|&&x| x > limit).count();
            let (lo, hi) = wilson_interval(k as u64, n as u64, LEVEL)
                .expect("n > 0, k <= n and a valid level");
            Exceedance {
                limit,
                p: k as f64 / n as f64,
                lo,
                hi,
            }
        });
        let ranks = TAUS
            .map(|tau| order_statistic_ranks(n, tau, LEVEL).expect("quantile and level in (0, 1)"));
        let (quantiles, quantile_cis) = if v.iter().any(|x| x.is_nan()) {
            // A NaN (which no model should produce) sorts above +inf for the intervals; the
            // quantiles are statrs' own on the sorted values.
            v.sort_unstable_by(f64::total_cmp);
            let cis = ranks.map(|r| r.map(|(l, u)| (v[l - 1], v[u - 1])));
            let mut data = Data::new(v);
            (TAUS.map(|tau| data.quantile(tau)), cis)
        } else {
            // Only a few order statistics are read (x_(l) is the sorted column's v[l - 1]):
            // they are found without sorting the column, and are its own values, so every
            // number is the sort's.
            let mut wanted: Vec<usize> = ranks
                .iter()
                .flatten()
                .flat_map(|&(l, u)| [l - 1, u - 1])
                .chain(TAUS.iter().flat_map(|&tau| quantile_ranks(n, tau)))
                .collect();
            wanted.sort_unstable();
            wanted.dedup();
            let found = order_statistics(v, &wanted);
            let at = |rank: usize| found[wanted.binary_search(&rank).expect("a wanted rank")];
            let cis = ranks.map(|r| r.map(|(l, u)| (at(l - 1), at(u - 1))));
            (TAUS.map(|tau| quantile(&at, n, tau, min, max)), cis)
        };
        Stats {
            n: n as u64,
            mean,
            std,
            min,
            max,
            quantiles,
            quantile_cis,
            exceedance,
        }
    }
}

/// statrs' `OrderStatistics::quantile` (Hyndman & Fan's definition 8), its arithmetic as it
/// is, on the order statistics `at(rank)` of a column of `n` values (0-based ranks, those of
/// [`quantile_ranks`]).
fn quantile(at: &impl Fn(usize) -> f64, n: usize, tau: f64, min: f64, max: f64) -> f64 {
    let h = (n as f64 + 1.0 / 3.0) * tau + 1.0 / 3.0;
    let hf = h as i64;
    if hf <= 0 || tau == 0.0 {
        return min;
    }
    if hf >= n as i64 || tau == 1.0 {
        return max;
    }
    let (a, b) = (at(hf as usize - 1), at(hf as usize));
    a + (h - hf as f64) * (b - a)
}

/// The 0-based ranks `quantile` reads at tau.
fn quantile_ranks(n: usize, tau: f64) -> Vec<usize> {
    let hf = ((n as f64 + 1.0 / 3.0) * tau + 1.0 / 3.0) as i64;
    if hf <= 0 || hf >= n as i64 {
        Vec::new()
    } else {
        vec![hf as usize - 1, hf as usize]
    }
}

/// Buckets of [`order_statistics`]' one counting pass: 256 KiB of counts, within L2.
const BUCKETS: usize = 1 << 16;

/// The order statistics of `v` at the 0-based `ranks` (increasing, distinct, below its
/// length), in the total order of `f64::total_cmp`: what `v` sorted holds there.
///
/// The values' order keys (their bits, made monotone) are counted into [`BUCKETS`] equal
/// ranges between the smallest and the largest key; the counts say which buckets hold the
/// ranks, and only those buckets' values are gathered and sorted. Three linear passes, where
/// selecting each rank in turn partitions the column a few times over; a column whose values
/// crowd into the wanted buckets (a few distinct values, one outlier stretching the range)
/// is selected instead.
fn order_statistics(v: &mut [f64], ranks: &[usize]) -> Vec<f64> {
    let n = v.len();
    if ranks.is_empty() {
        return Vec::new();
    }
    if n < 4 * BUCKETS || u32::try_from(n).is_err() {
        return select_ranks(v, ranks);
    }
    let key = |x: f64| {
        let u = x.to_bits();
        if u >> 63 == 1 { !u } else { u | 1 << 63 }
    };
    let (lo, hi) = v.iter().fold((u64::MAX, 0), |(lo, hi), &x| {
        let k = key(x);
        (lo.min(k), hi.max(k))
    });
    let shift = (u64::BITS - (hi - lo).leading_zeros()).saturating_sub(BUCKETS.trailing_zeros());
    let bucket = |x: f64| ((key(x) - lo) >> shift) as usize;
    let mut counts = vec![0u32; BUCKETS];
    for &x in v.iter() {
        counts[bucket(x)] += 1;
    }
    // Each rank's bucket and its rank among that bucket's values.
    let mut at = Vec::with_capacity(ranks.len());
    let (mut b, mut before) = (0usize, 0usize);
    for &r in ranks {
        while before + counts[b] as usize <= r {
            before += counts[b] as usize;
            b += 1;
        }
        at.push((b, r - before));
    }
    // The wanted buckets' values, bucket after bucket: `slot[b]` is where bucket b's go.
    let mut slot = vec![u32::MAX; BUCKETS];
    let mut gathered = 0usize;
    for &(b, _) in &at {
        if slot[b] == u32::MAX {
            slot[b] = gathered as u32;
            gathered += counts[b] as usize;
        }
    }
    if gathered > n / 8 {
        return select_ranks(v, ranks);
    }
    let mut fill: Vec<u32> = slot.clone();
    let mut values = vec![0.0f64; gathered];
    for &x in v.iter() {
        let b = bucket(x);
        if slot[b] != u32::MAX {
            values[fill[b] as usize] = x;
            fill[b] += 1;
        }
    }
    // Ranks are increasing, so the ranks of one bucket come together: it is sorted once.
    let mut last = usize::MAX;
    at.iter()
        .map(|&(b, k)| {
            let start = slot[b] as usize;
            let mine = &mut values[start..start + counts[b] as usize];
            if b != last {
                mine.sort_unstable_by(f64::total_cmp);
                last = b;
            }
            mine[k]
        })
        .collect()
}

/// [`order_statistics`] by selection: each rank of `ranks` (increasing) put in place in turn,
/// a selection at the middle rank splitting the column and each side done alike.
fn select_ranks(v: &mut [f64], ranks: &[usize]) -> Vec<f64> {
    fn place(v: &mut [f64], ranks: &[usize]) {
        if ranks.is_empty() {
            return;
        }
        let mid = ranks.len() / 2;
        let r = ranks[mid];
        v.select_nth_unstable_by(r, f64::total_cmp);
        let (left, right) = v.split_at_mut(r);
        place(left, &ranks[..mid]);
        let shifted: Vec<usize> = ranks[mid + 1..].iter().map(|&k| k - r - 1).collect();
        place(&mut right[1..], &shifted);
    }
    place(v, ranks);
    ranks.iter().map(|&r| v[r]).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The selected statistics are the sort's, bit for bit: on columns with ties, on the
    /// small sizes where the ranks run out, and on columns long enough to be counted into
    /// buckets, with negatives, signed zeros, infinities, a few distinct values (every rank
    /// in one bucket) and an outlier that stretches the buckets' range.
    #[test]
    fn selection_gives_the_sorts_numbers() {
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut next = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut columns: Vec<Vec<f64>> = Vec::new();
        for n in [1usize, 2, 5, 6, 71, 72, 367, 368, 1000, 10_007] {
            columns.push(
                (0..n)
                    .map(|i| if i % 7 == 0 { 0.5 } else { next() })
                    .collect(),
            );
        }
        let long = 4 * BUCKETS + 3;
        columns.push((0..long).map(|_| 40.0 + 140.0 * next()).collect());
        columns.push(
            (0..long)
                .map(|i| match i % 11 {
                    0 => 0.0,
                    1 => -0.0,
                    2 => f64::INFINITY,
                    3 => f64::NEG_INFINITY,
                    _ => 1e3 * (next() - 0.5),
                })
                .collect(),
        );
        columns.push((0..long).map(|i| (i % 3) as f64).collect());
        columns.push(
            (0..long)
                .map(|i| if i == 17 { 1e300 } else { next() })
                .collect(),
        );
        for col in columns {
            let n = col.len();
            let fast = Stats::of(&mut col.clone(), Some(0.5));
            let mut sorted = col.clone();
            sorted.sort_unstable_by(f64::total_cmp);
            let mut data = Data::new(sorted.clone());
            let quantiles = TAUS.map(|tau| data.quantile(tau));
            let cis = TAUS.map(|tau| {
                order_statistic_ranks(n, tau, LEVEL)
                    .unwrap()
                    .map(|(l, u)| (sorted[l - 1], sorted[u - 1]))
            });
            assert_eq!(
                fast.quantiles.map(f64::to_bits),
                quantiles.map(f64::to_bits),
                "n = {n}"
            );
            let bits =
                |c: [Option<(f64, f64)>; 4]| c.map(|c| c.map(|(a, b)| (a.to_bits(), b.to_bits())));
            assert_eq!(bits(fast.quantile_cis), bits(cis), "n = {n}");
            // Every rank at once, against the sort, on the counted path and on selection.
            let ranks: Vec<usize> = (0..n).step_by(n / 50 + 1).collect();
            let want: Vec<u64> = ranks.iter().map(|&r| sorted[r].to_bits()).collect();
            let got = order_statistics(&mut col.clone(), &ranks);
            assert_eq!(
                got.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
                want,
                "n = {n}"
            );
            let got = select_ranks(&mut col.clone(), &ranks);
            assert_eq!(
                got.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
                want,
                "n = {n}"
            );
            // statrs' moments, each its own pass.
            assert_eq!(fast.mean.to_bits(), col.iter().mean().to_bits(), "n = {n}");
            if n >= 2 {
                assert_eq!(fast.std.unwrap().to_bits(), col.iter().std_dev().to_bits());
            }
        }
    }
}
