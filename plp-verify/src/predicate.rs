//! State predicates and observed expressions of queries, compiled against a
//! network: names resolved to dense ids once, so evaluation is a `match` on a
//! small tree with vector indexing.
//!
//! Names are **IR names** (translation from user-level names such as
//! `open_door.succeeded` happens upstream):
//!
//! | name | meaning |
//! |---|---|
//! | `n`, `door_open` | a scalar variable (bool, int or double) |
//! | `k` | a constant |
//! | `t` | a clock's current value (a double) |
//! | `P.busy` | true when automaton `P` is in location `busy` |
//! | `deadlock` | no transition is possible now or after any delay (for the symbolic engine; the statistical engine rejects it) |
//!
//! Typing follows the IR's strict rules ([`plp_core::ir::Expr::check`]):
//! arithmetic on numbers (`int` with `double` gives `double`; clocks are
//! doubles), `%` on ints, `&& || ! ->` on bools, ordering comparisons on
//! numbers, `==`/`!=` on two numbers or two bools. `in lo..=hi` and
//! `forall`/`exists` over constant integer ranges are expanded.
//!
//! Unknown names are [`Code::UnknownPredicateName`] with a caret under the
//! name and a did-you-mean suggestion; type errors are [`Code::PredicateType`].
//!
//! ```
//! use plp_core::expr::Expr;
//! use plp_core::ir::{Location, Network, Origin};
//! use plp_verify::predicate::{compile_predicate, StateView};
//! let mut net = Network::new();
//! let n = net.add_int("n", 0, 10, 3);
//! let p = net.add_automaton("P", Origin::Other(String::new()));
//! let a = net.automaton_mut(p).expect("added");
//! let idle = a.add_location(Location::normal("idle"));
//! a.set_initial(idle);
//!
//! let pred = compile_predicate(&"n > 2 && P.idle".parse::<Expr>().unwrap(), &net, None).unwrap();
//! struct S;
//! impl StateView for S {
//!     fn ints(&self) -> &[i64] { &[3] }
//!     fn doubles(&self) -> &[f64] { &[] }
//!     fn location(&self, _: plp_core::ir::AutomatonId) -> Option<plp_core::ir::LocationId> { Some(plp_core::ir::LocationId(0)) }
//!     fn clock(&self, _: plp_core::ir::ClockId) -> f64 { 0.0 }
//!     fn deadlock(&self) -> bool { false }
//! }
//! assert_eq!(pred.holds(&S), Ok(true));
//!
//! let err = compile_predicate(&"P.idel".parse::<Expr>().unwrap(), &net, None).unwrap_err();
//! assert_eq!(err.0[0].help.as_deref(), Some("did you mean `P.idle`?"));
//! ```

use plp_core::Decimal;
use plp_core::diagnostic::{Code, Diagnostic, Diagnostics, TextSpan};
use plp_core::expr::lex::{Tok, tokenize};
use plp_core::expr::{BinOp as MBin, Expr, Quantifier, UnOp as MUn};
use plp_core::ir::eval::{EvalError, Layout, SlotKind, Value};
use plp_core::ir::{AutomatonId, ClockId, GlobalName, LocationId, Network, VarId};
use plp_core::suggest::closest;

/// The type of a compiled expression.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PTy {
    /// `bool`
    Bool,
    /// `int`
    Int,
    /// `double` (and clock values)
    Double,
}

impl PTy {
    fn is_number(self) -> bool {
        matches!(self, PTy::Int | PTy::Double)
    }
    fn name(self) -> &'static str {
        match self {
            PTy::Bool => "bool",
            PTy::Int => "int",
            PTy::Double => "double",
        }
    }
}

/// A binary operator of a compiled expression.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum POp {
    /// `+`
    Add,
    /// `-`
    Sub,
    /// `*`
    Mul,
    /// `/`
    Div,
    /// `%`
    Rem,
    /// `<`
    Lt,
    /// `<=`
    Le,
    /// `>`
    Gt,
    /// `>=`
    Ge,
    /// `==`
    Eq,
    /// `!=`
    Ne,
    /// `&&`
    And,
    /// `||`
    Or,
}

