//! Maximum-likelihood fits of the runtime families of the model
//! ([`Distribution`]) to observed durations, and the choice between them by
//! Akaike's information criterion.
//!
//! Each family's maximum-likelihood estimate (MLE), for samples `x₁ … xₙ`:
//!
//! | family | needs | estimate |
//! |---|---|---|
//! | constant | `n >= 1`, all equal within 1e-9 (relative) | the value (midpoint of min and max) |
//! | uniform | `n >= 2`, `max > min` | `lo = min`, `hi = max` |
//! | exponential | `n >= 2`, all `x >= 0`, mean `> 0` | `rate = 1 / mean` |
//! | normal | `n >= 2` | the mean, and `sd = √(Σ(x − mean)² / n)` (divided by `n`, not `n − 1`) |
//! | gamma | `n >= 2`, all `x > 0`, not all equal | Newton's method on the shape, `scale = mean / shape` |
//! | lognormal | `n >= 2`, all `x > 0` | the mean and MLE sd of `ln x` |
//!
//! Every sample must be finite, or no family fits. The gamma shape `k`
//! solves `ln k − ψ(k) = s` with `s = ln(mean) − mean(ln x) > 0`, by Newton's
//! method (safeguarded by bisection) from Minka's closed-form approximation
//! `k ≈ (3 − s + √((s − 3)² + 24s)) / (12s)`; `s` is summed as
//! `mean(d − ln(1 + d))` with `d = x/mean − 1`, whose terms are never
//! negative, so that nearly equal samples keep its digits. Each fit takes
//! one or two passes over the samples (O(n)); the Newton iterations are
//! O(1) each. The sums are taken on the samples divided by a power of two
//! near the largest magnitude, so huge and tiny durations neither overflow
//! nor underflow. A standard deviation (normal, lognormal) that comes out
//! 0 or below the resolution of the mean is floored at
//! `max(|mean|·ε, f64::MIN_POSITIVE)`, so that the fit stays a valid
//! distribution.
//!
//! The choice ([`best_fit`]) takes the smallest AIC `= 2k − 2 ln L` (`k`
//! parameters, `L` the maximized likelihood): the likelihood rewards a close
//! description, the `2k` penalizes flexibility. A constant sample is
//! described *exactly* by the constant family: its likelihood is that of a
//! point mass, `+∞`, so its AIC is `−∞` and it always wins. Where one family
//! contains another (the exponential is the gamma of shape 1) AIC picks the
//! larger one in about one sample in six drawn from the smaller (when twice
//! the log-likelihood gain exceeds 2); both then describe the sample alike.
//!
//! ```
//! use plp_logs::fit::{Family, fit};
//! let xs = [1.0, 2.0, 4.0, 1.5, 0.5, 3.0];
//! let e = fit(Family::Exponential, &xs).expect("positive durations");
//! assert!((e.param("rate").expect("a rate") - 0.5).abs() < 1e-15);
//! assert_eq!(e.distribution().to_string(), "exponential(0.5)");
//! ```

use plp_core::Decimal;
use plp_core::decimal::MAX_SCALE;
use plp_core::model::Distribution;
use plp_core::special::{digamma, gamma_p, ln_gamma, normal_cdf, trigamma};

/// A family of runtime distributions, as in [`Distribution`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Family {
    /// Always the same duration (1 parameter: `value`).
    Constant,
    /// Uniform on `[lo, hi]` (2 parameters).
    Uniform,
    /// Exponential with a `rate` (1 parameter).
    Exponential,
    /// Normal with a `mean` and an `sd` (2 parameters).
    Normal,
    /// Gamma with a `shape` and a `scale` (2 parameters).
    Gamma,
    /// Log-normal with the `mu` and `sigma` of the logarithm (2 parameters);
    /// `lognormal` in JSON, as the model writes it.
    #[serde(rename = "lognormal")]
    LogNormal,
}

impl Family {
    /// Every family, in the order [`fit_all`] returns them and ties of
    /// [`best_fit`] are broken (simpler families first).
    pub const ALL: [Family; 6] = [
        Family::Constant,
        Family::Uniform,
        Family::Exponential,
        Family::Normal,
        Family::Gamma,
        Family::LogNormal,
    ];

    /// The family's name as the model writes it (`"constant"`, `"uniform"`,
    /// `"exponential"`, `"normal"`, `"gamma"`, `"lognormal"`).
    pub fn name(self) -> &'static str {
        match self {
            Family::Constant => "constant",
            Family::Uniform => "uniform",
            Family::Exponential => "exponential",
            Family::Normal => "normal",
            Family::Gamma => "gamma",
            Family::LogNormal => "lognormal",
        }
    }
}

