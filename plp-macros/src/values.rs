//! Distributions, types and values written in attributes, read into the
//! `plp-core` model (to validate at expansion time) and printed as builder
//! arguments (for the generated code).

use proc_macro2::{Span, TokenStream};
use quote::{quote, quote_spanned};
use syn::spanned::Spanned;
use syn::{Expr, RangeLimits};

use plp_core::model::{Distribution, Value, VarType};

use crate::diag::{Ctxt, unknown_key};
use crate::expr::{Num, num, single_ident};

/// A distribution as written: its kind, its parameters in order, its span.
#[derive(Clone)]
pub struct Dist {
    /// `uniform`, `normal`, …
    pub kind: &'static str,
    /// The parameters, in the order of the constructor.
    pub params: Vec<Num>,
    /// The whole call.
    pub span: Span,
}

const DISTS: &[(&str, &[&str])] = &[
    ("uniform", &["lo", "hi"]),
    ("normal", &["mean", "sd"]),
    ("exponential", &["rate"]),
    ("gamma", &["shape", "scale"]),
    ("lognormal", &["mu", "sigma"]),
    ("constant", &["value"]),
];

/// Reads `uniform(2.0, 5.0)`, `normal(mean = 3.0, sd = 0.5)`, … (a bare
/// number is a constant).
pub fn dist(e: &Expr, errors: &mut Ctxt) -> Option<Dist> {
    let call = match e {
        Expr::Call(c) => c,
        Expr::Lit(_) | Expr::Unary(_) => {
            let n = num(e, errors)?;
            return Some(Dist {
                kind: "constant",
                params: vec![n],
                span: e.span(),
            });
        }
        _ => {
            errors.at(e.span(), "expected a distribution: uniform(lo, hi), normal(mean, sd), exponential(rate), gamma(shape, scale), lognormal(mu, sigma) or constant(value)");
            return None;
        }
    };
    let Some(kind) = single_ident(&call.func) else {
        errors.at(call.func.span(), "expected a distribution name");
        return None;
    };
    let name = kind.to_string();
    let Some((kind, names)) = DISTS.iter().find(|(k, _)| *k == name) else {
        let known: Vec<&str> = DISTS.iter().map(|(k, _)| *k).collect();
        unknown_key(errors, kind.span(), "distribution", &name, &known);
        return None;
    };
    let mut params: Vec<Option<Num>> = vec![None; names.len()];
    let mut positional = 0;
    for arg in &call.args {
        let (slot, value) = match arg {
            Expr::Assign(a) => {
                let Some(id) = single_ident(&a.left) else {
                    errors.at(a.left.span(), "expected a parameter name");
                    continue;
                };
                let pname = id.to_string();
                let alias = match (*kind, pname.as_str()) {
                    ("uniform", "a" | "min") => "lo",
                    ("uniform", "b" | "max") => "hi",
                    ("exponential", "lambda") => "rate",
                    (_, p) => p,
                };
                match names.iter().position(|n| *n == alias) {
                    Some(i) => (i, &*a.right),
                    None => {
                        unknown_key(
                            errors,
                            id.span(),
                            &format!("parameter of `{kind}`"),
                            &pname,
                            names,
                        );
                        continue;
                    }
                }
            }
            other => {
                let i = positional;
                positional += 1;
                if i >= names.len() {
                    errors.at(
                        other.span(),
                        format!(
                            "`{kind}` takes {} parameter(s): {}",
                            names.len(),
                            names.join(", ")
                        ),
                    );
                    continue;
                }
                (i, other)
            }
        };
        if params[slot].is_some() {
            errors.at(
                value.span(),
                format!("parameter `{}` of `{kind}` is given twice", names[slot]),
            );
            continue;
        }
        params[slot] = num(value, errors);
    }
    let mut out = Vec::new();
    for (p, n) in params.into_iter().zip(names.iter()) {
        match p {
            Some(p) => out.push(p),
            None => {
                errors.at(call.span(), format!("`{kind}` needs its parameter `{n}`"));
                return None;
            }
        }
    }
    Some(Dist {
        kind,
        params: out,
        span: e.span(),
    })
}

impl Dist {
    /// The model distribution.
    pub fn model(&self) -> Distribution {
        let p = |i: usize| self.params[i].value;
        match self.kind {
            "uniform" => Distribution::uniform(p(0), p(1)),
            "normal" => Distribution::normal(p(0), p(1)),
            "exponential" => Distribution::exponential(p(0)),
            "gamma" => Distribution::gamma(p(0), p(1)),
            "lognormal" => Distribution::lognormal(p(0), p(1)),
            _ => Distribution::constant(p(0)),
        }
    }