/// A compiled expression node (public so that other engines can inspect it).
#[derive(Debug, Clone, PartialEq)]
pub enum PExpr {
    /// A bool literal.
    Bool(bool),
    /// An int literal or constant.
    Int(i64),
    /// A double literal.
    Double(f64),
    /// A scalar variable and where it lives in the stores.
    Var {
        /// The variable.
        var: VarId,
        /// Whether it lives in the double store.
        double: bool,
        /// Its offset in its store.
        offset: u32,
    },
    /// A clock's value.
    Clock(ClockId),
    /// `automaton.location`.
    At(AutomatonId, LocationId),
    /// `deadlock`.
    Deadlock,
    /// `!e`
    Not(Box<PExpr>),
    /// `-e`
    Neg(Box<PExpr>),
    /// A binary operation.
    Bin(POp, Box<PExpr>, Box<PExpr>),
}

/// What an evaluation reads the state through.
pub trait StateView {
    /// The int store (bools and ints, laid out by [`Layout`]).
    fn ints(&self) -> &[i64];
    /// The double store.
    fn doubles(&self) -> &[f64];
    /// The current location of an automaton.
    fn location(&self, a: AutomatonId) -> Option<LocationId>;
    /// The current value of a clock.
    fn clock(&self, c: ClockId) -> f64;
    /// Whether the state is a deadlock.
    fn deadlock(&self) -> bool;
}

/// A compiled predicate or observed expression.
#[derive(Debug, Clone, PartialEq)]
pub struct Predicate {
    /// The tree.
    pub root: PExpr,
    /// Its type.
    pub ty: PTy,
    /// The expression, printed.
    pub text: String,
    /// Variables read (sorted, unique).
    pub vars: Vec<VarId>,
    /// Automata whose location is tested (sorted, unique).
    pub automata: Vec<AutomatonId>,
    /// Whether it reads a clock (then its value changes while time passes).
    pub reads_clock: bool,
    /// Whether it uses `deadlock`.
    pub uses_deadlock: bool,
}

impl Predicate {
    /// Evaluates as a truth value.
    #[inline]
    pub fn holds<V: StateView + ?Sized>(&self, v: &V) -> Result<bool, EvalError> {
        Ok(eval(&self.root, v)?.as_bool())
    }

    /// Evaluates as a number (bools are 0/1).
    #[inline]
    pub fn value<V: StateView + ?Sized>(&self, v: &V) -> Result<f64, EvalError> {
        Ok(eval(&self.root, v)?.as_f64())
    }

    /// Whether the predicate reads nothing of the state (a constant).
    pub fn is_constant(&self) -> bool {
        self.vars.is_empty() && self.automata.is_empty() && !self.reads_clock && !self.uses_deadlock
    }
}

/// Compiles a state predicate (it must be a `bool`).
///
/// `text` is the text the diagnostics point into (for example the whole
/// query); without it the predicate is printed.
pub fn compile_predicate(
    expr: &Expr,
    net: &Network,
    text: Option<&str>,
) -> Result<Predicate, Diagnostics> {
    let p = compile_expr(expr, net, text)?;
    if p.ty != PTy::Bool {
        let shown = text.map_or_else(|| p.text.clone(), str::to_owned);
        let span = shown
            .find(p.text.as_str())
            .map_or(TextSpan::new(0, shown.len()), |s| {
                TextSpan::new(s, s + p.text.len())
            });
        return Err(Diagnostic::error(
            Code::PredicateType,
            format!("a state predicate must be a bool, found {}", p.ty.name()),
        )
        .in_text(shown, span)
        .with_help("compare the value, e.g. `n > 0`")
        .into());
    }
    Ok(p)
}

/// Compiles an observed expression (a number or a bool).
pub fn compile_expr(
    expr: &Expr,
    net: &Network,
    text: Option<&str>,
) -> Result<Predicate, Diagnostics> {
    let text = text.map_or_else(|| expr.to_string(), str::to_owned);
    let layout = Layout::new(net);
    let mut c = Compiler {
        net,
        layout: &layout,
        text: &text,
        errors: Diagnostics::new(),
        bound: Vec::new(),
        vars: Vec::new(),
        automata: Vec::new(),
        reads_clock: false,
        uses_deadlock: false,
        budget: 100_000,
    };
    let out = c.expr(expr);
    if c.errors.has_errors() {
        return Err(c.errors);
    }
    let Some((root, ty)) = out else {
        return Err(
            Diagnostic::error(Code::PredicateType, "the expression cannot be compiled")
                .in_text(text.clone(), TextSpan::new(0, text.len()))
                .into(),
        );
    };
    c.vars.sort_unstable();
    c.vars.dedup();
    c.automata.sort_unstable();
    c.automata.dedup();
    Ok(Predicate {
        root,
        ty,
        vars: c.vars,
        automata: c.automata,
        reads_clock: c.reads_clock,
        uses_deadlock: c.uses_deadlock,
        text: expr.to_string(),
    })
}

