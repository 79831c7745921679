//! The statistics of one (model, output) of the summary: moments, extremes, quantiles and
//! their order-statistic intervals, and the probability of exceeding a limit with its Wilson
//! interval. Pure numbers: the reading and the writing are the summary's other modules.

use splash_stats::{order_statistic_ranks, wilson_interval};
use statrs::statistics::{Data, OrderStatistics, Statistics};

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
    /// Statistics of `v` (non-empty; sorted in place).
    pub(super) fn of(v: &mut [f64], limit: Option<f64>) -> Stats {
        let n = v.len();
        let mean = v.iter().mean();
        let std = (n >= 2).then(|| v.iter().std_dev());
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
        // One sort serves the intervals' order statistics (x_(l) is v[l - 1]); n log n, where
        // a selection per rank would be 8 linear passes, and it keeps the code obvious.
        v.sort_unstable_by(f64::total_cmp);
        let quantile_cis = TAUS.map(|tau| {
            order_statistic_ranks(n, tau, LEVEL)
                .expect("quantile and level in (0, 1)")
                .map(|(l, u)| (v[l - 1], v[u - 1]))
        });
        let mut data = Data::new(v);
        let quantiles = TAUS.map(|tau| data.quantile(tau));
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