/// A family fitted to samples by maximum likelihood.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Fit {
    /// The family.
    pub family: Family,
    /// The estimated parameters, in the order the model writes them:
    /// constant `value`; uniform `lo`, `hi`; exponential `rate`; normal
    /// `mean`, `sd`; gamma `shape`, `scale`; lognormal `mu`, `sigma`.
    pub params: Vec<(&'static str, f64)>,
    /// The maximized log-likelihood `ln L` (`+∞` for a constant sample).
    pub log_likelihood: f64,
    /// Akaike's information criterion `2k − 2 ln L` (`−∞` for a constant
    /// sample); smaller is better.
    pub aic: f64,
}

/// Significant digits of the parameters of [`Fit::distribution`].
const SIGNIFICANT: u32 = 6;

impl Fit {
    /// The parameter named `key`, if the family has one.
    pub fn param(&self, key: &str) -> Option<f64> {
        self.params.iter().find(|(k, _)| *k == key).map(|&(_, v)| v)
    }

    /// A parameter for the formulas (NaN when missing, which only a
    /// hand-made `Fit` can lack).
    fn p(&self, key: &str) -> f64 {
        self.param(key).unwrap_or(f64::NAN)
    }

    /// The fitted distribution as the model states it, each parameter
    /// rounded to 6 significant digits ([`round_sig`]).
    ///
    /// The result passes validation: the uniform's `lo` is rounded down and
    /// `hi` up (so every sample stays inside and `lo <= hi`), and the
    /// parameters that must be positive (`rate`, `sd`, `shape`, `scale`,
    /// `sigma`) stay positive. A decimal holds at most 18 digits after the
    /// point and about 38 before, so a parameter below 1e-13 keeps fewer
    /// digits (those at 18 places; a positive one is at least 1e-18) and
    /// one beyond ±1e38 becomes ±1e38.
    pub fn distribution(&self) -> Distribution {
        let near = |k: &str| to_decimal(self.p(k), Toward::Nearest, false);
        let positive = |k: &str| to_decimal(self.p(k), Toward::Nearest, true);
        match self.family {
            Family::Constant => Distribution::Constant {
                value: near("value"),
            },
            Family::Uniform => Distribution::Uniform {
                lo: to_decimal(self.p("lo"), Toward::Down, false),
                hi: to_decimal(self.p("hi"), Toward::Up, false),
            },
            Family::Exponential => Distribution::Exponential {
                rate: positive("rate"),
            },
            Family::Normal => Distribution::Normal {
                mean: near("mean"),
                sd: positive("sd"),
            },
            Family::Gamma => Distribution::Gamma {
                shape: positive("shape"),
                scale: positive("scale"),
            },
            Family::LogNormal => Distribution::LogNormal {
                mu: near("mu"),
                sigma: positive("sigma"),
            },
        }
    }

    /// The fitted CDF `P(X <= x)`, with the unrounded parameters (the
    /// positive families are 0 below 0; the normal is not truncated).
    pub fn cdf(&self, x: f64) -> f64 {
        match self.family {
            Family::Constant => {
                if x < self.p("value") {
                    0.0
                } else {
                    1.0
                }
            }
            Family::Uniform => {
                let (lo, hi) = (self.p("lo"), self.p("hi"));
                if x < lo {
                    0.0
                } else if x >= hi {
                    1.0
                } else {
                    let width = hi - lo;
                    let u = if width.is_finite() {
                        (x - lo) / width
                    } else {
                        (x / 2.0 - lo / 2.0) / (hi / 2.0 - lo / 2.0)
                    };
                    u.clamp(0.0, 1.0)
                }
            }
            Family::Exponential => {
                if x <= 0.0 {
                    0.0
                } else {
                    -(-self.p("rate") * x).exp_m1()
                }
            }
            Family::Normal => normal_cdf((x - self.p("mean")) / self.p("sd")),
            Family::Gamma => {
                if x <= 0.0 {
                    0.0
                } else {
                    gamma_p(self.p("shape"), x / self.p("scale"))
                }
            }
            Family::LogNormal => {
                if x <= 0.0 {
                    0.0
                } else {
                    normal_cdf((x.ln() - self.p("mu")) / self.p("sigma"))
                }
            }
        }
    }
}

/// `x` rounded to `digits` significant decimal digits (1 to 17), to the
/// nearest (ties to even on the exact binary value). Zero, infinities and
/// NaN are returned as they are, and so is a value whose rounding would
/// overflow.
///
/// ```
/// use plp_logs::fit::round_sig;
/// assert_eq!(round_sig(3.14159265, 6), 3.14159);
/// assert_eq!(round_sig(0.000123456789, 3), 0.000123);
/// assert_eq!(round_sig(987654.0, 2), 990000.0);
/// ```
pub fn round_sig(x: f64, digits: u32) -> f64 {
    if !x.is_finite() || x == 0.0 {
        return x;
    }
    let digits = digits.clamp(1, 17) as usize;
    match format!("{:.*e}", digits - 1, x).parse::<f64>() {
        Ok(r) if r.is_finite() => r,
        _ => x,
    }
}

/// Which way [`to_decimal`] rounds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Toward {
    Nearest,
    Down,
    Up,
}

