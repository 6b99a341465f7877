//! The name map back to the model: what each automaton, location and variable
//! of the IR stands for. Traces and reports use it to speak the user's language
//! (`open_door` failed with `gripper_slip`) rather than the IR's.
//!
//! Origins never affect semantics; engines and the UPPAAL writer ignore them.

use std::borrow::Cow;

use serde::{Deserialize, Serialize};

use crate::Decimal;

/// What an automaton was translated from.
///
/// ```
/// use plp_core::ir::Origin;
/// let o = Origin::Node { graph: "door_script".into(), node: "n1".into() };
/// assert_eq!(o.to_string(), "node `n1` of graph `door_script`");
/// ```
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Origin {
    /// The automaton of a PLP.
    Plp {
        /// The PLP's name.
        name: String,
    },
    /// The automaton of a control-graph node.
    Node {
        /// The control graph.
        graph: String,
        /// The node.
        node: String,
    },
    /// Anything else (an observer, a test harness), described in words.
    Other(String),
}

/// Printed piece by piece (the writer prints one per automaton and
/// instance; formatting arguments would cost more than the text).
impl std::fmt::Display for Origin {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Origin::Plp { name } => {
                f.write_str("plp `")?;
                f.write_str(name)?;
                f.write_str("`")
            }
            Origin::Node { graph, node } => {
                f.write_str("node `")?;
                f.write_str(node)?;
                f.write_str("` of graph `")?;
                f.write_str(graph)?;
                f.write_str("`")
            }
            Origin::Other(s) => f.write_str(s),
        }
    }
}

/// What a location or branchpoint stands for.
///
/// `role` is a short free-form word set by translation (`wait`, `main`,
/// `choose`, `trap_failure`, …); `element` optionally names the model element
/// the location is about (the failure mode `collision`, the resource `arm`).
///
/// ```
/// use plp_core::ir::LocationOrigin;
/// let o = LocationOrigin::role("trap_failure").with_element("collision");
/// assert_eq!(o.to_string(), "trap_failure (collision)");
/// ```
#[derive(Debug, Clone, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct LocationOrigin {
    /// The role of the location in its automaton (the translation's roles
    /// are literals, so a role usually costs no allocation).
    pub role: Cow<'static, str>,
    /// The model element the location is about, if any.
    pub element: Option<String>,
}

impl LocationOrigin {
    /// An origin with a role and no element.
    pub fn role(role: impl Into<Cow<'static, str>>) -> LocationOrigin {
        LocationOrigin {
            role: role.into(),
            element: None,
        }
    }
    /// Whether the origin prints as an empty text (no role, no element).
    ///
    /// ```
    /// use plp_core::ir::LocationOrigin;
    /// assert!(LocationOrigin::default().is_empty());
    /// assert!(!LocationOrigin::role("").with_element("arm").is_empty());
    /// ```
    pub fn is_empty(&self) -> bool {
        self.role.is_empty() && self.element.is_none()
    }
    /// The same origin naming a model element.
    pub fn with_element(mut self, element: impl Into<String>) -> LocationOrigin {
        self.element = Some(element.into());
        self
    }
}

/// Printed piece by piece (the writer prints one per location).
impl std::fmt::Display for LocationOrigin {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.role)?;
        if let Some(e) = &self.element {
            f.write_str(" (")?;
            f.write_str(e)?;
            f.write_str(")")?;
        }
        Ok(())
    }
}

/// What a data variable stands for.
///
/// ```
/// use plp_core::ir::VarOrigin;
/// use plp_core::Decimal;
/// let o = VarOrigin::Model { name: "speed".into(), unit: Some("0.1".parse().unwrap()) };
/// assert_eq!(o.to_string(), "variable `speed` (× 0.1)");
/// assert_eq!(VarOrigin::PlpParameter { plp: "move_to".into(), param: "destination".into() }.to_string(),
///            "parameter `move_to.destination`");
/// ```
#[derive(Debug, Clone, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum VarOrigin {
    /// A variable of the model. For a `real` model variable stored as scaled
    /// integers, `unit` is the model value of one integer step.
    Model {
        /// The model variable's name.
        name: String,
        /// Model value of the integer 1, for scaled reals.
        unit: Option<Decimal>,
    },
    /// A parameter of a PLP (`plp.param`).
    PlpParameter {
        /// The PLP.
        plp: String,
        /// The parameter.
        param: String,
    },
    /// The "is running" flag of a PLP.
    Running {
        /// The PLP.
        plp: String,
    },
    /// A sampled runtime (a `double`) of a PLP.
    Runtime {
        /// The PLP.
        plp: String,
    },
    /// A control-flow flag or counter of a control-graph node.
    ControlFlow {
        /// The control graph.
        graph: String,
        /// The node.
        node: String,
    },
    /// Something else, described in words.
    Other(String),
    /// A helper of translation with no model counterpart.
    #[default]
    Internal,
}

impl std::fmt::Display for VarOrigin {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            VarOrigin::Model { name, unit: None } => write!(f, "variable `{name}`"),
            VarOrigin::Model {
                name,
                unit: Some(u),
            } => write!(f, "variable `{name}` (× {u})"),
            VarOrigin::PlpParameter { plp, param } => write!(f, "parameter `{plp}.{param}`"),
            VarOrigin::Running { plp } => write!(f, "running flag of plp `{plp}`"),
            VarOrigin::Runtime { plp } => write!(f, "sampled runtime of plp `{plp}`"),
            VarOrigin::ControlFlow { graph, node } => {
                write!(f, "control flag of node `{node}` of graph `{graph}`")
            }
            VarOrigin::Other(s) => f.write_str(s),
            VarOrigin::Internal => f.write_str("internal"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn origins_print_their_parts() {
        for (o, text) in [
            (LocationOrigin::default(), ""),
            (LocationOrigin::role("wait"), "wait"),
            (LocationOrigin::role("").with_element("arm"), " (arm)"),
            (
                LocationOrigin::role("trap_failure").with_element("collision <&>"),
                "trap_failure (collision <&>)",
            ),
        ] {
            assert_eq!(o.to_string(), text);
            assert_eq!(o.is_empty(), text.is_empty());
        }
        for (o, text) in [
            (Origin::Plp { name: "p".into() }, "plp `p`"),
            (
                Origin::Node {
                    graph: "g".into(),
                    node: "n".into(),
                },
                "node `n` of graph `g`",
            ),
            (Origin::Other("anything `x`".into()), "anything `x`"),
            (Origin::Other(String::new()), ""),
        ] {
            assert_eq!(o.to_string(), text);
        }
    }
}
