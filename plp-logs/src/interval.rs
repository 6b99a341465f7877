//! Intervals for a probability learned from counted runs: `k` of `n` runs
//! ended one way (succeeded, say); what does that say about the probability?
//!
//! Two methods:
//!
//! - [`clopper_pearson`], the *exact* interval of frequentist statistics: it
//!   inverts two one-sided binomial tests, so for every true probability it
//!   covers it with probability at least the confidence (it is conservative,
//!   never below). Its bounds are Beta quantiles: the lower bound is the
//!   `α/2` quantile of Beta(k, n − k + 1) and the upper bound the `1 − α/2`
//!   quantile of Beta(k + 1, n − k), with `α = 1 − confidence`. With no
//!   success the lower bound is 0, with no failure the upper bound is 1.
//! - [`beta_posterior`], the Bayesian answer: a Beta prior whose mean is a
//!   prior guess (the number the PLP already states, say) and whose weight
//!   counts as that many runs, updated with the observed runs. The estimate
//!   is the posterior mean and the interval the equal-tailed credible
//!   interval. It is what to use when a handful of runs should refine an
//!   existing number rather than replace it.
//!
//! Both compute the quantiles with [`plp_core::special::beta_quantile`].
//!
//! ```
//! use plp_logs::interval::{beta_posterior, clopper_pearson};
//! let exact = clopper_pearson(45, 50, 0.95);
//! assert!(exact.contains(0.9));
//! // A prior of 0.95 worth 20 runs pulls the estimate up from 0.9.
//! let bayes = beta_posterior(45, 50, 0.95, 20.0, 0.95);
//! assert!(bayes.estimate > 0.9 && bayes.upper - bayes.lower < exact.upper - exact.lower);
//! ```

use plp_core::special::{self, beta_quantile};

/// A point estimate of a probability with the bounds of an interval around it.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Interval {
    /// The point estimate (the observed frequency, or a posterior mean).
    pub estimate: f64,
    /// The lower bound, in `[0, 1]`.
    pub lower: f64,
    /// The upper bound, in `[0, 1]`.
    pub upper: f64,
}

impl Interval {
    /// Whether `p` lies in `[lower, upper]` (bounds included; never for NaN).
    pub fn contains(&self, p: f64) -> bool {
        self.lower <= p && p <= self.upper
    }
}

/// `α = 1 − confidence`, with the confidence clamped into `[0, 1]` and NaN
/// read as 1 (the widest interval).
fn alpha(confidence: f64) -> f64 {
    if confidence.is_nan() {
        0.0
    } else {
        1.0 - confidence.clamp(0.0, 1.0)
    }
}

/// The exact (Clopper–Pearson) two-sided interval for a binomial proportion
/// at `confidence` (e.g. 0.95) after `successes` of `runs`.
///
/// The lower bound is the `α/2` quantile of Beta(k, n − k + 1) (0 when
/// k = 0), the upper bound the `1 − α/2` quantile of Beta(k + 1, n − k)
/// (1 when k = n), with `α = 1 − confidence`; the estimate is k/n. With no
/// runs the estimate is NaN and the interval `[0, 1]`.
///
/// More successes than runs are counted as `runs` (all succeeded). A
/// confidence outside `[0, 1]` is clamped into it, and NaN is read as 1
/// (the interval `[0, 1]`).
///
/// ```
/// use plp_logs::interval::clopper_pearson;
/// // No failure in 10 runs: at 95 %, the failure probability is at most 0.3085.
/// let i = clopper_pearson(0, 10, 0.95);
/// assert_eq!((i.estimate, i.lower), (0.0, 0.0));
/// assert!((i.upper - (1.0 - 0.025f64.powf(0.1))).abs() < 1e-12);
/// let half = clopper_pearson(5, 10, 0.95);
/// assert!((half.lower - 0.187_086).abs() < 1e-6 && (half.upper - 0.812_914).abs() < 1e-6);
/// ```
pub fn clopper_pearson(successes: u64, runs: u64, confidence: f64) -> Interval {
    if runs == 0 {
        return Interval {
            estimate: f64::NAN,
            lower: 0.0,
            upper: 1.0,
        };
    }
    let k = successes.min(runs);
    let (lower, upper) = special::clopper_pearson(k, runs, alpha(confidence));
    Interval {
        estimate: k as f64 / runs as f64,
        lower,
        upper,
    }
}

