//! Lowering model expressions to IR expressions.
//!
//! Names resolve in a scope (a PLP sees its parameters; a graph sees the
//! system's variables and constants; queries see more, see
//! [`super::query`]). Reals become scaled integers (`Scales::value` units per
//! real unit): an integer operand meeting a real one is multiplied by the
//! scale, a product of two reals is divided by it once, a quotient multiplied
//! by it once (both round toward zero, as C does). `a -> b` becomes `!a || b`,
//! `x in lo..=hi` becomes `lo <= x && x <= hi`, and quantifiers are expanded
//! over their (constant) integer domains.
//!
//! The lowering is written once, generically over the output ([`Sink`]), so
//! guards in the network and predicates in lowered queries follow exactly the
//! same typing and scaling rules.

use crate::decimal::Decimal;
use crate::diagnostic::{Code, Diagnostic};
use crate::expr::{BinOp, Expr, Quantifier, UnOp};
use crate::ir;

/// The type of a lowered expression.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Kind {
    Bool,
    Int,
    /// A real, in units of `1 / value scale`.
    Real,
}

impl Kind {
    fn name(self) -> &'static str {
        match self {
            Kind::Bool => "bool",
            Kind::Int => "int",
            Kind::Real => "real",
        }
    }
}

/// What a name denotes once resolved.
#[derive(Debug, Clone)]
pub(crate) enum Resolved {
    /// An IR variable of that kind.
    Var(ir::VarId, Kind),
    /// An IR constant of that kind.
    Const(ir::ConstId, Kind),
    /// A literal (quantified variables, boolean constants).
    Literal(Literal),
    /// Query only: a location test `automaton.location`.
    Location(String),
    /// Query only: a clock.
    Clock(ir::ClockId),
    /// Query only: an already built test (`plp.succeeded` → `plp_status == 2`).
    Test(Box<Expr>),
}

/// A literal value.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Literal {
    Bool(bool),
}

/// The output side of lowering.
pub(crate) trait Sink {
    type E: Clone;
    fn bool(&self, b: bool) -> Self::E;
    fn int(&self, v: i64) -> Self::E;
    fn var(&self, v: ir::VarId) -> Self::E;
    fn constant(&self, c: ir::ConstId) -> Self::E;
    fn clock(&self, c: ir::ClockId) -> Option<Self::E>;
    fn location(&self, name: &str) -> Option<Self::E>;
    fn deadlock(&self) -> Option<Self::E>;
    fn unary(&self, op: UnOp, e: Self::E) -> Self::E;
    fn binary(&self, op: BinOp, l: Self::E, r: Self::E) -> Self::E;
    fn as_int(&self, e: &Self::E) -> Option<i64>;
}

/// Lowers to IR expressions (guards, invariants, updates).
pub(crate) struct IrSink;

fn ir_op(op: BinOp) -> ir::BinOp {
    match op {
        BinOp::Add => ir::BinOp::Add,
        BinOp::Sub => ir::BinOp::Sub,
        BinOp::Mul => ir::BinOp::Mul,
        BinOp::Div => ir::BinOp::Div,
        BinOp::Rem => ir::BinOp::Mod,
        BinOp::Lt => ir::BinOp::Lt,
        BinOp::Le => ir::BinOp::Le,
        BinOp::Gt => ir::BinOp::Gt,
        BinOp::Ge => ir::BinOp::Ge,
        BinOp::Eq => ir::BinOp::Eq,
        BinOp::Ne => ir::BinOp::Ne,
        BinOp::And => ir::BinOp::And,
        // `Imply` never reaches a sink: lowering rewrites it first.
        BinOp::Or | BinOp::Imply => ir::BinOp::Or,
    }
}