    /// `::plp::__private::Distribution::uniform(2.0, 5.0)`.
    pub fn tokens(&self) -> TokenStream {
        let f = syn::Ident::new(self.kind, self.span);
        let ps = self.params.iter().map(Num::f64_lit);
        quote_spanned!(self.span=> ::plp::__private::Distribution::#f(#(#ps),*))
    }
}

/// A declared type: the model type and the Rust type of the check code.
#[derive(Clone)]
pub struct Ty {
    /// The model's type.
    pub model: VarType,
    /// `bool`, `i64` or `f64`.
    pub rust: TokenStream,
}

/// Reads a type with its range: `bool`, `i64` + `0..=5`, `f64` + `0.0..=1.0` +
/// resolution.
pub fn ty(
    rust: &syn::Type,
    range: Option<&Expr>,
    resolution: Option<&Expr>,
    errors: &mut Ctxt,
) -> Option<Ty> {
    let name = quote!(#rust).to_string();
    let span = rust.span();
    match name.as_str() {
        "bool" => {
            if let Some(r) = range {
                errors.at(r.span(), "a `bool` has no range");
            }
            Some(Ty {
                model: VarType::Bool,
                rust: quote_spanned!(span=> bool),
            })
        }
        "i64" => {
            let Some(r) = range else {
                errors.at(
                    span,
                    "an `i64` needs a range, like `in 0..=5` / `range = 0..=5`",
                );
                return None;
            };
            let (lo, hi) = bounds(r, errors)?;
            let (Ok(lo), Ok(hi)) = (lo.text.parse::<i64>(), hi.text.parse::<i64>()) else {
                errors.at(r.span(), "an `i64` range has integer bounds");
                return None;
            };
            if lo > hi {
                errors.at(r.span(), format!("empty range: {lo} is above {hi}"));
                return None;
            }
            Some(Ty {
                model: VarType::Int { lo, hi },
                rust: quote_spanned!(span=> i64),
            })
        }
        "f64" => {
            let Some(r) = range else {
                errors.at(span, "an `f64` needs a range and a resolution, like `range = 0.0..=100.0, resolution = 0.5`");
                return None;
            };
            let Some(res) = resolution else {
                errors.at(
                    span,
                    "an `f64` needs a resolution (the smallest step), like `resolution = 0.5`",
                );
                return None;
            };
            let (lo, hi) = bounds(r, errors)?;
            let res = num(res, errors)?;
            if lo.value > hi.value {
                errors.at(
                    r.span(),
                    format!("empty range: {} is above {}", lo.text, hi.text),
                );
                return None;
            }
            if res.value <= 0.0 {
                errors.at(res.span, "the resolution must be positive");
                return None;
            }
            let model = VarType::real(&lo.text, &hi.text, &res.text)?;
            Some(Ty {
                model,
                rust: quote_spanned!(span=> f64),
            })
        }
        _ => {
            errors.at(span, "the model knows `bool`, `i64` (with a range) and `f64` (with a range and resolution)");
            None
        }
    }
}

fn bounds(r: &Expr, errors: &mut Ctxt) -> Option<(Num, Num)> {
    match r {
        Expr::Range(rg) if matches!(rg.limits, RangeLimits::Closed(_)) => {
            let (Some(lo), Some(hi)) = (&rg.start, &rg.end) else {
                errors.at(r.span(), "a range needs both bounds: `lo..=hi`");
                return None;
            };
            Some((num(lo, errors)?, num(hi, errors)?))
        }
        Expr::Range(_) => {
            errors.at(r.span(), "write an inclusive range `lo..=hi`");
            None
        }
        _ => {
            errors.at(r.span(), "expected a range `lo..=hi`");
            None
        }
    }
}

/// Tokens building the model type.
pub fn ty_tokens(t: &VarType) -> TokenStream {
    match t {
        VarType::Bool => quote!(::plp::__private::VarType::Bool),
        VarType::Int { lo, hi } => quote!(::plp::__private::VarType::Int { lo: #lo, hi: #hi }),
        VarType::Real { lo, hi, resolution } => {
            let (lo, hi, r) = (lo.to_string(), hi.to_string(), resolution.to_string());
            quote!(::plp::__private::real_type(#lo, #hi, #r))
        }
    }
}

/// A value written for a declared type (an initial value, a default).
pub fn value(e: &Expr, t: &VarType, errors: &mut Ctxt) -> Option<(Value, TokenStream)> {
    match t {
        VarType::Bool => match e {
            Expr::Lit(syn::ExprLit {
                lit: syn::Lit::Bool(b),
                ..
            }) => {
                let v = b.value;
                Some((Value::Bool(v), quote_spanned!(e.span()=> #v)))
            }
            _ => {
                errors.at(e.span(), "expected `true` or `false`");
                None
            }
        },
        _ => {
            let n = num(e, errors)?;
            let Ok(d) = n.text.parse::<plp_core::Decimal>() else {
                errors.at(n.span, "this number cannot be represented exactly");
                return None;
            };
            if matches!(t, VarType::Int { .. }) && !d.is_integer() {
                errors.at(n.span, "an `i64` value must be an integer");
                return None;
            }
            let text = n.text.clone();
            Some((
                Value::Num(d),
                quote_spanned!(n.span=> ::plp::__private::num(#text)),
            ))
        }
    }
}

/// `d × 10^18` as an `i128` expression (saturating): exact for the model's
/// decimals, and comparable in const context.
fn scaled(d: plp_core::Decimal) -> TokenStream {
    let v = d
        .scaled_to(plp_core::decimal::MAX_SCALE)
        .unwrap_or(if d.is_negative() {
            -i128::MAX
        } else {
            i128::MAX
        })
        .max(-i128::MAX);
    // A negative number is a `-` and a literal.
    let l = proc_macro2::Literal::i128_unsuffixed(v.abs());
    if v < 0 { quote!(-#l) } else { quote!(#l) }
}

/// A number (a resource capacity or requirement, a bound value) for the
/// compile-time checks: `::plp::__private::Quantity { scaled, text }`.
pub fn quantity(text: &str) -> TokenStream {
    quantity_at(text, Span::call_site())
}

/// [`quantity`], with the tokens at `span`.
pub fn quantity_at(text: &str, span: Span) -> TokenStream {
    let s = text
        .parse::<plp_core::Decimal>()
        .map_or_else(|_| quote!(0), scaled);
    quote_spanned!(span=> ::plp::__private::Quantity { scaled: #s, text: #text })
}

/// The range of a numeric parameter for the compile-time binding checks:
/// `Option<::plp::__private::ParamRange>`.
pub fn param_range(t: &VarType) -> TokenStream {
    let (lo, hi, step) = match t {
        VarType::Bool => return quote!(::core::option::Option::None),
        VarType::Int { lo, hi } => (
            plp_core::Decimal::from_int(*lo),
            plp_core::Decimal::from_int(*hi),
            plp_core::Decimal::from_int(1),
        ),
        VarType::Real { lo, hi, resolution } => (*lo, *hi, *resolution),
    };
    let (lo, hi, step) = (scaled(lo), scaled(hi), scaled(step));
    let text = t.to_string();
    quote!(::core::option::Option::Some(::plp::__private::ParamRange { lo: #lo, hi: #hi, step: #step, text: #text }))
}

/// A model type as text for the world's callback (`bool`, `int:0:3`,
/// `real:0:100:0.5`), read back by [`decode_type`].
pub fn encode_type(t: &VarType) -> String {
    match t {
        VarType::Bool => "bool".into(),
        VarType::Int { lo, hi } => format!("int:{lo}:{hi}"),
        VarType::Real { lo, hi, resolution } => format!("real:{lo}:{hi}:{resolution}"),
    }
}

/// The type [`encode_type`] wrote.
pub fn decode_type(text: &str) -> Option<VarType> {
    let parts: Vec<&str> = text.split(':').collect();
    match parts.as_slice() {
        ["bool"] => Some(VarType::Bool),
        ["int", lo, hi] => Some(VarType::Int {
            lo: lo.parse().ok()?,
            hi: hi.parse().ok()?,
        }),
        ["real", lo, hi, r] => VarType::real(lo, hi, r),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn types_survive_the_callback() {
        for t in [
            VarType::Bool,
            VarType::Int { lo: -2, hi: 3 },
            VarType::real("-1.5", "100", "0.25").unwrap_or(VarType::Bool),
        ] {
            assert_eq!(decode_type(&encode_type(&t)), Some(t));
        }
    }
}
