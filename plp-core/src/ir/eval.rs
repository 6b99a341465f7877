//! Evaluation of clock-free IR expressions and updates over a valuation: the
//! core the simulator builds on, also used for constant folding in validation.
//!
//! # Store layout
//!
//! A [`Layout`] (computed once per network) places every bool and int variable
//! and array element in one flat `i64` store (`false`/`true` are 0/1) and every
//! double in an `f64` store; clocks live in their own `f64` vector indexed by
//! [`ClockId`]. Evaluation is a `match` on the compact [`Expr`] enum with
//! vector indexing — no hashing and no allocation.
//!
//! # Semantics (UPPAAL's)
//!
//! - `int` arithmetic is exact; `/` truncates toward zero and `%` takes the
//!   sign of the dividend (C). Division by zero and overflow are errors (UPPAAL
//!   aborts the run).
//! - An `int` meeting a `double` is converted; comparisons yield 0/1.
//! - `&&`, `||` and `?:` evaluate lazily, so an untaken branch draws no random
//!   number and cannot fail.
//! - Assigning a value outside a variable's range, indexing outside an array,
//!   or resetting a clock to a negative value is an error.
//! - Updates run in order, each seeing the effect of the previous ones.
//!
//! ```
//! use plp_core::ir::eval::{self, Layout, NoRandom, Value};
//! use plp_core::ir::{Expr, Network, Update};
//! let mut net = Network::new();
//! let x = net.add_int("x", 0, 10, 3);
//! let y = net.add_int("y", 0, 100, 0);
//! let layout = Layout::new(&net);
//! let mut store = layout.initial_store(&net);
//! let mut clocks = vec![];
//! let ups = [Update::assign(x, Expr::int(1)), Update::assign(y, Expr::int(2) * Expr::var(x))];
//! eval::apply_updates(&ups, &layout, &mut store.ints, &mut store.doubles, &mut clocks, &mut NoRandom).unwrap();
//! let env = layout.env(&store.ints, &store.doubles);
//! assert_eq!(eval::eval(&Expr::var(y), &env, &mut NoRandom), Ok(Value::Int(2)));
//! ```

use super::{BinOp, ClockId, Func, UnOp};
use super::{ConstId, Expr, LValue, Network, Update, VarId, VarKind};

/// The value of an expression: bools are `Int(0)` / `Int(1)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    /// An int or bool.
    Int(i64),
    /// A double.
    Double(f64),
}

impl Value {
    /// The value as a double.
    #[inline]
    pub fn as_f64(self) -> f64 {
        match self {
            Value::Int(i) => i as f64,
            Value::Double(d) => d,
        }
    }
    /// The value as a truth value (non-zero is true).
    #[inline]
    pub fn as_bool(self) -> bool {
        match self {
            Value::Int(i) => i != 0,
            Value::Double(d) => d != 0.0,
        }
    }
    /// The int, if it is one.
    #[inline]
    pub fn as_int(self) -> Option<i64> {
        match self {
            Value::Int(i) => Some(i),
            Value::Double(_) => None,
        }
    }
    #[inline]
    fn from_bool(b: bool) -> Value {
        Value::Int(i64::from(b))
    }
}

/// Why an evaluation failed (UPPAAL aborts the run in these cases).
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum EvalError {
    /// Integer division or remainder by zero.
    #[error("division by zero")]
    DivisionByZero,
    /// Integer overflow.
    #[error("integer overflow")]
    Overflow,
    /// An array index outside the array.
    #[error("index {index} is outside array {var}")]
    IndexOutOfRange {
        /// The array.
        var: VarId,
        /// The index.
        index: i64,
    },
    /// An assignment outside the variable's range.
    #[error("value {value} is outside the range of {var}")]
    ValueOutOfRange {
        /// The variable.
        var: VarId,
        /// The value.
        value: i64,
    },
    /// A clock reset to a negative value.
    #[error("clock {0} reset to a negative value")]
    NegativeClock(ClockId),
    /// A clock read where only clock-free expressions are evaluated.
    #[error("clock {0} in a clock-free expression")]
    ClockInExpression(ClockId),
    /// A reference that does not resolve, or a value of the wrong kind (the
    /// expression was not type-checked).
    #[error("ill-typed or dangling expression")]
    IllTyped,
    /// A variable read while folding constants.
    #[error("not a constant expression")]
    NotConstant,
    /// A `random*` built-in where no random source is available.
    #[error("no random source available")]
    RandomUnavailable,
}

