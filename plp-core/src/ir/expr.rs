//! IR expressions: the label language of guards, invariants, updates and sync
//! indices, with its type checker.
//!
//! This is not the model's expression AST (`plp_core::expr`): names are already
//! resolved to dense ids, numbers are already integers (ticks, scaled values) or
//! doubles, and only constructs with a direct UPPAAL spelling exist.
//!
//! # Types
//!
//! [`Ty::Bool`], [`Ty::Int`], [`Ty::Double`] and [`Ty::Clock`]. Typing is strict
//! (stricter than UPPAAL's C-like conversions, so that every engine computes the
//! same thing): arithmetic takes numbers (an `int` meets a `double` → `double`),
//! `%` takes ints, `&&`/`||`/`!` take bools, `==`/`!=` compare two numbers or two
//! bools, the ordering comparisons take numbers. `random*` and the maths
//! functions return `double`.
//!
//! Clocks may appear **only** in clock constraints of guards and invariants
//! (`t >= 100`, `t - u < 5`, see [`split_guard`](super::split_guard)); the type
//! checker [`Expr::check`] rejects a clock anywhere else. The `random*` built-ins
//! draw random numbers, so they are allowed only in the right-hand side of an
//! update.
//!
//! The enum is compact (24 bytes) and boxed only where it recurses, so the
//! evaluator ([`eval`](super::eval)) is a plain `match`.

use serde::{Deserialize, Serialize};

use super::{ClockId, ConstId, GlobalName, Network, VarId};
use crate::diagnostic::Code;

/// A unary operator.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum UnOp {
    /// `-e`
    Neg,
    /// `!e`
    Not,
}

/// A binary operator.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BinOp {
    /// `+`
    Add,
    /// `-`
    Sub,
    /// `*`
    Mul,
    /// `/` (integer division truncates toward zero, as in C)
    Div,
    /// `%` (remainder with the sign of the dividend, as in C)
    Mod,
    /// `<`
    Lt,
    /// `<=`
    Le,
    /// `==`
    Eq,
    /// `!=`
    Ne,
    /// `>=`
    Ge,
    /// `>`
    Gt,
    /// `&&` (short-circuit)
    And,
    /// `||` (short-circuit)
    Or,
}

impl BinOp {
    /// The UPPAAL spelling.
    pub fn symbol(self) -> &'static str {
        match self {
            BinOp::Add => "+",
            BinOp::Sub => "-",
            BinOp::Mul => "*",
            BinOp::Div => "/",
            BinOp::Mod => "%",
            BinOp::Lt => "<",
            BinOp::Le => "<=",
            BinOp::Eq => "==",
            BinOp::Ne => "!=",
            BinOp::Ge => ">=",
            BinOp::Gt => ">",
            BinOp::And => "&&",
            BinOp::Or => "||",
        }
    }

    /// Whether this is one of `< <= == != >= >`.
    pub fn is_comparison(self) -> bool {
        matches!(
            self,
            BinOp::Lt | BinOp::Le | BinOp::Eq | BinOp::Ne | BinOp::Ge | BinOp::Gt
        )
    }

    /// Whether this is one of `+ - * / %`.
    pub fn is_arithmetic(self) -> bool {
        matches!(
            self,
            BinOp::Add | BinOp::Sub | BinOp::Mul | BinOp::Div | BinOp::Mod
        )
    }
}

/// A built-in function (UPPAAL-SMC library).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Func {
    /// `random(max)`: uniform on `[0, max)`.
    Random,
    /// `random_normal(mean, sd)`.
    RandomNormal,
    /// `random_gamma(shape, scale)`.
    RandomGamma,
    /// `exp(x)`; a lognormal sample is `exp(random_normal(mu, sigma))`.
    Exp,
    /// `ln(x)`, the natural logarithm.
    Ln,
    /// `sqrt(x)`.
    Sqrt,
    /// `pow(x, y)`.
    Pow,
    /// `fabs(x)`.
    Fabs,
}

