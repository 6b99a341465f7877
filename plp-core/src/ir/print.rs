//! Printing the IR in UPPAAL syntax: expressions, guards, invariants, syncs,
//! updates, rates, and the global declarations. These strings are the label
//! contents the XML writer escapes and emits.
//!
//! Expressions print with the fewest parentheses UPPAAL's precedence
//! (`uppaal-format.md` §2.4) needs, plus a few for readers: `&&` inside `||`,
//! and a comparison inside a comparison, are always parenthesised. The right
//! operand of a binary operator at the same precedence is parenthesised (all
//! binary operators are left-associative), so the printed text parses back to
//! the same tree. Output is deterministic.
//!
//! Everything streams into any [`fmt::Write`]; [`write_declarations_io`] adapts
//! an [`io::Write`], so a network of any size is printed without building one
//! giant string. Ids that do not resolve print as `?var7` (never valid UPPAAL;
//! run [`Network::validate`] first).
//!
//! ```
//! use plp_core::ir::{Expr, Network};
//! let mut net = Network::new();
//! let a = net.add_int("a", 0, 9, 0);
//! let b = net.add_bool("b", false);
//! let e = (Expr::var(a) - (Expr::int(1) - Expr::int(2))).lt(Expr::int(3))
//!     .or(Expr::var(b).and(Expr::var(b).not()));
//! assert_eq!(e.to_uppaal(&net), "a - (1 - 2) < 3 || (b && !b)");
//! ```

use std::fmt;
use std::io;

use super::{
    BinOp, ChannelId, ClockId, ConstId, Expr, LValue, Network, Sync, SyncDir, UnOp, Update, VarId,
    VarKind,
};

// Precedence levels, tighter binds higher (UPPAAL §2.4).
const P_COND: u8 = 1;
const P_OR: u8 = 2;
const P_AND: u8 = 3;
const P_EQ: u8 = 4;
const P_REL: u8 = 5;
const P_ADD: u8 = 6;
const P_MUL: u8 = 7;
const P_UNARY: u8 = 8;
const P_PRIMARY: u8 = 9;

fn bin_prec(op: BinOp) -> u8 {
    match op {
        BinOp::Or => P_OR,
        BinOp::And => P_AND,
        BinOp::Eq | BinOp::Ne => P_EQ,
        BinOp::Lt | BinOp::Le | BinOp::Ge | BinOp::Gt => P_REL,
        BinOp::Add | BinOp::Sub => P_ADD,
        BinOp::Mul | BinOp::Div | BinOp::Mod => P_MUL,
    }
}

fn prec(e: &Expr) -> u8 {
    match e {
        Expr::Int(v) if *v < 0 => P_UNARY,
        Expr::Double(v) if v.is_sign_negative() => P_UNARY,
        Expr::Unary(..) => P_UNARY,
        Expr::Binary(op, ..) => bin_prec(*op),
        Expr::Cond(_) => P_COND,
        _ => P_PRIMARY,
    }
}

/// Whether the printed form of `e` starts with `-` (so `-` before it needs parentheses).
fn starts_with_minus(e: &Expr) -> bool {
    match e {
        Expr::Int(v) => *v < 0,
        Expr::Double(v) => v.is_sign_negative(),
        Expr::Unary(UnOp::Neg, _) => true,
        Expr::Binary(_, l, _) => prec(e) < P_UNARY && starts_with_minus(l),
        _ => false,
    }
}

/// A double literal UPPAAL reads back exactly: shortest round-trip digits,
/// always with a decimal point (`1.0`, `0.25`, `1.0e300`).
///
/// ```
/// use plp_core::ir::print::double_literal;
/// assert_eq!(double_literal(0.0), "0.0");
/// assert_eq!(double_literal(2.5), "2.5");
/// assert_eq!(double_literal(1e300), "1.0e300");
/// assert_eq!(double_literal(-1e-7), "-1.0e-7");
/// ```
pub fn double_literal(v: f64) -> String {
    let s = format!("{v:?}");
    match s.find('e') {
        Some(i) if !s[..i].contains('.') => format!("{}.0{}", &s[..i], &s[i..]),
        _ => s,
    }
}