/// A source of random numbers for the `random*` built-ins (the simulator
/// implements it on a seeded generator; `plp-core` draws nothing itself).
pub trait Sampler {
    /// A uniform sample on `[0, max)`.
    fn random(&mut self, max: f64) -> Result<f64, EvalError>;
    /// A normal sample.
    fn normal(&mut self, mean: f64, sd: f64) -> Result<f64, EvalError>;
    /// A gamma sample (shape k, scale θ).
    fn gamma(&mut self, shape: f64, scale: f64) -> Result<f64, EvalError>;
}

/// The sampler that refuses: every `random*` call is [`EvalError::RandomUnavailable`].
#[derive(Debug, Clone, Copy, Default)]
pub struct NoRandom;

impl Sampler for NoRandom {
    fn random(&mut self, _: f64) -> Result<f64, EvalError> {
        Err(EvalError::RandomUnavailable)
    }
    fn normal(&mut self, _: f64, _: f64) -> Result<f64, EvalError> {
        Err(EvalError::RandomUnavailable)
    }
    fn gamma(&mut self, _: f64, _: f64) -> Result<f64, EvalError> {
        Err(EvalError::RandomUnavailable)
    }
}

/// Where values are read from during evaluation.
pub trait Env {
    /// The value of a constant.
    fn constant(&self, c: ConstId) -> Result<i64, EvalError>;
    /// The value of a scalar variable.
    fn read(&self, v: VarId) -> Result<Value, EvalError>;
    /// The value of an array element.
    fn read_elem(&self, v: VarId, index: i64) -> Result<Value, EvalError>;
}

/// Which store a variable lives in, and its type.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SlotKind {
    /// A bool (0/1) in the int store.
    Bool,
    /// An int in the int store.
    Int,
    /// A double in the double store.
    Double,
}

/// Where one variable lives.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Slot {
    /// Int or double store, and the type.
    pub kind: SlotKind,
    /// Offset of the first element in its store.
    pub offset: u32,
    /// Number of elements; `None` for a scalar.
    pub len: Option<u32>,
    /// Least value (bools: 0).
    pub lo: i64,
    /// Greatest value (bools: 1).
    pub hi: i64,
}

/// The store layout of a network: where each variable lives, the constants'
/// values, and where each channel array starts in a flat channel numbering.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Layout {
    slots: Vec<Slot>,
    consts: Vec<i64>,
    channel_base: Vec<u32>,
    ints: usize,
    doubles: usize,
    channels: usize,
}

fn to_u32(n: usize) -> u32 {
    u32::try_from(n).unwrap_or(u32::MAX)
}

impl Layout {
    /// Lays out a network's variables in declaration order (one pass).
    pub fn new(net: &Network) -> Layout {
        let mut ints = 0usize;
        let mut doubles = 0usize;
        let mut slots = Vec::with_capacity(net.vars().len());
        for v in net.vars() {
            let (kind, len, lo, hi) = match &v.kind {
                VarKind::Bool { .. } => (SlotKind::Bool, None, 0, 1),
                VarKind::Int { lo, hi, .. } => (SlotKind::Int, None, *lo, *hi),
                VarKind::Double { .. } => (SlotKind::Double, None, 0, 0),
                VarKind::BoolArray { init } => (SlotKind::Bool, Some(to_u32(init.len())), 0, 1),
                VarKind::IntArray { lo, hi, init } => {
                    (SlotKind::Int, Some(to_u32(init.len())), *lo, *hi)
                }
            };
            let n = len.map_or(1, |l| l as usize);
            let offset = if kind == SlotKind::Double {
                let o = doubles;
                doubles += n;
                o
            } else {
                let o = ints;
                ints += n;
                o
            };
            slots.push(Slot {
                kind,
                offset: to_u32(offset),
                len,
                lo,
                hi,
            });
        }
        let mut channels = 0usize;
        let channel_base = net
            .channels()
            .iter()
            .map(|c| {
                let b = channels;
                channels += c.count();
                to_u32(b)
            })
            .collect();
        Layout {
            slots,
            consts: net.constants().iter().map(|c| c.value).collect(),
            channel_base,
            ints,
            doubles,
            channels,
        }
    }

