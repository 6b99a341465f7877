//! Runtime distributions (`runtime_given_success`, `runtime_given_failure`,
//! `time_until_true`).
//!
//! | XML | model |
//! |---|---|
//! | `uniform`: `lower_bound`, `upper_bound` | `uniform(lo, hi)` |
//! | `normal`: `mean`, `variance` | `normal(mean, sd)` with `sd = sqrt(variance)`: exact when the variance is the square of a decimal, otherwise rounded to 12 significant digits (a warning says so) |
//! | `gamma`: `k-shape`, `alpha-shape` (PLP-repo: `Θ-scale`) | `gamma(shape = k, scale = alpha)`: the original passed the second value to Apache's `GammaDistribution(shape, scale)`, so it is the scale θ whatever its name |
//! | `exp`: `lambda-rate` (PLP-repo: `λ-rate`) | `exponential(rate)`, events per time unit (the original wrote `(λ·M)/M` in integer arithmetic per clock tick) |
//! | `other_dist` | error [`Code::UnsupportedDistribution`] |
//!
//! A runtime list with several `conditional_distribution` entries becomes
//! [`Given::Cases`] with all of them (the original used only the first). Times
//! are in the user's time units, never scaled by the precision multiplier.
//!
//! Parameters are usually decimal literals. The original also accepted
//! expressions (`(linear_distance/req_linear_speed) + timeOffset`), evaluated
//! at run time; our distributions have fixed parameters, so such expressions
//! are evaluated once, during project assembly, over the constants and the
//! initial values of variables ([`PendingParam`]).

use plp_core::Decimal;
use plp_core::diagnostic::Code;
use plp_core::expr::Expr;
use plp_core::model::{Case, Distribution, Given};

use crate::condition::{self, with_conditions};
use crate::probability::Reported;
use crate::schema::{self, Occurs, slot};
use crate::scope::Doc;
use crate::xml::{Element, Pos};

/// Which runtime of a PLP a distribution belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum DistField {
    /// `runtime_given_success`.
    RuntimeSuccess,
    /// `runtime_given_failure`.
    RuntimeFailure,
    /// `time_until_true` of a maintain PLP.
    TimeUntilTrue,
}

/// A distribution parameter written as an expression, evaluated during project assembly.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PendingParam {
    /// The runtime it belongs to.
    pub field: DistField,
    /// The case of a conditional runtime (`None` for an unconditional one).
    pub case: Option<usize>,
    /// The parameter's index in [`Distribution::parameters`].
    pub param: usize,
    /// The expression (names resolved).
    pub expr: Expr,
    /// Whether the value is a variance whose square root is the parameter.
    pub sqrt: bool,
    /// Where it was written.
    pub pos: Pos,
    /// The element holding it.
    pub element: String,
}

/// Reads a runtime list; `Ok(None)` when it is empty.
pub(crate) fn runtimes(
    d: &mut Doc,
    el: &Element,
    field: DistField,
    pending: &mut Vec<PendingParam>,
) -> Result<Option<Given<Distribution>>, Reported> {
    let mark = d.cx.mark();
    schema::check_allowed(&mut d.cx, el, &["distribution", "conditional_distribution"]);
    let mut fixed = el.children_named("distribution");
    let (first_fixed, second_fixed) = (fixed.next(), fixed.next());
    let mut cases = el.children_named("conditional_distribution").peekable();
    if let Some(second) = second_fixed {
        d.cx.error(
            Code::DuplicateElement,
            second,
            format!("`<{}>` holds more than one `<distribution>`", el.name),
            "use `<conditional_distribution>` entries for runtimes that depend on conditions",
        );
    }
    if let (Some(f), Some(_)) = (first_fixed, cases.peek()) {
        d.cx.error(
            Code::DuplicateElement,
            f,
            format!(
                "`<{}>` mixes `<distribution>` and `<conditional_distribution>`",
                el.name
            ),
            "use either one `<distribution>` or a list of `<conditional_distribution>`",
        );
    }
    let result = if let Some(f) = first_fixed {
        distribution(d, f, field, None, pending).map(Given::Always)
    } else if cases.peek().is_none() {
        None
    } else {
        let mut out = Vec::new();
        const ALLOWED: [&str; 8] = with_conditions(&["distribution"]);
        for (i, c) in cases.enumerate() {
            schema::check_allowed(&mut d.cx, c, &ALLOWED);
            let Some(cond) = condition::the_condition(d, c) else {
                continue;
            };
            let when = condition::condition(d, cond);
            let Some(dist_el) = c.child("distribution") else {
                d.cx.error(
                    Code::MissingElement,
                    c,
                    "`<conditional_distribution>` lacks its `<distribution>`",
                    "write the condition, then `<distribution>`",
                );
                continue;
            };
            if let (Some(when), Some(then)) =
                (when, distribution(d, dist_el, field, Some(i), pending))
            {
                out.push(Case { when, then });
            }
        }
        Some(Given::Cases(out))
    };
    if d.cx.errors_since(mark) {
        Err(Reported)
    } else {
        Ok(result)
    }
}

const KINDS: &[&str] = &["uniform", "normal", "gamma", "exp", "other_dist"];