/// Writes an int literal; `i32::MIN` has no literal in C syntax and is written
/// `(-2147483647 - 1)`.
fn write_int(w: &mut dyn fmt::Write, v: i64) -> fmt::Result {
    if v == i64::from(i32::MIN) {
        w.write_str("(-2147483647 - 1)")
    } else {
        write!(w, "{v}")
    }
}

fn write_name(
    w: &mut dyn fmt::Write,
    name: Option<&str>,
    fallback: &dyn fmt::Display,
) -> fmt::Result {
    match name {
        Some(n) => w.write_str(n),
        None => write!(w, "?{fallback}"),
    }
}

fn write_var(w: &mut dyn fmt::Write, net: &Network, v: VarId) -> fmt::Result {
    write_name(w, net.var_name(v), &v)
}
fn write_const(w: &mut dyn fmt::Write, net: &Network, c: ConstId) -> fmt::Result {
    write_name(w, net.const_name(c), &c)
}
fn write_clock(w: &mut dyn fmt::Write, net: &Network, c: ClockId) -> fmt::Result {
    write_name(w, net.clock_name(c), &c)
}
fn write_channel(w: &mut dyn fmt::Write, net: &Network, c: ChannelId) -> fmt::Result {
    write_name(w, net.channel_name(c), &c)
}

/// Writes an expression in UPPAAL syntax.
pub fn write_expr(w: &mut dyn fmt::Write, e: &Expr, net: &Network) -> fmt::Result {
    match e {
        Expr::Bool(b) => w.write_str(if *b { "true" } else { "false" }),
        Expr::Int(v) => write_int(w, *v),
        Expr::Double(v) => w.write_str(&double_literal(*v)),
        Expr::Const(c) => write_const(w, net, *c),
        Expr::Var(v) => write_var(w, net, *v),
        Expr::Elem(v, i) => {
            write_var(w, net, *v)?;
            w.write_char('[')?;
            write_expr(w, i, net)?;
            w.write_char(']')
        }
        Expr::Clock(c) => write_clock(w, net, *c),
        Expr::Unary(op, x) => {
            w.write_char(match op {
                UnOp::Neg => '-',
                UnOp::Not => '!',
            })?;
            let paren = prec(x) < P_UNARY || (*op == UnOp::Neg && starts_with_minus(x));
            write_sub(w, x, net, paren)
        }
        Expr::Binary(op, l, r) => {
            let p = bin_prec(*op);
            let readable = |child: &Expr| match child {
                Expr::Binary(cop, ..) => {
                    (*op == BinOp::Or && *cop == BinOp::And)
                        || (op.is_comparison() && cop.is_comparison())
                }
                _ => false,
            };
            write_sub(w, l, net, prec(l) < p || readable(l))?;
            write!(w, " {} ", op.symbol())?;
            write_sub(w, r, net, prec(r) <= p || readable(r))
        }
        Expr::Cond(c) => {
            write_sub(w, &c.0, net, prec(&c.0) <= P_COND)?;
            w.write_str(" ? ")?;
            write_sub(w, &c.1, net, prec(&c.1) <= P_COND)?;
            w.write_str(" : ")?;
            write_sub(w, &c.2, net, prec(&c.2) < P_COND)
        }
        Expr::Call(f, args) => {
            w.write_str(f.name())?;
            w.write_char('(')?;
            for (i, a) in args.iter().enumerate() {
                if i > 0 {
                    w.write_str(", ")?;
                }
                write_expr(w, a, net)?;
            }
            w.write_char(')')
        }
    }
}

fn write_sub(w: &mut dyn fmt::Write, e: &Expr, net: &Network, paren: bool) -> fmt::Result {
    if paren {
        w.write_char('(')?;
        write_expr(w, e, net)?;
        w.write_char(')')
    } else {
        write_expr(w, e, net)
    }
}