    /// Where a variable lives.
    #[inline]
    pub fn slot(&self, v: VarId) -> Option<&Slot> {
        self.slots.get(v.index())
    }
    /// Size of the int store.
    pub fn int_store_len(&self) -> usize {
        self.ints
    }
    /// Size of the double store.
    pub fn double_store_len(&self) -> usize {
        self.doubles
    }
    /// Number of channels, counting each element of a channel array.
    pub fn channel_count(&self) -> usize {
        self.channels
    }
    /// The flat number of channel `c` (element `index` of an array; 0 for a
    /// single channel), for engines that match broadcasts by integer.
    #[inline]
    pub fn channel_index(&self, c: super::ChannelId, index: i64) -> Option<usize> {
        let base = *self.channel_base.get(c.index())? as usize;
        let end = self
            .channel_base
            .get(c.index() + 1)
            .map_or(self.channels, |&e| e as usize);
        let i = usize::try_from(index).ok()?;
        (base + i < end).then_some(base + i)
    }

    /// The initial values of all variables.
    pub fn initial_store(&self, net: &Network) -> Store {
        let mut ints = Vec::with_capacity(self.ints);
        let mut doubles = Vec::with_capacity(self.doubles);
        for v in net.vars() {
            match &v.kind {
                VarKind::Bool { init } => ints.push(i64::from(*init)),
                VarKind::Int { init, .. } => ints.push(*init),
                VarKind::Double { init } => doubles.push(*init),
                VarKind::BoolArray { init } => ints.extend(init.iter().map(|b| i64::from(*b))),
                VarKind::IntArray { init, .. } => ints.extend_from_slice(init),
            }
        }
        Store { ints, doubles }
    }

    /// An evaluation environment over stores laid out by this layout.
    #[inline]
    pub fn env<'a>(&'a self, ints: &'a [i64], doubles: &'a [f64]) -> StoreEnv<'a> {
        StoreEnv {
            layout: self,
            ints,
            doubles,
        }
    }
}

/// Values of all variables, laid out by a [`Layout`].
#[derive(Debug, Clone, PartialEq)]
pub struct Store {
    /// Bools, ints and their arrays.
    pub ints: Vec<i64>,
    /// Doubles.
    pub doubles: Vec<f64>,
}

/// Reads variables from an int and a double store.
#[derive(Debug, Clone, Copy)]
pub struct StoreEnv<'a> {
    layout: &'a Layout,
    ints: &'a [i64],
    doubles: &'a [f64],
}

impl StoreEnv<'_> {
    #[inline]
    fn at(&self, slot: &Slot, i: usize) -> Result<Value, EvalError> {
        let at = slot.offset as usize + i;
        match slot.kind {
            SlotKind::Double => self
                .doubles
                .get(at)
                .map(|d| Value::Double(*d))
                .ok_or(EvalError::IllTyped),
            _ => self
                .ints
                .get(at)
                .map(|i| Value::Int(*i))
                .ok_or(EvalError::IllTyped),
        }
    }
}

impl Env for StoreEnv<'_> {
    #[inline]
    fn constant(&self, c: ConstId) -> Result<i64, EvalError> {
        self.layout
            .consts
            .get(c.index())
            .copied()
            .ok_or(EvalError::IllTyped)
    }
    #[inline]
    fn read(&self, v: VarId) -> Result<Value, EvalError> {
        let slot = self.layout.slot(v).ok_or(EvalError::IllTyped)?;
        if slot.len.is_some() {
            return Err(EvalError::IllTyped);
        }
        self.at(slot, 0)
    }
    #[inline]
    fn read_elem(&self, v: VarId, index: i64) -> Result<Value, EvalError> {
        let slot = self.layout.slot(v).ok_or(EvalError::IllTyped)?;
        let len = slot.len.ok_or(EvalError::IllTyped)?;
        match u32::try_from(index) {
            Ok(i) if i < len => self.at(slot, i as usize),
            _ => Err(EvalError::IndexOutOfRange { var: v, index }),
        }
    }
}

/// Constants only: every variable read is [`EvalError::NotConstant`].
struct ConstEnv<'a>(&'a Network);

impl Env for ConstEnv<'_> {
    fn constant(&self, c: ConstId) -> Result<i64, EvalError> {
        self.0
            .const_decl(c)
            .map(|c| c.value)
            .ok_or(EvalError::IllTyped)
    }
    fn read(&self, _: VarId) -> Result<Value, EvalError> {
        Err(EvalError::NotConstant)
    }
    fn read_elem(&self, _: VarId, _: i64) -> Result<Value, EvalError> {
        Err(EvalError::NotConstant)
    }
}