/// `x` as a decimal of [`SIGNIFICANT`] digits (fewer below 1e-13, where a
/// decimal's 18 places end), rounded as asked, within ±1e38; NaN is 0. With
/// `positive`, a result that is not positive becomes 1e-18.
fn to_decimal(x: f64, toward: Toward, positive: bool) -> Decimal {
    let d = to_decimal_unchecked(x, toward);
    if positive && d <= Decimal::ZERO {
        Decimal::new(1, MAX_SCALE).unwrap_or(Decimal::ONE)
    } else {
        d
    }
}

fn to_decimal_unchecked(x: f64, toward: Toward) -> Decimal {
    if x.is_nan() {
        return Decimal::ZERO;
    }
    if x.abs() >= 1e38 {
        let big = Decimal::new(10i128.pow(38), 0).unwrap_or(Decimal::ONE);
        return if x > 0.0 { big } else { -big };
    }
    let r = round_sig(x, SIGNIFICANT);
    let (nearest, unit) = match Decimal::from_f64(r) {
        Some(d) => {
            // One unit in the last of the significant digits.
            let text = format!("{r:e}");
            let exponent: i64 = text
                .rsplit('e')
                .next()
                .and_then(|e| e.parse().ok())
                .unwrap_or(0);
            let place = exponent - (i64::from(SIGNIFICANT) - 1);
            let unit = if place >= 0 {
                Decimal::new(10i128.pow(u32::try_from(place).unwrap_or(0)), 0)
            } else {
                let scale = u32::try_from(-place).unwrap_or(MAX_SCALE).min(MAX_SCALE);
                Decimal::new(1, scale)
            };
            (d, unit)
        }
        None => {
            // Too small for 6 digits in 18 places: round at the 18th.
            let text = format!("{x:.*}", MAX_SCALE as usize);
            (
                text.parse().unwrap_or(Decimal::ZERO),
                Decimal::new(1, MAX_SCALE),
            )
        }
    };
    let Some(unit) = unit else {
        return nearest;
    };
    match toward {
        Toward::Nearest => nearest,
        Toward::Down if nearest.to_f64() > x => nearest.checked_sub(unit).unwrap_or(nearest),
        Toward::Up if nearest.to_f64() < x => nearest.checked_add(unit).unwrap_or(nearest),
        Toward::Down | Toward::Up => nearest,
    }
}

/// Fits `family` to `samples` by maximum likelihood; `None` when the family
/// cannot describe the samples or there are too few (fewer than 2; the
/// constant needs 1). See the [module documentation](self) for each
/// family's conditions and estimates. Never returns a NaN or infinite
/// parameter.
pub fn fit(family: Family, samples: &[f64]) -> Option<Fit> {
    let (min, max) = finite_range(samples)?;
    let n = samples.len() as f64;
    if family != Family::Constant && samples.len() < 2 {
        return None;
    }
    let (params, log_likelihood) = match family {
        Family::Constant => {
            let tolerance = 1e-9 * min.abs().max(max.abs());
            if max - min > tolerance {
                return None;
            }
            (vec![("value", min + (max - min) / 2.0)], f64::INFINITY)
        }
        Family::Uniform => {
            if max <= min {
                return None;
            }
            let width = max - min;
            let ln_width = if width.is_finite() {
                width.ln()
            } else {
                (max / 2.0 - min / 2.0).ln() + std::f64::consts::LN_2
            };
            (vec![("lo", min), ("hi", max)], -n * ln_width)
        }
        Family::Exponential => {
            if min < 0.0 || max <= 0.0 {
                return None;
            }
            let mean = scaled_mean(samples, scale_for(max));
            let rate = 1.0 / mean;
            (vec![("rate", rate)], -n * (mean.ln() + 1.0))
        }
        Family::Normal => {
            let (mean, sd, ll) =
                normal_mle(samples.iter().copied(), n, scale_for(max_abs(min, max)));
            (vec![("mean", mean), ("sd", sd)], ll)
        }
        Family::Gamma => {
            if min <= 0.0 {
                return None;
            }
            let (shape, scale, ll) = gamma_mle(samples, n, scale_for(max))?;
            (vec![("shape", shape), ("scale", scale)], ll)
        }
        Family::LogNormal => {
            if min <= 0.0 {
                return None;
            }
            let logs = samples.iter().map(|x| x.ln());
            let lmax = max_abs(min.ln(), max.ln());
            let (mu, sigma, ll) = normal_mle(logs, n, scale_for(lmax));
            // The density of x is that of ln x divided by x: Σ ln x = n·mu.
            (vec![("mu", mu), ("sigma", sigma)], ll - n * mu)
        }
    };
    if log_likelihood.is_nan() || params.iter().any(|(_, v)| !v.is_finite()) {
        return None;
    }
    let k = params.len() as f64;
    Some(Fit {
        family,
        params,
        log_likelihood,
        aic: 2.0 * k - 2.0 * log_likelihood,
    })
}