struct Compiler<'a> {
    net: &'a Network,
    layout: &'a Layout,
    text: &'a str,
    errors: Diagnostics,
    bound: Vec<(String, i64)>,
    vars: Vec<VarId>,
    automata: Vec<AutomatonId>,
    reads_clock: bool,
    uses_deadlock: bool,
    budget: usize,
}

impl Compiler<'_> {
    fn span_of(&self, name: &str) -> TextSpan {
        tokenize(self.text)
            .ok()
            .and_then(|toks| {
                toks.iter()
                    .find(|t| matches!(&t.tok, Tok::Ident(w) if w == name))
                    .map(|t| t.span)
            })
            .unwrap_or_else(|| TextSpan::new(0, self.text.len()))
    }

    fn type_error(&mut self, msg: String, help: &str) {
        self.errors.push(
            Diagnostic::error(Code::PredicateType, msg)
                .in_text(self.text.to_owned(), TextSpan::new(0, self.text.len()))
                .with_help(help),
        );
    }

    fn name(&mut self, name: &str) -> Option<(PExpr, PTy)> {
        if let Some((_, v)) = self.bound.iter().rev().find(|(n, _)| n == name) {
            return Some((PExpr::Int(*v), PTy::Int));
        }
        if let Some((aut, loc)) = name.split_once('.') {
            if let Some(a) = self.net.automaton_id(aut)
                && let Some(l) = self.net.automaton(a).and_then(|x| x.location_by_name(loc))
            {
                self.automata.push(a);
                return Some((PExpr::At(a, l), PTy::Bool));
            }
            self.unknown(name);
            return None;
        }
        match self.net.lookup(name) {
            Some(GlobalName::Var(v)) => {
                let slot = self.layout.slot(v)?;
                if slot.len.is_some() {
                    let span = self.span_of(name);
                    self.errors.push(
                        Diagnostic::error(
                            Code::PredicateType,
                            format!("array `{name}` is used without an index"),
                        )
                        .in_text(self.text.to_owned(), span)
                        .with_help("queries can read scalar variables only"),
                    );
                    return None;
                }
                self.vars.push(v);
                let ty = match slot.kind {
                    SlotKind::Bool => PTy::Bool,
                    SlotKind::Int => PTy::Int,
                    SlotKind::Double => PTy::Double,
                };
                Some((
                    PExpr::Var {
                        var: v,
                        double: slot.kind == SlotKind::Double,
                        offset: slot.offset,
                    },
                    ty,
                ))
            }
            Some(GlobalName::Const(c)) => {
                let v = self.net.const_decl(c).map_or(0, |c| c.value);
                Some((PExpr::Int(v), PTy::Int))
            }
            Some(GlobalName::Clock(c)) => {
                self.reads_clock = true;
                Some((PExpr::Clock(c), PTy::Double))
            }
            Some(GlobalName::Channel(_)) | Some(GlobalName::Automaton(_)) => {
                let what = if matches!(self.net.lookup(name), Some(GlobalName::Channel(_))) {
                    "a channel"
                } else {
                    "an automaton"
                };
                let span = self.span_of(name);
                self.errors.push(
                    Diagnostic::error(
                        Code::PredicateType,
                        format!("`{name}` is {what}, not a value"),
                    )
                    .in_text(self.text.to_owned(), span)
                    .with_help("test a location with `automaton.location`"),
                );
                None
            }
            None => {
                self.unknown(name);
                None
            }
        }
    }

    fn unknown(&mut self, name: &str) {
        let span = self.span_of(name);
        let suggestion = suggest(self.net, name);
        let help = match suggestion {
            Some(s) => format!("did you mean `{s}`?"),
            None => "a predicate reads variables, constants, clocks and locations `automaton.location` of the network".to_owned(),
        };
        let what = if name.contains('.') {
            "location"
        } else {
            "name"
        };
        self.errors.push(
            Diagnostic::error(
                Code::UnknownPredicateName,
                format!("unknown {what} `{name}` in predicate"),
            )
            .in_text(self.text.to_owned(), span)
            .with_help(help),
        );
    }

    fn const_int(&mut self, e: &Expr) -> Option<i64> {
        let (p, ty) = self.expr(e)?;
        match (const_eval(&p), ty) {
            (Some(Value::Int(i)), PTy::Int) => Some(i),
            _ => {
                self.type_error(
                    format!("`{e}` must be a constant int (a quantifier or range bound)"),
                    "use literals and constants in quantifier domains",
                );
                None
            }
        }
    }

    fn expr(&mut self, e: &Expr) -> Option<(PExpr, PTy)> {
        if self.budget == 0 {
            self.type_error(
                "the predicate expands to too many terms".to_owned(),
                "shrink the quantifier domains",
            );
            return None;
        }
        self.budget -= 1;
        match e {
            Expr::Bool(b) => Some((PExpr::Bool(*b), PTy::Bool)),
            Expr::Num(d) => Some(number(*d)),
            Expr::Var(n) => self.name(n),
            Expr::Deadlock => {
                self.uses_deadlock = true;
                Some((PExpr::Deadlock, PTy::Bool))
            }
            Expr::Unary { op, expr } => {
                let (x, t) = self.expr(expr)?;
                match (op, t) {
                    (MUn::Not, PTy::Bool) => Some((PExpr::Not(Box::new(x)), PTy::Bool)),
                    (MUn::Neg, t) if t.is_number() => Some((PExpr::Neg(Box::new(x)), t)),
                    (MUn::Not, t) => {
                        self.type_error(
                            format!("`!` needs a bool, found {}", t.name()),
                            "compare the value, e.g. `n == 0`",
                        );
                        None
                    }
                    (MUn::Neg, t) => {
                        self.type_error(
                            format!("`-` needs a number, found {}", t.name()),
                            "negate a number",
                        );
                        None
                    }
                }
            }
            Expr::Binary { op, lhs, rhs } => {
                let l = self.expr(lhs);
                let r = self.expr(rhs);
                let ((l, lt), (r, rt)) = (l?, r?);
                self.binary(*op, l, lt, r, rt)
            }
            Expr::InRange {
                expr,
                lo,
                hi,
                inclusive,
            } => {
                let x = Expr::binary(MBin::Le, (**lo).clone(), (**expr).clone());
                let upper = if *inclusive { MBin::Le } else { MBin::Lt };
                let y = Expr::binary(upper, (**expr).clone(), (**hi).clone());
                self.expr(&x.and(y))
            }
            Expr::Quant {
                kind,
                var,
                lo,
                hi,
                body,
            } => {
                let lo = self.const_int(lo)?;
                let hi = self.const_int(hi)?;
                if hi.saturating_sub(lo) > 10_000 {
                    self.type_error(
                        format!("the domain {lo}..={hi} of `{var}` is too large to expand"),
                        "use a domain of at most 10,000 values",
                    );
                    return None;
                }
                let (join, unit) = match kind {
                    Quantifier::Forall => (POp::And, true),
                    Quantifier::Exists => (POp::Or, false),
                };
                let mut acc: Option<PExpr> = None;
                for v in lo..=hi {
                    self.bound.push((var.clone(), v));
                    let part = self.expr(body);
                    self.bound.pop();
                    let (p, t) = part?;
                    if t != PTy::Bool {
                        self.type_error(
                            format!(
                                "the body of a quantifier must be a bool, found {}",
                                t.name()
                            ),
                            "quantify over a condition",
                        );
                        return None;
                    }
                    acc = Some(match acc {
                        None => p,
                        Some(a) => PExpr::Bin(join, Box::new(a), Box::new(p)),
                    });
                }
                Some((acc.unwrap_or(PExpr::Bool(unit)), PTy::Bool))
            }
        }
    }

    fn binary(&mut self, op: MBin, l: PExpr, lt: PTy, r: PExpr, rt: PTy) -> Option<(PExpr, PTy)> {
        let s = op.symbol();
        let bin = |o: POp, l: PExpr, r: PExpr| PExpr::Bin(o, Box::new(l), Box::new(r));
        let arith = |o| {
            match (lt, rt) {
                (PTy::Int, PTy::Int) => Some(PTy::Int),
                (a, b) if a.is_number() && b.is_number() => Some(PTy::Double),
                _ => None,
            }
            .map(|t| (bin(o, l.clone(), r.clone()), t))
        };
        let out = match op {
            MBin::Add => arith(POp::Add),
            MBin::Sub => arith(POp::Sub),
            MBin::Mul => arith(POp::Mul),
            MBin::Div => arith(POp::Div),
            MBin::Rem => (lt == PTy::Int && rt == PTy::Int)
                .then(|| (bin(POp::Rem, l.clone(), r.clone()), PTy::Int)),
            MBin::Lt | MBin::Le | MBin::Gt | MBin::Ge => {
                (lt.is_number() && rt.is_number()).then(|| {
                    let o = match op {
                        MBin::Lt => POp::Lt,
                        MBin::Le => POp::Le,
                        MBin::Gt => POp::Gt,
                        _ => POp::Ge,
                    };
                    (bin(o, l.clone(), r.clone()), PTy::Bool)
                })
            }
            MBin::Eq | MBin::Ne => ((lt.is_number() && rt.is_number())
                || (lt == PTy::Bool && rt == PTy::Bool))
                .then(|| {
                    let o = if op == MBin::Eq { POp::Eq } else { POp::Ne };
                    (bin(o, l.clone(), r.clone()), PTy::Bool)
                }),
            MBin::And | MBin::Or => (lt == PTy::Bool && rt == PTy::Bool).then(|| {
                let o = if op == MBin::And { POp::And } else { POp::Or };
                (bin(o, l.clone(), r.clone()), PTy::Bool)
            }),
            MBin::Imply => (lt == PTy::Bool && rt == PTy::Bool).then(|| {
                (
                    bin(POp::Or, PExpr::Not(Box::new(l.clone())), r.clone()),
                    PTy::Bool,
                )
            }),
        };
        if out.is_none() {
            let want = match op {
                MBin::Rem => "ints",
                MBin::And | MBin::Or | MBin::Imply => "bools",
                MBin::Eq | MBin::Ne => "two numbers or two bools",
                _ => "numbers",
            };
            self.type_error(
                format!("`{s}` needs {want}, found {} and {}", lt.name(), rt.name()),
                "bools and numbers do not mix: compare numbers (`n > 0`) to get a bool",
            );
        }
        out
    }
}

