//! Variables, constants, values and shared resources.

use serde::{Deserialize, Serialize};

use crate::decimal::Decimal;

/// The type of a variable or parameter.
///
/// ```
/// use plp_core::model::VarType;
/// use plp_core::Decimal;
/// let loc = VarType::Int { lo: 0, hi: 5 };
/// assert!(loc.contains_int(3));
/// let battery = VarType::real("0", "100", "0.5").unwrap();
/// assert_eq!(battery.to_string(), "real[0, 100] step 0.5");
/// ```
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "type")]
pub enum VarType {
    /// `true` / `false`.
    Bool,
    /// An integer in `lo..=hi`.
    Int {
        /// Lowest value.
        lo: i64,
        /// Highest value, included.
        hi: i64,
    },
    /// A real number in `[lo, hi]` that moves in steps of `resolution`; stored
    /// as a scaled integer by translation.
    Real {
        /// Lowest value.
        lo: Decimal,
        /// Highest value, included.
        hi: Decimal,
        /// The smallest difference between two values.
        resolution: Decimal,
    },
}

impl VarType {
    /// A real type from decimal literals; `None` if one does not parse.
    pub fn real(lo: &str, hi: &str, resolution: &str) -> Option<VarType> {
        Some(VarType::Real {
            lo: lo.parse().ok()?,
            hi: hi.parse().ok()?,
            resolution: resolution.parse().ok()?,
        })
    }

    /// Whether an integer lies in the type's range.
    pub fn contains_int(&self, v: i64) -> bool {
        match self {
            VarType::Bool => v == 0 || v == 1,
            VarType::Int { lo, hi } => *lo <= v && v <= *hi,
            VarType::Real { lo, hi, .. } => {
                let d = Decimal::from_int(v);
                *lo <= d && d <= *hi
            }
        }
    }

    /// Whether a value fits the type: right kind, inside the range, and on the
    /// resolution grid for reals.
    pub fn admits(&self, value: &Value) -> bool {
        match (self, value) {
            (VarType::Bool, Value::Bool(_)) => true,
            (VarType::Int { lo, hi }, Value::Num(d)) => {
                d.to_i64().is_some_and(|v| *lo <= v && v <= *hi)
            }
            (VarType::Real { lo, hi, resolution }, Value::Num(d)) => {
                *lo <= *d && *d <= *hi && on_grid(*d - *lo, *resolution)
            }
            _ => false,
        }
    }

    /// Whether the type is numeric (int or real).
    pub fn is_numeric(&self) -> bool {
        !matches!(self, VarType::Bool)
    }
}

/// Whether `offset` is a whole multiple of `step`.
pub(crate) fn on_grid(offset: Decimal, step: Decimal) -> bool {
    if step <= Decimal::ZERO {
        return false;
    }
    let scale = offset.scale().max(step.scale());
    match (offset.scaled_to(scale), step.scaled_to(scale)) {
        (Some(o), Some(s)) if s != 0 => o % s == 0,
        _ => false,
    }
}

impl std::fmt::Display for VarType {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            VarType::Bool => f.write_str("bool"),
            VarType::Int { lo, hi } => write!(f, "int[{lo}, {hi}]"),
            VarType::Real { lo, hi, resolution } => write!(f, "real[{lo}, {hi}] step {resolution}"),
        }
    }
}

/// A value of a variable or constant.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Value {
    /// A boolean.
    Bool(bool),
    /// A number (integer or real).
    Num(Decimal),
}

impl From<bool> for Value {
    fn from(v: bool) -> Self {
        Value::Bool(v)
    }
}

impl From<i64> for Value {
    fn from(v: i64) -> Self {
        Value::Num(Decimal::from_int(v))
    }
}

impl From<i32> for Value {
    fn from(v: i32) -> Self {
        Value::Num(Decimal::from(v))
    }
}

impl From<Decimal> for Value {
    fn from(v: Decimal) -> Self {
        Value::Num(v)
    }
}

impl std::fmt::Display for Value {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Value::Bool(b) => write!(f, "{b}"),
            Value::Num(d) => write!(f, "{d}"),
        }
    }
}

/// A state variable of the system (shared by all PLPs and graphs).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Variable {
    /// The name, an identifier.
    pub name: String,
    /// The type and range.
    pub ty: VarType,
    /// The value at time 0.
    pub initial: Value,
    /// What the variable stands for.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub doc: String,
}

impl Variable {
    /// A variable with no description.
    pub fn new(name: impl Into<String>, ty: VarType, initial: impl Into<Value>) -> Variable {
        Variable {
            name: name.into(),
            ty,
            initial: initial.into(),
            doc: String::new(),
        }
    }
}

/// A named constant (`at_door = 3`).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Constant {
    /// The name, an identifier.
    pub name: String,
    /// The value.
    pub value: Value,
    /// What it stands for.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub doc: String,
}

impl Constant {
    /// A constant with no description.
    pub fn new(name: impl Into<String>, value: impl Into<Value>) -> Constant {
        Constant {
            name: name.into(),
            value: value.into(),
            doc: String::new(),
        }
    }
}

/// A resource that PLPs may require (an arm, a camera, a corridor).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Resource {
    /// The name, an identifier.
    pub name: String,
    /// How much of it exists, for quantity requirements; `None` means one unit.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub capacity: Option<Decimal>,
    /// What it is.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub doc: String,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn d(s: &str) -> Decimal {
        s.parse().expect("decimal")
    }

    #[test]
    fn admits_checks_kind_range_and_grid() {
        let real = VarType::real("-1", "1", "0.25").expect("real");
        assert!(real.admits(&Value::Num(d("0.75"))));
        assert!(!real.admits(&Value::Num(d("0.8"))));
        assert!(!real.admits(&Value::Num(d("1.25"))));
        assert!(!real.admits(&Value::Bool(true)));
        let int = VarType::Int { lo: 0, hi: 5 };
        assert!(int.admits(&Value::from(5)));
        assert!(!int.admits(&Value::from(6)));
        assert!(!int.admits(&Value::Num(d("2.5"))));
        assert!(VarType::Bool.admits(&Value::Bool(false)));
    }
}
