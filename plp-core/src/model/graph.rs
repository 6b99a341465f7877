//! Control graphs: how a script schedules PLPs.
//!
//! A graph has one root and a list of nodes. A [`NodeKind::Launcher`] runs PLP
//! invocations one after another; a [`NodeKind::Probabilistic`] node picks a
//! successor by weight; a [`NodeKind::Conditional`] node picks a successor whose
//! guard holds (several: nondeterministic choice; none: a visible `no_branch`
//! failure); a [`NodeKind::Concurrent`] node starts all its successors. Each
//! node starts when its predecessors have finished, per its [`Join`]. Edges
//! back to earlier nodes make loops; the root may sit inside one.

use serde::{Deserialize, Serialize};

use crate::decimal::Decimal;
use crate::expr::{Assignment, Expr};

/// When a node with several predecessors starts.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Join {
    /// When any predecessor has finished (the original tool's `any_predecessor_done`).
    #[default]
    Any,
    /// When every predecessor has finished since the node last started.
    All,
}

/// A control graph.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct ControlGraph {
    /// The name, an identifier unique among the system's graphs.
    pub name: String,
    /// What the script does.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub doc: String,
    /// The node that starts at time 0.
    pub root: String,
    /// The nodes, in declaration order.
    pub nodes: Vec<Node>,
}

impl ControlGraph {
    /// The node with that name.
    pub fn node(&self, name: &str) -> Option<&Node> {
        self.nodes.iter().find(|n| n.name == name)
    }
}

/// A node of a control graph.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Node {
    /// The name, an identifier unique within the graph.
    pub name: String,
    /// How the node joins its predecessors.
    #[serde(default)]
    pub join: Join,
    /// What the node does.
    pub kind: NodeKind,
    /// Assignments made when the node starts.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub updates: Vec<Assignment>,
    /// A delay, in time units, between the node starting and its work.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wait: Option<Decimal>,
    /// What the step means.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub doc: String,
}

impl Node {
    /// A node with no updates, no wait and an `any` join.
    pub fn new(name: impl Into<String>, kind: NodeKind) -> Node {
        Node {
            name: name.into(),
            join: Join::Any,
            kind,
            updates: Vec::new(),
            wait: None,
            doc: String::new(),
        }
    }

    /// The names of the successors, in order (`None` targets left out).
    pub fn successors(&self) -> Vec<&str> {
        match &self.kind {
            NodeKind::Launcher { next, .. } => next.iter().map(String::as_str).collect(),
            NodeKind::Probabilistic { branches } => branches
                .iter()
                .filter_map(|b| b.target.as_deref())
                .collect(),
            NodeKind::Conditional { branches } => branches
                .iter()
                .filter_map(|b| b.target.as_deref())
                .collect(),
            NodeKind::Concurrent { targets } => targets.iter().map(String::as_str).collect(),
        }
    }

    /// The node kind's name as written.
    pub fn kind_name(&self) -> &'static str {
        match self.kind {
            NodeKind::Launcher { .. } => "launcher",
            NodeKind::Probabilistic { .. } => "probabilistic",
            NodeKind::Conditional { .. } => "conditional",
            NodeKind::Concurrent { .. } => "concurrent",
        }
    }
}

/// What a node does.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum NodeKind {
    /// Runs PLP invocations one after another, then continues to `next`.
    Launcher {
        /// The invocations, in order.
        runs: Vec<Invocation>,
        /// The successor; `None` ends this branch of the script.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        next: Option<String>,
    },
    /// Picks one branch with the given probabilities.
    Probabilistic {
        /// The branches.
        branches: Vec<ProbBranch>,
    },
    /// Picks a branch whose condition holds.
    Conditional {
        /// The branches, tried together (several true: any one may be taken).
        branches: Vec<CondBranch>,
    },
    /// Starts all successors at once.
    Concurrent {
        /// The successors.
        targets: Vec<String>,
    },
}

/// A branch of a probabilistic node.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct ProbBranch {
    /// Its probability.
    pub probability: Decimal,
    /// The successor; `None` ends the script on this branch.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub target: Option<String>,
    /// Assignments made when the branch is taken.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub updates: Vec<Assignment>,
}

/// A branch of a conditional node.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct CondBranch {
    /// The guard.
    pub condition: Expr,
    /// The successor; `None` ends the script on this branch.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub target: Option<String>,
    /// Assignments made when the branch is taken.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub updates: Vec<Assignment>,
}

/// One run of a PLP from a launcher.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Invocation {
    /// The PLP started.
    pub plp: String,
    /// Values of its parameters (input: any expression; output: the variable that receives the result).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub bindings: Vec<Binding>,
    /// A delay, in time units, before the PLP is started.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wait: Option<Decimal>,
    /// Assignments made just before the PLP is started.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub updates: Vec<Assignment>,
}

impl Invocation {
    /// An invocation with no bindings, wait or updates.
    pub fn new(plp: impl Into<String>) -> Invocation {
        Invocation {
            plp: plp.into(),
            bindings: Vec::new(),
            wait: None,
            updates: Vec::new(),
        }
    }
}

/// `param = value` in an invocation.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Binding {
    /// The PLP's parameter.
    pub param: String,
    /// For an input: the value, evaluated when the PLP starts. For an output:
    /// the name of the variable that receives the result.
    pub value: Expr,
}