/// The value of an expression made of literals and constants only (no
/// variables, clocks or random draws), if it evaluates without error.
///
/// ```
/// use plp_core::ir::eval::{fold, Value};
/// use plp_core::ir::{Expr, Network};
/// let mut net = Network::new();
/// let k = net.add_const("k", 7);
/// let v = net.add_int("v", 0, 1, 0);
/// assert_eq!(fold(&(Expr::constant(k) * Expr::int(2)), &net), Some(Value::Int(14)));
/// assert_eq!(fold(&Expr::var(v), &net), None);
/// ```
pub fn fold(e: &Expr, net: &Network) -> Option<Value> {
    eval(e, &ConstEnv(net), &mut NoRandom).ok()
}

/// Evaluates a clock-free expression.
#[inline]
pub fn eval<E: Env + ?Sized, S: Sampler + ?Sized>(
    e: &Expr,
    env: &E,
    rng: &mut S,
) -> Result<Value, EvalError> {
    Ok(match e {
        Expr::Bool(b) => Value::from_bool(*b),
        Expr::Int(i) => Value::Int(*i),
        Expr::Double(d) => Value::Double(*d),
        Expr::Const(c) => Value::Int(env.constant(*c)?),
        Expr::Var(v) => env.read(*v)?,
        Expr::Elem(v, idx) => {
            let i = eval(idx, env, rng)?.as_int().ok_or(EvalError::IllTyped)?;
            env.read_elem(*v, i)?
        }
        Expr::Clock(c) => return Err(EvalError::ClockInExpression(*c)),
        Expr::Unary(UnOp::Neg, x) => match eval(x, env, rng)? {
            Value::Int(i) => Value::Int(i.checked_neg().ok_or(EvalError::Overflow)?),
            Value::Double(d) => Value::Double(-d),
        },
        Expr::Unary(UnOp::Not, x) => Value::from_bool(!eval(x, env, rng)?.as_bool()),
        Expr::Binary(BinOp::And, l, r) => {
            Value::from_bool(eval(l, env, rng)?.as_bool() && eval(r, env, rng)?.as_bool())
        }
        Expr::Binary(BinOp::Or, l, r) => {
            Value::from_bool(eval(l, env, rng)?.as_bool() || eval(r, env, rng)?.as_bool())
        }
        Expr::Binary(op, l, r) => binary(*op, eval(l, env, rng)?, eval(r, env, rng)?)?,
        Expr::Cond(c) => {
            if eval(&c.0, env, rng)?.as_bool() {
                eval(&c.1, env, rng)?
            } else {
                eval(&c.2, env, rng)?
            }
        }
        Expr::Call(f, args) => {
            let arg = |i: usize, rng: &mut S| -> Result<f64, EvalError> {
                Ok(eval(args.get(i).ok_or(EvalError::IllTyped)?, env, rng)?.as_f64())
            };
            Value::Double(match f {
                Func::Random => {
                    let m = arg(0, rng)?;
                    rng.random(m)?
                }
                Func::RandomNormal => {
                    let (m, s) = (arg(0, rng)?, arg(1, rng)?);
                    rng.normal(m, s)?
                }
                Func::RandomGamma => {
                    let (k, t) = (arg(0, rng)?, arg(1, rng)?);
                    rng.gamma(k, t)?
                }
                Func::Exp => arg(0, rng)?.exp(),
                Func::Ln => arg(0, rng)?.ln(),
                Func::Sqrt => arg(0, rng)?.sqrt(),
                Func::Pow => {
                    let (x, y) = (arg(0, rng)?, arg(1, rng)?);
                    x.powf(y)
                }
                Func::Fabs => arg(0, rng)?.abs(),
            })
        }
    })
}