/// Every family that fits `samples` ([`fit`]), in [`Family::ALL`] order.
pub fn fit_all(samples: &[f64]) -> Vec<Fit> {
    Family::ALL
        .iter()
        .filter_map(|&family| fit(family, samples))
        .collect()
}

/// The fit with the smallest AIC among [`fit_all`]'s (ties go to the
/// earlier family of [`Family::ALL`]); `None` when no family fits (no
/// samples, or a non-finite one).
///
/// ```
/// use plp_logs::fit::{Family, best_fit};
/// // 100 durations spread evenly over [2, 5]: uniform.
/// let xs: Vec<f64> = (0..100).map(|i| 2.0 + 3.0 * (i as f64 + 0.5) / 100.0).collect();
/// let best = best_fit(&xs).expect("a fit");
/// assert_eq!(best.family, Family::Uniform);
/// assert_eq!(best.distribution().to_string(), "uniform(2.015, 4.985)");
/// // A constant sample is described exactly.
/// assert_eq!(best_fit(&[3.0; 5]).expect("a fit").family, Family::Constant);
/// ```
pub fn best_fit(samples: &[f64]) -> Option<Fit> {
    let mut best: Option<Fit> = None;
    for f in fit_all(samples) {
        if best.as_ref().is_none_or(|b| f.aic < b.aic) {
            best = Some(f);
        }
    }
    best
}

/// The smallest and largest sample, when there is one and all are finite.
fn finite_range(samples: &[f64]) -> Option<(f64, f64)> {
    let mut range: Option<(f64, f64)> = None;
    for &x in samples {
        if !x.is_finite() {
            return None;
        }
        range = Some(match range {
            None => (x, x),
            Some((lo, hi)) => (lo.min(x), hi.max(x)),
        });
    }
    range
}

fn max_abs(a: f64, b: f64) -> f64 {
    a.abs().max(b.abs())
}

/// A power of two near `largest` (a magnitude), to divide samples by before
/// summing: exact, and it keeps the sums of n values in `[−2n, 2n]`.
fn scale_for(largest: f64) -> f64 {
    if largest > 0.0 && largest.is_finite() {
        let e = largest.log2().floor().clamp(-1000.0, 1000.0) as i32;
        2f64.powi(e)
    } else {
        1.0
    }
}

/// The mean, summed on the samples divided by `scale`.
fn scaled_mean(samples: &[f64], scale: f64) -> f64 {
    let sum: f64 = samples.iter().map(|x| x / scale).sum();
    sum / samples.len() as f64 * scale
}

/// The normal MLE of `values` (`n` of them, summed divided by `scale`):
/// the mean, the floored standard deviation and the log-likelihood.
fn normal_mle(values: impl Iterator<Item = f64> + Clone, n: f64, scale: f64) -> (f64, f64, f64) {
    let mean_s = values.clone().map(|v| v / scale).sum::<f64>() / n;
    let (mut dev, mut dev2) = (0.0f64, 0.0f64);
    for v in values {
        let d = v / scale - mean_s;
        dev += d;
        dev2 += d * d;
    }
    // The corrected two-pass variance.
    let var_s = ((dev2 - dev * dev / n) / n).max(0.0);
    let mean = mean_s * scale;
    let sd_mle = var_s.sqrt() * scale;
    let sd = sd_mle.max((mean.abs() * f64::EPSILON).max(f64::MIN_POSITIVE));
    let ratio = (sd_mle / sd).powi(2);
    let ll = -0.5 * n * (2.0 * std::f64::consts::PI).ln() - n * sd.ln() - 0.5 * n * ratio;
    (mean, sd, ll)
}

/// `d − ln(1 + d)` for `d > −1`, accurate near 0 (where it is `d²/2`).
fn d_minus_ln1p(d: f64) -> f64 {
    if d.abs() < 0.01 {
        // d²/2 − d³/3 + d⁴/4 − …, to d¹¹ (the rest is below 1e-18 relative).
        let mut sum = 0.0;
        let mut power = d * d;
        for j in 2..=11 {
            let term = power / f64::from(j);
            sum += if j % 2 == 0 { term } else { -term };
            power *= d;
        }
        sum
    } else {
        d - d.ln_1p()
    }
}

/// `d − ln(1 + d)` with `d = x/mean − 1`, for `x, mean > 0`: near 0 from
/// `d` (no cancellation), elsewhere from the ratio (which keeps its digits
/// even when `x` is negligible next to the mean and `d` rounds to −1).
fn gamma_term(x: f64, mean: f64) -> f64 {
    let d = (x - mean) / mean;
    if d.abs() < 0.5 {
        d_minus_ln1p(d)
    } else {
        let ratio = x / mean;
        let ln_ratio = if ratio >= f64::MIN_POSITIVE {
            ratio.ln()
        } else {
            x.ln() - mean.ln()
        };
        d - ln_ratio
    }
}

