//! The one-sample Kolmogorov–Smirnov test: does a sample look drawn from a
//! distribution?
//!
//! The statistic is `D = sup_x |F_n(x) − F(x)|`, the largest distance
//! between the sample's empirical CDF `F_n` and the model's CDF `F`. The
//! sample is walked in order with equal values grouped, comparing `F_n` just
//! before and at each distinct value with `F` just before (at the next
//! smaller double) and at it, which is the exact supremum for any CDF on the
//! doubles, with or without jumps: a constant sample against the point mass
//! at its value has `D = 0`.
//!
//! The p-value `P(D_n ≥ D)` is that of a continuous `F`:
//!
//! - for `n <= 100`, exact: Marsaglia, Tsang and Wang's matrix method
//!   ("Evaluating Kolmogorov's distribution", *Journal of Statistical
//!   Software* 8(18), 2003) gives `P(D_n < d)`. In the far tail, where
//!   `1 − P(D_n < d)` would lose its digits to cancellation, twice the exact
//!   one-sided tail of Smirnov and Birnbaum–Tingey is used instead: it is
//!   exact for `d >= 1/2` (the two one-sided excesses cannot both happen)
//!   and below `1e-6` it differs from the two-sided tail by far less than
//!   its last digit;
//! - for `n > 100`, the asymptotic Kolmogorov distribution
//!   `Q(λ) = 2 Σ (−1)^(k−1) exp(−2k²λ²)` at Stephens' corrected
//!   `λ = (√n + 0.12 + 0.11/√n)·D`, good to a few units in the third digit.
//!
//! When the distribution's parameters were estimated from the same sample
//! (as after [`crate::fit`]), the fitted CDF follows the sample more closely
//! than the true one would, so `D` is smaller than for a fixed model and the
//! p-value is *conservative* (too large): a small p-value still rejects, a
//! large one is weaker evidence than it looks (Lilliefors' observation; his
//! tables give the exact correction for the normal). For a CDF with jumps
//! (a constant) the p-value is conservative too.

/// The result of a one-sample Kolmogorov–Smirnov test.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct KsTest {
    /// `D = sup |F_n − F|`, in `[0, 1]`.
    pub statistic: f64,
    /// `P(D_n ≥ D)` under the hypothesis that the sample comes from `F`.
    pub p_value: f64,
}

/// The one-sample Kolmogorov–Smirnov test of `samples` against the CDF
/// `cdf`: sorts a copy of the samples and calls [`ks_sorted`].
///
/// The p-value is exact for up to 100 samples and asymptotic (with
/// Stephens' correction) beyond; see [`kolmogorov_p`] and the
/// [module documentation](self), also on why it is conservative when the
/// CDF was fitted to the same samples. No samples: statistic 0, p-value 1.
///
/// ```
/// use plp_core::model::Distribution;
/// use plp_logs::ks::ks_test;
/// let model = Distribution::uniform(0.0, 1.0);
/// // 20 samples spread evenly over [0, 1]: D = 1/40, a perfect fit.
/// let xs: Vec<f64> = (0..20).map(|i| (i as f64 + 0.5) / 20.0).collect();
/// let t = ks_test(&xs, |x| model.cdf(x));
/// assert!((t.statistic - 0.025).abs() < 1e-12 && t.p_value > 0.99);
/// // The same samples against uniform(0.5, 1.5): rejected.
/// let shifted = Distribution::uniform(0.5, 1.5);
/// let t = ks_test(&xs, |x| shifted.cdf(x));
/// assert!(t.statistic > 0.45 && t.p_value < 0.001);
/// ```
pub fn ks_test(samples: &[f64], cdf: impl Fn(f64) -> f64) -> KsTest {
    let mut sorted = samples.to_vec();
    sorted.sort_unstable_by(f64::total_cmp);
    ks_sorted(&sorted, cdf)
}

