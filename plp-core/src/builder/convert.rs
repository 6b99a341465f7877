//! What the builder accepts where the model wants an expression, a list of
//! assignments or effects, an exact number or a value.
//!
//! Text is parsed with the expression parser; a parse error becomes a
//! [`Diagnostic`] that keeps the text and the span of the offending token (the
//! builder then points it at the field it was given for). Already-built model
//! values pass through unchanged. Floating-point numbers are converted exactly
//! as they print (`0.999` stays `0.999`, see [`Decimal::from_f64`]).

use crate::decimal::Decimal;
use crate::diagnostic::{Code, Diagnostic};
use crate::expr::{Assignment, Effect, Expr, parse_assignments, parse_effects, parse_expr};
use crate::model::{Case, Given, Value};

/// Something that can become an [`Expr`]: condition text (`"door_open && !locked"`),
/// an [`Expr`], a `bool`, an integer, an `f64` or a [`Decimal`].
///
/// ```
/// use plp_core::builder::IntoExpr;
/// use plp_core::expr::Expr;
/// assert_eq!("!door_open".into_expr().unwrap(), Expr::var("door_open").not());
/// assert_eq!(true.into_expr().unwrap(), Expr::Bool(true));
/// assert!("door_open = true".into_expr().is_err()); // `=` assigns
/// ```
pub trait IntoExpr {
    /// The expression, or the parse error.
    ///
    /// ```
    /// use plp_core::builder::IntoExpr;
    /// assert_eq!("a && b".into_expr().unwrap().to_string(), "a && b");
    /// ```
    ///
    /// # Errors
    /// A syntax error with the text and span (text input), or a non-finite
    /// number (`f64` input).
    fn into_expr(self) -> Result<Expr, Diagnostic>;
}

impl IntoExpr for &str {
    fn into_expr(self) -> Result<Expr, Diagnostic> {
        parse_expr(self)
    }
}

impl IntoExpr for String {
    fn into_expr(self) -> Result<Expr, Diagnostic> {
        parse_expr(&self)
    }
}

impl IntoExpr for &String {
    fn into_expr(self) -> Result<Expr, Diagnostic> {
        parse_expr(self)
    }
}

impl IntoExpr for Expr {
    fn into_expr(self) -> Result<Expr, Diagnostic> {
        Ok(self)
    }
}

impl IntoExpr for &Expr {
    fn into_expr(self) -> Result<Expr, Diagnostic> {
        Ok(self.clone())
    }
}

impl IntoExpr for bool {
    fn into_expr(self) -> Result<Expr, Diagnostic> {
        Ok(Expr::Bool(self))
    }
}

impl IntoExpr for i32 {
    fn into_expr(self) -> Result<Expr, Diagnostic> {
        Ok(Expr::from(self))
    }
}

impl IntoExpr for i64 {
    fn into_expr(self) -> Result<Expr, Diagnostic> {
        Ok(Expr::from(self))
    }
}

impl IntoExpr for f64 {
    fn into_expr(self) -> Result<Expr, Diagnostic> {
        self.into_decimal().map(Expr::Num)
    }
}

impl IntoExpr for Decimal {
    fn into_expr(self) -> Result<Expr, Diagnostic> {
        Ok(Expr::Num(self))
    }
}

/// Something that can become a list of [`Assignment`]s: text
/// (`"x = 1; y = x + 2"`, separated by `;` or `,`), one [`Assignment`], or a
/// `Vec` of them.
///
/// ```
/// use plp_core::builder::IntoAssignments;
/// let a = "holding_key = true; key_location = 0".into_assignments().unwrap();
/// assert_eq!(a.len(), 2);
/// assert_eq!(a[1].target, "key_location");
/// ```
pub trait IntoAssignments {
    /// The assignments, or the parse error.
    ///
    /// ```
    /// use plp_core::builder::IntoAssignments;
    /// assert_eq!("x = 1, y = 2".into_assignments().unwrap().len(), 2);
    /// ```
    ///
    /// # Errors
    /// A syntax error with the text and span.
    fn into_assignments(self) -> Result<Vec<Assignment>, Diagnostic>;
}