fn number(d: Decimal) -> (PExpr, PTy) {
    match d.to_i64() {
        Some(i) if d.is_integer() => (PExpr::Int(i), PTy::Int),
        _ => (PExpr::Double(d.to_f64()), PTy::Double),
    }
}

/// The nearest known name to a misspelt one, if close enough.
fn suggest(net: &Network, name: &str) -> Option<String> {
    if let Some((aut, loc)) = name.split_once('.') {
        // A known automaton: suggest among its locations.
        if let Some(a) = net.automaton_id(aut).and_then(|a| net.automaton(a)) {
            let names: Vec<&str> = a.locations().iter().map(|l| l.name()).collect();
            return closest(loc, &names).map(|l| format!("{aut}.{l}"));
        }
        let names: Vec<&str> = net.automata().iter().map(|a| a.name()).collect();
        let a = closest(aut, &names)?;
        let has = net
            .automaton_id(a)
            .and_then(|i| net.automaton(i))
            .is_some_and(|x| x.location_by_name(loc).is_some());
        return has.then(|| format!("{a}.{loc}"));
    }
    let names: Vec<&str> = net
        .vars()
        .iter()
        .map(|v| v.name())
        .chain(net.constants().iter().map(|c| c.name()))
        .chain(net.clocks().iter().map(|c| c.name()))
        .collect();
    closest(name, &names).map(str::to_owned)
}