/// The same test as [`ks_test`], for samples already sorted in increasing
/// order (not copied; unsorted samples give a meaningless statistic).
///
/// The CDF is evaluated twice per distinct sample value: at it and at the
/// next smaller double (its left limit there). A CDF value outside `[0, 1]`
/// is clamped into it. A NaN (a CDF that
/// cannot be evaluated at a sample, or a NaN sample) is read as the worst
/// discrepancy: statistic 1, p-value 0.
pub fn ks_sorted(sorted: &[f64], cdf: impl Fn(f64) -> f64) -> KsTest {
    let n = sorted.len();
    if n == 0 {
        return KsTest {
            statistic: 0.0,
            p_value: 1.0,
        };
    }
    let nf = n as f64;
    let mut d = 0.0f64;
    let mut i = 0;
    while i < n {
        let x = sorted[i];
        // The group of samples equal to x: indices i..j.
        let mut j = i + 1;
        while j < n && sorted[j] == x {
            j += 1;
        }
        let at = cdf(x);
        // The left limit of F at x, on the doubles.
        let before = cdf(x.next_down());
        if at.is_nan() || before.is_nan() {
            return KsTest {
                statistic: 1.0,
                p_value: 0.0,
            };
        }
        let (at, before) = (at.clamp(0.0, 1.0), before.clamp(0.0, 1.0));
        let (below_n, at_n) = (i as f64 / nf, j as f64 / nf);
        d = d.max((at_n - at).abs()).max((below_n - before).abs());
        i = j;
    }
    let statistic = d.min(1.0);
    KsTest {
        statistic,
        p_value: kolmogorov_p(n, statistic),
    }
}

/// `P(D_n ≥ d)`: the probability that the Kolmogorov–Smirnov statistic of
/// `n` samples from a continuous distribution is at least `d`.
///
/// Exact for `n <= 100` (Marsaglia–Tsang–Wang, with the exact one-sided
/// tail in the far tail), asymptotic with Stephens' correction for
/// `n > 100`; see the [module documentation](self). It is 1 for `n = 0` or
/// `d <= 0`, 0 for `d >= 1`, and NaN for a NaN `d`.
///
/// ```
/// use plp_logs::ks::kolmogorov_p;
/// // One sample: P(D_1 >= d) = 2 (1 − d) for d >= 1/2.
/// assert!((kolmogorov_p(1, 0.8) - 0.4).abs() < 1e-12);
/// ```
pub fn kolmogorov_p(n: usize, d: f64) -> f64 {
    if d.is_nan() {
        return f64::NAN;
    }
    if n == 0 || d <= 0.0 {
        return 1.0;
    }
    if d >= 1.0 {
        return 0.0;
    }
    let p = if n <= EXACT_UP_TO {
        exact_p(n, d)
    } else {
        let sn = (n as f64).sqrt();
        kolmogorov_q((sn + 0.12 + 0.11 / sn) * d)
    };
    p.clamp(0.0, 1.0)
}

/// The largest sample size whose p-value is computed exactly.
const EXACT_UP_TO: usize = 100;

/// Below this, twice the one-sided tail is the p-value (see the module
/// documentation); above it `1 − P(D_n < d)` keeps at least 10 digits.
const TAIL_FROM: f64 = 1e-6;

/// The exact `P(D_n ≥ d)` for `0 < d < 1`.
fn exact_p(n: usize, d: f64) -> f64 {
    // D_n >= 1/(2n) always.
    if 2.0 * n as f64 * d <= 1.0 {
        return 1.0;
    }
    let two_sided_tail = 2.0 * smirnov_upper_tail(n, d);
    if d >= 0.5 || two_sided_tail < TAIL_FROM {
        return two_sided_tail;
    }
    1.0 - mtw_cdf(n, d)
}

/// `P(D_n⁺ ≥ d)`, the exact one-sided tail (Smirnov; Birnbaum and Tingey
/// 1951): `d Σ_{j=0}^{⌊n(1−d)⌋} C(n, j) (1 − d − j/n)^(n−j) (d + j/n)^(j−1)`,
/// for `0 < d < 1`, summed in logarithms.
fn smirnov_upper_tail(n: usize, d: f64) -> f64 {
    let nf = n as f64;
    let mut ln_choose = 0.0f64; // ln C(n, j)
    let mut sum = 0.0f64;
    for j in 0..=n {
        let jf = j as f64;
        if j > 0 {
            ln_choose += ((nf - jf + 1.0) / jf).ln();
        }
        let left = 1.0 - d - jf / nf;
        if left < 0.0 {
            break;
        }
        let right = d + jf / nf;
        let ln_left = if j == n { 0.0 } else { (nf - jf) * left.ln() };
        let term = ln_choose + ln_left + (jf - 1.0) * right.ln();
        sum += term.exp();
    }
    (d * sum).clamp(0.0, 1.0)
}

