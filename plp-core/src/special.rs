//! Special functions for the statistics of the engines and of learning:
//! log-gamma and its derivatives (digamma, trigamma), the regularized
//! incomplete beta and gamma functions, the normal CDF, and the quantiles
//! built on them (Beta and Student-t). No
//! external crate: these are small, well-known algorithms (Lanczos'
//! log-gamma, Lentz's continued fractions, bisection on the monotone CDF),
//! tested against reference values.
//!
//! ```
//! use plp_core::special::{beta_cdf, beta_quantile, t_quantile};
//! // I_0.5(2, 3) = 11/16
//! assert!((beta_cdf(0.5, 2.0, 3.0) - 0.6875).abs() < 1e-12);
//! let q = beta_quantile(0.025, 1.0, 72.0);
//! assert!((q - (1.0 - 0.975f64.powf(1.0 / 72.0))).abs() < 1e-10);
//! assert!((t_quantile(0.975, 10.0) - 2.228138851986).abs() < 1e-8);
//! ```

/// `ln Γ(x)` for `x > 0` (Lanczos approximation, g = 7, 9 terms; relative
/// error below 1e-13 on the positive axis).
pub fn ln_gamma(x: f64) -> f64 {
    const G: f64 = 7.0;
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
        // Reflection: Γ(x)Γ(1-x) = π / sin(πx).
        let s = (std::f64::consts::PI * x).sin();
        return (std::f64::consts::PI / s.abs()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let mut a = C[0];
    let t = x + G + 0.5;
    for (i, c) in C.iter().enumerate().skip(1) {
        a += c / (x + i as f64);
    }
    0.5 * (2.0 * std::f64::consts::PI).ln() + (x + 0.5) * t.ln() - t + a.ln()
}

/// Below this the recurrences of [`digamma`] and [`trigamma`] shift the
/// argument up before the asymptotic series (accurate to ~1e-16 from 10 on).
const SERIES_FROM: f64 = 10.0;

/// The digamma function `ψ(x) = d/dx ln Γ(x)`.
///
/// For `x > 0` it shifts the argument above 10 with `ψ(x) = ψ(x + 1) − 1/x`
/// and sums the asymptotic (Bernoulli) series there; negative non-integers
/// use the reflection `ψ(x) = ψ(1 − x) − π / tan(πx)`. The poles (0 and the
/// negative integers) and NaN give NaN; `ψ(+∞) = +∞`. Absolute error below
/// 1e-14 for moderate arguments, relative error below 1e-14 for large ones.
///
/// ```
/// use plp_core::special::digamma;
/// // ψ(1) = −γ (the Euler–Mascheroni constant)
/// assert!((digamma(1.0) + 0.577_215_664_901_532_9).abs() < 1e-14);
/// ```
pub fn digamma(x: f64) -> f64 {
    if x.is_nan() || x == f64::NEG_INFINITY {
        return f64::NAN;
    }
    if x == f64::INFINITY {
        return f64::INFINITY;
    }
    if x <= 0.0 {
        if x == x.floor() {
            return f64::NAN;
        }
        let pi = std::f64::consts::PI;
        return digamma(1.0 - x) - pi / (pi * x).tan();
    }
    let mut x = x;
    let mut shift = 0.0;
    while x < SERIES_FROM {
        shift -= 1.0 / x;
        x += 1.0;
    }
    // ψ(x) ~ ln x − 1/(2x) − Σ B₂ₖ / (2k x²ᵏ)
    let r = 1.0 / (x * x);
    let tail = r
        * (1.0 / 12.0
            - r * (1.0 / 120.0
                - r * (1.0 / 252.0
                    - r * (1.0 / 240.0 - r * (1.0 / 132.0 - r * (691.0 / 32_760.0 - r / 12.0))))));
    shift + x.ln() - 0.5 / x - tail
}

/// The trigamma function `ψ'(x) = d²/dx² ln Γ(x)`.
///
/// For `x > 0` it shifts the argument above 10 with `ψ'(x) = ψ'(x + 1) + 1/x²`
/// and sums the asymptotic series there; negative non-integers use the
/// reflection `ψ'(x) = π² / sin²(πx) − ψ'(1 − x)`. At the poles (0 and the
/// negative integers) it is `+∞`; NaN and `−∞` give NaN; `ψ'(+∞) = 0`.
/// Relative error below 1e-14.
///
/// ```
/// use plp_core::special::trigamma;
/// // ψ'(1) = π²/6
/// let pi = std::f64::consts::PI;
/// assert!((trigamma(1.0) - pi * pi / 6.0).abs() < 1e-14);
/// ```
pub fn trigamma(x: f64) -> f64 {
    if x.is_nan() || x == f64::NEG_INFINITY {
        return f64::NAN;
    }
    if x == f64::INFINITY {
        return 0.0;
    }
    if x <= 0.0 {
        if x == x.floor() {
            return f64::INFINITY;
        }
        let pi = std::f64::consts::PI;
        let s = (pi * x).sin();
        return pi * pi / (s * s) - trigamma(1.0 - x);
    }
    let mut x = x;
    let mut shift = 0.0;
    while x < SERIES_FROM {
        shift += 1.0 / (x * x);
        x += 1.0;
    }
    // ψ'(x) ~ 1/x + 1/(2x²) + Σ B₂ₖ / x²ᵏ⁺¹
    let r = 1.0 / (x * x);
    let series = (1.0
        + r * (1.0 / 6.0
            - r * (1.0 / 30.0
                - r * (1.0 / 42.0
                    - r * (1.0 / 30.0
                        - r * (5.0 / 66.0 - r * (691.0 / 2_730.0 - r * 7.0 / 6.0)))))))
        / x;
    shift + series + 0.5 * r
}

/// The continued fraction of the incomplete beta function (modified Lentz).
fn beta_cf(x: f64, a: f64, b: f64) -> f64 {
    const TINY: f64 = 1e-300;
    const EPS: f64 = 1e-15;
    let qab = a + b;
    let qap = a + 1.0;
    let qam = a - 1.0;
    let mut c = 1.0;
    let mut d = 1.0 - qab * x / qap;
    if d.abs() < TINY {
        d = TINY;
    }
    d = 1.0 / d;
    let mut h = d;
    // Converges in O(sqrt(max(a, b))) iterations; the cap is generous.
    for m in 1..100_000 {
        let m = m as f64;
        let m2 = 2.0 * m;
        let aa = m * (b - m) * x / ((qam + m2) * (a + m2));
        d = 1.0 + aa * d;
        if d.abs() < TINY {
            d = TINY;
        }
        c = 1.0 + aa / c;
        if c.abs() < TINY {
            c = TINY;
        }
        d = 1.0 / d;
        h *= d * c;
        let aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
        d = 1.0 + aa * d;
        if d.abs() < TINY {
            d = TINY;
        }
        c = 1.0 + aa / c;
        if c.abs() < TINY {
            c = TINY;
        }
        d = 1.0 / d;
        let del = d * c;
        h *= del;
        if (del - 1.0).abs() < EPS {
            break;
        }
    }
    h
}

/// The regularized incomplete beta function `I_x(a, b)`, the CDF of the
/// Beta(a, b) distribution at `x` (`a, b > 0`; `x` is clamped to `[0, 1]`).
pub fn beta_cdf(x: f64, a: f64, b: f64) -> f64 {
    if x.is_nan() || a.is_nan() || b.is_nan() {
        return f64::NAN;
    }
    if x <= 0.0 {
        return 0.0;
    }
    if x >= 1.0 {
        return 1.0;
    }
    let ln_front = ln_gamma(a + b) - ln_gamma(a) - ln_gamma(b) + a * x.ln() + b * (-x).ln_1p();
    let front = ln_front.exp();
    if x < (a + 1.0) / (a + b + 2.0) {
        (front * beta_cf(x, a, b) / a).clamp(0.0, 1.0)
    } else {
        (1.0 - front * beta_cf(1.0 - x, b, a) / b).clamp(0.0, 1.0)
    }
}

/// The `p`-quantile of Beta(a, b): the `x` with `I_x(a, b) = p`, by
/// bisection on the monotone CDF to full double precision.
pub fn beta_quantile(p: f64, a: f64, b: f64) -> f64 {
    if p <= 0.0 {
        return 0.0;
    }
    if p >= 1.0 {
        return 1.0;
    }
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if beta_cdf(mid, a, b) < p {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The exact (Clopper–Pearson) interval `[lower, upper]` for `k`
/// successes in `n` runs at confidence `1 − alpha` (`[0, 1]` when `n = 0`):
/// the Beta quantiles `α/2` of Beta(k, n − k + 1) and `1 − α/2` of
/// Beta(k + 1, n − k).
///
/// ```
/// let (lo, hi) = plp_core::special::clopper_pearson(0, 10, 0.05);
/// assert_eq!(lo, 0.0);
/// assert!((hi - (1.0 - 0.025f64.powf(0.1))).abs() < 1e-12);
/// ```
pub fn clopper_pearson(k: u64, n: u64, alpha: f64) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let k = k.min(n);
    let (kf, nf) = (k as f64, n as f64);
    let lower = if k == 0 {
        0.0
    } else {
        beta_quantile(alpha / 2.0, kf, nf - kf + 1.0)
    };
    let upper = if k == n {
        1.0
    } else {
        beta_quantile(1.0 - alpha / 2.0, kf + 1.0, nf - kf)
    };
    (lower, upper)
}

/// The CDF of Student's t distribution with `nu > 0` degrees of freedom.
pub fn t_cdf(t: f64, nu: f64) -> f64 {
    if t.is_nan() {
        return f64::NAN;
    }
    let x = nu / (nu + t * t);
    let tail = 0.5 * beta_cdf(x, nu / 2.0, 0.5);
    if t > 0.0 { 1.0 - tail } else { tail }
}

/// The `p`-quantile of Student's t distribution with `nu > 0` degrees of
/// freedom (bisection on [`t_cdf`]).
pub fn t_quantile(p: f64, nu: f64) -> f64 {
    if p <= 0.0 {
        return f64::NEG_INFINITY;
    }
    if p >= 1.0 {
        return f64::INFINITY;
    }
    if p == 0.5 {
        return 0.0;
    }
    // Bracket: expand until the CDF crosses p.
    let (mut lo, mut hi) = (-1.0f64, 1.0f64);
    while t_cdf(lo, nu) > p && lo > -1e300 {
        lo *= 2.0;
    }
    while t_cdf(hi, nu) < p && hi < 1e300 {
        hi *= 2.0;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if t_cdf(mid, nu) < p {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The standard normal CDF, via a high-precision complementary error function.
pub fn normal_cdf(z: f64) -> f64 {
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

/// `P(a, x)`, the regularized lower incomplete gamma function: the CDF of
/// Gamma(a, 1) at `x` (0 for `x <= 0` or `a <= 0`).
pub fn gamma_p(a: f64, x: f64) -> f64 {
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

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol * b.abs().max(1.0)
    }

    #[test]
    fn ln_gamma_known_values() {
        assert!(close(ln_gamma(1.0), 0.0, 1e-14));
        assert!(close(
            ln_gamma(0.5),
            std::f64::consts::PI.sqrt().ln(),
            1e-13
        ));
        // ln(10!) = ln Γ(11)
        assert!(close(ln_gamma(11.0), 3_628_800f64.ln(), 1e-13));
        assert!(close(ln_gamma(100.0), 359.134_205_369_575_4, 1e-13));
    }

    #[test]
    fn incomplete_beta_known_values() {
        // I_x(1, 1) = x; I_x(a, 1) = x^a; I_x(1, b) = 1 - (1-x)^b.
        assert!(close(beta_cdf(0.3, 1.0, 1.0), 0.3, 1e-13));
        assert!(close(beta_cdf(0.3, 4.0, 1.0), 0.3f64.powi(4), 1e-12));
        assert!(close(beta_cdf(0.3, 1.0, 7.0), 1.0 - 0.7f64.powi(7), 1e-12));
        // Integer parameters: I_x(a, b) = P(Binomial(a+b-1, x) >= a), summed exactly.
        assert!(close(beta_cdf(0.4, 5.0, 10.0), 0.720_743_012_761_6, 1e-10));
        assert!(close(
            beta_cdf(0.5, 200.0, 210.0),
            0.689_485_213_427_4,
            1e-9
        ));
        // symmetry
        assert!(close(
            beta_cdf(0.2, 3.5, 2.0),
            1.0 - beta_cdf(0.8, 2.0, 3.5),
            1e-12
        ));
    }

    #[test]
    fn normal_and_gamma_cdfs_match_tables() {
        assert!((normal_cdf(0.0) - 0.5).abs() < 1e-7);
        assert!((normal_cdf(1.0) - 0.841_344_746).abs() < 1e-6);
        assert!((normal_cdf(-1.96) - 0.024_997_895).abs() < 1e-6);
        // P(1, x) = 1 - e^-x; P(3, 2) = 1 - e^-2 (1 + 2 + 2).
        assert!(close(gamma_p(1.0, 2.0), 1.0 - (-2.0f64).exp(), 1e-12));
        assert!(close(gamma_p(3.0, 2.0), 1.0 - (-2.0f64).exp() * 5.0, 1e-12));
        assert!(close(
            gamma_p(3.0, 10.0),
            1.0 - (-10.0f64).exp() * 61.0,
            1e-12
        ));
        assert_eq!(gamma_p(2.0, 0.0), 0.0);
    }

    #[test]
    fn digamma_and_trigamma_match_references() {
        // (x, ψ(x), ψ'(x)), computed with 30-digit arithmetic.
        let table = [
            (1.0, -0.577_215_664_901_532_9, 1.644_934_066_848_226_4),
            (0.5, -1.963_510_026_021_423_5, 4.934_802_200_544_679),
            (10.0, 2.251_752_589_066_721, 0.105_166_335_681_685_75),
            (2.5, 0.703_156_640_645_243_2, 0.490_357_756_100_234_86),
            (1e-3, -1_000.575_571_931_810_3, 1_000_001.642_533_195_8),
            (100.0, 4.600_161_852_738_087, 0.010_050_166_663_333_571),
            (-0.5, 0.036_489_973_978_576_52, 8.934_802_200_544_679),
            (-2.5, 1.103_156_640_645_243, 9.539_246_644_989_124),
        ];
        for (x, psi, psi1) in table {
            assert!(close(digamma(x), psi, 1e-13), "ψ({x}) = {}", digamma(x));
            assert!(close(trigamma(x), psi1, 1e-13), "ψ'({x}) = {}", trigamma(x));
        }
        // Large arguments: ψ(x) ≈ ln x − 1/(2x), ψ'(x) ≈ 1/x + 1/(2x²).
        let x = 1e12;
        assert!(close(digamma(x), x.ln() - 0.5 / x, 1e-15));
        assert!(((trigamma(x) - 1.0 / x) * x * x - 0.5).abs() < 1e-3);
        // ψ(x + 1) = ψ(x) + 1/x, ψ'(x + 1) = ψ'(x) − 1/x².
        for x in [0.1, 3.7, 9.5, 42.0] {
            assert!(close(digamma(x + 1.0), digamma(x) + 1.0 / x, 1e-14));
            assert!(close(trigamma(x + 1.0), trigamma(x) - 1.0 / (x * x), 1e-13));
        }
        assert!(digamma(0.0).is_nan() && digamma(-3.0).is_nan() && digamma(f64::NAN).is_nan());
        assert_eq!(trigamma(-2.0), f64::INFINITY);
        assert_eq!(digamma(f64::INFINITY), f64::INFINITY);
        assert_eq!(trigamma(f64::INFINITY), 0.0);
    }

    #[test]
    fn quantiles_invert_the_cdf() {
        for &(a, b) in &[(1.0, 72.0), (3.0, 5.0), (201.0, 202.0), (0.5, 0.5)] {
            for &p in &[0.025, 0.5, 0.975] {
                let q = beta_quantile(p, a, b);
                assert!(close(beta_cdf(q, a, b), p, 1e-9), "{a} {b} {p}");
            }
        }
        // Student t: known table values.
        assert!(close(t_quantile(0.975, 1.0), 12.706_204_736, 1e-8));
        assert!(close(t_quantile(0.975, 30.0), 2.042_272_456, 1e-8));
        assert!(close(t_quantile(0.95, 5.0), 2.015_048_373, 1e-8));
        assert!(close(t_quantile(0.025, 10.0), -2.228_138_852, 1e-8));
        assert!(close(t_quantile(0.975, 1e6), 1.959_966, 1e-5));
    }
}
