//! Type checking of expressions, assignments and effects.
//!
//! Every expression has one of three [`Type`]s: `bool`, `int` or `real`.
//! Integer literals (`3`) are `int`, literals with a fraction (`0.5`) are
//! `real`, and `int` unifies with `real` wherever a number is expected (the
//! result of mixing them is `real`). Names are resolved by a [`Scope`], which
//! answers "what is this name" with a [`Symbol`]: a variable, a constant, a
//! PLP parameter, or a quantified (integer) variable. [`TypeEnv`] is the
//! ready-made scope; scopes nest (a PLP's parameters over the system's
//! variables and constants).
//!
//! The rules:
//!
//! | form | operands | result |
//! |---|---|---|
//! | `!e`, `a && b`, `a \|\| b`, `a -> b` | bool | bool |
//! | `-e`, `a + b`, `a - b`, `a * b` | numbers | int if both are int, else real |
//! | `a / b` | numbers | as `*`; `int / int` truncates, as in C and UPPAAL |
//! | `a % b` | int | int |
//! | `a < b`, `<=`, `>`, `>=` | numbers | bool |
//! | `a == b`, `a != b` | both bool, or both numbers | bool |
//! | `x in lo..=hi` | numbers | bool |
//! | `forall (i : lo..=hi) e` | integer constant bounds, bool body | bool |
//! | `deadlock` | — | only in queries ([`check_query_predicate`]) |
//!
//! Quantifier bounds are integer constant expressions: literals, constants,
//! and the variables of enclosing quantifiers. A quantified variable shadows a
//! declared name of the same spelling inside its body.
//!
//! Diagnostics carry the printed text of the checked element
//! (`expr.to_string()`, or `assignment.to_string()`) and a span pointing at the
//! offending name or sub-expression in it, so that they display with a caret.
//! They carry no model path: the caller (validation) adds it with
//! [`Diagnostic::at`].
//!
//! ```
//! use plp_core::expr::typeck::{check_condition, TypeEnv};
//! use plp_core::model::VarType;
//! let mut env = TypeEnv::new();
//! env.add_variable("door_open", VarType::Bool);
//! env.add_variable("battery", VarType::Int { lo: 0, hi: 100 });
//! assert!(check_condition(&"door_open && battery > 20".parse().unwrap(), &env).is_ok());
//!
//! let err = check_condition(&"dor_open && battery > 20".parse().unwrap(), &env).unwrap_err();
//! let d = &err.0[0];
//! assert_eq!(d.code.as_str(), "PLP0002");
//! assert_eq!(d.help.as_deref(), Some("did you mean `door_open`?"));
//! assert_eq!(d.column(), Some(1));
//! ```

use std::borrow::Cow;
use std::fmt;

use indexmap::IndexMap;

use super::eval::{evaluate, int_domain};
use super::quantifier::MAX_QUANTIFIER_DOMAIN;
use super::{Assignment, BinOp, Effect, Expr, UnOp};
use crate::diagnostic::{Code, Diagnostic, Diagnostics, TextSpan};
use crate::model::{Value, VarType};
use crate::suggest::Suggester;

/// The type of an expression.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Type {
    /// `true` / `false`.
    Bool,
    /// A whole number.
    Int,
    /// A number that may have a fraction.
    Real,
}

impl Type {
    /// The type of values of a declared type.
    ///
    /// ```
    /// use plp_core::expr::typeck::Type;
    /// use plp_core::model::VarType;
    /// assert_eq!(Type::of_var_type(&VarType::Int { lo: 0, hi: 3 }), Type::Int);
    /// ```
    pub fn of_var_type(ty: &VarType) -> Type {
        match ty {
            VarType::Bool => Type::Bool,
            VarType::Int { .. } => Type::Int,
            VarType::Real { .. } => Type::Real,
        }
    }

    /// The type of a value: booleans are `bool`, whole numbers `int`, others `real`.
    pub fn of_value(value: &Value) -> Type {
        match value {
            Value::Bool(_) => Type::Bool,
            Value::Num(d) if d.is_integer() => Type::Int,
            Value::Num(_) => Type::Real,
        }
    }

    /// Whether the type is `int` or `real`.
    pub fn is_numeric(self) -> bool {
        self != Type::Bool
    }

    /// Whether a value of type `self` may be stored where `target` is expected
    /// (`int` into `real` yes, `real` into `int` no, `bool` only into `bool`).
    pub fn fits(self, target: Type) -> bool {
        self == target || (self == Type::Int && target == Type::Real)
    }

    /// The name as written in messages.
    pub fn name(self) -> &'static str {
        match self {
            Type::Bool => "bool",
            Type::Int => "int",
            Type::Real => "real",
        }
    }
}

impl fmt::Display for Type {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// What a name stands for.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Symbol {
    /// A system variable, writable.
    Variable(VarType),
    /// A named constant.
    Constant(Value),
    /// A PLP parameter; `writable` says whether assignments may target it
    /// (validation makes output and non-observable parameters writable inside
    /// their PLP, and every parameter writable in an invocation's updates).
    Parameter {
        /// Its type.
        ty: VarType,
        /// Whether it may be assigned.
        writable: bool,
    },
    /// A variable bound by `forall`/`exists`: an integer.
    Bound,
    /// A PLP's outcome (`grasp.succeeded`, `grasp.failed_slip`): a boolean
    /// that cannot be assigned.
    Outcome,
}