impl IntoAssignments for &str {
    fn into_assignments(self) -> Result<Vec<Assignment>, Diagnostic> {
        parse_assignments(self)
    }
}

impl IntoAssignments for String {
    fn into_assignments(self) -> Result<Vec<Assignment>, Diagnostic> {
        parse_assignments(&self)
    }
}

impl IntoAssignments for &String {
    fn into_assignments(self) -> Result<Vec<Assignment>, Diagnostic> {
        parse_assignments(self)
    }
}

impl IntoAssignments for Assignment {
    fn into_assignments(self) -> Result<Vec<Assignment>, Diagnostic> {
        Ok(vec![self])
    }
}

impl IntoAssignments for &Assignment {
    fn into_assignments(self) -> Result<Vec<Assignment>, Diagnostic> {
        Ok(vec![self.clone()])
    }
}

impl IntoAssignments for Vec<Assignment> {
    fn into_assignments(self) -> Result<Vec<Assignment>, Diagnostic> {
        Ok(self)
    }
}

/// Something that can become a list of side [`Effect`]s: text
/// (`"x = 1; if (low) { alarm = true }"`), one [`Effect`] or [`Assignment`], or
/// a `Vec` of effects.
///
/// ```
/// use plp_core::builder::IntoEffects;
/// use plp_core::expr::Effect;
/// let fx = "moved = true; if (battery < 10) { low = true }".into_effects().unwrap();
/// assert!(matches!(fx[1], Effect::When { .. }));
/// ```
pub trait IntoEffects {
    /// The effects, or the parse error.
    ///
    /// ```
    /// use plp_core::builder::IntoEffects;
    /// assert_eq!("x = 1".into_effects().unwrap().len(), 1);
    /// ```
    ///
    /// # Errors
    /// A syntax error with the text and span.
    fn into_effects(self) -> Result<Vec<Effect>, Diagnostic>;
}

impl IntoEffects for &str {
    fn into_effects(self) -> Result<Vec<Effect>, Diagnostic> {
        parse_effects(self)
    }
}

impl IntoEffects for String {
    fn into_effects(self) -> Result<Vec<Effect>, Diagnostic> {
        parse_effects(&self)
    }
}

impl IntoEffects for &String {
    fn into_effects(self) -> Result<Vec<Effect>, Diagnostic> {
        parse_effects(self)
    }
}

impl IntoEffects for Effect {
    fn into_effects(self) -> Result<Vec<Effect>, Diagnostic> {
        Ok(vec![self])
    }
}

impl IntoEffects for Assignment {
    fn into_effects(self) -> Result<Vec<Effect>, Diagnostic> {
        Ok(vec![Effect::Assign(self)])
    }
}

impl IntoEffects for Vec<Effect> {
    fn into_effects(self) -> Result<Vec<Effect>, Diagnostic> {
        Ok(self)
    }
}

/// Something that can become an exact [`Decimal`]: `f64` (converted as it
/// prints, so `0.999` stays `0.999`), integers, a [`Decimal`], or decimal text
/// (`"0.999"`).
///
/// ```
/// use plp_core::builder::IntoDecimal;
/// assert_eq!(0.999.into_decimal().unwrap().to_string(), "0.999");
/// assert_eq!("25.01".into_decimal().unwrap().to_string(), "25.01");
/// assert!(f64::NAN.into_decimal().is_err());
/// ```
pub trait IntoDecimal {
    /// The exact number.
    ///
    /// ```
    /// use plp_core::builder::IntoDecimal;
    /// assert_eq!(2.5.into_decimal().unwrap().to_string(), "2.5");
    /// ```
    ///
    /// # Errors
    /// A [`Code::InvalidNumber`] diagnostic for NaN, infinities, numbers that
    /// need more than 18 decimals, and text that is not a decimal literal.
    fn into_decimal(self) -> Result<Decimal, Diagnostic>;
}

