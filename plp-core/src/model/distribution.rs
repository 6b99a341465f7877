//! Probability distributions of runtimes and delays, and values that depend
//! on conditions ("given …").

use serde::{Deserialize, Serialize};

use crate::decimal::Decimal;
use crate::expr::Expr;

/// A distribution of a duration, in time units.
///
/// ```
/// use plp_core::model::Distribution;
/// let d = Distribution::uniform(2.0, 5.0);
/// assert_eq!(d.to_string(), "uniform(2, 5)");
/// assert_eq!(d.mean(), Some(3.5));
/// ```
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum Distribution {
    /// Uniform on `[lo, hi]`.
    Uniform {
        /// Shortest duration.
        lo: Decimal,
        /// Longest duration.
        hi: Decimal,
    },
    /// Exponential with `rate` events per time unit (mean `1 / rate`).
    Exponential {
        /// λ > 0.
        rate: Decimal,
    },
    /// Normal with a mean and a standard deviation (truncated at 0 when sampled).
    Normal {
        /// μ.
        mean: Decimal,
        /// σ > 0.
        sd: Decimal,
    },
    /// Gamma with a shape `k` and a scale `θ` (mean `kθ`).
    Gamma {
        /// k > 0.
        shape: Decimal,
        /// θ > 0.
        scale: Decimal,
    },
    /// Log-normal: `exp(N(mu, sigma))`.
    LogNormal {
        /// Mean of the logarithm.
        mu: Decimal,
        /// Standard deviation of the logarithm, > 0.
        sigma: Decimal,
    },
    /// Always exactly `value`.
    Constant {
        /// The duration.
        value: Decimal,
    },
}

fn dec(v: f64) -> Decimal {
    // Non-finite inputs become an impossible parameter that validation reports.
    Decimal::from_f64(v).unwrap_or(-Decimal::ONE)
}

impl Distribution {
    /// `uniform(lo, hi)`.
    pub fn uniform(lo: f64, hi: f64) -> Distribution {
        Distribution::Uniform {
            lo: dec(lo),
            hi: dec(hi),
        }
    }
    /// `exponential(rate)`.
    pub fn exponential(rate: f64) -> Distribution {
        Distribution::Exponential { rate: dec(rate) }
    }
    /// `normal(mean, sd)`.
    pub fn normal(mean: f64, sd: f64) -> Distribution {
        Distribution::Normal {
            mean: dec(mean),
            sd: dec(sd),
        }
    }
    /// `gamma(shape, scale)`.
    pub fn gamma(shape: f64, scale: f64) -> Distribution {
        Distribution::Gamma {
            shape: dec(shape),
            scale: dec(scale),
        }
    }
    /// `lognormal(mu, sigma)`.
    pub fn lognormal(mu: f64, sigma: f64) -> Distribution {
        Distribution::LogNormal {
            mu: dec(mu),
            sigma: dec(sigma),
        }
    }
    /// `constant(value)`.
    pub fn constant(value: f64) -> Distribution {
        Distribution::Constant { value: dec(value) }
    }