impl Symbol {
    /// The type of the name's values.
    pub fn ty(&self) -> Type {
        match self {
            Symbol::Variable(t) | Symbol::Parameter { ty: t, .. } => Type::of_var_type(t),
            Symbol::Constant(v) => Type::of_value(v),
            Symbol::Bound => Type::Int,
            Symbol::Outcome => Type::Bool,
        }
    }

    /// What the name is, in a message ("variable", "constant", …).
    pub fn describe(&self) -> &'static str {
        match self {
            Symbol::Variable(_) => "variable",
            Symbol::Constant(_) => "constant",
            Symbol::Parameter { .. } => "parameter",
            Symbol::Bound => "quantified variable",
            Symbol::Outcome => "PLP outcome",
        }
    }
}

/// Answers "what is this name" for the type checker. Scopes are `Sync`, so
/// validation can check PLPs in parallel against one system scope.
pub trait Scope: Sync {
    /// The symbol named `name`, or `None` when the name is unknown.
    fn lookup(&self, name: &str) -> Option<Symbol>;

    /// Calls `f` with every name in scope (for "did you mean" hints).
    fn for_each_name(&self, f: &mut dyn FnMut(&str));

    /// Calls `f` with the names in scope that could be meant by the unknown
    /// `name`: by default every name; a scope of many names built on
    /// demand (the outcomes of every PLP) offers only those near it.
    fn for_each_name_like(&self, name: &str, f: &mut dyn FnMut(&str)) {
        let _ = name;
        self.for_each_name(f);
    }
}

/// A scope of named symbols, optionally nested in a parent scope whose names
/// it shadows.
///
/// ```
/// use plp_core::expr::typeck::{Scope, Symbol, TypeEnv};
/// use plp_core::model::{Value, VarType};
/// let mut system = TypeEnv::new();
/// system.add_constant("at_door", Value::from(3));
/// let mut plp = TypeEnv::child(&system);
/// plp.add_parameter("destination", VarType::Int { lo: 0, hi: 5 }, false);
/// assert!(matches!(plp.lookup("at_door"), Some(Symbol::Constant(_))));
/// assert!(plp.lookup("nowhere").is_none());
/// ```
#[derive(Default)]
pub struct TypeEnv<'a> {
    parent: Option<&'a dyn Scope>,
    symbols: IndexMap<Cow<'a, str>, Symbol>,
}

impl fmt::Debug for TypeEnv<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("TypeEnv")
            .field("symbols", &self.symbols)
            .field("has_parent", &self.parent.is_some())
            .finish()
    }
}

impl<'a> TypeEnv<'a> {
    /// An empty scope.
    pub fn new() -> TypeEnv<'a> {
        TypeEnv::default()
    }

    /// An empty scope nested in `parent`.
    pub fn child(parent: &'a dyn Scope) -> TypeEnv<'a> {
        TypeEnv {
            parent: Some(parent),
            symbols: IndexMap::new(),
        }
    }

    /// Adds a symbol. The first declaration of a name wins; returns `false`
    /// (and changes nothing) when the name is already in this scope.
    pub fn insert(&mut self, name: impl Into<Cow<'a, str>>, symbol: Symbol) -> bool {
        match self.symbols.entry(name.into()) {
            indexmap::map::Entry::Occupied(_) => false,
            indexmap::map::Entry::Vacant(v) => {
                v.insert(symbol);
                true
            }
        }
    }

    /// Adds a variable.
    pub fn add_variable(&mut self, name: impl Into<Cow<'a, str>>, ty: VarType) -> bool {
        self.insert(name, Symbol::Variable(ty))
    }

    /// Adds a constant.
    pub fn add_constant(&mut self, name: impl Into<Cow<'a, str>>, value: Value) -> bool {
        self.insert(name, Symbol::Constant(value))
    }

    /// Adds a parameter.
    pub fn add_parameter(
        &mut self,
        name: impl Into<Cow<'a, str>>,
        ty: VarType,
        writable: bool,
    ) -> bool {
        self.insert(name, Symbol::Parameter { ty, writable })
    }

    /// The number of names declared in this scope (not counting the parent).
    pub fn len(&self) -> usize {
        self.symbols.len()
    }

    /// Whether this scope (not counting the parent) is empty.
    pub fn is_empty(&self) -> bool {
        self.symbols.is_empty()
    }
}

impl Scope for TypeEnv<'_> {
    fn lookup(&self, name: &str) -> Option<Symbol> {
        match self.symbols.get(name) {
            Some(s) => Some(s.clone()),
            None => self.parent.and_then(|p| p.lookup(name)),
        }
    }

    fn for_each_name(&self, f: &mut dyn FnMut(&str)) {
        for name in self.symbols.keys() {
            f(name);
        }
        if let Some(p) = self.parent {
            p.for_each_name(f);
        }
    }

    fn for_each_name_like(&self, name: &str, f: &mut dyn FnMut(&str)) {
        for n in self.symbols.keys() {
            f(n);
        }
        if let Some(p) = self.parent {
            p.for_each_name_like(name, f);
        }
    }
}