impl Func {
    /// The UPPAAL name.
    pub fn name(self) -> &'static str {
        match self {
            Func::Random => "random",
            Func::RandomNormal => "random_normal",
            Func::RandomGamma => "random_gamma",
            Func::Exp => "exp",
            Func::Ln => "ln",
            Func::Sqrt => "sqrt",
            Func::Pow => "pow",
            Func::Fabs => "fabs",
        }
    }

    /// The number of arguments.
    pub fn arity(self) -> usize {
        match self {
            Func::RandomNormal | Func::RandomGamma | Func::Pow => 2,
            _ => 1,
        }
    }

    /// Whether the function draws a random number.
    pub fn is_random(self) -> bool {
        matches!(self, Func::Random | Func::RandomNormal | Func::RandomGamma)
    }
}

/// An IR expression.
///
/// Build with the constructors and operators:
///
/// ```
/// use plp_core::ir::{Expr, Network, Ty};
/// let mut net = Network::new();
/// let n = net.add_int("n", 0, 10, 0);
/// let e = (Expr::var(n) + Expr::int(1)) * Expr::int(2);
/// assert_eq!(e.to_uppaal(&net), "(n + 1) * 2");
/// assert_eq!(e.check(&net, false), Ok(Ty::Int));
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Expr {
    /// `true` / `false`.
    Bool(bool),
    /// An int literal (must fit UPPAAL's 32-bit `int`).
    Int(i64),
    /// A double literal (finite).
    Double(f64),
    /// A named constant.
    Const(ConstId),
    /// A scalar variable.
    Var(VarId),
    /// An array element `a[i]`.
    Elem(VarId, Box<Expr>),
    /// A clock (only inside clock constraints).
    Clock(ClockId),
    /// A unary operation.
    Unary(UnOp, Box<Expr>),
    /// A binary operation.
    Binary(BinOp, Box<Expr>, Box<Expr>),
    /// `c ? a : b`.
    Cond(Box<(Expr, Expr, Expr)>),
    /// A built-in function call.
    Call(Func, Box<[Expr]>),
}

/// The type of an expression.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Ty {
    /// `bool`
    Bool,
    /// `int`
    Int,
    /// `double`
    Double,
    /// `clock`
    Clock,
}

impl Ty {
    /// Whether the type is `int` or `double`.
    pub fn is_number(self) -> bool {
        matches!(self, Ty::Int | Ty::Double)
    }
}

impl std::fmt::Display for Ty {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Ty::Bool => "bool",
            Ty::Int => "int",
            Ty::Double => "double",
            Ty::Clock => "clock",
        })
    }
}

/// Why an expression is ill-formed; [`Network::validate`] turns it into a
/// diagnostic with this code.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TypeError {
    /// The diagnostic code (a `PLP03xx` code).
    pub code: Code,
    /// What is wrong.
    pub message: String,
}

impl TypeError {
    pub(crate) fn new(code: Code, message: impl Into<String>) -> TypeError {
        TypeError {
            code,
            message: message.into(),
        }
    }
}

impl std::fmt::Display for TypeError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "[{}] {}", self.code, self.message)
    }
}

impl std::error::Error for TypeError {}

/// The range of UPPAAL's `int`.
pub(crate) fn fits_i32(v: i64) -> bool {
    i32::try_from(v).is_ok()
}

// ── constructors ────────────────────────────────────────────────────────