impl Sink for IrSink {
    type E = ir::Expr;
    fn bool(&self, b: bool) -> ir::Expr {
        ir::Expr::Bool(b)
    }
    fn int(&self, v: i64) -> ir::Expr {
        ir::Expr::Int(v)
    }
    fn var(&self, v: ir::VarId) -> ir::Expr {
        ir::Expr::Var(v)
    }
    fn constant(&self, c: ir::ConstId) -> ir::Expr {
        ir::Expr::Const(c)
    }
    fn clock(&self, c: ir::ClockId) -> Option<ir::Expr> {
        Some(ir::Expr::Clock(c))
    }
    fn location(&self, _: &str) -> Option<ir::Expr> {
        None
    }
    fn deadlock(&self) -> Option<ir::Expr> {
        None
    }
    fn unary(&self, op: UnOp, e: ir::Expr) -> ir::Expr {
        match op {
            // In negation normal form: a test made for a name (`!grasp.failed_slip`)
            // is negated like any comparison.
            UnOp::Not => super::emit::not(e),
            UnOp::Neg => e.negated(),
        }
    }
    fn binary(&self, op: BinOp, l: ir::Expr, r: ir::Expr) -> ir::Expr {
        // Fold the trivial cases that translation produces often.
        match (op, &l, &r) {
            (BinOp::And, ir::Expr::Bool(true), _) => return r,
            (BinOp::And, _, ir::Expr::Bool(true)) => return l,
            (BinOp::And, ir::Expr::Bool(false), _) | (BinOp::And, _, ir::Expr::Bool(false)) => {
                return ir::Expr::Bool(false);
            }
            (BinOp::Or, ir::Expr::Bool(false), _) => return r,
            (BinOp::Or, _, ir::Expr::Bool(false)) => return l,
            (BinOp::Or, ir::Expr::Bool(true), _) | (BinOp::Or, _, ir::Expr::Bool(true)) => {
                return ir::Expr::Bool(true);
            }
            (BinOp::Mul, ir::Expr::Int(a), ir::Expr::Int(b)) => {
                if let Some(v) = a.checked_mul(*b) {
                    return ir::Expr::Int(v);
                }
            }
            _ => {}
        }
        ir::Expr::Binary(ir_op(op), Box::new(l), Box::new(r))
    }
    fn as_int(&self, e: &ir::Expr) -> Option<i64> {
        match e {
            ir::Expr::Int(v) => Some(*v),
            _ => None,
        }
    }
}

/// Lowers to model expressions over IR names (queries), using the network
/// for names.
pub(crate) struct NameSink<'a>(pub &'a ir::Network);

impl Sink for NameSink<'_> {
    type E = Expr;
    fn bool(&self, b: bool) -> Expr {
        Expr::Bool(b)
    }
    fn int(&self, v: i64) -> Expr {
        Expr::Num(Decimal::from_int(v))
    }
    fn var(&self, v: ir::VarId) -> Expr {
        Expr::Var(self.0.var_name(v).unwrap_or("?").to_string())
    }
    fn constant(&self, c: ir::ConstId) -> Expr {
        Expr::Var(self.0.const_name(c).unwrap_or("?").to_string())
    }
    fn clock(&self, c: ir::ClockId) -> Option<Expr> {
        Some(Expr::Var(self.0.clock_name(c)?.to_string()))
    }
    fn location(&self, name: &str) -> Option<Expr> {
        Some(Expr::Var(name.to_string()))
    }
    fn deadlock(&self) -> Option<Expr> {
        Some(Expr::Deadlock)
    }
    fn unary(&self, op: UnOp, e: Expr) -> Expr {
        Expr::Unary {
            op,
            expr: Box::new(e),
        }
    }
    fn binary(&self, op: BinOp, l: Expr, r: Expr) -> Expr {
        Expr::binary(op, l, r)
    }
    fn as_int(&self, e: &Expr) -> Option<i64> {
        match e {
            Expr::Num(d) => d.to_i64(),
            _ => None,
        }
    }
}

/// The context of a lowering: the name resolver and the value scale.
pub(crate) struct Lowerer<'a, S: Sink> {
    pub sink: &'a S,
    pub resolve: &'a dyn Fn(&str) -> Option<Resolved>,
    /// Integer units per real unit.
    pub value_scale: i64,
    /// The element being lowered, for messages (formatted only for an error).
    pub what: &'a dyn std::fmt::Display,
}

type R<T> = Result<T, Diagnostic>;