/// The closest name in `scope` to `name`, for a "did you mean" hint.
pub fn suggest_in_scope(name: &str, scope: &dyn Scope) -> Option<String> {
    let mut s = Suggester::new(name);
    scope.for_each_name(&mut |c| s.offer(c));
    s.finish()
}

/// Infers the type of an expression.
///
/// # Errors
/// Every unknown name and type error, each as a diagnostic.
///
/// ```
/// use plp_core::expr::typeck::{infer_type, Type, TypeEnv};
/// let env = TypeEnv::new();
/// assert_eq!(infer_type(&"1 + 0.5".parse().unwrap(), &env).unwrap(), Type::Real);
/// assert_eq!(infer_type(&"7 / 2".parse().unwrap(), &env).unwrap(), Type::Int);
/// ```
pub fn infer_type(expr: &Expr, env: &dyn Scope) -> Result<Type, Diagnostics> {
    let mut c = Checker::new(env, Source::Expr(expr), false);
    let t = c.infer(expr);
    c.finish_with(t)
}

/// Checks that an expression is a well-typed condition (`bool`). `deadlock`
/// is rejected: it is only meaningful in queries.
///
/// # Errors
/// Every problem found, as diagnostics without a model path.
///
/// ```
/// use plp_core::expr::typeck::{check_condition, TypeEnv};
/// use plp_core::model::VarType;
/// let mut env = TypeEnv::new();
/// env.add_variable("x", VarType::Int { lo: 0, hi: 9 });
/// assert!(check_condition(&"x in 1..=3".parse().unwrap(), &env).is_ok());
/// let err = check_condition(&"x + 1".parse().unwrap(), &env).unwrap_err();
/// assert_eq!(err.0[0].code.as_str(), "PLP0003");
/// ```
pub fn check_condition(expr: &Expr, env: &dyn Scope) -> Result<(), Diagnostics> {
    check_bool(expr, env, false)
}

/// Checks a state predicate of a query: as [`check_condition`], but
/// `deadlock` is allowed (where in a query it may appear is the query
/// checker's business).
///
/// # Errors
/// As [`check_condition`].
pub fn check_query_predicate(expr: &Expr, env: &dyn Scope) -> Result<(), Diagnostics> {
    check_bool(expr, env, true)
}

fn check_bool(expr: &Expr, env: &dyn Scope, allow_deadlock: bool) -> Result<(), Diagnostics> {
    let mut c = Checker::new(env, Source::Expr(expr), allow_deadlock);
    if let Some(t) = c.infer(expr)
        && t != Type::Bool
    {
        let d = c.error(
            Code::TypeMismatch,
            format!("expected a condition, found a number (`{expr}` is {t})"),
            c.whole(),
            "compare the number with something, e.g. `x > 0`",
        );
        c.diags.push(d);
    }
    c.finish_with(Some(())).map(|_| ())
}

/// Checks that an expression is a well-typed number (`int` or `real`).
///
/// # Errors
/// Every problem found, as diagnostics without a model path.
///
/// ```
/// use plp_core::expr::typeck::{check_numeric, TypeEnv};
/// let env = TypeEnv::new();
/// assert!(check_numeric(&"2 * 3.5".parse().unwrap(), &env).is_ok());
/// assert!(check_numeric(&"true".parse().unwrap(), &env).is_err());
/// ```
pub fn check_numeric(expr: &Expr, env: &dyn Scope) -> Result<(), Diagnostics> {
    let mut c = Checker::new(env, Source::Expr(expr), false);
    if let Some(Type::Bool) = c.infer(expr) {
        let d = c.error(
            Code::TypeMismatch,
            format!("expected a number, found the condition `{expr}`"),
            c.whole(),
            "a number is needed here",
        );
        c.diags.push(d);
    }
    c.finish_with(Some(())).map(|_| ())
}

/// Checks that `value` may be stored in something of type `ty`: the right
/// kind (`bool` only into `bool`, `real` not into `int`) and, when the value is
/// constant, inside the type's range and on its resolution grid.
///
/// # Errors
/// [`Code::TypeMismatch`], [`Code::ValueOutOfRange`], and the errors of the
/// value itself.
///
/// ```
/// use plp_core::expr::typeck::{check_value, TypeEnv};
/// use plp_core::model::VarType;
/// let env = TypeEnv::new();
/// let loc = VarType::Int { lo: 0, hi: 5 };
/// assert!(check_value(&"3".parse().unwrap(), &loc, &env).is_ok());
/// let err = check_value(&"9".parse().unwrap(), &loc, &env).unwrap_err();
/// assert_eq!(err.0[0].code.as_str(), "PLP0111");
/// ```
pub fn check_value(value: &Expr, ty: &VarType, env: &dyn Scope) -> Result<(), Diagnostics> {
    let mut c = Checker::new(env, Source::Expr(value), false);
    c.check_value_into(value, ty, &"the target");
    c.finish_with(Some(())).map(|_| ())
}

