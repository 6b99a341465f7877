//! Ground truth for the runtime fits: samples drawn from each family with
//! known parameters must be recognised (by AIC), estimated within a few
//! standard errors, and pass the Kolmogorov–Smirnov test against the fit.
//! Five seeds per family, so that no single lucky draw carries the test.
//!
//! The assertions are statistical, so some seed will eventually break one.
//! Over 1,000 seeds per family (measured while writing this test): the
//! exponential loses to the gamma in 14 % (accepted below, see there), the
//! normal to another family in 0.7 %, the lognormal in 0.1 %, the others
//! never; the KS p-value of the fit is at most 0.01 in 1 % of the uniform
//! samples (its endpoints are estimated so precisely that the test is
//! barely conservative) and never for the others.

use plp_core::model::Distribution as ModelDistribution;
use plp_core::special::trigamma;
use plp_logs::fit::{Family, Fit, best_fit, fit};
use plp_logs::ks::ks_test;
use rand::SeedableRng;
use rand_distr::{Distribution, Exp, Gamma, LogNormal, Normal, Uniform};
use rand_pcg::Pcg64;

const N: usize = 1000;
const SEEDS: u64 = 5;
/// How many standard errors an estimate may be off.
const Z: f64 = 4.0;

/// `N` samples from `family` with the test's parameters: uniform(2, 5),
/// exponential(0.5), normal(10, 2) (all positive in practice: 5 sd above
/// 0), gamma(2, 1.5), lognormal(1, 0.5), constant(3). Each family and seed
/// has its own stream.
fn draw(family: Family, seed: u64) -> Vec<f64> {
    let index = Family::ALL.iter().position(|&f| f == family).unwrap_or(0) as u64;
    let mut rng = Pcg64::seed_from_u64(1000 * index + seed);
    fn take(d: impl Distribution<f64>, rng: &mut Pcg64) -> Vec<f64> {
        (0..N).map(|_| d.sample(rng)).collect()
    }
    match family {
        Family::Constant => vec![3.0; N],
        Family::Uniform => take(Uniform::new(2.0, 5.0).expect("valid"), &mut rng),
        Family::Exponential => take(Exp::new(0.5).expect("valid"), &mut rng),
        Family::Normal => take(Normal::new(10.0, 2.0).expect("valid"), &mut rng),
        Family::Gamma => take(Gamma::new(2.0, 1.5).expect("valid"), &mut rng),
        Family::LogNormal => take(LogNormal::new(1.0, 0.5).expect("valid"), &mut rng),
    }
}

fn param(fit: &Fit, key: &str) -> f64 {
    fit.param(key).expect("the family's parameter")
}

/// Asserts `|estimate − truth| <= Z · se`.
fn within(what: &str, estimate: f64, truth: f64, se: f64) {
    assert!(
        (estimate - truth).abs() <= Z * se,
        "{what}: {estimate} is more than {Z} standard errors ({se}) from {truth}"
    );
}

/// The standard errors of the gamma MLE at shape `k`, scale `theta`, from
/// the inverse Fisher information: var(k) = k / (n (k ψ'(k) − 1)),
/// var(θ) = θ² ψ'(k) / (n (k ψ'(k) − 1)).
fn gamma_se(k: f64, theta: f64) -> (f64, f64) {
    let n = N as f64;
    let det = k * trigamma(k) - 1.0;
    (
        (k / (n * det)).sqrt(),
        (theta * theta * trigamma(k) / (n * det)).sqrt(),
    )
}