    /// The distribution's name as written.
    pub fn kind_name(&self) -> &'static str {
        match self {
            Distribution::Uniform { .. } => "uniform",
            Distribution::Exponential { .. } => "exponential",
            Distribution::Normal { .. } => "normal",
            Distribution::Gamma { .. } => "gamma",
            Distribution::LogNormal { .. } => "lognormal",
            Distribution::Constant { .. } => "constant",
        }
    }

    /// The parameters in the order they are written.
    pub fn parameters(&self) -> Vec<(&'static str, Decimal)> {
        match *self {
            Distribution::Uniform { lo, hi } => vec![("lo", lo), ("hi", hi)],
            Distribution::Exponential { rate } => vec![("rate", rate)],
            Distribution::Normal { mean, sd } => vec![("mean", mean), ("sd", sd)],
            Distribution::Gamma { shape, scale } => vec![("shape", shape), ("scale", scale)],
            Distribution::LogNormal { mu, sigma } => vec![("mu", mu), ("sigma", sigma)],
            Distribution::Constant { value } => vec![("value", value)],
        }
    }

    /// The mean, when the parameters make sense.
    pub fn mean(&self) -> Option<f64> {
        let m = match *self {
            Distribution::Uniform { lo, hi } => (lo.to_f64() + hi.to_f64()) / 2.0,
            Distribution::Exponential { rate } if rate > Decimal::ZERO => 1.0 / rate.to_f64(),
            Distribution::Normal { mean, .. } => mean.to_f64(),
            Distribution::Gamma { shape, scale } => shape.to_f64() * scale.to_f64(),
            Distribution::LogNormal { mu, sigma } => {
                (mu.to_f64() + sigma.to_f64().powi(2) / 2.0).exp()
            }
            Distribution::Constant { value } => value.to_f64(),
            Distribution::Exponential { .. } => return None,
        };
        m.is_finite().then_some(m)
    }

    /// The probability of `(-inf, x]` under the distribution (durations, so
    /// 0 below 0 for the positive families; the normal is not truncated).
    ///
    /// ```
    /// use plp_core::model::Distribution;
    /// assert_eq!(Distribution::uniform(2.0, 4.0).cdf(3.0), 0.5);
    /// assert!((Distribution::exponential(1.0).cdf(1.0) - 0.632_120_558_8).abs() < 1e-9);
    /// ```
    pub fn cdf(&self, x: f64) -> f64 {
        use crate::special::{gamma_p, normal_cdf};
        match *self {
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
                    gamma_p(shape.to_f64(), x / scale.to_f64())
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

    /// Whether the duration is bounded above (uniform and constant are).
    pub fn is_bounded(&self) -> bool {
        matches!(
            self,
            Distribution::Uniform { .. } | Distribution::Constant { .. }
        )
    }
}

impl std::fmt::Display for Distribution {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}(", self.kind_name())?;
        for (i, (_, v)) in self.parameters().iter().enumerate() {
            if i > 0 {
                f.write_str(", ")?;
            }
            write!(f, "{v}")?;
        }
        f.write_str(")")
    }
}

/// One case of a conditional value: `when condition => value`.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Case<T> {
    /// The condition, evaluated when the PLP starts.
    pub when: Expr,
    /// The value that applies when it holds.
    pub then: T,
}

/// A value that is either fixed or depends on conditions, first match wins.
/// When no condition holds, the PLP takes a visible `no_condition` failure in
/// the translated model (never a silent deadlock).
///
/// ```
/// use plp_core::model::{Case, Given};
/// use plp_core::expr::Expr;
/// let p: Given<f64> = Given::Cases(vec![
///     Case { when: Expr::var("door_open"), then: 0.95 },
///     Case { when: Expr::Bool(true), then: 0.5 },
/// ]);
/// assert_eq!(p.values().count(), 2);
/// assert!(!p.is_fixed());
/// ```
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Given<T> {
    /// Always this value.
    Always(T),
    /// The first case whose condition holds.
    Cases(Vec<Case<T>>),
}

impl<T> Given<T> {
    /// Every value mentioned, in order.
    pub fn values(&self) -> impl Iterator<Item = &T> {
        let (one, many) = match self {
            Given::Always(v) => (Some(v), &[][..]),
            Given::Cases(cs) => (None, cs.as_slice()),
        };
        one.into_iter().chain(many.iter().map(|c| &c.then))
    }

    /// Every condition mentioned, in order.
    pub fn conditions(&self) -> impl Iterator<Item = &Expr> {
        let cases = match self {
            Given::Always(_) => &[][..],
            Given::Cases(cs) => cs.as_slice(),
        };
        cases.iter().map(|c| &c.when)
    }

    /// Whether the value is unconditional.
    pub fn is_fixed(&self) -> bool {
        matches!(self, Given::Always(_))
    }

    /// The value, when it is unconditional.
    pub fn fixed(&self) -> Option<&T> {
        match self {
            Given::Always(v) => Some(v),
            Given::Cases(_) => None,
        }
    }

    /// Applies `f` to every value.
    pub fn map<U>(&self, mut f: impl FnMut(&T) -> U) -> Given<U> {
        match self {
            Given::Always(v) => Given::Always(f(v)),
            Given::Cases(cs) => Given::Cases(
                cs.iter()
                    .map(|c| Case {
                        when: c.when.clone(),
                        then: f(&c.then),
                    })
                    .collect(),
            ),
        }
    }
}

impl<T> From<T> for Given<T> {
    fn from(v: T) -> Self {
        Given::Always(v)
    }
}