/// Checks an assignment: the target is a writable name in scope (a variable or
/// a writable parameter; not a constant, not a quantified variable, not
/// unknown) and the value fits the target's type ([`check_value`]).
///
/// # Errors
/// [`Code::UnknownName`], [`Code::AssignToConstant`],
/// [`Code::InvalidAssignTarget`], [`Code::TypeMismatch`],
/// [`Code::ValueOutOfRange`], and the errors of the value.
///
/// ```
/// use plp_core::expr::{typeck::{check_assignment, TypeEnv}, Assignment};
/// use plp_core::model::{Value, VarType};
/// let mut env = TypeEnv::new();
/// env.add_variable("moved", VarType::Bool);
/// env.add_variable("x", VarType::Int { lo: 0, hi: 5 });
/// env.add_constant("at_door", Value::from(3));
/// assert!(check_assignment(&Assignment::new("x", 3), &env).is_ok());
/// let err = check_assignment(&Assignment::new("x", true), &env).unwrap_err();
/// assert_eq!(err.0[0].code.as_str(), "PLP0003");
/// let err = check_assignment(&Assignment::new("at_door", 1), &env).unwrap_err();
/// assert_eq!(err.0[0].code.as_str(), "PLP0004");
/// ```
pub fn check_assignment(assignment: &Assignment, env: &dyn Scope) -> Result<(), Diagnostics> {
    let mut c = Checker::new(env, Source::None, false);
    c.assignment(assignment);
    c.finish_with(Some(())).map(|_| ())
}

/// Checks a side effect: assignments as [`check_assignment`], the conditions
/// of `if` effects as [`check_condition`], and the bounds of `forall` effects
/// as quantifier bounds (their variable is an integer in scope of the inner
/// effects, and cannot be assigned).
///
/// # Errors
/// Every problem found in the effect and its nested effects.
///
/// ```
/// use plp_core::expr::{parse_effects, typeck::{check_effect, TypeEnv}};
/// use plp_core::model::VarType;
/// let mut env = TypeEnv::new();
/// env.add_variable("low", VarType::Bool);
/// env.add_variable("battery", VarType::Int { lo: 0, hi: 100 });
/// let fx = parse_effects("if (battery < 10) { low = true }").unwrap();
/// assert!(check_effect(&fx[0], &env).is_ok());
/// ```
pub fn check_effect(effect: &Effect, env: &dyn Scope) -> Result<(), Diagnostics> {
    let mut c = Checker::new(env, Source::None, false);
    c.effect(effect);
    c.finish_with(Some(())).map(|_| ())
}

/// Whether a declared type is well formed (non-empty range, positive
/// resolution that divides the range). Range checks against an ill-formed
/// type are skipped, so that its one declaration error does not cascade.
pub fn is_well_formed(ty: &VarType) -> bool {
    match ty {
        VarType::Bool => true,
        VarType::Int { lo, hi } => lo <= hi,
        VarType::Real { lo, hi, resolution } => {
            lo <= hi && *resolution > crate::Decimal::ZERO && ty.admits(&Value::Num(*hi))
        }
    }
}

/// Whether `c` may continue an identifier (dotted names included).
fn is_ident_char(c: char) -> bool {
    c.is_ascii_alphanumeric() || c == '_' || c == '.'
}

/// The first whole-word occurrence of `name` in `text` at or after `from`.
pub(crate) fn find_name(text: &str, name: &str, from: usize) -> Option<TextSpan> {
    if name.is_empty() {
        return None;
    }
    let mut start = from.min(text.len());
    while let Some(rel) = text.get(start..)?.find(name) {
        let s = start + rel;
        let e = s + name.len();
        let before = text[..s].chars().next_back();
        let after = text[e..].chars().next();
        if !before.is_some_and(is_ident_char) && !after.is_some_and(is_ident_char) {
            return Some(TextSpan::new(s, e));
        }
        start = s + name.len();
    }
    None
}

struct Checker<'s> {
    scope: &'s dyn Scope,
    /// What the checked text is printed from: only diagnostics need the
    /// text, so it is printed on the first one.
    source: Source<'s>,
    text: std::cell::OnceCell<String>,
    from: usize,
    bound: Vec<String>,
    allow_deadlock: bool,
    reported: Vec<String>,
    diags: Diagnostics,
}