/// The value of a state-free expression.
fn const_eval(e: &PExpr) -> Option<Value> {
    struct NoState;
    impl StateView for NoState {
        fn ints(&self) -> &[i64] {
            &[]
        }
        fn doubles(&self) -> &[f64] {
            &[]
        }
        fn location(&self, _: AutomatonId) -> Option<LocationId> {
            None
        }
        fn clock(&self, _: ClockId) -> f64 {
            f64::NAN
        }
        fn deadlock(&self) -> bool {
            false
        }
    }
    fn pure(e: &PExpr) -> bool {
        match e {
            PExpr::Bool(_) | PExpr::Int(_) | PExpr::Double(_) => true,
            PExpr::Var { .. } | PExpr::Clock(_) | PExpr::At(..) | PExpr::Deadlock => false,
            PExpr::Not(x) | PExpr::Neg(x) => pure(x),
            PExpr::Bin(_, l, r) => pure(l) && pure(r),
        }
    }
    if !pure(e) {
        return None;
    }
    eval(e, &NoState).ok()
}

#[inline]
fn from_bool(b: bool) -> Value {
    Value::Int(i64::from(b))
}

/// Evaluates a compiled expression.
pub fn eval<V: StateView + ?Sized>(e: &PExpr, v: &V) -> Result<Value, EvalError> {
    Ok(match e {
        PExpr::Bool(b) => from_bool(*b),
        PExpr::Int(i) => Value::Int(*i),
        PExpr::Double(d) => Value::Double(*d),
        PExpr::Var { double, offset, .. } => {
            let o = *offset as usize;
            if *double {
                Value::Double(*v.doubles().get(o).ok_or(EvalError::IllTyped)?)
            } else {
                Value::Int(*v.ints().get(o).ok_or(EvalError::IllTyped)?)
            }
        }
        PExpr::Clock(c) => Value::Double(v.clock(*c)),
        PExpr::At(a, l) => from_bool(v.location(*a) == Some(*l)),
        PExpr::Deadlock => from_bool(v.deadlock()),
        PExpr::Not(x) => from_bool(!eval(x, v)?.as_bool()),
        PExpr::Neg(x) => match eval(x, v)? {
            Value::Int(i) => Value::Int(i.checked_neg().ok_or(EvalError::Overflow)?),
            Value::Double(d) => Value::Double(-d),
        },
        PExpr::Bin(POp::And, l, r) => from_bool(eval(l, v)?.as_bool() && eval(r, v)?.as_bool()),
        PExpr::Bin(POp::Or, l, r) => from_bool(eval(l, v)?.as_bool() || eval(r, v)?.as_bool()),
        PExpr::Bin(op, l, r) => binary(*op, eval(l, v)?, eval(r, v)?)?,
    })
}