impl IntoDecimal for f64 {
    fn into_decimal(self) -> Result<Decimal, Diagnostic> {
        Decimal::from_f64(self).ok_or_else(|| {
            Diagnostic::error(
                Code::InvalidNumber,
                format!("`{self}` cannot be represented as an exact decimal"),
            )
            .with_help("use a finite number with at most 18 digits after the point")
        })
    }
}

impl IntoDecimal for f32 {
    fn into_decimal(self) -> Result<Decimal, Diagnostic> {
        // Go through the f32's own shortest text so `0.1f32` stays `0.1`.
        format!("{self}").as_str().into_decimal()
    }
}

impl IntoDecimal for i32 {
    fn into_decimal(self) -> Result<Decimal, Diagnostic> {
        Ok(Decimal::from(self))
    }
}

impl IntoDecimal for i64 {
    fn into_decimal(self) -> Result<Decimal, Diagnostic> {
        Ok(Decimal::from_int(self))
    }
}

impl IntoDecimal for u32 {
    fn into_decimal(self) -> Result<Decimal, Diagnostic> {
        Ok(Decimal::from(self))
    }
}

impl IntoDecimal for Decimal {
    fn into_decimal(self) -> Result<Decimal, Diagnostic> {
        Ok(self)
    }
}

impl IntoDecimal for &str {
    fn into_decimal(self) -> Result<Decimal, Diagnostic> {
        self.trim().parse::<Decimal>().map_err(|e| {
            Diagnostic::error(Code::InvalidNumber, e.to_string())
                .with_help("write a decimal literal such as `0.95`")
        })
    }
}

/// Something that can become a possibly conditional probability
/// ([`Given<Decimal>`]): any [`IntoDecimal`] (a fixed value), a
/// [`Given<Decimal>`], or a [`Given<f64>`].
///
/// ```
/// use plp_core::builder::IntoGivenDecimal;
/// use plp_core::model::{Case, Given};
/// use plp_core::expr::Expr;
/// assert!(0.9.into_given().unwrap().is_fixed());
/// let g = Given::Cases(vec![Case { when: Expr::var("door_open"), then: 0.95 }]);
/// assert_eq!(g.into_given().unwrap().values().count(), 1);
/// ```
pub trait IntoGivenDecimal {
    /// The value.
    ///
    /// ```
    /// use plp_core::builder::IntoGivenDecimal;
    /// assert_eq!(0.5.into_given().unwrap().fixed().map(|p| p.to_string()), Some("0.5".into()));
    /// ```
    ///
    /// # Errors
    /// As [`IntoDecimal`], for the first value that does not convert.
    fn into_given(self) -> Result<Given<Decimal>, Diagnostic>;
}

impl<T: IntoDecimal> IntoGivenDecimal for T {
    fn into_given(self) -> Result<Given<Decimal>, Diagnostic> {
        self.into_decimal().map(Given::Always)
    }
}

impl IntoGivenDecimal for Given<Decimal> {
    fn into_given(self) -> Result<Given<Decimal>, Diagnostic> {
        Ok(self)
    }
}

impl IntoGivenDecimal for Given<f64> {
    fn into_given(self) -> Result<Given<Decimal>, Diagnostic> {
        match self {
            Given::Always(v) => v.into_decimal().map(Given::Always),
            Given::Cases(cases) => cases
                .into_iter()
                .map(|c| {
                    c.then
                        .into_decimal()
                        .map(|then| Case { when: c.when, then })
                })
                .collect::<Result<Vec<_>, _>>()
                .map(Given::Cases),
        }
    }
}