/// The gamma MLE of positive samples: shape, scale and log-likelihood.
fn gamma_mle(samples: &[f64], n: f64, scale: f64) -> Option<(f64, f64, f64)> {
    let mean = scaled_mean(samples, scale);
    if !(mean > 0.0 && mean.is_finite()) {
        return None;
    }
    // s = ln(mean) − mean(ln x) = mean(d − ln(1 + d)), d = x/mean − 1,
    // up to a term of the order of (mean(d))², which vanishes.
    let s = samples.iter().map(|&x| gamma_term(x, mean)).sum::<f64>() / n;
    if !(s > 0.0 && s.is_finite()) {
        return None;
    }
    let shape = gamma_shape(s)?;
    let theta = mean / shape;
    if !(theta > 0.0 && theta.is_finite()) {
        return None;
    }
    // ln L / n = −ln(mean) − (k − 1)s + (k ln k − k − ln Γ(k)).
    let ll = n * (-mean.ln() - (shape - 1.0) * s + stirling_part(shape));
    Some((shape, theta, ll))
}

/// `ln k − ψ(k)`, accurate also for large `k` (where it is about `1/(2k)`).
fn ln_minus_digamma(k: f64) -> f64 {
    if k >= 10.0 {
        let r = 1.0 / (k * k);
        0.5 / k
            + r * (1.0 / 12.0
                - r * (1.0 / 120.0
                    - r * (1.0 / 252.0
                        - r * (1.0 / 240.0
                            - r * (1.0 / 132.0 - r * (691.0 / 32_760.0 - r / 12.0))))))
    } else {
        k.ln() - digamma(k)
    }
}

/// `ψ'(k) − 1/k`, accurate also for large `k` (where it is about `1/(2k²)`).
fn trigamma_minus_inv(k: f64) -> f64 {
    if k >= 10.0 {
        let r = 1.0 / (k * k);
        r * (0.5
            + (1.0 / 6.0
                - r * (1.0 / 30.0
                    - r * (1.0 / 42.0
                        - r * (1.0 / 30.0
                            - r * (5.0 / 66.0 - r * (691.0 / 2_730.0 - r * 7.0 / 6.0))))))
                / k)
    } else {
        trigamma(k) - 1.0 / k
    }
}

/// `k ln k − k − ln Γ(k)`, by Stirling's series for large `k` (where the
/// direct difference would cancel).
fn stirling_part(k: f64) -> f64 {
    if k >= 20.0 {
        let r = 1.0 / (k * k);
        0.5 * (k / (2.0 * std::f64::consts::PI)).ln()
            - (1.0 / 12.0 - r * (1.0 / 360.0 - r * (1.0 / 1260.0 - r / 1680.0))) / k
    } else {
        k * k.ln() - k - ln_gamma(k)
    }
}