/// The text a [`Checker`]'s diagnostics point into.
#[derive(Clone, Copy)]
enum Source<'s> {
    /// No text (effects set one per assignment).
    None,
    /// A printed expression.
    Expr(&'s Expr),
    /// A printed assignment.
    Assignment(&'s Assignment),
    /// A printed effect (a `forall`).
    Effect(&'s Effect),
}

impl<'s> Checker<'s> {
    fn new(scope: &'s dyn Scope, source: Source<'s>, allow_deadlock: bool) -> Checker<'s> {
        Checker {
            scope,
            source,
            text: std::cell::OnceCell::new(),
            from: 0,
            bound: Vec::new(),
            allow_deadlock,
            reported: Vec::new(),
            diags: Diagnostics::new(),
        }
    }

    fn finish_with<T>(self, value: Option<T>) -> Result<T, Diagnostics> {
        match value {
            Some(v) if self.diags.is_empty() => Ok(v),
            _ => Err(self.diags),
        }
    }

    fn set_source(&mut self, source: Source<'s>, from: usize) {
        self.source = source;
        self.text = std::cell::OnceCell::new();
        self.from = from;
        self.reported.clear();
    }

    /// The checked text, printed on first use.
    fn text(&self) -> &str {
        self.text.get_or_init(|| match self.source {
            Source::None => String::new(),
            Source::Expr(e) => e.to_string(),
            Source::Assignment(a) => a.to_string(),
            Source::Effect(e) => e.to_string(),
        })
    }

    fn whole(&self) -> TextSpan {
        let text = self.text();
        TextSpan::new(self.from.min(text.len()), text.len())
    }

    fn span_of(&self, e: &Expr) -> TextSpan {
        let text = self.text();
        let found = match e {
            Expr::Var(n) => find_name(text, n, self.from),
            _ => {
                let s = e.to_string();
                text.get(self.from.min(text.len())..)
                    .and_then(|t| t.find(&s))
                    .map(|i| TextSpan::new(self.from + i, self.from + i + s.len()))
            }
        };
        found.unwrap_or_else(|| self.whole())
    }

    fn error(
        &self,
        code: Code,
        message: impl Into<String>,
        span: TextSpan,
        help: impl Into<String>,
    ) -> Diagnostic {
        Diagnostic::error(code, message)
            .in_text(self.text().to_string(), span)
            .with_help(help)
    }

    fn lookup(&self, name: &str) -> Option<Symbol> {
        if self.bound.iter().any(|b| b == name) {
            return Some(Symbol::Bound);
        }
        self.scope.lookup(name)
    }

    fn unknown(&mut self, name: &str, what: &str) {
        if self.reported.iter().any(|r| r == name) {
            return;
        }
        self.reported.push(name.to_string());
        let mut s = Suggester::new(name);
        for b in &self.bound {
            s.offer(b);
        }
        self.scope.for_each_name_like(name, &mut |c| s.offer(c));
        let help = match s.finish() {
            Some(best) => format!("did you mean `{best}`?"),
            None => format!(
                "declare `{name}` as a variable, constant or parameter, or check the spelling"
            ),
        };
        let span = find_name(self.text(), name, self.from).unwrap_or_else(|| self.whole());
        let d = self.error(
            Code::UnknownName,
            format!("unknown {what} `{name}`"),
            span,
            help,
        );
        self.diags.push(d);
    }

    fn mismatch(&mut self, e: &Expr, message: String, help: &str) {
        let d = self.error(Code::TypeMismatch, message, self.span_of(e), help);
        self.diags.push(d);
    }

    /// The type of `e`, or `None` when an error was reported.
    fn infer(&mut self, e: &Expr) -> Option<Type> {
        match e {
            Expr::Bool(_) => Some(Type::Bool),
            Expr::Num(d) => Some(if d.is_integer() {
                Type::Int
            } else {
                Type::Real
            }),
            Expr::Var(n) => match self.lookup(n) {
                Some(s) => Some(s.ty()),
                None => {
                    self.unknown(n, "name");
                    None
                }
            },
            Expr::Deadlock => {
                if self.allow_deadlock {
                    return Some(Type::Bool);
                }
                let d = self.error(
                    Code::DeadlockInModel,
                    "`deadlock` cannot be used in a model condition",
                    self.span_of(e),
                    "deadlock is only meaningful in queries (`E<> deadlock`, `A[] !deadlock`)",
                );
                self.diags.push(d);
                None
            }
            Expr::Unary { op, expr } => {
                let t = self.infer(expr)?;
                match op {
                    UnOp::Not if t == Type::Bool => Some(Type::Bool),
                    UnOp::Not => {
                        self.mismatch(
                            expr,
                            format!("`!` needs a condition, but `{expr}` is {t}"),
                            "compare the number, e.g. `x == 0`",
                        );
                        None
                    }
                    UnOp::Neg if t.is_numeric() => Some(t),
                    UnOp::Neg => {
                        self.mismatch(
                            expr,
                            format!("`-` needs a number, but `{expr}` is a condition"),
                            "use `!` to negate a condition",
                        );
                        None
                    }
                }
            }
            Expr::Binary { op, lhs, rhs } => self.binary(*op, lhs, rhs),
            Expr::InRange { expr, lo, hi, .. } => {
                let mut ok = true;
                for part in [expr, lo, hi] {
                    match self.infer(part) {
                        Some(Type::Bool) => {
                            self.mismatch(
                                part,
                                format!(
                                    "`in` ranges are over numbers, but `{part}` is a condition"
                                ),
                                "write `x in lo..=hi` with numeric `x`, `lo` and `hi`",
                            );
                            ok = false;
                        }
                        Some(_) => {}
                        None => ok = false,
                    }
                }
                ok.then_some(Type::Bool)
            }
            Expr::Quant {
                var, lo, hi, body, ..
            } => {
                let bounds_ok = self.quant_bounds(lo, hi);
                self.bound.push(var.clone());
                let t = self.infer(body);
                self.bound.pop();
                match t {
                    Some(Type::Bool) => bounds_ok.then_some(Type::Bool),
                    Some(t) => {
                        self.mismatch(
                            body,
                            format!("the body of a quantifier must be a condition, not {t}"),
                            "write a condition over the quantified variable",
                        );
                        None
                    }
                    None => None,
                }
            }
        }
    }

    fn binary(&mut self, op: BinOp, lhs: &Expr, rhs: &Expr) -> Option<Type> {
        let l = self.infer(lhs);
        let r = self.infer(rhs);
        let (l, r) = (l?, r?);
        let sym = op.symbol();
        if op.is_logical() {
            let mut ok = true;
            for (e, t) in [(lhs, l), (rhs, r)] {
                if t != Type::Bool {
                    self.mismatch(
                        e,
                        format!("`{sym}` needs conditions, but `{e}` is {t}"),
                        "compare the number with something, e.g. `x > 0`",
                    );
                    ok = false;
                }
            }
            return ok.then_some(Type::Bool);
        }
        if matches!(op, BinOp::Eq | BinOp::Ne) {
            if (l == Type::Bool) != (r == Type::Bool) {
                self.mismatch(
                    rhs,
                    format!("`{sym}` compares a {l} with a {r}"),
                    "compare booleans with booleans and numbers with numbers",
                );
                return None;
            }
            return Some(Type::Bool);
        }
        let mut ok = true;
        for (e, t) in [(lhs, l), (rhs, r)] {
            if t == Type::Bool {
                self.mismatch(
                    e,
                    format!("`{sym}` needs numbers, but `{e}` is a condition"),
                    if op.is_comparison() {
                        "order comparisons apply to numbers; compare conditions with `==`"
                    } else {
                        "arithmetic applies to numbers"
                    },
                );
                ok = false;
            }
        }
        if !ok {
            return None;
        }
        if op.is_comparison() {
            return Some(Type::Bool);
        }
        if op == BinOp::Rem {
            for (e, t) in [(lhs, l), (rhs, r)] {
                if t != Type::Int {
                    self.mismatch(
                        e,
                        format!("`%` needs integers, but `{e}` is real"),
                        "the remainder is defined on integers only",
                    );
                    ok = false;
                }
            }
            return ok.then_some(Type::Int);
        }
        Some(if l == Type::Int && r == Type::Int {
            Type::Int
        } else {
            Type::Real
        })
    }

    /// Checks quantifier bounds; `true` when they are fine.
    fn quant_bounds(&mut self, lo: &Expr, hi: &Expr) -> bool {
        let mut ok = true;
        let mut constant = true;
        for b in [lo, hi] {
            match self.infer(b) {
                None => {
                    ok = false;
                    continue;
                }
                Some(Type::Int) => {}
                Some(t) => {
                    let d = self.error(
                        Code::InvalidQuantifierDomain,
                        format!("the quantifier bound `{b}` is {t}, not an integer"),
                        self.span_of(b),
                        "quantifiers range over integers: use integer bounds",
                    );
                    self.diags.push(d);
                    ok = false;
                    continue;
                }
            }
            for n in b.names() {
                match self.lookup(n) {
                    Some(Symbol::Constant(_)) => {}
                    Some(Symbol::Bound) => constant = false,
                    Some(s) => {
                        let span =
                            find_name(self.text(), n, self.from).unwrap_or_else(|| self.whole());
                        let d = self.error(
                            Code::InvalidQuantifierDomain,
                            format!(
                                "the quantifier bound `{b}` reads the {} `{n}`",
                                s.describe()
                            ),
                            span,
                            "bounds are expanded before the model runs: use literals and constants",
                        );
                        self.diags.push(d);
                        ok = false;
                    }
                    None => ok = false,
                }
            }
        }
        if ok && constant {
            let scope = self.scope;
            let consts = |n: &str| match scope.lookup(n) {
                Some(Symbol::Constant(v)) => Some(v),
                _ => None,
            };
            match int_domain(lo, hi, &|e| evaluate(e, &consts)) {
                Ok((l, h)) if h >= l && h - l >= MAX_QUANTIFIER_DOMAIN as i128 => {
                    let d = self.error(
                        Code::InvalidQuantifierDomain,
                        format!(
                            "the quantifier domain {l}..={h} has {} values, more than the {MAX_QUANTIFIER_DOMAIN} that can be expanded",
                            h - l + 1
                        ),
                        self.span_of(hi),
                        "split the condition, or use a smaller domain",
                    );
                    self.diags.push(d);
                    ok = false;
                }
                Ok(_) => {}
                Err(err) => {
                    let d = self.error(
                        Code::InvalidQuantifierDomain,
                        format!("the quantifier domain cannot be computed: {err}"),
                        self.span_of(lo),
                        "use integer literals or integer constants as bounds",
                    );
                    self.diags.push(d);
                    ok = false;
                }
            }
        }
        ok
    }

    /// The constant value of `e`, when it reads only literals and constants.
    fn constant_value(&self, e: &Expr) -> Option<Value> {
        let scope = self.scope;
        let bound = &self.bound;
        let consts = |n: &str| {
            if bound.iter().any(|b| b == n) {
                return None;
            }
            match scope.lookup(n) {
                Some(Symbol::Constant(v)) => Some(v),
                _ => None,
            }
        };
        evaluate(e, &consts).ok()
    }

    fn check_value_into(&mut self, value: &Expr, ty: &VarType, target: &dyn fmt::Display) {
        let Some(t) = self.infer(value) else { return };
        let want = Type::of_var_type(ty);
        if !t.fits(want) {
            let help = match (t, want) {
                (Type::Real, Type::Int) => {
                    "the value may have a fraction; declare the target as real, or use integers"
                }
                (Type::Bool, _) => "a condition cannot be stored in a number",
                _ => "a number cannot be stored in a boolean; compare it, e.g. `x > 0`",
            };
            let d = self.error(
                Code::TypeMismatch,
                format!("cannot store {t} value `{value}` in {target} of type {ty}"),
                self.span_of(value),
                help,
            );
            self.diags.push(d);
            return;
        }
        if !is_well_formed(ty) {
            return;
        }
        if let Some(v) = self.constant_value(value)
            && !ty.admits(&v)
        {
            let help = match ty {
                VarType::Real { resolution, .. } => {
                    format!(
                        "values of {ty} lie in its range and are multiples of {resolution} from its lower bound"
                    )
                }
                _ => format!("values of {ty} lie in its range"),
            };
            let d = self.error(
                Code::ValueOutOfRange,
                format!("the value {v} is outside {target}'s type {ty}"),
                self.span_of(value),
                help,
            );
            self.diags.push(d);
        }
    }

    fn assignment(&mut self, a: &'s Assignment) {
        let value_from = a.target.len() + 3;
        self.set_source(Source::Assignment(a), 0);
        let target_span = TextSpan::new(0, a.target.len());
        let is_literal = a.target.is_empty()
            || a.target == "true"
            || a.target == "false"
            || a.target.parse::<crate::Decimal>().is_ok();
        if is_literal {
            let d = self.error(
                Code::InvalidAssignTarget,
                format!(
                    "`{}` is a literal, not a variable, and cannot be assigned",
                    a.target
                ),
                target_span,
                "the left side of an assignment names the variable to write",
            );
            self.diags.push(d);
            self.from = value_from;
            let _ = self.infer(&a.value);
            return;
        }
        match self.lookup(&a.target) {
            None => {
                self.unknown(&a.target, "assignment target");
                self.from = value_from;
                let _ = self.infer(&a.value);
            }
            Some(Symbol::Constant(_)) => {
                let d = self.error(
                    Code::AssignToConstant,
                    format!("`{}` is a constant and cannot be assigned", a.target),
                    target_span,
                    format!(
                        "declare `{}` as a variable if it changes, or assign another variable",
                        a.target
                    ),
                );
                self.diags.push(d);
                self.from = value_from;
                let _ = self.infer(&a.value);
            }
            Some(
                s @ (Symbol::Bound
                | Symbol::Outcome
                | Symbol::Parameter {
                    writable: false, ..
                }),
            ) => {
                let d = self.error(
                    Code::InvalidAssignTarget,
                    format!("the {} `{}` cannot be assigned", s.describe(), a.target),
                    target_span,
                    "only variables (and output parameters inside their PLP) can be assigned",
                );
                self.diags.push(d);
                self.from = value_from;
                let _ = self.infer(&a.value);
            }
            Some(Symbol::Variable(ty) | Symbol::Parameter { ty, .. }) => {
                self.from = value_from;
                self.check_value_into(&a.value, &ty, &format_args!("`{}`", a.target));
            }
        }
    }

    fn effect(&mut self, effect: &'s Effect) {
        match effect {
            Effect::Assign(a) => self.assignment(a),
            Effect::When { condition, effects } => {
                self.set_source(Source::Expr(condition), 0);
                match self.infer(condition) {
                    Some(Type::Bool) | None => {}
                    Some(t) => self.mismatch(
                        condition,
                        format!("the condition of an `if` effect is {t}, not a condition"),
                        "compare the number with something, e.g. `x > 0`",
                    ),
                }
                for e in effects {
                    self.effect(e);
                }
            }
            Effect::Forall {
                var,
                lo,
                hi,
                effects,
            } => {
                self.set_source(Source::Effect(effect), 0);
                self.quant_bounds(lo, hi);
                self.bound.push(var.clone());
                for e in effects {
                    self.effect(e);
                }
                self.bound.pop();
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expr::parse_effects;

    fn env() -> TypeEnv<'static> {
        let mut env = TypeEnv::new();
        env.add_variable("door_open", VarType::Bool);
        env.add_variable("x", VarType::Int { lo: 0, hi: 5 });
        env.add_variable(
            "battery",
            VarType::real("0", "100", "0.5").expect("real type"),
        );
        env.add_constant("at_door", Value::from(3));
        env.add_constant("n", Value::from(4));
        env.add_constant("half", Value::Num("0.5".parse().expect("decimal")));
        env.add_parameter("destination", VarType::Int { lo: 0, hi: 5 }, false);
        env.add_parameter("result", VarType::Bool, true);
        env
    }

    fn e(s: &str) -> Expr {
        s.parse().unwrap_or_else(|d| panic!("{s}: {d}"))
    }

    fn cond_err(s: &str) -> Diagnostics {
        check_condition(&e(s), &env()).expect_err(s)
    }

    #[test]
    fn well_typed_conditions() {
        for s in [
            "door_open",
            "x == at_door && !door_open",
            "battery >= 20.5 || x in 1..=n",
            "x + 1 > destination -> result",
            "door_open == (x > 2)",
            "forall (i : 0..=n) i != x",
            "exists (i : 0..=2) forall (j : i..=n) j > i - 1",
            "x % 2 == 0",
            "-x < 0",
        ] {
            assert!(check_condition(&e(s), &env()).is_ok(), "{s}");
        }
    }

    #[test]
    fn type_errors() {
        for (s, code, col) in [
            ("x + 1", Code::TypeMismatch, 1),
            ("door_open && x", Code::TypeMismatch, 14),
            ("door_open < 1", Code::TypeMismatch, 1),
            ("door_open == 1", Code::TypeMismatch, 14),
            ("!x", Code::TypeMismatch, 2),
            ("-door_open", Code::TypeMismatch, 2),
            ("battery % 2 == 0", Code::TypeMismatch, 1),
            ("door_open in 0..=1", Code::TypeMismatch, 1),
            ("deadlock", Code::DeadlockInModel, 1),
            (
                "forall (i : 0..=x) i > 0",
                Code::InvalidQuantifierDomain,
                17,
            ),
            (
                "forall (i : 0..=half) i > 0",
                Code::InvalidQuantifierDomain,
                17,
            ),
            (
                "forall (i : 0..=100000) i > 0",
                Code::InvalidQuantifierDomain,
                17,
            ),
            ("forall (i : 0..=2) i + 1", Code::TypeMismatch, 20),
        ] {
            let err = cond_err(s);
            assert_eq!(err.len(), 1, "{s}: {err}");
            let d = &err.0[0];
            assert_eq!(d.code, code, "{s}: {d}");
            assert_eq!(d.column(), Some(col), "{s}: {d}");
            assert!(d.help.is_some());
        }
        let err = cond_err("deadlock");
        assert!(
            err.0[0]
                .help
                .as_deref()
                .unwrap_or("")
                .contains("only meaningful in queries")
        );
        assert!(check_query_predicate(&e("deadlock || door_open"), &env()).is_ok());
    }

    #[test]
    fn unknown_names_suggest_and_point() {
        let err = cond_err("x > 1 && dor_open");
        let d = &err.0[0];
        assert_eq!(d.code, Code::UnknownName);
        assert_eq!(d.help.as_deref(), Some("did you mean `door_open`?"));
        assert_eq!(d.column(), Some(10));
        assert!(
            d.to_string()
                .contains("   | x > 1 && dor_open\n   |          ^^^^^^^^")
        );
        // Each unknown name once per expression; no cascade into the operators.
        let err = cond_err("zzz_unknown > 1 && zzz_unknown < 3");
        assert_eq!(err.len(), 1);
        assert!(
            err.0[0]
                .help
                .as_deref()
                .unwrap_or("")
                .starts_with("declare")
        );
        // A name inside a longer name is not taken for it.
        let err = cond_err("xx > x");
        assert_eq!(err.0[0].column(), Some(1));
    }

    #[test]
    fn assignments() {
        let ok = |s: &str| {
            for fx in parse_effects(s).expect("parses") {
                check_effect(&fx, &env()).unwrap_or_else(|d| panic!("{s}: {d}"));
            }
        };
        ok("x = at_door");
        ok("battery = 99.5");
        ok("battery = x");
        ok("result = x > 2");
        ok("forall (i : 0..=2) { x = i }");
        ok("if (door_open) { x = 1; door_open = false }");
        let err = |s: &str| -> Diagnostic {
            let fx = parse_effects(s).expect("parses");
            let all = check_effect(&fx[0], &env()).expect_err(s);
            assert_eq!(all.len(), 1, "{s}: {all}");
            all.0[0].clone()
        };
        assert_eq!(err("at_door = 1").code, Code::AssignToConstant);
        let literal = check_assignment(&Assignment::new("3", 1), &env()).expect_err("literal");
        assert_eq!(literal.0[0].code, Code::InvalidAssignTarget);
        let literal = check_assignment(&Assignment::new("true", 1), &env()).expect_err("literal");
        assert_eq!(literal.0[0].code, Code::InvalidAssignTarget);
        assert_eq!(err("destination = 1").code, Code::InvalidAssignTarget);
        assert_eq!(
            err("forall (i : 0..=2) { i = 1 }").code,
            Code::InvalidAssignTarget
        );
        let d = err("dor_open = true");
        assert_eq!(d.code, Code::UnknownName);
        assert_eq!(d.help.as_deref(), Some("did you mean `door_open`?"));
        let d = err("x = true");
        assert_eq!(d.code, Code::TypeMismatch);
        assert_eq!(d.column(), Some(5));
        assert_eq!(err("x = 0.5").code, Code::TypeMismatch);
        assert_eq!(err("door_open = 1").code, Code::TypeMismatch);
        let d = err("x = 6");
        assert_eq!(d.code, Code::ValueOutOfRange);
        assert_eq!(d.column(), Some(5));
        assert_eq!(err("x = at_door + 3").code, Code::ValueOutOfRange);
        assert_eq!(err("battery = 0.25").code, Code::ValueOutOfRange);
        assert_eq!(err("if (x) { x = 1 }").code, Code::TypeMismatch);
    }
}