fn distribution(
    d: &mut Doc,
    el: &Element,
    field: DistField,
    case: Option<usize>,
    pending: &mut Vec<PendingParam>,
) -> Option<Distribution> {
    schema::check_allowed(&mut d.cx, el, KINDS);
    let mut kinds = el.children.iter().filter(|c| KINDS.contains(&c.name));
    let kind = match (kinds.next(), kinds.next()) {
        (Some(k), None) => k,
        (None, _) => {
            d.cx.error(
                Code::MissingElement,
                el,
                "`<distribution>` is empty",
                "write one of `<uniform>`, `<normal>`, `<gamma>`, `<exp>`",
            );
            return None;
        }
        (Some(_), Some(second)) => {
            d.cx.error(
                Code::DuplicateElement,
                second,
                "`<distribution>` holds more than one distribution",
                "keep one; conditional runtimes use `<conditional_distribution>` entries",
            );
            return None;
        }
    };
    let mut p = Params {
        d,
        field,
        case,
        pending,
        ok: true,
    };
    match kind.name {
        "uniform" => {
            let [lo, hi] = p.read(
                kind,
                [&["lower_bound"][..], &["upper_bound"][..]],
                [false, false],
            )?;
            Some(Distribution::Uniform { lo, hi })
        }
        "normal" => {
            let [mean, sd] = p.read(kind, [&["mean"][..], &["variance"][..]], [false, true])?;
            Some(Distribution::Normal { mean, sd })
        }
        "gamma" => {
            let [shape, scale] = p.read(
                kind,
                [
                    &["k-shape"][..],
                    &[
                        "alpha-shape",
                        "\u{398}-scale",
                        "\u{3b8}-scale",
                        "theta-scale",
                    ][..],
                ],
                [false, false],
            )?;
            Some(Distribution::Gamma { shape, scale })
        }
        "exp" => {
            let [rate] = p.read(kind, [&["lambda-rate", "\u{3bb}-rate"][..]], [false])?;
            Some(Distribution::Exponential { rate })
        }
        _ => {
            let what = kind.attr("description").unwrap_or("").trim();
            p.d.cx.error(
                Code::UnsupportedDistribution,
                kind,
                if what.is_empty() {
                    "`<other_dist>` cannot be used: it has no parameters".to_string()
                } else {
                    format!("`<other_dist description=\"{what}\">` cannot be used: it has no parameters")
                },
                "use uniform, normal, gamma or exp (or approximate the distribution by conditional uniform runtimes)",
            );
            None
        }
    }
}

struct Params<'a> {
    d: &'a mut Doc,
    field: DistField,
    case: Option<usize>,
    pending: &'a mut Vec<PendingParam>,
    ok: bool,
}

impl Params<'_> {
    /// Reads the named parameter elements in order; `sqrt[i]` marks a variance.
    fn read<const N: usize>(
        &mut self,
        kind: &Element,
        names: [&[&'static str]; N],
        sqrt: [bool; N],
    ) -> Option<[Decimal; N]> {
        // At most five names (gamma's); a list for more, should one come.
        let mut few = [slot("", 0, Occurs::Optional); 5];
        let mut many = Vec::new();
        let mut count = 0;
        for (i, alts) in names.iter().enumerate() {
            for n in alts.iter() {
                let s = slot(n, u8::try_from(i).unwrap_or(u8::MAX), Occurs::Optional);
                match few.get_mut(count) {
                    Some(free) => *free = s,
                    None => many.push(s),
                }
                count += 1;
            }
        }
        let slots = if many.is_empty() {
            few.get(..count).unwrap_or_default()
        } else {
            many.splice(0..0, few);
            &many[..]
        };
        schema::check_sequence(&mut self.d.cx, kind, slots);
        let mut out = [Decimal::ZERO; N];
        for i in 0..N {
            let found = names[i].iter().find_map(|n| kind.child(n));
            let Some(el) = found else {
                self.d.cx.error(
                    Code::MissingElement,
                    kind,
                    format!("`<{}>` lacks `<{}>`", kind.name, names[i][0]),
                    format!("add `<{} value=\"…\"/>`", names[i][0]),
                );
                self.ok = false;
                continue;
            };
            out[i] = self.param(el, i, sqrt[i]).unwrap_or_else(|| {
                self.ok = false;
                Decimal::ZERO
            });
        }
        self.ok.then_some(out)
    }

    fn param(&mut self, el: &Element, index: usize, sqrt: bool) -> Option<Decimal> {
        schema::check_empty(&mut self.d.cx, el);
        let expr = self.d.value(el)?;
        let pos = crate::context::Ctx::attr_pos(el, "value");
        match expr {
            Expr::Num(v) if !sqrt => Some(v),
            Expr::Num(v) => match crate::numbers::sqrt(v) {
                Some((sd, exact)) => {
                    if !exact {
                        self.d.cx.warn_at(
                            Code::InvalidNumber,
                            pos,
                            el.name,
                            format!("the standard deviation sqrt({v}) is not a finite decimal; {sd} is used"),
                            "write a variance that is the square of a decimal (e.g. 6.25) for an exact value",
                        );
                    }
                    Some(sd)
                }
                None => {
                    self.d.cx.error_at(
                        Code::InvalidDistribution,
                        pos,
                        el.name,
                        format!("a variance of {v} is negative"),
                        "a variance is at least 0",
                    );
                    None
                }
            },
            e => {
                self.pending.push(PendingParam {
                    field: self.field,
                    case: self.case,
                    param: index,
                    expr: e,
                    sqrt,
                    pos,
                    element: el.name.to_string(),
                });
                Some(Decimal::ZERO)
            }
        }
    }
}