#[inline]
fn binary(op: BinOp, l: Value, r: Value) -> Result<Value, EvalError> {
    use Value::{Double as D, Int as I};
    Ok(match (l, r) {
        (I(a), I(b)) => match op {
            BinOp::Add => I(a.checked_add(b).ok_or(EvalError::Overflow)?),
            BinOp::Sub => I(a.checked_sub(b).ok_or(EvalError::Overflow)?),
            BinOp::Mul => I(a.checked_mul(b).ok_or(EvalError::Overflow)?),
            BinOp::Div | BinOp::Mod if b == 0 => return Err(EvalError::DivisionByZero),
            BinOp::Div => I(a.checked_div(b).ok_or(EvalError::Overflow)?),
            BinOp::Mod => I(a.checked_rem(b).ok_or(EvalError::Overflow)?),
            BinOp::Lt => Value::from_bool(a < b),
            BinOp::Le => Value::from_bool(a <= b),
            BinOp::Eq => Value::from_bool(a == b),
            BinOp::Ne => Value::from_bool(a != b),
            BinOp::Ge => Value::from_bool(a >= b),
            BinOp::Gt => Value::from_bool(a > b),
            BinOp::And => Value::from_bool(a != 0 && b != 0),
            BinOp::Or => Value::from_bool(a != 0 || b != 0),
        },
        (l, r) => {
            let (a, b) = (l.as_f64(), r.as_f64());
            match op {
                BinOp::Add => D(a + b),
                BinOp::Sub => D(a - b),
                BinOp::Mul => D(a * b),
                BinOp::Div => D(a / b),
                BinOp::Mod => return Err(EvalError::IllTyped),
                BinOp::Lt => Value::from_bool(a < b),
                BinOp::Le => Value::from_bool(a <= b),
                BinOp::Eq => Value::from_bool(a == b),
                BinOp::Ne => Value::from_bool(a != b),
                BinOp::Ge => Value::from_bool(a >= b),
                BinOp::Gt => Value::from_bool(a > b),
                BinOp::And => Value::from_bool(a != 0.0 && b != 0.0),
                BinOp::Or => Value::from_bool(a != 0.0 || b != 0.0),
            }
        }
    })
}

/// Runs updates in order on the stores and clock valuation, checking ranges.
///
/// On error, the updates before the failing one have been applied (the run is
/// aborted anyway, as in UPPAAL).
pub fn apply_updates<S: Sampler + ?Sized>(
    updates: &[Update],
    layout: &Layout,
    ints: &mut [i64],
    doubles: &mut [f64],
    clocks: &mut [f64],
    rng: &mut S,
) -> Result<(), EvalError> {
    for u in updates {
        apply_update(u, layout, ints, doubles, clocks, rng)?;
    }
    Ok(())
}