impl Expr {
    /// An int literal.
    pub fn int(v: i64) -> Expr {
        Expr::Int(v)
    }
    /// A bool literal.
    pub fn bool(v: bool) -> Expr {
        Expr::Bool(v)
    }
    /// A double literal.
    pub fn double(v: f64) -> Expr {
        Expr::Double(v)
    }
    /// A scalar variable.
    pub fn var(v: VarId) -> Expr {
        Expr::Var(v)
    }
    /// An array element.
    pub fn elem(array: VarId, index: Expr) -> Expr {
        Expr::Elem(array, Box::new(index))
    }
    /// A constant.
    pub fn constant(c: ConstId) -> Expr {
        Expr::Const(c)
    }
    /// A clock.
    pub fn clock(c: ClockId) -> Expr {
        Expr::Clock(c)
    }
    /// A binary operation.
    pub fn binary(op: BinOp, l: Expr, r: Expr) -> Expr {
        Expr::Binary(op, Box::new(l), Box::new(r))
    }
    /// `self < r`
    pub fn lt(self, r: Expr) -> Expr {
        Expr::binary(BinOp::Lt, self, r)
    }
    /// `self <= r`
    pub fn le(self, r: Expr) -> Expr {
        Expr::binary(BinOp::Le, self, r)
    }
    /// `self == r`
    pub fn equals(self, r: Expr) -> Expr {
        Expr::binary(BinOp::Eq, self, r)
    }
    /// `self != r`
    pub fn not_equals(self, r: Expr) -> Expr {
        Expr::binary(BinOp::Ne, self, r)
    }
    /// `self >= r`
    pub fn ge(self, r: Expr) -> Expr {
        Expr::binary(BinOp::Ge, self, r)
    }
    /// `self > r`
    pub fn gt(self, r: Expr) -> Expr {
        Expr::binary(BinOp::Gt, self, r)
    }
    /// `self && r`
    pub fn and(self, r: Expr) -> Expr {
        Expr::binary(BinOp::And, self, r)
    }
    /// `self || r`
    pub fn or(self, r: Expr) -> Expr {
        Expr::binary(BinOp::Or, self, r)
    }
    /// `!self` (also available as the `!` operator).
    #[allow(clippy::should_implement_trait)]
    pub fn not(self) -> Expr {
        Expr::Unary(UnOp::Not, Box::new(self))
    }
    /// `c ? a : b`
    pub fn cond(c: Expr, a: Expr, b: Expr) -> Expr {
        Expr::Cond(Box::new((c, a, b)))
    }
    /// A function call.
    pub fn call(f: Func, args: Vec<Expr>) -> Expr {
        Expr::Call(f, args.into_boxed_slice())
    }
    /// `random(max)`
    pub fn random(max: Expr) -> Expr {
        Expr::call(Func::Random, vec![max])
    }
    /// `random_normal(mean, sd)`
    pub fn random_normal(mean: Expr, sd: Expr) -> Expr {
        Expr::call(Func::RandomNormal, vec![mean, sd])
    }
    /// `random_gamma(shape, scale)`
    pub fn random_gamma(shape: Expr, scale: Expr) -> Expr {
        Expr::call(Func::RandomGamma, vec![shape, scale])
    }
    /// `exp(x)`
    pub fn exp(x: Expr) -> Expr {
        Expr::call(Func::Exp, vec![x])
    }
    /// `ln(x)`
    pub fn ln(x: Expr) -> Expr {
        Expr::call(Func::Ln, vec![x])
    }

    /// The conjunction of all `parts` (`true` when empty), as a left-nested chain.
    ///
    /// ```
    /// use plp_core::ir::{Expr, Network};
    /// let net = Network::new();
    /// let e = Expr::all([Expr::bool(true), Expr::bool(false), Expr::bool(true)]);
    /// assert_eq!(e.to_uppaal(&net), "true && false && true");
    /// assert_eq!(Expr::all([]).to_uppaal(&net), "true");
    /// ```
    pub fn all(parts: impl IntoIterator<Item = Expr>) -> Expr {
        parts
            .into_iter()
            .reduce(Expr::and)
            .unwrap_or(Expr::Bool(true))
    }

    /// The disjunction of all `parts` (`false` when empty).
    pub fn any(parts: impl IntoIterator<Item = Expr>) -> Expr {
        parts
            .into_iter()
            .reduce(Expr::or)
            .unwrap_or(Expr::Bool(false))
    }

    /// The negation `-self`, folding literals and double negation (used for
    /// lower clock bounds `t >= e` ⇒ `0 - t <= -e`).
    pub fn negated(self) -> Expr {
        match self {
            Expr::Int(v) if v != i64::MIN => Expr::Int(-v),
            Expr::Double(v) => Expr::Double(-v),
            Expr::Unary(UnOp::Neg, inner) => *inner,
            e => Expr::Unary(UnOp::Neg, Box::new(e)),
        }
    }

    /// Whether a clock occurs anywhere in the expression.
    pub fn mentions_clock(&self) -> bool {
        self.any_node(&mut |e| matches!(e, Expr::Clock(_)))
    }

    /// Whether a `random*` built-in occurs anywhere in the expression.
    pub fn mentions_random(&self) -> bool {
        self.any_node(&mut |e| matches!(e, Expr::Call(f, _) if f.is_random()))
    }

