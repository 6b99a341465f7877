//! Runtime encodings: how a duration distribution becomes clock constraints.
//!
//! | distribution | [`RuntimeEncoding::Exact`] (default, for simulation) | [`RuntimeEncoding::Discretised`] (for symbolic analysis) |
//! |---|---|---|
//! | `uniform(a, b)` | invariant `t <= b`, exit guard `t >= a` (UPPAAL-SMC then draws the delay uniformly) | the same |
//! | `constant(c)` | invariant `t <= c`, exit guard `t >= c` | the same |
//! | `exponential(λ)` | exponential rate `λ / ticks` on the location, unguarded exit | the same |
//! | `normal`, `gamma`, `lognormal` | a sample `d` drawn on entry (`random_normal`, `random_gamma`, `exp(random_normal)`; negative normal samples become 0), invariant `t <= d`, exit guard `t >= d` | `k` windows between the 0.15 % and 99.85 % quantiles, chosen by a branchpoint with weights proportional to their probability mass (6 significant digits), each a uniform window |
//!
//! All bounds are in clock ticks (the system's time scale). Window bounds of
//! discretised distributions are rounded outward to whole ticks.

use serde::{Deserialize, Serialize};

use crate::decimal::Decimal;
use crate::model::Distribution;

/// How distributions other than uniform, constant and exponential are encoded.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum RuntimeEncoding {
    /// Draw exact samples into a `double` (simulation only).
    #[default]
    Exact,
    /// Split into this many weighted uniform windows (exact for symbolic analysis
    /// of the discretised model).
    Discretised {
        /// Number of windows, at least 1.
        windows: u32,
    },
}

/// A uniform window in ticks with a weight.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Window {
    pub lo: i64,
    pub hi: i64,
    pub weight: u64,
}

fn quantile(d: &Distribution, p: f64) -> f64 {
    let mean = d.mean().unwrap_or(1.0).max(1e-9);
    let mut hi = mean.max(1.0);
    let mut guard = 0;
    while d.cdf(hi) < p && guard < 200 {
        hi *= 2.0;
        guard += 1;
    }
    let mut lo = 0.0;
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if d.cdf(mid) < p {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Splits a distribution into `k` weighted windows of ticks.
pub(crate) fn windows(d: &Distribution, k: u32, ticks_per_unit: f64) -> Vec<Window> {
    let k = k.max(1);
    let a = quantile(d, 0.0015).max(0.0);
    let b = quantile(d, 0.9985).max(a);
    let width = (b - a) / f64::from(k);
    let total = d.cdf(b) - d.cdf(a);
    let mut out = Vec::with_capacity(k as usize);
    for i in 0..k {
        let lo = a + width * f64::from(i);
        let hi = if i + 1 == k { b } else { lo + width };
        let mass = if total > 0.0 {
            (d.cdf(hi) - d.cdf(lo)) / total
        } else {
            1.0 / f64::from(k)
        };
        let weight = (mass * 1e6).round().max(1.0) as u64;
        let lo_t = (lo * ticks_per_unit).floor() as i64;
        let hi_t = ((hi * ticks_per_unit).ceil() as i64).max(lo_t);
        out.push(Window {
            lo: lo_t,
            hi: hi_t,
            weight,
        });
    }
    out
}

/// An exponential rate per time unit as a rate per tick, `num / den`.
pub(crate) fn rate_per_tick(rate: Decimal, ticks_per_unit: u64) -> Option<(u64, u64)> {
    let scale = rate.scale();
    let num = u64::try_from(rate.mantissa()).ok()?;
    let den = 10u64.checked_pow(scale)?.checked_mul(ticks_per_unit)?;
    let g = gcd(num, den);
    if g == 0 {
        return None;
    }
    Some((num / g, den / g))
}

fn gcd(a: u64, b: u64) -> u64 {
    if b == 0 { a } else { gcd(b, a % b) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gamma_cdf_matches_exponential_and_erlang() {
        let exp = Distribution::gamma(1.0, 2.0);
        assert!((exp.cdf(2.0) - (1.0 - (-1.0f64).exp())).abs() < 1e-9);
        // Erlang(3, 1) at 2: 1 - e^-2 (1 + 2 + 2).
        let erlang = Distribution::gamma(3.0, 1.0);
        let expect = 1.0 - (-2.0f64).exp() * 5.0;
        assert!((erlang.cdf(2.0) - expect).abs() < 1e-9);
        let big = Distribution::gamma(3.0, 1.0);
        assert!((big.cdf(10.0) - (1.0 - (-10.0f64).exp() * (1.0 + 10.0 + 50.0))).abs() < 1e-9);
    }

    #[test]
    fn windows_cover_the_distribution_symmetrically() {
        let w = windows(&Distribution::normal(10.0, 1.0), 5, 100.0);
        assert_eq!(w.len(), 5);
        assert!(w[0].lo >= 690 && w[0].lo <= 710, "{w:?}");
        assert!(w[4].hi >= 1290 && w[4].hi <= 1310, "{w:?}");
        assert_eq!(w[0].weight, w[4].weight);
        assert!(w[2].weight > w[1].weight);
        let total: u64 = w.iter().map(|x| x.weight).sum();
        assert!((999_990..=1_000_010).contains(&total));
    }

    #[test]
    fn rates_become_exact_fractions_per_tick() {
        let r: Decimal = "0.5".parse().expect("decimal");
        assert_eq!(rate_per_tick(r, 10), Some((1, 20)));
        assert_eq!(rate_per_tick(Decimal::from_int(3), 1), Some((3, 1)));
    }
}