/// Writes a synchronisation: `c!`, `c?`, `c[i]!`.
pub fn write_sync(w: &mut dyn fmt::Write, s: &Sync, net: &Network) -> fmt::Result {
    write_channel(w, net, s.channel)?;
    if let Some(i) = &s.index {
        w.write_char('[')?;
        write_expr(w, i, net)?;
        w.write_char(']')?;
    }
    w.write_char(match s.dir {
        SyncDir::Send => '!',
        SyncDir::Recv => '?',
    })
}

/// Writes one update: `x = e`, `a[i] = e`, `t = 0`.
pub fn write_update(w: &mut dyn fmt::Write, u: &Update, net: &Network) -> fmt::Result {
    match u {
        Update::Assign { target, value } => {
            match target {
                LValue::Var(v) => write_var(w, net, *v)?,
                LValue::Elem(v, i) => {
                    write_var(w, net, *v)?;
                    w.write_char('[')?;
                    write_expr(w, i, net)?;
                    w.write_char(']')?;
                }
            }
            w.write_str(" = ")?;
            write_expr(w, value, net)
        }
        Update::Reset { clock, value } => {
            write_clock(w, net, *clock)?;
            w.write_str(" = ")?;
            write_expr(w, value, net)
        }
    }
}

/// Writes an update list, comma-separated (the `assignment` label).
pub fn write_updates(w: &mut dyn fmt::Write, us: &[Update], net: &Network) -> fmt::Result {
    for (i, u) in us.iter().enumerate() {
        if i > 0 {
            w.write_str(", ")?;
        }
        write_update(w, u, net)?;
    }
    Ok(())
}

/// An update list as the text of an `assignment` label (empty for no updates).
pub fn updates_to_uppaal(us: &[Update], net: &Network) -> String {
    let mut s = String::new();
    // Writing into a String cannot fail.
    let _ = write_updates(&mut s, us, net);
    s
}

impl Expr {
    /// The expression in UPPAAL syntax.
    pub fn to_uppaal(&self, net: &Network) -> String {
        let mut s = String::new();
        let _ = write_expr(&mut s, self, net);
        s
    }

    /// A [`fmt::Display`] adapter printing the expression with `net`'s names.
    ///
    /// ```
    /// use plp_core::ir::{Expr, Network};
    /// let net = Network::new();
    /// assert_eq!(format!("{}", (-Expr::int(-2)).display(&net)), "-(-2)");
    /// ```
    pub fn display<'a>(&'a self, net: &'a Network) -> Displayed<'a, Expr> {
        Displayed { item: self, net }
    }
}

impl Sync {
    /// The synchronisation in UPPAAL syntax.
    pub fn to_uppaal(&self, net: &Network) -> String {
        let mut s = String::new();
        let _ = write_sync(&mut s, self, net);
        s
    }
}

impl Update {
    /// The update in UPPAAL syntax.
    pub fn to_uppaal(&self, net: &Network) -> String {
        let mut s = String::new();
        let _ = write_update(&mut s, self, net);
        s
    }
}

/// Something printed with a network's names (see [`Expr::display`]).
#[derive(Debug, Clone, Copy)]
pub struct Displayed<'a, T> {
    item: &'a T,
    net: &'a Network,
}

impl fmt::Display for Displayed<'_, Expr> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write_expr(f, self.item, self.net)
    }
}

fn write_list<T>(
    w: &mut dyn fmt::Write,
    items: &[T],
    mut one: impl FnMut(&mut dyn fmt::Write, &T) -> fmt::Result,
) -> fmt::Result {
    w.write_char('{')?;
    for (i, x) in items.iter().enumerate() {
        if i > 0 {
            w.write_char(',')?;
        }
        one(w, x)?;
    }
    w.write_char('}')
}

