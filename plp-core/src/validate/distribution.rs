//! Distributions and times.
//!
//! Distribution parameters ([`Code::InvalidDistribution`]):
//!
//! | distribution | constraint |
//! |---|---|
//! | `uniform(lo, hi)` | `0 <= lo <= hi` |
//! | `exponential(rate)` | `rate > 0` |
//! | `normal(mean, sd)` | `sd > 0`, `mean >= 0`; a warning when `mean < 3 sd` (negative samples are truncated to 0, which shifts the distribution) |
//! | `gamma(shape, scale)` | `shape > 0`, `scale > 0` |
//! | `lognormal(mu, sigma)` | `sigma > 0` |
//! | `constant(c)` | `c >= 0` |
//!
//! One diagnostic per distribution: the first constraint it breaks.
//!
//! Times ([`Code::InvalidTime`]): waits and time-outs are `>= 0`; frequencies
//! and rates of progress measures are `> 0`; the false-positive rate of a
//! detect PLP is `>= 0`.

use super::{At, Ctx};
use crate::decimal::Decimal;
use crate::diagnostic::Code;
use crate::expr::typeck::Scope;
use crate::model::{Distribution, Given};

/// Checks one distribution; `what` names its use ("success runtime").
pub(crate) fn check(ctx: &mut Ctx<'_>, d: &Distribution, what: &str, path: impl At) {
    let zero = Decimal::ZERO;
    let problem: Option<(String, &str)> = match *d {
        Distribution::Uniform { lo, hi } => {
            if lo < zero {
                Some((
                    format!("its lower bound {lo} is negative"),
                    "a duration is never negative: use 0 <= lo <= hi",
                ))
            } else if lo > hi {
                Some((
                    format!("its bounds are inverted ({lo} > {hi})"),
                    "uniform(lo, hi) needs lo <= hi",
                ))
            } else {
                None
            }
        }
        Distribution::Exponential { rate } => (rate <= zero).then(|| {
            (
                format!("its rate is {rate}"),
                "exponential(rate) needs rate > 0 (the mean duration is 1 / rate)",
            )
        }),
        Distribution::Normal { mean, sd } => {
            if sd <= zero {
                Some((
                    format!("its standard deviation is {sd}"),
                    "normal(mean, sd) needs sd > 0; use constant(mean) for a fixed duration",
                ))
            } else if mean < zero {
                Some((
                    format!("its mean {mean} is negative"),
                    "normal(mean, sd) needs mean >= 0: durations are never negative",
                ))
            } else {
                let three_sd = sd.checked_mul(Decimal::from_int(3)).unwrap_or(sd + sd + sd);
                if mean < three_sd {
                    ctx.warning(
                        Code::InvalidDistribution,
                        path.path(),
                        format!(
                            "the {what} {d} is less than 3 standard deviations above 0, so its negative samples are truncated to 0"
                        ),
                        "truncation shifts the mean and variance; use mean >= 3 sd, or a gamma or lognormal distribution",
                    );
                }
                None
            }
        }
        Distribution::Gamma { shape, scale } => {
            if shape <= zero {
                Some((
                    format!("its shape is {shape}"),
                    "gamma(shape, scale) needs shape > 0",
                ))
            } else if scale <= zero {
                Some((
                    format!("its scale is {scale}"),
                    "gamma(shape, scale) needs scale > 0 (the mean is shape × scale)",
                ))
            } else {
                None
            }
        }
        Distribution::LogNormal { sigma, .. } => (sigma <= zero).then(|| {
            (
                format!("its sigma is {sigma}"),
                "lognormal(mu, sigma) needs sigma > 0",
            )
        }),
        Distribution::Constant { value } => (value < zero).then(|| {
            (
                format!("its value {value} is negative"),
                "constant(c) needs c >= 0: durations are never negative",
            )
        }),
    };
    if let Some((why, help)) = problem {
        ctx.error(
            Code::InvalidDistribution,
            path,
            format!("the {what} {d} is invalid: {why}"),
            help,
        );
    }
}

/// Checks a possibly conditional distribution, and the conditions of its
/// cases (at `path[k].when`).
pub(crate) fn check_given(
    ctx: &mut Ctx<'_>,
    given: &Given<Distribution>,
    scope: &dyn Scope,
    what: &str,
    path: impl At,
) {
    match given {
        Given::Always(d) => check(ctx, d, what, path),
        Given::Cases(cases) => {
            for (k, c) in cases.iter().enumerate() {
                ctx.condition(&c.when, scope, || path.path().index(k).field("when"));
                check(ctx, &c.then, what, || path.path().index(k).field("then"));
            }
        }
    }
}

/// Checks a time that must be `>= 0` (a wait, a time-out).
pub(crate) fn check_duration(ctx: &mut Ctx<'_>, t: Decimal, what: &str, path: impl At) {
    if t < Decimal::ZERO {
        ctx.error(
            Code::InvalidTime,
            path,
            format!("the {what} {t} is negative"),
            "times are in time units and never negative; use 0 for no delay",
        );
    }
}

/// Checks a frequency that must be `> 0`.
pub(crate) fn check_frequency(ctx: &mut Ctx<'_>, f: Decimal, what: &str, path: impl At) {
    if f <= Decimal::ZERO {
        ctx.error(
            Code::InvalidTime,
            path,
            format!("the {what} {f} is not positive"),
            "a frequency counts events per time unit and is > 0",
        );
    }
}

/// Checks a rate that must be `>= 0`.
pub(crate) fn check_rate(ctx: &mut Ctx<'_>, r: Decimal, what: &str, path: impl At) {
    if r < Decimal::ZERO {
        ctx.error(
            Code::InvalidTime,
            path,
            format!("the {what} {r} is negative"),
            "a rate counts events per time unit and is >= 0; use 0 (or leave it out) for none",
        );
    }
}