    /// Whether `other` is this expression with its variables and clocks
    /// replaced: walked side by side, every node must be the same but for
    /// the globals, and `pair` must accept each pair of globals met at the
    /// same place (in pre-order; it sees only [`GlobalName::Var`] and
    /// [`GlobalName::Clock`]). Constants and literals must be equal.
    ///
    /// ```
    /// use plp_core::ir::{Expr, GlobalName, VarId};
    /// let e = Expr::var(VarId(0)) + Expr::int(1);
    /// let f = Expr::var(VarId(5)) + Expr::int(1);
    /// let mut met = Vec::new();
    /// assert!(e.same_up_to_globals(&f, &mut |x, y| { met.push((x, y)); true }));
    /// assert_eq!(met, [(GlobalName::Var(VarId(0)), GlobalName::Var(VarId(5)))]);
    /// assert!(!e.same_up_to_globals(&(Expr::var(VarId(5)) + Expr::int(2)), &mut |_, _| true));
    /// ```
    pub fn same_up_to_globals(
        &self,
        other: &Expr,
        pair: &mut impl FnMut(GlobalName, GlobalName) -> bool,
    ) -> bool {
        match (self, other) {
            (Expr::Bool(a), Expr::Bool(b)) => a == b,
            (Expr::Int(a), Expr::Int(b)) => a == b,
            (Expr::Double(a), Expr::Double(b)) => a.to_bits() == b.to_bits(),
            (Expr::Const(a), Expr::Const(b)) => a == b,
            (Expr::Var(a), Expr::Var(b)) => pair(GlobalName::Var(*a), GlobalName::Var(*b)),
            (Expr::Elem(a, i), Expr::Elem(b, j)) => {
                pair(GlobalName::Var(*a), GlobalName::Var(*b)) && i.same_up_to_globals(j, pair)
            }
            (Expr::Clock(a), Expr::Clock(b)) => pair(GlobalName::Clock(*a), GlobalName::Clock(*b)),
            (Expr::Unary(o, a), Expr::Unary(p, b)) => o == p && a.same_up_to_globals(b, pair),
            (Expr::Binary(o, a, b), Expr::Binary(p, c, d)) => {
                o == p && a.same_up_to_globals(c, pair) && b.same_up_to_globals(d, pair)
            }
            (Expr::Cond(x), Expr::Cond(y)) => {
                x.0.same_up_to_globals(&y.0, pair)
                    && x.1.same_up_to_globals(&y.1, pair)
                    && x.2.same_up_to_globals(&y.2, pair)
            }
            (Expr::Call(g, a), Expr::Call(h, b)) => {
                g == h
                    && a.len() == b.len()
                    && a.iter()
                        .zip(b.iter())
                        .all(|(x, y)| x.same_up_to_globals(y, pair))
            }
            _ => false,
        }
    }

    /// Whether `pred` holds for some node (pre-order, stops at the first hit).
    pub fn any_node(&self, pred: &mut impl FnMut(&Expr) -> bool) -> bool {
        if pred(self) {
            return true;
        }
        match self {
            Expr::Bool(_)
            | Expr::Int(_)
            | Expr::Double(_)
            | Expr::Const(_)
            | Expr::Var(_)
            | Expr::Clock(_) => false,
            Expr::Elem(_, i) | Expr::Unary(_, i) => i.any_node(pred),
            Expr::Binary(_, l, r) => l.any_node(pred) || r.any_node(pred),
            Expr::Cond(c) => c.0.any_node(pred) || c.1.any_node(pred) || c.2.any_node(pred),
            Expr::Call(_, args) => args.iter().any(|a| a.any_node(pred)),
        }
    }

    // ── type checking ───────────────────────────────────────────────────