/// Something that can become a [`Value`] (an initial value or a constant):
/// `bool`, integers, `f64` (exactly, as it prints), a [`Decimal`] or a [`Value`].
///
/// ```
/// use plp_core::builder::IntoValue;
/// use plp_core::model::Value;
/// assert_eq!(true.into_value().unwrap(), Value::Bool(true));
/// assert_eq!(0.5.into_value().unwrap().to_string(), "0.5");
/// ```
pub trait IntoValue {
    /// The value.
    ///
    /// ```
    /// use plp_core::builder::IntoValue;
    /// assert_eq!(3.into_value().unwrap().to_string(), "3");
    /// ```
    ///
    /// # Errors
    /// A [`Code::InvalidNumber`] diagnostic for a non-finite `f64`.
    fn into_value(self) -> Result<Value, Diagnostic>;
}

impl IntoValue for bool {
    fn into_value(self) -> Result<Value, Diagnostic> {
        Ok(Value::Bool(self))
    }
}

impl IntoValue for i32 {
    fn into_value(self) -> Result<Value, Diagnostic> {
        Ok(Value::from(self))
    }
}

impl IntoValue for i64 {
    fn into_value(self) -> Result<Value, Diagnostic> {
        Ok(Value::from(self))
    }
}

impl IntoValue for f64 {
    fn into_value(self) -> Result<Value, Diagnostic> {
        self.into_decimal().map(Value::Num)
    }
}

impl IntoValue for Decimal {
    fn into_value(self) -> Result<Value, Diagnostic> {
        Ok(Value::Num(self))
    }
}

impl IntoValue for Value {
    fn into_value(self) -> Result<Value, Diagnostic> {
        Ok(self)
    }
}

/// A value being assembled from a fixed part and conditional cases.
///
/// `set(Given::Always(v))` sets the value used when no case applies;
/// `set(Given::Cases(..))` replaces the cases; `push` adds one case. When
/// finished, cases come first (in the order given) and the fixed value, if any,
/// becomes a last `true => v` case.
#[derive(Debug, Clone)]
pub(crate) struct GivenAcc<T> {
    cases: Vec<Case<T>>,
    otherwise: Option<T>,
}

impl<T> Default for GivenAcc<T> {
    fn default() -> Self {
        GivenAcc {
            cases: Vec::new(),
            otherwise: None,
        }
    }
}

impl<T> GivenAcc<T> {
    pub(crate) fn set(&mut self, value: Given<T>) {
        match value {
            Given::Always(v) => self.otherwise = Some(v),
            Given::Cases(cases) => self.cases = cases,
        }
    }

    /// Adds a case; returns its index.
    pub(crate) fn push(&mut self, when: Expr, then: T) -> usize {
        self.cases.push(Case { when, then });
        self.cases.len() - 1
    }

    /// The number of cases so far.
    pub(crate) fn next_index(&self) -> usize {
        self.cases.len()
    }

    pub(crate) fn finish(self) -> Option<Given<T>> {
        let GivenAcc {
            mut cases,
            otherwise,
        } = self;
        if cases.is_empty() {
            return otherwise.map(Given::Always);
        }
        if let Some(v) = otherwise {
            cases.push(Case {
                when: Expr::Bool(true),
                then: v,
            });
        }
        Some(Given::Cases(cases))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn given_acc_puts_fixed_value_last() {
        let mut g = GivenAcc::default();
        g.set(Given::Always(1));
        g.push(Expr::var("a"), 2);
        let Some(Given::Cases(cs)) = g.finish() else {
            panic!("expected cases")
        };
        assert_eq!(cs.len(), 2);
        assert_eq!(cs[0].then, 2);
        assert_eq!(cs[1].when, Expr::Bool(true));
        assert_eq!(cs[1].then, 1);
    }

    #[test]
    fn f64_conversion_is_exact() {
        assert_eq!(0.999f64.into_decimal().ok(), "0.999".parse().ok());
        assert_eq!(0.1f32.into_decimal().ok(), "0.1".parse().ok());
        assert!(f64::INFINITY.into_decimal().is_err());
        assert!("abc".into_decimal().is_err());
    }
}
