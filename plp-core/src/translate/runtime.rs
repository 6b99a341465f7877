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

/// The probability of `(-inf, x]` under the distribution (durations, so 0 below 0).
pub(crate) fn cdf(d: &Distribution, x: f64) -> f64 {
    match *d {
        Distribution::Normal { mean, sd } => normal_cdf((x - mean.to_f64()) / sd.to_f64()),
        Distribution::LogNormal { mu, sigma } => {
            if x <= 0.0 {
                0.0
            } else {
                normal_cdf((x.ln() - mu.to_f64()) / sigma.to_f64())
            }
        }
        Distribution::Gamma { shape, scale } => {
            if x <= 0.0 {
                0.0
            } else {
                lower_gamma_regularized(shape.to_f64(), x / scale.to_f64())
            }
        }
        Distribution::Exponential { rate } => {
            if x <= 0.0 {
                0.0
            } else {
                1.0 - (-rate.to_f64() * x).exp()
            }
        }
        Distribution::Uniform { lo, hi } => {
            let (a, b) = (lo.to_f64(), hi.to_f64());
            if x < a {
                0.0
            } else if x >= b {
                1.0
            } else {
                (x - a) / (b - a)
            }
        }
        Distribution::Constant { value } => {
            if x < value.to_f64() {
                0.0
            } else {
                1.0
            }
        }
    }
}

fn quantile(d: &Distribution, p: f64) -> f64 {
    let mean = d.mean().unwrap_or(1.0).max(1e-9);
    let mut hi = mean.max(1.0);
    let mut guard = 0;
    while cdf(d, hi) < p && guard < 200 {
        hi *= 2.0;
        guard += 1;
    }
    let mut lo = 0.0;
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if cdf(d, mid) < p {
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
    let total = cdf(d, b) - cdf(d, a);
    let mut out = Vec::with_capacity(k as usize);
    for i in 0..k {
        let lo = a + width * f64::from(i);
        let hi = if i + 1 == k { b } else { lo + width };
        let mass = if total > 0.0 {
            (cdf(d, hi) - cdf(d, lo)) / total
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

/// The standard normal CDF, via a high-precision complementary error function.
pub(crate) fn normal_cdf(z: f64) -> f64 {
    0.5 * erfc(-z / std::f64::consts::SQRT_2)
}

/// Complementary error function (W. J. Cody's rational approximations are
/// overkill here; this Chebyshev fit has relative error below 1.2e-7).
fn erfc(x: f64) -> f64 {
    let z = x.abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    let r = t
        * (-z * z - 1.265_512_23
            + t * (1.000_023_68
                + t * (0.374_091_96
                    + t * (0.096_784_18
                        + t * (-0.186_288_06
                            + t * (0.278_868_07
                                + t * (-1.135_203_98
                                    + t * (1.488_515_87
                                        + t * (-0.822_152_23 + t * 0.170_872_77)))))))))
            .exp();
    if x >= 0.0 { r } else { 2.0 - r }
}

fn ln_gamma(x: f64) -> f64 {
    // Lanczos approximation (g = 7, n = 9).
    const C: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        let pi = std::f64::consts::PI;
        return (pi / (pi * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let mut a = C[0];
    let t = x + 7.5;
    for (i, c) in C.iter().enumerate().skip(1) {
        a += c / (x + i as f64);
    }
    0.5 * (2.0 * std::f64::consts::PI).ln() + (x + 0.5) * t.ln() - t + a.ln()
}

/// P(a, x), the regularized lower incomplete gamma function.
fn lower_gamma_regularized(a: f64, x: f64) -> f64 {
    if x <= 0.0 || a <= 0.0 {
        return 0.0;
    }
    let gln = ln_gamma(a);
    if x < a + 1.0 {
        let mut sum = 1.0 / a;
        let mut del = sum;
        let mut ap = a;
        for _ in 0..500 {
            ap += 1.0;
            del *= x / ap;
            sum += del;
            if del.abs() < sum.abs() * 1e-15 {
                break;
            }
        }
        (sum * (-x + a * x.ln() - gln).exp()).clamp(0.0, 1.0)
    } else {
        // Continued fraction (modified Lentz).
        let tiny = 1e-300;
        let mut b = x + 1.0 - a;
        let mut c = 1.0 / tiny;
        let mut d = 1.0 / b;
        let mut h = d;
        for i in 1..500 {
            let an = -(i as f64) * (i as f64 - a);
            b += 2.0;
            d = an * d + b;
            if d.abs() < tiny {
                d = tiny;
            }
            c = b + an / c;
            if c.abs() < tiny {
                c = tiny;
            }
            d = 1.0 / d;
            let del = d * c;
            h *= del;
            if (del - 1.0).abs() < 1e-15 {
                break;
            }
        }
        (1.0 - (-x + a * x.ln() - gln).exp() * h).clamp(0.0, 1.0)
    }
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
    fn normal_cdf_matches_tables() {
        assert!((normal_cdf(0.0) - 0.5).abs() < 1e-7);
        assert!((normal_cdf(1.0) - 0.841_344_746).abs() < 1e-6);
        assert!((normal_cdf(-1.96) - 0.024_997_895).abs() < 1e-6);
    }

    #[test]
    fn gamma_cdf_matches_exponential_and_erlang() {
        let exp = Distribution::gamma(1.0, 2.0);
        assert!((cdf(&exp, 2.0) - (1.0 - (-1.0f64).exp())).abs() < 1e-9);
        // Erlang(3, 1) at 2: 1 - e^-2 (1 + 2 + 2).
        let erlang = Distribution::gamma(3.0, 1.0);
        let expect = 1.0 - (-2.0f64).exp() * 5.0;
        assert!((cdf(&erlang, 2.0) - expect).abs() < 1e-9);
        let big = Distribution::gamma(3.0, 1.0);
        assert!((cdf(&big, 10.0) - (1.0 - (-10.0f64).exp() * (1.0 + 10.0 + 50.0))).abs() < 1e-9);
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