    /// Type-checks a clock-free expression and returns its type.
    ///
    /// `allow_random` admits the `random*` built-ins (true only for the
    /// right-hand side of an update). Every id must resolve, int literals must
    /// fit UPPAAL's 32-bit `int`, doubles must be finite, and array indices that
    /// are constant must lie in the array.
    ///
    /// ```
    /// use plp_core::ir::{Expr, Network, Ty};
    /// use plp_core::Code;
    /// let mut net = Network::new();
    /// let b = net.add_bool("b", false);
    /// let t = net.add_clock("t");
    /// assert_eq!(Expr::var(b).not().check(&net, false), Ok(Ty::Bool));
    /// assert_eq!(Expr::var(b).check(&net, false).map(|t| t.is_number()), Ok(false));
    /// let err = (Expr::var(b) + Expr::int(1)).check(&net, false).unwrap_err();
    /// assert_eq!(err.code, Code::IrTypeMismatch);
    /// assert_eq!(Expr::clock(t).le(Expr::int(3)).check(&net, false).unwrap_err().code,
    ///            Code::IrMisplacedClock);
    /// ```
    pub fn check(&self, net: &Network, allow_random: bool) -> Result<Ty, TypeError> {
        let ty = |e: &Expr| e.check(net, allow_random);
        match self {
            Expr::Bool(_) => Ok(Ty::Bool),
            Expr::Int(v) => {
                if fits_i32(*v) {
                    Ok(Ty::Int)
                } else {
                    Err(TypeError::new(
                        Code::IrNumberRange,
                        format!("int literal {v} does not fit UPPAAL's 32-bit int"),
                    ))
                }
            }
            Expr::Double(v) => {
                if v.is_finite() {
                    Ok(Ty::Double)
                } else {
                    Err(TypeError::new(
                        Code::IrNumberRange,
                        format!("double literal {v} is not finite"),
                    ))
                }
            }
            Expr::Const(c) => match net.const_decl(*c) {
                Some(_) => Ok(Ty::Int),
                None => Err(dangling(format!("constant {c}"))),
            },
            Expr::Var(v) => {
                let d = net
                    .var_decl(*v)
                    .ok_or_else(|| dangling(format!("variable {v}")))?;
                if d.kind.is_array() {
                    return Err(TypeError::new(
                        Code::IrTypeMismatch,
                        format!("array `{}` is used without an index", d.name()),
                    ));
                }
                Ok(d.kind.elem_ty())
            }
            Expr::Elem(v, idx) => {
                let d = net
                    .var_decl(*v)
                    .ok_or_else(|| dangling(format!("variable {v}")))?;
                if !d.kind.is_array() {
                    return Err(TypeError::new(
                        Code::IrTypeMismatch,
                        format!("`{}` is not an array but is indexed", d.name()),
                    ));
                }
                check_index(net, idx, d.kind.len(), d.name(), allow_random)?;
                Ok(d.kind.elem_ty())
            }
            Expr::Clock(c) => Err(TypeError::new(
                Code::IrMisplacedClock,
                format!(
                    "clock `{}` is used outside a clock constraint of a guard or invariant",
                    net.clock_name(*c).unwrap_or("?")
                ),
            )),
            Expr::Unary(UnOp::Neg, e) => match ty(e)? {
                t @ (Ty::Int | Ty::Double) => Ok(t),
                t => Err(mismatch(format!("`-` needs a number, found {t}"))),
            },
            Expr::Unary(UnOp::Not, e) => match ty(e)? {
                Ty::Bool => Ok(Ty::Bool),
                t => Err(mismatch(format!("`!` needs a bool, found {t}"))),
            },
            Expr::Binary(op, l, r) => {
                let (lt, rt) = (ty(l)?, ty(r)?);
                binary_type(*op, lt, rt)
            }
            Expr::Cond(c) => {
                let (ct, at, bt) = (ty(&c.0)?, ty(&c.1)?, ty(&c.2)?);
                if ct != Ty::Bool {
                    return Err(mismatch(format!(
                        "the condition of `?:` must be a bool, found {ct}"
                    )));
                }
                match (at, bt) {
                    (a, b) if a == b => Ok(a),
                    (a, b) if a.is_number() && b.is_number() => Ok(Ty::Double),
                    (a, b) => Err(mismatch(format!(
                        "the branches of `?:` have different types {a} and {b}"
                    ))),
                }
            }
            Expr::Call(f, args) => {
                if f.is_random() && !allow_random {
                    return Err(TypeError::new(
                        Code::IrMisplacedRandom,
                        format!(
                            "`{}` draws a random number; it is allowed only in the value of an update",
                            f.name()
                        ),
                    ));
                }
                if args.len() != f.arity() {
                    return Err(mismatch(format!(
                        "`{}` takes {} argument(s), found {}",
                        f.name(),
                        f.arity(),
                        args.len()
                    )));
                }
                for a in args.iter() {
                    let t = ty(a)?;
                    if !t.is_number() {
                        return Err(mismatch(format!("`{}` takes numbers, found {t}", f.name())));
                    }
                }
                Ok(Ty::Double)
            }
        }
    }
}

