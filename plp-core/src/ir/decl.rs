//! Global declarations of a [`Network`](super::Network): data variables,
//! constants, clocks and broadcast channels.
//!
//! Names are private fields (they key the network's name index, so they cannot
//! change after the declaration was added); everything else is public.

use serde::{Deserialize, Serialize};

use super::{AutomatonId, VarOrigin};

/// The type and initial value of a data variable.
///
/// Bool and int values (and array elements) live in the engines' integer store
/// (`false`/`true` as 0/1); doubles in the double store, see
/// [`eval::Layout`](super::eval::Layout).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum VarKind {
    /// `bool x = init;`
    Bool {
        /// Initial value.
        init: bool,
    },
    /// `int[lo,hi] x = init;`
    Int {
        /// Least value.
        lo: i64,
        /// Greatest value.
        hi: i64,
        /// Initial value, in `lo..=hi`.
        init: i64,
    },
    /// `double x = init;` (SMC only).
    Double {
        /// Initial value (finite).
        init: f64,
    },
    /// `bool x[n] = {…};` with `n = init.len()`.
    BoolArray {
        /// Initial values, one per element.
        init: Vec<bool>,
    },
    /// `int[lo,hi] x[n] = {…};` with `n = init.len()`.
    IntArray {
        /// Least element value.
        lo: i64,
        /// Greatest element value.
        hi: i64,
        /// Initial values, one per element.
        init: Vec<i64>,
    },
}

impl VarKind {
    /// Whether this is an array.
    pub fn is_array(&self) -> bool {
        matches!(self, VarKind::BoolArray { .. } | VarKind::IntArray { .. })
    }

    /// The number of elements (1 for scalars).
    pub fn len(&self) -> usize {
        match self {
            VarKind::BoolArray { init } => init.len(),
            VarKind::IntArray { init, .. } => init.len(),
            _ => 1,
        }
    }

    /// Whether this is an array without elements (invalid).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The value range of the variable or its elements: bools are `0..=1`,
    /// doubles have none.
    pub fn range(&self) -> Option<(i64, i64)> {
        match self {
            VarKind::Bool { .. } | VarKind::BoolArray { .. } => Some((0, 1)),
            VarKind::Int { lo, hi, .. } | VarKind::IntArray { lo, hi, .. } => Some((*lo, *hi)),
            VarKind::Double { .. } => None,
        }
    }

    /// The type of the variable, or of one element for arrays.
    pub fn elem_ty(&self) -> super::Ty {
        match self {
            VarKind::Bool { .. } | VarKind::BoolArray { .. } => super::Ty::Bool,
            VarKind::Int { .. } | VarKind::IntArray { .. } => super::Ty::Int,
            VarKind::Double { .. } => super::Ty::Double,
        }
    }
}

/// A global data variable.
///
/// ```
/// use plp_core::ir::{VarDecl, VarKind};
/// let d = VarDecl::new("n", VarKind::Int { lo: 0, hi: 5, init: 1 });
/// assert_eq!(d.name(), "n");
/// assert_eq!(d.kind.range(), Some((0, 5)));
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VarDecl {
    name: String,
    /// Type and initial value.
    pub kind: VarKind,
    /// What the variable stands for in the model.
    #[serde(default)]
    pub origin: VarOrigin,
}

impl VarDecl {
    /// A declaration with origin [`VarOrigin::Internal`].
    pub fn new(name: impl Into<String>, kind: VarKind) -> VarDecl {
        VarDecl {
            name: name.into(),
            kind,
            origin: VarOrigin::Internal,
        }
    }
    /// The same declaration with an origin.
    pub fn with_origin(mut self, origin: VarOrigin) -> VarDecl {
        self.origin = origin;
        self
    }
    /// The declared name.
    pub fn name(&self) -> &str {
        &self.name
    }
}

/// `const int name = value;`
///
/// ```
/// use plp_core::ir::ConstDecl;
/// assert_eq!(ConstDecl::new("at_a", 1).value, 1);
/// ```
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct ConstDecl {
    name: String,
    /// The value (must fit UPPAAL's 32-bit `int`).
    pub value: i64,
}

impl ConstDecl {
    /// A constant.
    pub fn new(name: impl Into<String>, value: i64) -> ConstDecl {
        ConstDecl {
            name: name.into(),
            value,
        }
    }
    /// The declared name.
    pub fn name(&self) -> &str {
        &self.name
    }
}

/// `clock name;`, with the automaton that owns it.
///
/// ```
/// use plp_core::ir::ClockDecl;
/// assert_eq!(ClockDecl::new("t").owner, None);
/// ```
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct ClockDecl {
    name: String,
    /// The automaton whose edges reset and read this clock (`None`: shared or global time).
    pub owner: Option<AutomatonId>,
}

impl ClockDecl {
    /// A clock without owner.
    pub fn new(name: impl Into<String>) -> ClockDecl {
        ClockDecl {
            name: name.into(),
            owner: None,
        }
    }
    /// The declared name.
    pub fn name(&self) -> &str {
        &self.name
    }
}

/// `broadcast chan name;` or `broadcast chan name[len];`.
///
/// ```
/// use plp_core::ir::ChannelDecl;
/// assert_eq!(ChannelDecl::new("start", Some(3)).len, Some(3));
/// ```
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct ChannelDecl {
    name: String,
    /// `Some(n)` for an array of `n` channels (`n >= 1`), `None` for a single channel.
    pub len: Option<u32>,
}

impl ChannelDecl {
    /// A channel (`len: None`) or channel array.
    pub fn new(name: impl Into<String>, len: Option<u32>) -> ChannelDecl {
        ChannelDecl {
            name: name.into(),
            len,
        }
    }
    /// The declared name.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// The number of channels (1 for a single channel).
    pub fn count(&self) -> usize {
        self.len.map_or(1, |n| n as usize)
    }
}