/// The posterior of a probability with a Beta prior of mean `prior` worth
/// `weight` runs, Beta(weight·prior, weight·(1 − prior)), after `successes`
/// of `runs`: the posterior is Beta(a, b) with `a = weight·prior + k` and
/// `b = weight·(1 − prior) + (n − k)`. The estimate is the posterior mean
/// `a / (a + b)` and the interval the equal-tailed credible interval at
/// `confidence` (its bounds are the `α/2` and `1 − α/2` posterior quantiles).
///
/// A weight of 0 is the improper Haldane prior (the estimate is then the
/// observed frequency), and a prior of 0 or 1 has a zero Beta parameter.
/// A zero parameter is read as the limit of a vanishing one: Beta(a, b)
/// concentrates at 0 as `a → 0` and at 1 as `b → 0`. So when `a = 0` (no
/// success, and a prior of 0 or no weight) the posterior is the point mass
/// at 0 — estimate 0, interval `[0, 0]` — and when `b = 0` the point mass
/// at 1. Only when both are 0 (no runs and no weight) is there no
/// information: estimate NaN, interval `[0, 1]`. With `runs > 0` the result
/// is never NaN.
///
/// An infinite weight is the prior itself, a point mass at `prior`. The
/// prior is clamped into `[0, 1]` and a negative or NaN weight is read as 0;
/// more successes than runs count as `runs`; the confidence is read as in
/// [`clopper_pearson`].
///
/// ```
/// use plp_logs::interval::beta_posterior;
/// // A uniform prior (mean 0.5 worth 2 runs) and 3 successes in 10 runs:
/// // Beta(4, 8), mean 1/3.
/// let i = beta_posterior(3, 10, 0.5, 2.0, 0.95);
/// assert!((i.estimate - 1.0 / 3.0).abs() < 1e-15);
/// assert!((i.lower - 0.109_263).abs() < 1e-6 && (i.upper - 0.609_743).abs() < 1e-6);
/// ```
pub fn beta_posterior(
    successes: u64,
    runs: u64,
    prior: f64,
    weight: f64,
    confidence: f64,
) -> Interval {
    let prior = if prior.is_nan() {
        0.5
    } else {
        prior.clamp(0.0, 1.0)
    };
    let weight = if weight > 0.0 { weight } else { 0.0 };
    let point = |p: f64| Interval {
        estimate: p,
        lower: p,
        upper: p,
    };
    if weight == f64::INFINITY {
        return point(prior);
    }
    let k = successes.min(runs);
    let a = weight * prior + k as f64;
    let b = weight * (1.0 - prior) + (runs - k) as f64;
    match (a > 0.0, b > 0.0) {
        (false, false) => Interval {
            estimate: f64::NAN,
            lower: 0.0,
            upper: 1.0,
        },
        (false, true) => point(0.0),
        (true, false) => point(1.0),
        (true, true) => {
            let al = alpha(confidence);
            let estimate = a / (a + b);
            // Keep the bounds around the mean even where the quantiles'
            // bisection cannot resolve a very concentrated posterior.
            let lower = beta_quantile(al / 2.0, a, b).min(estimate);
            let upper = beta_quantile(1.0 - al / 2.0, a, b).max(estimate);
            Interval {
                estimate,
                lower,
                upper,
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use plp_core::special::ln_gamma;

    fn near(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol
    }

    #[test]
    fn clopper_pearson_known_values() {
        // 0 of 10: upper = 1 − 0.025^(1/10).
        let i = clopper_pearson(0, 10, 0.95);
        assert_eq!((i.estimate, i.lower), (0.0, 0.0));
        assert!(near(i.upper, 0.308_497_107_818_760_8, 1e-12), "{i:?}");
        // 10 of 10 mirrors it.
        let i = clopper_pearson(10, 10, 0.95);
        assert_eq!((i.estimate, i.upper), (1.0, 1.0));
        assert!(near(i.lower, 1.0 - 0.308_497_107_818_760_8, 1e-12), "{i:?}");
        // References computed with 30-digit arithmetic.
        let i = clopper_pearson(5, 10, 0.95);
        assert!(near(i.lower, 0.187_086_028_447_398_5, 1e-12), "{i:?}");
        assert!(near(i.upper, 0.812_913_971_552_601_4, 1e-12), "{i:?}");
        assert_eq!(i.estimate, 0.5);
        let i = clopper_pearson(3, 20, 0.95);
        assert!(near(i.lower, 0.032_070_937_185_463_71, 1e-12), "{i:?}");
        assert!(near(i.upper, 0.378_926_826_545_313_9, 1e-12), "{i:?}");
        let i = clopper_pearson(47, 50, 0.90);
        assert!(near(i.lower, 0.852_162_823_635_818_8, 1e-12), "{i:?}");
        assert!(near(i.upper, 0.983_448_140_810_768_6, 1e-12), "{i:?}");
    }

    #[test]
    fn clopper_pearson_edges() {
        let i = clopper_pearson(0, 0, 0.95);
        assert!(i.estimate.is_nan());
        assert_eq!((i.lower, i.upper), (0.0, 1.0));
        // More successes than runs: all succeeded.
        assert_eq!(clopper_pearson(12, 10, 0.95), clopper_pearson(10, 10, 0.95));
        // Confidence 1 (and NaN) is the whole range; 0 is a point-ish interval.
        let i = clopper_pearson(3, 10, 1.0);
        assert_eq!((i.lower, i.upper), (0.0, 1.0));
        let i = clopper_pearson(3, 10, f64::NAN);
        assert_eq!((i.lower, i.upper), (0.0, 1.0));
        let i = clopper_pearson(3, 10, 1.5);
        assert_eq!((i.lower, i.upper), (0.0, 1.0));
        let i = clopper_pearson(3, 10, -1.0);
        assert!(i.lower < i.upper && i.lower > 0.0 && i.upper < 1.0);
        // Larger confidence, wider interval; more runs, narrower.
        let (a, b) = (
            clopper_pearson(30, 100, 0.9),
            clopper_pearson(30, 100, 0.99),
        );
        assert!(b.lower < a.lower && a.upper < b.upper);
        let c = clopper_pearson(300, 1000, 0.9);
        assert!(c.upper - c.lower < a.upper - a.lower);
        // Huge counts stay finite and around the frequency.
        let i = clopper_pearson(1_000_000, 10_000_000, 0.95);
        assert!(
            i.lower < 0.1 && 0.1 < i.upper && i.upper - i.lower < 1e-3,
            "{i:?}"
        );
    }

    /// The binomial probability of `k` successes in `n` runs.
    fn binomial_pmf(k: u64, n: u64, p: f64) -> f64 {
        let (k, n) = (k as f64, n as f64);
        (ln_gamma(n + 1.0) - ln_gamma(k + 1.0) - ln_gamma(n - k + 1.0)
            + k * p.ln()
            + (n - k) * (1.0 - p).ln())
        .exp()
    }

    #[test]
    fn clopper_pearson_covers_at_least_the_confidence() {
        // Coverage over the exact binomial distribution, for a few p and n.
        for &(p, n) in &[(0.3, 50), (0.05, 40), (0.5, 17), (0.9, 100)] {
            let coverage: f64 = (0..=n)
                .filter(|&k| clopper_pearson(k, n, 0.95).contains(p))
                .map(|k| binomial_pmf(k, n, p))
                .sum();
            assert!(coverage >= 0.95, "p = {p}, n = {n}: coverage {coverage}");
            assert!(coverage <= 1.0 + 1e-12);
        }
    }

    #[test]
    fn beta_posterior_hand_computed() {
        // Uniform prior, no runs: Beta(1, 1), the quantiles are the levels.
        let i = beta_posterior(0, 0, 0.5, 2.0, 0.95);
        assert!(near(i.estimate, 0.5, 1e-15));
        assert!(
            near(i.lower, 0.025, 1e-12) && near(i.upper, 0.975, 1e-12),
            "{i:?}"
        );
        // Uniform prior, 0 of 9: Beta(1, 10), quantile q = 1 − (1 − p)^(1/10).
        let i = beta_posterior(0, 9, 0.5, 2.0, 0.95);
        assert!(near(i.estimate, 1.0 / 11.0, 1e-15));
        assert!(near(i.lower, 1.0 - 0.975f64.powf(0.1), 1e-12), "{i:?}");
        assert!(near(i.upper, 1.0 - 0.025f64.powf(0.1), 1e-12), "{i:?}");
        // Uniform prior, 9 of 9: Beta(10, 1), quantile q = p^(1/10).
        let i = beta_posterior(9, 9, 0.5, 2.0, 0.90);
        assert!(near(i.estimate, 10.0 / 11.0, 1e-15));
        assert!(near(i.lower, 0.05f64.powf(0.1), 1e-12), "{i:?}");
        assert!(near(i.upper, 0.95f64.powf(0.1), 1e-12), "{i:?}");
        // Uniform prior, 3 of 10: Beta(4, 8) (30-digit references).
        let i = beta_posterior(3, 10, 0.5, 2.0, 0.95);
        assert!(near(i.estimate, 1.0 / 3.0, 1e-15));
        assert!(near(i.lower, 0.109_263_443_819_098_1, 1e-12), "{i:?}");
        assert!(near(i.upper, 0.609_742_559_572_421_2, 1e-12), "{i:?}");
        // Haldane prior (weight 0), 3 of 10: Beta(3, 7), mean = frequency.
        let i = beta_posterior(3, 10, 0.8, 0.0, 0.95);
        assert!(near(i.estimate, 0.3, 1e-15));
        assert!(near(i.lower, 0.074_854_631_419_691_81, 1e-12), "{i:?}");
        assert!(near(i.upper, 0.600_093_573_716_312_1, 1e-12), "{i:?}");
        // Prior 0.9 worth 10 runs, 7 of 10: Beta(16, 4), mean 0.8, 90 %.
        let i = beta_posterior(7, 10, 0.9, 10.0, 0.90);
        assert!(near(i.estimate, 0.8, 1e-15));
        assert!(near(i.lower, 0.640_574_350_359_627, 1e-12), "{i:?}");
        assert!(near(i.upper, 0.924_706_183_431_124_3, 1e-12), "{i:?}");
    }

    #[test]
    fn beta_posterior_zero_parameters_are_point_masses() {
        let point = |p: f64| Interval {
            estimate: p,
            lower: p,
            upper: p,
        };
        // Prior 0 and no success: Beta(0, ·), the point mass at 0.
        assert_eq!(beta_posterior(0, 10, 0.0, 5.0, 0.95), point(0.0));
        // Prior 1 and no failure: Beta(·, 0), the point mass at 1.
        assert_eq!(beta_posterior(10, 10, 1.0, 5.0, 0.95), point(1.0));
        // Weight 0: the same at the extremes of the data.
        assert_eq!(beta_posterior(0, 4, 0.5, 0.0, 0.95), point(0.0));
        assert_eq!(beta_posterior(4, 4, 0.5, 0.0, 0.95), point(1.0));
        // Prior 0 but some successes: a proper posterior Beta(3, 5 + 7).
        let i = beta_posterior(3, 10, 0.0, 5.0, 0.95);
        assert!(near(i.estimate, 0.2, 1e-15) && i.lower > 0.0 && i.upper < 1.0);
        // Prior 1 worth 5 runs, 3 of 10: Beta(8, 7).
        let i = beta_posterior(3, 10, 1.0, 5.0, 0.95);
        assert!(near(i.estimate, 8.0 / 15.0, 1e-15));
        // No runs and no weight: nothing known.
        let i = beta_posterior(0, 0, 0.5, 0.0, 0.95);
        assert!(i.estimate.is_nan());
        assert_eq!((i.lower, i.upper), (0.0, 1.0));
        // No runs, a prior of 0 with weight: the prior's point mass.
        assert_eq!(beta_posterior(0, 0, 0.0, 3.0, 0.95), point(0.0));
        // Infinite weight: the prior itself.
        assert_eq!(beta_posterior(1, 10, 0.7, f64::INFINITY, 0.95), point(0.7));
        // Bad inputs are read sensibly and never give NaN with runs.
        for &(prior, weight) in &[
            (f64::NAN, 1.0),
            (-0.5, 2.0),
            (1.5, 2.0),
            (0.5, f64::NAN),
            (0.5, -3.0),
            (0.3, 1e-300),
            (0.3, 1e12),
        ] {
            for &(k, n) in &[(0, 1), (1, 1), (3, 7), (9, 3)] {
                let i = beta_posterior(k, n, prior, weight, 0.95);
                assert!(!i.estimate.is_nan(), "{prior} {weight} {k}/{n}: {i:?}");
                assert!(0.0 <= i.lower && i.lower <= i.estimate, "{i:?}");
                assert!(i.estimate <= i.upper && i.upper <= 1.0, "{i:?}");
            }
        }
    }

    #[test]
    fn beta_posterior_with_a_weak_prior_approaches_the_frequency() {
        let i = beta_posterior(300, 1000, 0.9, 1e-9, 0.95);
        let c = clopper_pearson(300, 1000, 0.95);
        assert!(near(i.estimate, 0.3, 1e-9));
        // The credible interval sits inside the conservative exact one.
        assert!(c.lower < i.lower && i.upper < c.upper);
        assert!(near(i.lower, c.lower, 2e-3) && near(i.upper, c.upper, 2e-3));
    }
}