impl<S: Sink> Lowerer<'_, S> {
    fn err(&self, message: String, help: &str) -> Diagnostic {
        Diagnostic::error(Code::TranslateExpr, format!("{message} in {}", self.what))
            .with_help(help)
    }

    /// Lowers a condition (must be boolean).
    pub fn condition(&self, e: &Expr) -> R<S::E> {
        let (out, kind) = self.lower(e, &mut Vec::new())?;
        if kind != Kind::Bool {
            return Err(self.err(
                format!("`{e}` is a {} where a condition is needed", kind.name()),
                "write a comparison such as `x > 0`",
            ));
        }
        Ok(out)
    }

    /// Lowers a value and returns it with its kind.
    pub fn value(&self, e: &Expr) -> R<(S::E, Kind)> {
        self.lower(e, &mut Vec::new())
    }

    /// Lowers a value for a target of kind `target`, converting an int to a real.
    pub fn value_for(&self, e: &Expr, target: Kind) -> R<S::E> {
        let (out, kind) = self.value(e)?;
        match (target, kind) {
            (a, b) if a == b => Ok(out),
            (Kind::Real, Kind::Int) => Ok(self.promote(out, Kind::Int)),
            _ => Err(self.err(
                format!(
                    "`{e}` is a {} but a {} is needed",
                    kind.name(),
                    target.name()
                ),
                "assign a value of the variable's type",
            )),
        }
    }

    /// A constant integer (quantifier bounds).
    pub fn constant_int(&self, e: &Expr, bound: &mut Vec<(String, i64)>) -> R<i64> {
        let (out, kind) = self.lower(e, bound)?;
        match (kind, self.sink.as_int(&out)) {
            (Kind::Int, Some(v)) => Ok(v),
            _ => Err(self.err(
                format!("`{e}` is not a constant integer"),
                "quantifier domains use literals and named constants",
            )),
        }
    }

    fn promote(&self, e: S::E, from: Kind) -> S::E {
        if from == Kind::Int && self.value_scale != 1 {
            match self.sink.as_int(&e) {
                Some(v) => self.sink.int(v.saturating_mul(self.value_scale)),
                None => self
                    .sink
                    .binary(BinOp::Mul, e, self.sink.int(self.value_scale)),
            }
        } else {
            e
        }
    }

    fn numeric(&self, e: &Expr, k: Kind) -> R<()> {
        if k == Kind::Bool {
            return Err(self.err(
                format!("`{e}` is a bool where a number is needed"),
                "compare booleans with `==`/`!=` or combine them with `&&`/`||`",
            ));
        }
        Ok(())
    }

    fn boolean(&self, e: &Expr, k: Kind) -> R<()> {
        if k != Kind::Bool {
            return Err(self.err(
                format!("`{e}` is a {} where a bool is needed", k.name()),
                "write a comparison such as `x > 0`",
            ));
        }
        Ok(())
    }

    fn literal(&self, d: Decimal) -> R<(S::E, Kind)> {
        if let Some(v) = d.to_i64() {
            return Ok((self.sink.int(v), Kind::Int));
        }
        let exp = self.value_scale.ilog10();
        match d.scaled_to(exp).and_then(|v| i64::try_from(v).ok()) {
            Some(v) => Ok((self.sink.int(v), Kind::Real)),
            None => Err(Diagnostic::error(
                Code::InexactNumber,
                format!("{d} cannot be represented exactly in {}", self.what),
            )
            .with_help("declare a real variable whose resolution makes this literal exact")),
        }
    }

    fn lower(&self, e: &Expr, bound: &mut Vec<(String, i64)>) -> R<(S::E, Kind)> {
        match e {
            Expr::Bool(b) => Ok((self.sink.bool(*b), Kind::Bool)),
            Expr::Num(d) => self.literal(*d),
            Expr::Deadlock => match self.sink.deadlock() {
                Some(d) => Ok((d, Kind::Bool)),
                None => Err(self.err(
                    "`deadlock` is only meaningful in queries".into(),
                    "remove it from the model",
                )),
            },
            Expr::Var(name) => {
                if let Some((_, v)) = bound.iter().rev().find(|(n, _)| n == name) {
                    return Ok((self.sink.int(*v), Kind::Int));
                }
                let unknown = || {
                    self.err(
                        format!("unknown name `{name}`"),
                        "declare it as a variable, constant or parameter",
                    )
                };
                match (self.resolve)(name).ok_or_else(unknown)? {
                    Resolved::Var(v, k) => Ok((self.sink.var(v), k)),
                    Resolved::Const(c, k) => Ok((self.sink.constant(c), k)),
                    Resolved::Literal(Literal::Bool(b)) => Ok((self.sink.bool(b), Kind::Bool)),
                    Resolved::Location(loc) => {
                        Ok((self.sink.location(&loc).ok_or_else(unknown)?, Kind::Bool))
                    }
                    Resolved::Clock(c) => Ok((self.sink.clock(c).ok_or_else(unknown)?, Kind::Int)),
                    Resolved::Test(t) => self.lower(&t, bound),
                }
            }
            Expr::Unary { op, expr } => {
                let (inner, k) = self.lower(expr, bound)?;
                match op {
                    UnOp::Not => self.boolean(expr, k)?,
                    UnOp::Neg => self.numeric(expr, k)?,
                }
                Ok((self.sink.unary(*op, inner), k))
            }
            Expr::Binary { op, lhs, rhs } => self.binary(*op, lhs, rhs, bound),
            Expr::InRange {
                expr,
                lo,
                hi,
                inclusive,
            } => {
                let lower = Expr::binary(BinOp::Le, (**lo).clone(), (**expr).clone());
                let upper = Expr::binary(
                    if *inclusive { BinOp::Le } else { BinOp::Lt },
                    (**expr).clone(),
                    (**hi).clone(),
                );
                self.lower(&lower.and(upper), bound)
            }
            Expr::Quant {
                kind,
                var,
                lo,
                hi,
                body,
            } => {
                let lo = self.constant_int(lo, bound)?;
                let hi = self.constant_int(hi, bound)?;
                if hi.saturating_sub(lo) > 10_000 {
                    return Err(Diagnostic::error(
                        Code::InvalidQuantifierDomain,
                        format!(
                            "the domain {lo}..={hi} of `{var}` is too large to expand in {}",
                            self.what
                        ),
                    )
                    .with_help("quantify over at most 10,001 values"));
                }
                let (op, unit) = match kind {
                    Quantifier::Forall => (BinOp::And, true),
                    Quantifier::Exists => (BinOp::Or, false),
                };
                let mut acc = self.sink.bool(unit);
                for v in lo..=hi {
                    bound.push((var.clone(), v));
                    let part = self.lower(body, bound);
                    bound.pop();
                    let (part, k) = part?;
                    self.boolean(body, k)?;
                    acc = self.sink.binary(op, acc, part);
                }
                Ok((acc, Kind::Bool))
            }
        }
    }

    fn binary(
        &self,
        op: BinOp,
        lhs: &Expr,
        rhs: &Expr,
        bound: &mut Vec<(String, i64)>,
    ) -> R<(S::E, Kind)> {
        if op == BinOp::Imply {
            let rewritten = lhs.clone().not().or(rhs.clone());
            return self.lower(&rewritten, bound);
        }
        let (l, lk) = self.lower(lhs, bound)?;
        let (r, rk) = self.lower(rhs, bound)?;
        if op.is_logical() {
            self.boolean(lhs, lk)?;
            self.boolean(rhs, rk)?;
            return Ok((self.sink.binary(op, l, r), Kind::Bool));
        }
        if matches!(op, BinOp::Eq | BinOp::Ne) && lk == Kind::Bool && rk == Kind::Bool {
            return Ok((self.sink.binary(op, l, r), Kind::Bool));
        }
        self.numeric(lhs, lk)?;
        self.numeric(rhs, rk)?;
        let real = lk == Kind::Real || rk == Kind::Real;
        let scale = self.sink.int(self.value_scale);
        if op.is_comparison() {
            let (l, r) = if real {
                (self.promote(l, lk), self.promote(r, rk))
            } else {
                (l, r)
            };
            return Ok((self.sink.binary(op, l, r), Kind::Bool));
        }
        if !real {
            return Ok((self.sink.binary(op, l, r), Kind::Int));
        }
        let out = match op {
            BinOp::Add | BinOp::Sub | BinOp::Rem => {
                self.sink
                    .binary(op, self.promote(l, lk), self.promote(r, rk))
            }
            BinOp::Mul => match (lk, rk) {
                (Kind::Real, Kind::Real) if self.value_scale != 1 => {
                    self.sink
                        .binary(BinOp::Div, self.sink.binary(BinOp::Mul, l, r), scale)
                }
                _ => self.sink.binary(BinOp::Mul, l, r),
            },
            // Div: the result is a real; scale the numerator so that it stays one.
            _ => match (lk, rk) {
                (Kind::Real, Kind::Int) => self.sink.binary(BinOp::Div, l, r),
                (Kind::Real, _) => {
                    self.sink
                        .binary(BinOp::Div, self.sink.binary(BinOp::Mul, l, scale), r)
                }
                _ => {
                    let num = self.promote(self.promote(l, lk), Kind::Int);
                    self.sink.binary(BinOp::Div, num, r)
                }
            },
        };
        Ok((out, Kind::Real))
    }
}