fn check_parameters(family: Family, best: &Fit, seed: u64) {
    let n = N as f64;
    let tag = |p: &str| format!("{} seed {seed} {p}", family.name());
    match family {
        Family::Constant => {
            assert_eq!(best.params, vec![("value", 3.0)]);
            assert_eq!(best.distribution(), ModelDistribution::constant(3.0));
        }
        Family::Uniform => {
            // min − 2 and 5 − max are about exponential with mean 3/(n + 1).
            let (lo, hi) = (param(best, "lo"), param(best, "hi"));
            assert!(
                (2.0..2.0 + 10.0 * 3.0 / n).contains(&lo),
                "{}: {lo}",
                tag("lo")
            );
            assert!(
                (5.0 - 10.0 * 3.0 / n..5.0).contains(&hi),
                "{}: {hi}",
                tag("hi")
            );
        }
        Family::Exponential => within(&tag("rate"), param(best, "rate"), 0.5, 0.5 / n.sqrt()),
        Family::Normal => {
            within(&tag("mean"), param(best, "mean"), 10.0, 2.0 / n.sqrt());
            within(&tag("sd"), param(best, "sd"), 2.0, 2.0 / (2.0 * n).sqrt());
        }
        Family::Gamma => {
            let (se_k, se_theta) = gamma_se(2.0, 1.5);
            within(&tag("shape"), param(best, "shape"), 2.0, se_k);
            within(&tag("scale"), param(best, "scale"), 1.5, se_theta);
        }
        Family::LogNormal => {
            within(&tag("mu"), param(best, "mu"), 1.0, 0.5 / n.sqrt());
            within(
                &tag("sigma"),
                param(best, "sigma"),
                0.5,
                0.5 / (2.0 * n).sqrt(),
            );
        }
    }
}

#[test]
fn best_fit_recovers_each_family() {
    for family in Family::ALL {
        for seed in 0..SEEDS {
            let xs = draw(family, seed);
            let best = best_fit(&xs).expect("some family fits");
            let chosen = if family == Family::Exponential && best.family == Family::Gamma {
                // The exponential is the gamma of shape 1: AIC takes the
                // gamma whenever twice the log-likelihood gain of the extra
                // parameter exceeds 2, in about 16 % of exponential samples.
                // Then the gamma must be that exponential: shape 1 within
                // its error, and a gain no larger than chance allows (the
                // gain is χ²₁ distributed, below 10.83 with 99.9 %).
                let e = fit(Family::Exponential, &xs).expect("exponential fits");
                let gain = 2.0 * (best.log_likelihood - e.log_likelihood);
                assert!(gain < 10.83, "seed {seed}: gamma gains {gain}");
                let (se_k, _) = gamma_se(1.0, 2.0);
                within(
                    "exponential as gamma shape",
                    param(&best, "shape"),
                    1.0,
                    se_k,
                );
                e
            } else {
                assert_eq!(best.family, family, "seed {seed}: {best:?}");
                best.clone()
            };
            check_parameters(family, &chosen, seed);
            // The fit (and the rounded distribution the model will state)
            // passes the Kolmogorov–Smirnov test.
            let t = ks_test(&xs, |x| best.cdf(x));
            assert!(t.p_value > 0.01, "{} seed {seed}: {t:?}", family.name());
            let model = best.distribution();
            assert_eq!(model.kind_name(), best.family.name());
            let t = ks_test(&xs, |x| model.cdf(x));
            assert!(
                t.p_value > 0.01,
                "{} seed {seed}: rounded {t:?}",
                family.name()
            );
        }
    }
}

#[test]
fn a_wrong_family_fails_the_ks_test() {
    // Gamma(2, 1.5) samples forced into a uniform or a normal: the KS test
    // rejects them, while the gamma fit passes.
    let xs = draw(Family::Gamma, 0);
    for wrong in [Family::Uniform, Family::Normal] {
        let f = fit(wrong, &xs).expect("fits");
        let t = ks_test(&xs, |x| f.cdf(x));
        assert!(t.p_value < 1e-4, "{}: {t:?}", wrong.name());
    }
    let g = fit(Family::Gamma, &xs).expect("fits");
    assert!(ks_test(&xs, |x| g.cdf(x)).p_value > 0.01);
}

#[test]
fn exponential_samples_mostly_choose_the_exponential() {
    // Over 40 seeds the smaller family wins clearly more often than not
    // (expected about 84 %).
    let wins = (0..40)
        .filter(|&seed| {
            let xs = draw(Family::Exponential, 100 + seed);
            best_fit(&xs).expect("fits").family == Family::Exponential
        })
        .count();
    assert!(wins >= 26, "{wins} of 40");
}

#[test]
fn families_are_named_in_json_as_the_model_writes_them() {
    for f in plp_logs::fit::Family::ALL {
        assert_eq!(serde_json::to_value(f).expect("serialises"), f.name());
    }
}