/// Checks an index expression (int, in range when constant).
pub(crate) fn check_index(
    net: &Network,
    idx: &Expr,
    len: usize,
    what: &str,
    allow_random: bool,
) -> Result<(), TypeError> {
    let it = idx.check(net, allow_random)?;
    if it != Ty::Int {
        return Err(mismatch(format!(
            "the index of `{what}` must be an int, found {it}"
        )));
    }
    if let Some(super::eval::Value::Int(i)) = super::eval::fold(idx, net)
        && (i < 0 || i as u64 >= len as u64)
    {
        return Err(TypeError::new(
            Code::IrValueOutOfRange,
            format!("index {i} is outside `{what}[0..{len}]`"),
        ));
    }
    Ok(())
}

fn binary_type(op: BinOp, lt: Ty, rt: Ty) -> Result<Ty, TypeError> {
    let s = op.symbol();
    match op {
        BinOp::Add | BinOp::Sub | BinOp::Mul | BinOp::Div => match (lt, rt) {
            (Ty::Int, Ty::Int) => Ok(Ty::Int),
            (a, b) if a.is_number() && b.is_number() => Ok(Ty::Double),
            (a, b) => Err(mismatch(format!("`{s}` needs numbers, found {a} and {b}"))),
        },
        BinOp::Mod => match (lt, rt) {
            (Ty::Int, Ty::Int) => Ok(Ty::Int),
            (a, b) => Err(mismatch(format!("`%` needs ints, found {a} and {b}"))),
        },
        BinOp::Lt | BinOp::Le | BinOp::Ge | BinOp::Gt => {
            if lt.is_number() && rt.is_number() {
                Ok(Ty::Bool)
            } else {
                Err(mismatch(format!(
                    "`{s}` compares numbers, found {lt} and {rt}"
                )))
            }
        }
        BinOp::Eq | BinOp::Ne => {
            if (lt.is_number() && rt.is_number()) || (lt == Ty::Bool && rt == Ty::Bool) {
                Ok(Ty::Bool)
            } else {
                Err(mismatch(format!(
                    "`{s}` compares two numbers or two bools, found {lt} and {rt}"
                )))
            }
        }
        BinOp::And | BinOp::Or => {
            if lt == Ty::Bool && rt == Ty::Bool {
                Ok(Ty::Bool)
            } else {
                Err(mismatch(format!("`{s}` needs bools, found {lt} and {rt}")))
            }
        }
    }
}

fn mismatch(msg: String) -> TypeError {
    TypeError::new(Code::IrTypeMismatch, msg)
}

pub(crate) fn dangling(what: String) -> TypeError {
    TypeError::new(
        Code::IrDanglingId,
        format!("{what} does not exist in this network"),
    )
}

macro_rules! arith_op {
    ($trait:ident, $method:ident, $op:expr) => {
        impl std::ops::$trait for Expr {
            type Output = Expr;
            fn $method(self, rhs: Expr) -> Expr {
                Expr::binary($op, self, rhs)
            }
        }
    };
}
arith_op!(Add, add, BinOp::Add);
arith_op!(Sub, sub, BinOp::Sub);
arith_op!(Mul, mul, BinOp::Mul);
arith_op!(Div, div, BinOp::Div);
arith_op!(Rem, rem, BinOp::Mod);

impl std::ops::Neg for Expr {
    type Output = Expr;
    /// `-e` as a node (no folding; see [`Expr::negated`]).
    fn neg(self) -> Expr {
        Expr::Unary(UnOp::Neg, Box::new(self))
    }
}

impl std::ops::Not for Expr {
    type Output = Expr;
    fn not(self) -> Expr {
        Expr::Unary(UnOp::Not, Box::new(self))
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn expr_is_compact() {
        assert!(std::mem::size_of::<Expr>() <= 24);
    }
}