/// The gamma shape `k` with `ln k − ψ(k) = s` (`s > 0`): Newton's method
/// from Minka's approximation, kept inside a shrinking bracket (the left
/// side decreases in `k`).
fn gamma_shape(s: f64) -> Option<f64> {
    let start = if s <= 3.0 {
        (3.0 - s + ((s - 3.0).powi(2) + 24.0 * s).sqrt()) / (12.0 * s)
    } else {
        // The same, rationalized: no cancellation for large s.
        2.0 / (((s - 3.0).powi(2) + 24.0 * s).sqrt() + s - 3.0)
    };
    if !(start > 0.0 && start.is_finite()) {
        return None;
    }
    let (mut lo, mut hi) = (0.0f64, f64::INFINITY);
    let mut k = start;
    for _ in 0..200 {
        let f = ln_minus_digamma(k) - s;
        if f == 0.0 {
            return Some(k);
        }
        if f > 0.0 {
            lo = lo.max(k);
        } else {
            hi = hi.min(k);
        }
        // f'(k) = 1/k − ψ'(k) < 0.
        let mut next = k + f / trigamma_minus_inv(k);
        if !(next > lo && next < hi) {
            next = if hi.is_infinite() {
                2.0 * k
            } else if lo == 0.0 {
                hi / 2.0
            } else {
                (lo * hi).sqrt()
            };
        }
        if !next.is_finite() || next <= 0.0 {
            return None;
        }
        if (next - k).abs() <= 4.0 * f64::EPSILON * k {
            return Some(next);
        }
        k = next;
    }
    k.is_finite().then_some(k)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol * b.abs().max(1.0)
    }

    #[test]
    fn names_and_order() {
        let names: Vec<_> = Family::ALL.iter().map(|f| f.name()).collect();
        assert_eq!(
            names,
            [
                "constant",
                "uniform",
                "exponential",
                "normal",
                "gamma",
                "lognormal"
            ]
        );
        // The model writes the same names.
        assert_eq!(
            Distribution::lognormal(1.0, 0.5).kind_name(),
            Family::LogNormal.name()
        );
    }

    #[test]
    fn closed_form_estimates() {
        let xs = [1.0, 2.0, 3.0, 4.0, 10.0];
        let u = fit(Family::Uniform, &xs).expect("uniform");
        assert_eq!(u.params, vec![("lo", 1.0), ("hi", 10.0)]);
        assert!(close(u.log_likelihood, -5.0 * 9f64.ln(), 1e-15));
        assert!(close(u.aic, 4.0 + 10.0 * 9f64.ln(), 1e-15));
        let e = fit(Family::Exponential, &xs).expect("exponential");
        assert!(close(e.p("rate"), 0.25, 1e-15));
        assert!(close(e.log_likelihood, -5.0 * (4f64.ln() + 1.0), 1e-14));
        let nrm = fit(Family::Normal, &xs).expect("normal");
        // mean 4, MLE variance (9 + 4 + 1 + 0 + 36)/5 = 10.
        assert!(close(nrm.p("mean"), 4.0, 1e-15) && close(nrm.p("sd"), 10f64.sqrt(), 1e-15));
        let direct: f64 = xs
            .iter()
            .map(|x| {
                let z = (x - 4.0) / 10f64.sqrt();
                -0.5 * z * z - (2.0 * std::f64::consts::PI * 10.0).sqrt().ln()
            })
            .sum();
        assert!(close(nrm.log_likelihood, direct, 1e-13));
        let ln = fit(Family::LogNormal, &xs).expect("lognormal");
        let logs: Vec<f64> = xs.iter().map(|x| x.ln()).collect();
        let mu = logs.iter().sum::<f64>() / 5.0;
        let var = logs.iter().map(|l| (l - mu).powi(2)).sum::<f64>() / 5.0;
        assert!(close(ln.p("mu"), mu, 1e-14) && close(ln.p("sigma"), var.sqrt(), 1e-14));
        let direct: f64 = logs
            .iter()
            .map(|l| {
                -0.5 * (l - mu).powi(2) / var - 0.5 * (2.0 * std::f64::consts::PI * var).ln() - l
            })
            .sum();
        assert!(close(ln.log_likelihood, direct, 1e-13));
    }

    #[test]
    fn gamma_solves_the_likelihood_equation() {
        let xs = [0.5, 1.2, 2.0, 2.2, 3.1, 4.8, 0.9, 1.7];
        let g = fit(Family::Gamma, &xs).expect("gamma");
        let (k, theta) = (g.p("shape"), g.p("scale"));
        let n = xs.len() as f64;
        let mean = xs.iter().sum::<f64>() / n;
        let mean_ln = xs.iter().map(|x| x.ln()).sum::<f64>() / n;
        // ln k − ψ(k) = ln(mean) − mean(ln x), and k θ = mean.
        assert!(close(k.ln() - digamma(k), mean.ln() - mean_ln, 1e-12));
        assert!(close(k * theta, mean, 1e-14));
        let direct: f64 = xs
            .iter()
            .map(|x| (k - 1.0) * x.ln() - x / theta - k * theta.ln() - ln_gamma(k))
            .sum();
        assert!(close(g.log_likelihood, direct, 1e-12));
        // The likelihood is maximal: nearby shapes (with the scale that keeps
        // the mean) do worse.
        for dk in [-1e-3, 1e-3] {
            let k2 = k + dk;
            let t2 = mean / k2;
            let other: f64 = xs
                .iter()
                .map(|x| (k2 - 1.0) * x.ln() - x / t2 - k2 * t2.ln() - ln_gamma(k2))
                .sum();
            assert!(other < g.log_likelihood);
        }
    }

    #[test]
    fn gamma_shape_across_its_range() {
        // Samples whose s = ln(mean) − mean(ln x) spans tiny to large.
        for s in [1e-14, 1e-8, 1e-3, 0.1, 0.5, 1.0, 3.0, 10.0, 100.0] {
            let k = gamma_shape(s).expect("a shape");
            let f = ln_minus_digamma(k);
            assert!(close(f, s, 1e-12), "s = {s}: k = {k}, f = {f}");
        }
        // Large k: ln k − ψ(k) ≈ 1/(2k) + 1/(12k²).
        let k = gamma_shape(1e-10).expect("a shape");
        assert!(close(k, 0.5e10, 1e-9), "{k}");
        // The series and the direct forms agree where they meet.
        for k in [10.0f64, 20.0] {
            let direct = k.ln() - digamma(k);
            assert!(close(ln_minus_digamma(k), direct, 1e-13));
            assert!(close(trigamma_minus_inv(k), trigamma(k) - 1.0 / k, 1e-12));
            assert!(close(stirling_part(k), k * k.ln() - k - ln_gamma(k), 1e-12));
        }
        assert!(close(
            d_minus_ln1p(0.009_999),
            0.009_999 - 0.009_999f64.ln_1p(),
            1e-10
        ));
        assert!(close(d_minus_ln1p(1e-9), 5e-19, 1e-8));
    }

    #[test]
    fn what_each_family_refuses() {
        assert!(fit_all(&[]).is_empty());
        assert!(best_fit(&[]).is_none());
        // One sample: only the constant.
        let one = fit_all(&[2.5]);
        assert_eq!(one.len(), 1);
        assert_eq!(one[0].family, Family::Constant);
        assert_eq!(one[0].params, vec![("value", 2.5)]);
        // A non-finite sample: nothing.
        assert!(fit_all(&[1.0, f64::NAN]).is_empty());
        assert!(fit_all(&[1.0, f64::INFINITY]).is_empty());
        // Negative samples: no exponential, gamma, lognormal.
        let fams = |xs: &[f64]| fit_all(xs).iter().map(|f| f.family).collect::<Vec<_>>();
        assert_eq!(fams(&[-1.0, 2.0, 3.0]), [Family::Uniform, Family::Normal]);
        // A zero: the exponential fits, gamma and lognormal do not.
        assert_eq!(
            fams(&[0.0, 2.0, 3.0]),
            [Family::Uniform, Family::Exponential, Family::Normal]
        );
        // All zero: the constant (and the normal with a floored sd).
        assert_eq!(fams(&[0.0, 0.0]), [Family::Constant, Family::Normal]);
        // Equal within 1e-9: the constant; beyond: not.
        let near = [5.0, 5.0 + 4e-9];
        assert!(fit(Family::Constant, &near).is_some());
        assert!(fit(Family::Constant, &[5.0, 5.0 + 6e-9]).is_none());
        assert!(fit(Family::Gamma, &[5.0, 5.0]).is_none());
        assert!(fit(Family::Uniform, &[5.0, 5.0]).is_none());
    }

    #[test]
    fn a_constant_sample_is_described_exactly() {
        let xs = [0.1, 0.1, 0.1];
        let c = fit(Family::Constant, &xs).expect("constant");
        assert_eq!(c.params, vec![("value", 0.1)]);
        assert_eq!(
            (c.log_likelihood, c.aic),
            (f64::INFINITY, f64::NEG_INFINITY)
        );
        let best = best_fit(&xs).expect("a fit");
        assert_eq!(best.family, Family::Constant);
        assert_eq!(best.distribution().to_string(), "constant(0.1)");
        let t = crate::ks::ks_test(&xs, |x| best.cdf(x));
        assert_eq!((t.statistic, t.p_value), (0.0, 1.0));
        let normal = fit(Family::Normal, &xs).expect("normal");
        assert!(normal.p("sd") > 0.0 && normal.log_likelihood.is_finite());
    }

    #[test]
    fn huge_and_tiny_durations() {
        for factor in [1e-300, 1e-200, 1e-30, 1.0, 1e30, 1e200, 1e300] {
            let xs: Vec<f64> = [1.0, 2.5, 3.0, 4.5, 7.0]
                .iter()
                .map(|x| x * factor)
                .collect();
            let all = fit_all(&xs);
            assert_eq!(all.len(), 5, "{factor}: {all:?}");
            for f in &all {
                for &(k, v) in &f.params {
                    assert!(v.is_finite(), "{factor} {:?} {k} = {v}", f.family);
                }
                assert!(!f.log_likelihood.is_nan() && !f.aic.is_nan());
                // The distribution passes validation's constraints.
                let d = f.distribution();
                for (k, v) in d.parameters() {
                    if matches!(k, "rate" | "sd" | "shape" | "scale" | "sigma") {
                        assert!(v > Decimal::ZERO, "{factor}: {d}");
                    }
                }
                if let Distribution::Uniform { lo, hi } = d {
                    assert!(lo <= hi);
                }
            }
            // Scale invariance: shapes and sigma do not depend on the unit,
            // and the log-likelihoods move by n ln(factor).
            let base = fit_all(&[1.0, 2.5, 3.0, 4.5, 7.0]);
            for (f, b) in all.iter().zip(&base) {
                if f.family == Family::Gamma {
                    assert!(close(f.p("shape"), b.p("shape"), 1e-12), "{factor}");
                }
                if f.family == Family::LogNormal {
                    assert!(close(f.p("sigma"), b.p("sigma"), 1e-9), "{factor}");
                }
                let shift = -5.0 * factor.ln();
                assert!(
                    close(f.log_likelihood, b.log_likelihood + shift, 1e-9),
                    "{factor} {:?}: {} vs {}",
                    f.family,
                    f.log_likelihood,
                    b.log_likelihood + shift
                );
            }
        }
        // Extremes of the range together.
        let xs = [f64::MAX, -f64::MAX, 0.0];
        let u = fit(Family::Uniform, &xs).expect("uniform");
        assert!(u.log_likelihood.is_finite() && (u.cdf(0.0) - 0.5).abs() < 1e-15);
        let nrm = fit(Family::Normal, &xs).expect("normal");
        assert!(nrm.p("sd").is_finite() && nrm.log_likelihood.is_finite());
        let tiny = [5e-324, 1e-323, 2e-323];
        for f in fit_all(&tiny) {
            assert!(f.params.iter().all(|(_, v)| v.is_finite()), "{f:?}");
        }
        // A sample negligible next to the others (x/mean − 1 rounds to −1).
        let g = fit(Family::Gamma, &[1e-20, 1.0, 2.0]).expect("gamma");
        let s = (1.0f64 / 1.0).ln() - (1e-20f64.ln() + 2f64.ln()) / 3.0;
        assert!(
            close(g.p("shape").ln() - digamma(g.p("shape")), s, 1e-12),
            "{g:?}"
        );
        let g = fit(Family::Gamma, &[1e-300, 1e300]).expect("gamma");
        assert!(
            g.params.iter().all(|(_, v)| v.is_finite() && *v > 0.0),
            "{g:?}"
        );
        // Nearly equal samples: a very large but finite shape.
        let xs = [1.0, 1.0 + 1e-7, 1.0 - 1e-7, 1.0 + 2e-7];
        let g = fit(Family::Gamma, &xs).expect("gamma");
        assert!(g.p("shape") > 1e12 && g.p("shape").is_finite());
        assert!(close(g.p("shape") * g.p("scale"), 1.0 + 0.5e-7, 1e-14));
    }

    #[test]
    fn rounding_for_the_model() {
        assert_eq!(round_sig(1.234_567_89, 6), 1.234_57);
        assert_eq!(round_sig(-1.234_567_89, 3), -1.23);
        assert_eq!(round_sig(0.0, 6), 0.0);
        assert!(round_sig(f64::NAN, 6).is_nan());
        assert_eq!(round_sig(f64::MAX, 6), 1.797_69e308);
        // 1.7977e308 would overflow.
        assert_eq!(round_sig(f64::MAX, 5), f64::MAX);
        assert_eq!(round_sig(1.234_567e-300, 4), 1.235e-300);
        let t = |x, toward| to_decimal(x, toward, false).to_string();
        assert_eq!(t(4.123_456_1, Toward::Nearest), "4.12346");
        assert_eq!(t(4.123_456_1, Toward::Down), "4.12345");
        assert_eq!(t(4.123_454_9, Toward::Up), "4.12346");
        assert_eq!(t(4.123_454_9, Toward::Down), "4.12345");
        assert_eq!(t(2.0, Toward::Down), "2");
        assert_eq!(t(0.1, Toward::Up), "0.1");
        assert_eq!(t(-0.001_234_567, Toward::Down), "-0.00123457");
        assert_eq!(t(123_456_789.0, Toward::Nearest), "123457000");
        assert_eq!(t(123_456_789.0, Toward::Down), "123456000");
        assert_eq!(t(1.234_567e-15, Toward::Nearest), "0.000000000000001235");
        assert_eq!(t(1.234_567e-15, Toward::Up), "0.000000000000001235");
        assert_eq!(t(1.234_567e-15, Toward::Down), "0.000000000000001234");
        assert_eq!(t(1e-25, Toward::Up), "0.000000000000000001");
        assert_eq!(t(1e-25, Toward::Nearest), "0");
        assert_eq!(t(5e40, Toward::Nearest), format!("1{}", "0".repeat(38)));
        assert_eq!(
            to_decimal(1e-25, Toward::Nearest, true).to_string(),
            "0.000000000000000001"
        );
        assert_eq!(
            to_decimal(f64::NAN, Toward::Nearest, true).to_string(),
            "0.000000000000000001"
        );
        // A uniform fit's rounded bounds enclose the samples.
        let xs = [2.000_001_6, 3.0, 4.999_998_4];
        let d = fit(Family::Uniform, &xs).expect("uniform").distribution();
        assert_eq!(d.to_string(), "uniform(2, 5)");
        let xs = [2.000_004_4, 3.0, 4.123_454_9];
        let d = fit(Family::Uniform, &xs).expect("uniform").distribution();
        assert_eq!(d.to_string(), "uniform(2, 4.12346)");
    }

    #[test]
    fn cdfs_of_the_fits() {
        let xs = [1.0, 2.0, 3.0, 4.0, 10.0];
        for f in fit_all(&xs) {
            let d = f.distribution();
            for x in [-1.0, 0.0, 0.5, 1.0, 2.2, 4.0, 9.0, 10.0, 20.0] {
                let (a, b) = (f.cdf(x), d.cdf(x));
                assert!((0.0..=1.0).contains(&a));
                // Rounding to 6 digits moves the CDF very little.
                assert!((a - b).abs() < 1e-5, "{:?} at {x}: {a} vs {b}", f.family);
            }
        }
        // A hand-made fit without its parameters: NaN, no panic.
        let broken = Fit {
            family: Family::Gamma,
            params: vec![],
            log_likelihood: 0.0,
            aic: 0.0,
        };
        assert!(broken.cdf(1.0).is_nan());
        assert_eq!(
            broken.distribution().to_string(),
            "gamma(0.000000000000000001, 0.000000000000000001)"
        );
    }
}