/// Runs one update (see [`apply_updates`]).
#[inline]
pub fn apply_update<S: Sampler + ?Sized>(
    update: &Update,
    layout: &Layout,
    ints: &mut [i64],
    doubles: &mut [f64],
    clocks: &mut [f64],
    rng: &mut S,
) -> Result<(), EvalError> {
    match update {
        Update::Reset { clock, value } => {
            let env = layout.env(ints, doubles);
            let v = eval(value, &env, rng)?
                .as_int()
                .ok_or(EvalError::IllTyped)?;
            if v < 0 {
                return Err(EvalError::NegativeClock(*clock));
            }
            *clocks.get_mut(clock.index()).ok_or(EvalError::IllTyped)? = v as f64;
        }
        Update::Assign { target, value } => {
            let env = layout.env(ints, doubles);
            let var = target.var();
            let slot = *layout.slot(var).ok_or(EvalError::IllTyped)?;
            let elem = match target {
                LValue::Var(_) if slot.len.is_none() => 0usize,
                LValue::Elem(_, idx) => {
                    let len = slot.len.ok_or(EvalError::IllTyped)?;
                    let i = eval(idx, &env, rng)?.as_int().ok_or(EvalError::IllTyped)?;
                    match u32::try_from(i) {
                        Ok(i) if i < len => i as usize,
                        _ => return Err(EvalError::IndexOutOfRange { var, index: i }),
                    }
                }
                LValue::Var(_) => return Err(EvalError::IllTyped),
            };
            let v = eval(value, &env, rng)?;
            let at = slot.offset as usize + elem;
            match slot.kind {
                SlotKind::Double => {
                    *doubles.get_mut(at).ok_or(EvalError::IllTyped)? = v.as_f64();
                }
                SlotKind::Int | SlotKind::Bool => {
                    let i = match (slot.kind, v) {
                        (SlotKind::Bool, v) => i64::from(v.as_bool()),
                        (_, Value::Int(i)) => i,
                        (_, Value::Double(_)) => return Err(EvalError::IllTyped),
                    };
                    if i < slot.lo || i > slot.hi {
                        return Err(EvalError::ValueOutOfRange { var, value: i });
                    }
                    *ints.get_mut(at).ok_or(EvalError::IllTyped)? = i;
                }
            }
        }
    }
    Ok(())
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn c_division_semantics() {
        let net = Network::new();
        let f = |e: Expr| fold(&e, &net);
        assert_eq!(f(Expr::int(-7) / Expr::int(2)), Some(Value::Int(-3)));
        assert_eq!(f(Expr::int(-7) % Expr::int(2)), Some(Value::Int(-1)));
        assert_eq!(f(Expr::int(7) / Expr::int(0)), None);
        assert_eq!(
            f(Expr::int(7) / Expr::double(2.0)),
            Some(Value::Double(3.5))
        );
        assert_eq!(
            f((Expr::int(7) / Expr::int(2)) + Expr::double(0.5)),
            Some(Value::Double(3.5))
        );
    }

    #[test]
    fn lazy_logic_and_errors() {
        let mut net = Network::new();
        let a = net.add_int_array("a", 0, 5, vec![1, 2]);
        let layout = Layout::new(&net);
        let store = layout.initial_store(&net);
        let env = layout.env(&store.ints, &store.doubles);
        // false && (1/0 == 0) does not fail
        let e = Expr::bool(false).and((Expr::int(1) / Expr::int(0)).equals(Expr::int(0)));
        assert_eq!(eval(&e, &env, &mut NoRandom), Ok(Value::Int(0)));
        assert_eq!(
            eval(&Expr::elem(a, Expr::int(2)), &env, &mut NoRandom),
            Err(EvalError::IndexOutOfRange { var: a, index: 2 })
        );
        assert_eq!(
            eval(&Expr::elem(a, Expr::int(1)), &env, &mut NoRandom),
            Ok(Value::Int(2))
        );
        assert_eq!(
            eval(&Expr::random(Expr::int(1)), &env, &mut NoRandom),
            Err(EvalError::RandomUnavailable)
        );
    }

    struct Fixed(f64);
    impl Sampler for Fixed {
        fn random(&mut self, max: f64) -> Result<f64, EvalError> {
            Ok(self.0 * max)
        }
        fn normal(&mut self, mean: f64, sd: f64) -> Result<f64, EvalError> {
            Ok(mean + self.0 * sd)
        }
        fn gamma(&mut self, shape: f64, scale: f64) -> Result<f64, EvalError> {
            Ok(shape * scale * self.0)
        }
    }

    #[test]
    fn updates_are_sequential_and_range_checked() {
        let mut net = Network::new();
        let x = net.add_int("x", 0, 5, 0);
        let b = net.add_bool_array("b", vec![false, false]);
        let d = net.add_double("d", 0.0);
        let t = net.add_clock("t");
        let layout = Layout::new(&net);
        let mut s = layout.initial_store(&net);
        let mut clocks = vec![7.5];
        let ups = [
            Update::assign(x, Expr::int(2)),
            Update::assign_elem(b, Expr::var(x) - Expr::int(1), Expr::bool(true)),
            Update::assign(
                d,
                Expr::exp(Expr::random_normal(Expr::int(0), Expr::int(1))),
            ),
            Update::reset_to(t, Expr::var(x)),
        ];
        apply_updates(
            &ups,
            &layout,
            &mut s.ints,
            &mut s.doubles,
            &mut clocks,
            &mut Fixed(0.0),
        )
        .unwrap();
        assert_eq!(s.ints, vec![2, 0, 1]);
        assert_eq!(s.doubles, vec![1.0]);
        assert_eq!(clocks, vec![2.0]);
        let bad = [Update::assign(x, Expr::var(x) * Expr::int(3))];
        assert_eq!(
            apply_updates(
                &bad,
                &layout,
                &mut s.ints,
                &mut s.doubles,
                &mut clocks,
                &mut NoRandom
            ),
            Err(EvalError::ValueOutOfRange { var: x, value: 6 })
        );
        let neg = [Update::reset_to(t, Expr::int(-1))];
        assert_eq!(
            apply_updates(
                &neg,
                &layout,
                &mut s.ints,
                &mut s.doubles,
                &mut clocks,
                &mut NoRandom
            ),
            Err(EvalError::NegativeClock(t))
        );
    }

    #[test]
    fn channel_numbering() {
        let mut net = Network::new();
        let go = net.add_channel("go");
        let start = net.add_channel_array("start", 3);
        let done = net.add_channel("done");
        let l = Layout::new(&net);
        assert_eq!(l.channel_count(), 5);
        assert_eq!(l.channel_index(go, 0), Some(0));
        assert_eq!(l.channel_index(start, 2), Some(3));
        assert_eq!(l.channel_index(start, 3), None);
        assert_eq!(l.channel_index(done, 0), Some(4));
        assert_eq!(l.channel_index(done, -1), None);
    }
}