/// A square matrix of side `m` (row-major) times `2^exp`, so that powers
/// neither overflow nor underflow.
struct Scaled {
    m: usize,
    a: Vec<f64>,
    exp: i64,
}

impl Scaled {
    fn times(&self, other: &Scaled) -> Scaled {
        let m = self.m;
        let mut a = vec![0.0; m * m];
        for i in 0..m {
            let row = &mut a[i * m..(i + 1) * m];
            for l in 0..m {
                let x = self.a[i * m + l];
                if x == 0.0 {
                    continue;
                }
                for (r, y) in row.iter_mut().zip(&other.a[l * m..(l + 1) * m]) {
                    *r += x * y;
                }
            }
        }
        let mut product = Scaled {
            m,
            a,
            exp: self.exp + other.exp,
        };
        product.normalise();
        product
    }

    /// Rescales by a power of two (exactly) so that the largest entry is
    /// near 1.
    fn normalise(&mut self) {
        let largest = self.a.iter().fold(0.0f64, |acc, x| acc.max(x.abs()));
        if largest > 0.0 && largest.is_finite() {
            let shift = largest.log2().floor() as i32;
            if shift != 0 {
                let factor = 2f64.powi(-shift);
                self.a.iter_mut().for_each(|x| *x *= factor);
                self.exp += i64::from(shift);
            }
        }
    }
}

/// `P(D_n < d)` by Marsaglia, Tsang and Wang's method: with `k = ⌊nd⌋ + 1`,
/// `m = 2k − 1` and `h = k − nd`, it is `n!/nⁿ` times the central entry
/// `(k, k)` of `Hⁿ`, where the `m × m` matrix `H` has
/// `h_ij = 1/(i − j + 1)!` for `i − j + 1 >= 0` (and 0 above that), except
/// its first column `(1 − hⁱ)/i!`, its last row `(1 − h^(m−j+1))/(m−j+1)!`
/// and its corner `(1 − 2hᵐ + max(0, 2h − 1)ᵐ)/m!` (1-based indices).
fn mtw_cdf(n: usize, d: f64) -> f64 {
    let nf = n as f64;
    let nd = nf * d;
    let k = nd.floor() as usize + 1;
    let h = k as f64 - nd;
    let m = 2 * k - 1;
    // 1/t! for t = 0..=m.
    let mut inv_fact = vec![1.0f64; m + 1];
    for t in 1..=m {
        inv_fact[t] = inv_fact[t - 1] / t as f64;
    }
    let mut a = vec![0.0f64; m * m];
    // 0-based: h_ij depends on t = i − j + 1 >= 0.
    for i in 0..m {
        for j in 0..=(i + 1).min(m - 1) {
            a[i * m + j] = 1.0;
        }
    }
    for i in 0..m {
        a[i * m] -= h.powi((i + 1) as i32);
        a[(m - 1) * m + i] -= h.powi((m - i) as i32);
    }
    if 2.0 * h - 1.0 > 0.0 {
        a[(m - 1) * m] += (2.0 * h - 1.0).powi(m as i32);
    }
    for i in 0..m {
        for j in 0..=(i + 1).min(m - 1) {
            a[i * m + j] *= inv_fact[i + 1 - j];
        }
    }
    let mut base = Scaled { m, a, exp: 0 };
    base.normalise();
    // Hⁿ by repeated squaring.
    let mut identity = vec![0.0; m * m];
    for i in 0..m {
        identity[i * m + i] = 1.0;
    }
    let mut power = Scaled {
        m,
        a: identity,
        exp: 0,
    };
    let mut e = n;
    while e > 0 {
        if e & 1 == 1 {
            power = power.times(&base);
        }
        e >>= 1;
        if e > 0 {
            base = base.times(&base);
        }
    }
    // Times n!/nⁿ = Π i/n, keeping the scale.
    let mut s = power.a[(k - 1) * m + (k - 1)];
    let mut exp = power.exp;
    for i in 1..=n {
        s *= i as f64 / nf;
        if s != 0.0 && s.abs() < 1e-100 {
            s *= 2f64.powi(400);
            exp -= 400;
        }
    }
    if s <= 0.0 {
        return 0.0;
    }
    // s · 2^exp, in steps that cannot overflow the exponent of powi.
    let mut value = s;
    let mut rest = exp;
    while rest != 0 {
        let step = rest.clamp(-1000, 1000);
        value *= 2f64.powi(step as i32);
        rest -= step;
        if value == 0.0 || value.is_infinite() {
            break;
        }
    }
    value.clamp(0.0, 1.0)
}