/// Writes the global declarations, one per line: constants, variables, clocks,
/// channels, each group in id order.
///
/// ```
/// use plp_core::ir::Network;
/// let mut net = Network::new();
/// net.add_const("at_a", 1);
/// net.add_bool("x", false);
/// net.add_int("loc", 0, 5, 1);
/// net.add_double("d", 0.0);
/// net.add_int_array("a", 0, 1, vec![0, 0, 1]);
/// net.add_bool_array("f", vec![true, false]);
/// net.add_clock("t");
/// net.add_channel("go");
/// net.add_channel_array("start", 3);
/// assert_eq!(net.declarations_to_string(), "\
/// const int at_a = 1;
/// bool x = false;
/// int[0,5] loc = 1;
/// double d = 0.0;
/// int[0,1] a[3] = {0,0,1};
/// bool f[2] = {true,false};
/// clock t;
/// broadcast chan go;
/// broadcast chan start[3];
/// ");
/// ```
pub fn write_declarations(w: &mut dyn fmt::Write, net: &Network) -> fmt::Result {
    for c in net.constants() {
        w.write_str("const int ")?;
        w.write_str(c.name())?;
        w.write_str(" = ")?;
        write_int(w, c.value)?;
        w.write_str(";\n")?;
    }
    for v in net.vars() {
        match &v.kind {
            VarKind::Bool { init } => write!(w, "bool {} = {init};", v.name())?,
            VarKind::Int { lo, hi, init } => {
                write!(w, "int[{lo},{hi}] {} = ", v.name())?;
                write_int(w, *init)?;
                w.write_char(';')?;
            }
            VarKind::Double { init } => {
                write!(w, "double {} = {};", v.name(), double_literal(*init))?;
            }
            VarKind::BoolArray { init } => {
                write!(w, "bool {}[{}] = ", v.name(), init.len())?;
                write_list(w, init, |w, b| write!(w, "{b}"))?;
                w.write_char(';')?;
            }
            VarKind::IntArray { lo, hi, init } => {
                write!(w, "int[{lo},{hi}] {}[{}] = ", v.name(), init.len())?;
                write_list(w, init, |w, i| write_int(w, *i))?;
                w.write_char(';')?;
            }
        }
        w.write_char('\n')?;
    }
    for c in net.clocks() {
        writeln!(w, "clock {};", c.name())?;
    }
    for c in net.channels() {
        match c.len {
            None => writeln!(w, "broadcast chan {};", c.name())?,
            Some(n) => writeln!(w, "broadcast chan {}[{n}];", c.name())?,
        }
    }
    Ok(())
}

/// [`write_declarations`] into an [`io::Write`] (a file, a buffered socket).
///
/// ```
/// use plp_core::ir::{print::write_declarations_io, Network};
/// let mut net = Network::new();
/// net.add_clock("t");
/// let mut out: Vec<u8> = Vec::new();
/// write_declarations_io(&mut out, &net).unwrap();
/// assert_eq!(out, b"clock t;\n");
/// ```
pub fn write_declarations_io<W: io::Write>(w: &mut W, net: &Network) -> io::Result<()> {
    let mut adapter = IoAdapter {
        inner: w,
        error: None,
    };
    match write_declarations(&mut adapter, net) {
        Ok(()) => Ok(()),
        Err(fmt::Error) => Err(adapter
            .error
            .unwrap_or_else(|| io::Error::other("formatting failed"))),
    }
}

struct IoAdapter<'a, W: io::Write> {
    inner: &'a mut W,
    error: Option<io::Error>,
}

impl<W: io::Write> fmt::Write for IoAdapter<'_, W> {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        self.inner.write_all(s.as_bytes()).map_err(|e| {
            self.error = Some(e);
            fmt::Error
        })
    }
}

impl Network {
    /// The global declarations as one string (see [`write_declarations`]; for
    /// large networks stream with [`write_declarations_io`] instead).
    pub fn declarations_to_string(&self) -> String {
        let mut s = String::new();
        let _ = write_declarations(&mut s, self);
        s
    }
}