#[inline]
fn binary(op: POp, l: Value, r: Value) -> Result<Value, EvalError> {
    use Value::{Double as D, Int as I};
    Ok(match (l, r) {
        (I(a), I(b)) => match op {
            POp::Add => I(a.checked_add(b).ok_or(EvalError::Overflow)?),
            POp::Sub => I(a.checked_sub(b).ok_or(EvalError::Overflow)?),
            POp::Mul => I(a.checked_mul(b).ok_or(EvalError::Overflow)?),
            POp::Div | POp::Rem if b == 0 => return Err(EvalError::DivisionByZero),
            POp::Div => I(a.checked_div(b).ok_or(EvalError::Overflow)?),
            POp::Rem => I(a.checked_rem(b).ok_or(EvalError::Overflow)?),
            POp::Lt => from_bool(a < b),
            POp::Le => from_bool(a <= b),
            POp::Gt => from_bool(a > b),
            POp::Ge => from_bool(a >= b),
            POp::Eq => from_bool(a == b),
            POp::Ne => from_bool(a != b),
            POp::And => from_bool(a != 0 && b != 0),
            POp::Or => from_bool(a != 0 || b != 0),
        },
        (l, r) => {
            let (a, b) = (l.as_f64(), r.as_f64());
            match op {
                POp::Add => D(a + b),
                POp::Sub => D(a - b),
                POp::Mul => D(a * b),
                POp::Div => D(a / b),
                POp::Rem => return Err(EvalError::IllTyped),
                POp::Lt => from_bool(a < b),
                POp::Le => from_bool(a <= b),
                POp::Gt => from_bool(a > b),
                POp::Ge => from_bool(a >= b),
                POp::Eq => from_bool(a == b),
                POp::Ne => from_bool(a != b),
                POp::And => from_bool(a != 0.0 && b != 0.0),
                POp::Or => from_bool(a != 0.0 || b != 0.0),
            }
        }
    })
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use plp_core::ir::{Location, Origin};

    fn net() -> Network {
        let mut net = Network::new();
        net.add_int("battery", 0, 100, 50);
        net.add_bool("door_open", false);
        net.add_double("d", 1.5);
        net.add_const("k", 7);
        net.add_int_array("arr", 0, 1, vec![0, 1]);
        let c = net.add_clock("t");
        let p = net.add_automaton("open_door", Origin::Other(String::new()));
        net.set_clock_owner(c, p);
        let a = net.automaton_mut(p).unwrap();
        let w = a.add_location(Location::normal("wait"));
        a.add_location(Location::normal("succeeded"));
        a.set_initial(w);
        net
    }

    fn compile(s: &str) -> Result<Predicate, Diagnostics> {
        let net = net();
        compile_predicate(&s.parse::<Expr>().unwrap(), &net, None)
    }

    struct St;
    impl StateView for St {
        fn ints(&self) -> &[i64] {
            &[50, 1, 0, 1]
        }
        fn doubles(&self) -> &[f64] {
            &[1.5]
        }
        fn location(&self, _: AutomatonId) -> Option<LocationId> {
            Some(LocationId(1))
        }
        fn clock(&self, _: ClockId) -> f64 {
            2.5
        }
        fn deadlock(&self) -> bool {
            false
        }
    }

    #[test]
    fn evaluates() {
        let t = |s: &str| compile(s).unwrap().holds(&St).unwrap();
        assert!(t("battery >= 50 && door_open"));
        assert!(t("open_door.succeeded && !open_door.wait"));
        assert!(t("d * 2 == 3"));
        assert!(t("t > 2 && t < k"));
        assert!(t("battery in 0..=50"));
        assert!(!t("battery in 0..50"));
        assert!(t("forall (i : 0..=2) battery > i"));
        assert!(t("exists (i : 0..=60) battery == i"));
        assert!(t("door_open -> battery > 0"));
        assert!(t("7 / 2 == 3 && 7 % 2 == 1 && 7.5 / 2 == 3.75"));
        let p = compile("open_door.succeeded && battery > 1").unwrap();
        assert_eq!(p.vars, vec![VarId(0)]);
        assert_eq!(p.automata, vec![AutomatonId(0)]);
        assert!(!p.reads_clock);
        assert!(compile("t > 1").unwrap().reads_clock);
    }

    #[test]
    fn errors_are_located_with_suggestions() {
        let e = compile("batery > 3").unwrap_err();
        let d = &e.0[0];
        assert_eq!(d.code, Code::UnknownPredicateName);
        assert_eq!(d.help.as_deref(), Some("did you mean `battery`?"));
        assert_eq!(d.column(), Some(1));
        let e = compile("battery > 3 && open_dor.succeeded").unwrap_err();
        assert_eq!(
            e.0[0].help.as_deref(),
            Some("did you mean `open_door.succeeded`?")
        );
        assert_eq!(e.0[0].column(), Some(16));
        assert!(
            e.0[0].to_string().contains("^^^^^^^^^^^^^^^^^^"),
            "{}",
            e.0[0]
        );
        let e = compile("open_door.succeded").unwrap_err();
        assert_eq!(
            e.0[0].help.as_deref(),
            Some("did you mean `open_door.succeeded`?")
        );
        // Types.
        assert_eq!(
            compile("battery && door_open").unwrap_err().0[0].code,
            Code::PredicateType
        );
        assert_eq!(
            compile("battery + 1").unwrap_err().0[0].code,
            Code::PredicateType
        );
        assert_eq!(
            compile("d % 2 == 0").unwrap_err().0[0].code,
            Code::PredicateType
        );
        assert_eq!(
            compile("arr == 1").unwrap_err().0[0].code,
            Code::PredicateType
        );
        assert_eq!(
            compile("open_door").unwrap_err().0[0].code,
            Code::PredicateType
        );
        assert!(compile("door_open == true").is_ok());
        assert!(compile("deadlock").unwrap().uses_deadlock);
    }

    #[test]
    fn runtime_errors_surface() {
        let p = compile("battery / (battery - 50) > 0").unwrap();
        assert_eq!(p.holds(&St), Err(EvalError::DivisionByZero));
    }
}