/// The tail `Q(λ) = P(K > λ)` of Kolmogorov's limiting distribution.
fn kolmogorov_q(lambda: f64) -> f64 {
    if lambda.is_nan() {
        return f64::NAN;
    }
    if lambda <= 0.0 {
        return 1.0;
    }
    if lambda < 1.18 {
        // P(K <= λ) = √(2π)/λ Σ_{j>=1} exp(−(2j − 1)² π² / (8λ²)),
        // which converges fast for small λ.
        let c = std::f64::consts::PI * std::f64::consts::PI / (8.0 * lambda * lambda);
        let mut sum = 0.0;
        for j in 1..=20u32 {
            let odd = f64::from(2 * j - 1);
            let term = (-odd * odd * c).exp();
            sum += term;
            if term < 1e-17 * sum {
                break;
            }
        }
        (1.0 - (2.0 * std::f64::consts::PI).sqrt() / lambda * sum).clamp(0.0, 1.0)
    } else {
        let mut sum = 0.0;
        let mut sign = 1.0;
        for j in 1..=100u32 {
            let jf = f64::from(j);
            let term = (-2.0 * jf * jf * lambda * lambda).exp();
            sum += sign * term;
            if term < 1e-17 {
                break;
            }
            sign = -sign;
        }
        (2.0 * sum).clamp(0.0, 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use plp_core::model::Distribution;

    fn near(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol
    }

    #[test]
    fn statistic_of_a_small_sample_against_uniform() {
        let u = Distribution::uniform(0.0, 1.0);
        // F_n jumps at 0.05, 0.2, 0.3, 0.9; the largest gap is just after
        // 0.3: 3/4 − 0.3 = 0.45.
        let t = ks_test(&[0.9, 0.05, 0.3, 0.2], |x| u.cdf(x));
        assert!(near(t.statistic, 0.45, 1e-12), "{t:?}");
        // The largest gap below the samples: F(0.7) − 0 just before it.
        let t = ks_test(&[0.7, 0.8, 0.95], |x| u.cdf(x));
        assert!(near(t.statistic, 0.7, 1e-12), "{t:?}");
        // And above them: 1 − F(0.1).
        let t = ks_test(&[0.01, 0.05, 0.1], |x| u.cdf(x));
        assert!(near(t.statistic, 0.9, 1e-12), "{t:?}");
        // One sample at the median: D = 1/2, p = 1.
        let t = ks_test(&[0.5], |x| u.cdf(x));
        assert!(
            near(t.statistic, 0.5, 1e-12) && near(t.p_value, 1.0, 1e-12),
            "{t:?}"
        );
        // ks_sorted agrees on sorted input.
        let xs = [0.05, 0.2, 0.3, 0.9];
        assert_eq!(ks_sorted(&xs, |x| u.cdf(x)), ks_test(&xs, |x| u.cdf(x)));
    }

    #[test]
    fn empty_and_broken_inputs() {
        let t = ks_test(&[], |x| x);
        assert_eq!((t.statistic, t.p_value), (0.0, 1.0));
        let t = ks_test(&[0.2, f64::NAN], |x| x.clamp(0.0, 1.0));
        assert_eq!((t.statistic, t.p_value), (1.0, 0.0));
        let t = ks_test(&[0.2, 0.4], |_| f64::NAN);
        assert_eq!((t.statistic, t.p_value), (1.0, 0.0));
        // A CDF out of range is clamped.
        let t = ks_test(&[0.2, 0.4], |_| 7.0);
        assert!(near(t.statistic, 1.0, 1e-12));
        // Infinite samples are fine.
        let n = Distribution::normal(0.0, 1.0);
        let t = ks_test(&[f64::NEG_INFINITY, 0.0, f64::INFINITY], |x| n.cdf(x));
        assert!(t.statistic.is_finite() && t.p_value.is_finite());
    }

    #[test]
    fn point_masses_and_ties() {
        let c = Distribution::constant(3.0);
        let t = ks_test(&[3.0; 25], |x| c.cdf(x));
        assert_eq!((t.statistic, t.p_value), (0.0, 1.0));
        let t = ks_test(&[3.0; 500], |x| c.cdf(x));
        assert_eq!((t.statistic, t.p_value), (0.0, 1.0));
        // Half the samples elsewhere: half the mass is missing.
        let t = ks_test(&[3.0, 3.0, 4.0, 4.0], |x| c.cdf(x));
        assert!(near(t.statistic, 0.5, 1e-15), "{t:?}");
        let t = ks_test(&[2.0, 3.0, 3.0, 3.0], |x| c.cdf(x));
        assert!(near(t.statistic, 0.25, 1e-15), "{t:?}");
        // Ties against a continuous CDF: the whole jump of F_n counts.
        let u = Distribution::uniform(0.0, 1.0);
        let t = ks_test(&[0.5, 0.5, 0.5, 0.5], |x| u.cdf(x));
        assert!(near(t.statistic, 0.5, 1e-12), "{t:?}");
        // A two-point distribution matched exactly by its sample.
        let two = |x: f64| {
            if x < 1.0 {
                0.0
            } else if x < 2.0 {
                0.5
            } else {
                1.0
            }
        };
        let t = ks_test(&[2.0, 1.0, 1.0, 2.0], two);
        assert_eq!(t.statistic, 0.0);
    }

    #[test]
    fn asymptotic_kolmogorov_tail_matches_tables() {
        // Critical values of the Kolmogorov distribution: Q(1.2238) = 0.10,
        // Q(1.3581) = 0.05, Q(1.6276) = 0.01.
        assert!(near(kolmogorov_q(1.223_848), 0.10, 1e-6));
        assert!(near(kolmogorov_q(1.358_099), 0.05, 1e-6));
        assert!(near(kolmogorov_q(1.627_624), 0.01, 1e-6));
        // Q(1.36) = 0.049 49 and Q(1) = 0.270 00 (40-digit references).
        assert!(near(kolmogorov_q(1.36), 0.049_485_876_755_377_88, 1e-12));
        assert!(near(kolmogorov_q(1.0), 0.269_999_671_677_354_5, 1e-12));
        // Both series agree where they meet.
        let (lo, hi) = (kolmogorov_q(1.18 - 1e-12), kolmogorov_q(1.18));
        assert!(near(lo, hi, 1e-12));
        assert_eq!(kolmogorov_q(0.1), 1.0);
        assert!(kolmogorov_q(5.0) < 1e-20);
        // n = 1000, D = 0.043: λ = (√1000 + 0.12 + 0.11/√1000)·0.043.
        let p = kolmogorov_p(1000, 0.043);
        assert!(near(p, 0.048_132_264_429_084_13, 1e-12), "{p}");
    }

    #[test]
    fn exact_distribution_small_n() {
        // One sample: P(D_1 >= d) = 1 for d <= 1/2, 2(1 − d) beyond.
        assert_eq!(kolmogorov_p(1, 0.3), 1.0);
        assert!(near(kolmogorov_p(1, 0.75), 0.5, 1e-14));
        // Two samples: P(D_2 < d) = 2(2d − 1/2)² for 1/4 <= d <= 1/2.
        for d in [0.3, 0.4, 0.45] {
            let exact = 1.0 - 2.0 * (2.0 * d - 0.5f64).powi(2);
            assert!(near(kolmogorov_p(2, d), exact, 1e-13), "{d}");
            assert!(near(1.0 - mtw_cdf(2, d), exact, 1e-13), "{d}");
        }
        // Marsaglia, Tsang and Wang's example: P(D_10 < 0.274) = 0.628 479 615 456 504.
        assert!(near(mtw_cdf(10, 0.274), 0.628_479_615_456_504_3, 1e-13));
        // Against exact rational arithmetic.
        for &(n, d, p) in REFERENCE {
            let got = kolmogorov_p(n, d);
            assert!(
                (got - p).abs() <= 1e-10 * p.max(1e-3),
                "n = {n}, d = {d}: {got} vs {p}"
            );
        }
    }

    /// `(n, d, P(D_n >= d))`, computed in exact rational arithmetic (with
    /// `d` the exact value of the double) from Durbin's matrix formula.
    const REFERENCE: &[(usize, f64, f64)] = &[
        (3, 0.4, 0.5946666666666666),
        (5, 0.3, 0.664),
        (5, 0.5, 0.112),
        (8, 0.25, 0.6134090423583984),
        (10, 0.274, 0.3715203845434956),
        (10, 0.41, 0.0493207578287049),
        (20, 0.2, 0.35272017362341596),
        (20, 0.35, 0.010754963444390508),
        (30, 0.15, 0.4648728040090538),
        (50, 0.12, 0.43376796613102325),
        (50, 0.25, 0.003065762019870634),
        (80, 0.1, 0.3755936158184267),
        (100, 0.05, 0.9532159710635725),
        (100, 0.136, 0.04486029979085484),
        (100, 0.2, 0.0005551927328028097),
        (100, 0.27, 6.266673841225714e-07),
    ];

    #[test]
    fn the_tail_formula_and_the_matrix_agree() {
        // For d >= 1/2 twice the one-sided tail is exact: check the matrix.
        for n in [2, 3, 5, 10, 25, 40] {
            for d in [0.5, 0.6, 0.75, 0.9] {
                let tail = 2.0 * smirnov_upper_tail(n, d);
                let matrix = 1.0 - mtw_cdf(n, d);
                assert!(
                    (tail - matrix).abs() <= 1e-12_f64.max(1e-9 * tail),
                    "n = {n}, d = {d}: {tail} vs {matrix}"
                );
            }
        }
        // Where the tail is just above the switch, the matrix and the
        // one-sided tail agree to far more digits than the p-value needs.
        for n in [20, 50, 100] {
            let d = (7.5 / n as f64).sqrt();
            let tail = 2.0 * smirnov_upper_tail(n, d);
            let matrix = 1.0 - mtw_cdf(n, d);
            assert!(
                (tail - matrix).abs() <= 1e-6 * tail,
                "{n}: {tail} vs {matrix}"
            );
        }
    }

    #[test]
    fn p_values_are_monotone_and_continuous_at_the_switches() {
        for n in [1, 2, 7, 30, 100, 101, 1000] {
            let mut last = 1.0;
            for i in 0..=100 {
                let d = f64::from(i) / 100.0;
                let p = kolmogorov_p(n, d);
                assert!((0.0..=1.0).contains(&p), "n = {n}, d = {d}: {p}");
                assert!(p <= last + 1e-12, "n = {n}, d = {d}: {p} > {last}");
                last = p;
            }
        }
        // The exact and asymptotic answers agree around n = 100.
        for d in [0.08, 0.12, 0.15, 0.2] {
            let (exact, asymptotic) = (kolmogorov_p(100, d), kolmogorov_p(101, d));
            assert!(
                (exact - asymptotic).abs() < 0.01,
                "{d}: {exact} vs {asymptotic}"
            );
        }
        assert!(kolmogorov_p(10, f64::NAN).is_nan());
        assert_eq!(kolmogorov_p(0, 0.5), 1.0);
        assert_eq!(kolmogorov_p(10, 1.0), 0.0);
        assert_eq!(kolmogorov_p(10, -0.5), 1.0);
    }
}
