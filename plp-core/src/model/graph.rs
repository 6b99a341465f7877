//! Control graphs: how a script schedules PLPs.
//!
//! A graph has one root and a list of nodes. A [`NodeKind::Launcher`] runs PLP
//! invocations one after another; a [`NodeKind::Probabilistic`] node picks a
//! successor by weight; a [`NodeKind::Conditional`] node picks a successor whose
//! guard holds (several: nondeterministic choice; none: a visible `no_branch`
//! failure); a [`NodeKind::Concurrent`] node starts all its successors; a
//! [`NodeKind::Fallback`] node tries its runs in order until one succeeds.
//! Each node starts when its predecessors have finished, per its [`Join`].
//! Edges back to earlier nodes make loops; the root may sit inside one.
//!
//! **Recovery** (beyond the paper, opt-in): an [`Invocation`] may carry a
//! [`Recovery`] — `retry(n)` reruns a failed PLP up to `n` more times, and
//! failure edges send control to another node when it fails (for any
//! failure, or for one failure by name). Without recovery a failure is
//! final, as in the paper.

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

    /// The names of the successors, in order (`None` targets left out): a
    /// launcher's `next`, then its runs' failure edges in run order; a
    /// fallback's `next`, then its own failure edge.
    pub fn successors(&self) -> Vec<&str> {
        match &self.kind {
            NodeKind::Launcher { next, runs } => next
                .iter()
                .map(String::as_str)
                .chain(runs.iter().flat_map(|r| r.recovery.targets()))
                .collect(),
            NodeKind::Fallback {
                next, on_failure, ..
            } => next.iter().chain(on_failure).map(String::as_str).collect(),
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
            NodeKind::Fallback { .. } => "fallback",
        }
    }

    /// The PLP runs of the node (a launcher's or a fallback's), in order.
    pub fn runs(&self) -> &[Invocation] {
        match &self.kind {
            NodeKind::Launcher { runs, .. } | NodeKind::Fallback { runs, .. } => runs,
            _ => &[],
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
    /// Tries its runs in order until one succeeds (a behaviour tree's
    /// selector), then continues to `next`; when every run has failed (each
    /// after its retries), it follows `on_failure`, or stops there.
    Fallback {
        /// The runs, tried in order.
        runs: Vec<Invocation>,
        /// The successor once a run has succeeded; `None` ends this branch.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        next: Option<String>,
        /// The successor when every run failed; `None`: the failure is final.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        on_failure: Option<String>,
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
    /// What happens when the PLP fails; by default the failure is final.
    #[serde(default, skip_serializing_if = "Recovery::is_final")]
    pub recovery: Recovery,
}

impl Invocation {
    /// An invocation with no bindings, wait, updates or recovery.
    pub fn new(plp: impl Into<String>) -> Invocation {
        Invocation {
            plp: plp.into(),
            bindings: Vec::new(),
            wait: None,
            updates: Vec::new(),
            recovery: Recovery::default(),
        }
    }
}

/// What a run does when its PLP fails: retry it, then follow a failure
/// edge. The default is no recovery: the failure is final.
///
/// ```
/// use plp_core::model::{FailureEdge, Recovery};
/// let r = Recovery {
///     retry: Some(2),
///     on_failure: vec![FailureEdge::on("slip", "regrasp"), FailureEdge::any("give_up")],
///     ..Recovery::default()
/// };
/// assert_eq!(r.targets().collect::<Vec<_>>(), ["regrasp", "give_up"]);
/// assert!(!r.is_final() && Recovery::default().is_final());
/// ```
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Recovery {
    /// How many more times a failed run is started again before the failure
    /// edges apply (`retry(n)`: `n + 1` attempts in all); at least 1.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub retry: Option<i64>,
    /// A wait, in time units, before each new attempt.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub retry_wait: Option<Decimal>,
    /// Where control goes when the PLP has failed (after the retries): the
    /// first edge whose failure matches; an edge without a failure matches
    /// any. When none matches, the failure is final.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub on_failure: Vec<FailureEdge>,
}

impl Recovery {
    /// Whether a failure stays final: no retry and no failure edge.
    pub fn is_final(&self) -> bool {
        self.retry.is_none() && self.on_failure.is_empty()
    }

    /// The targets of the failure edges, in order.
    pub fn targets(&self) -> impl Iterator<Item = &str> {
        self.on_failure.iter().map(|e| e.target.as_str())
    }
}

/// A failure edge: when the PLP failed with `failure` (any failure when
/// `None`), control goes to `target`.
///
/// A failure is named as in queries (`grasp.failed_slip`): a failure mode's
/// name, or `general`, `precondition`, `concurrent` (`concurrent_<k>`),
/// `resource` (`resource_<k>`), `termination`, `maintained`, `missed`,
/// `observe`, `no_condition`, `no_outcome`, `no_runtime` (see
/// [`Plp::failure_names`](super::Plp::failure_names)).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct FailureEdge {
    /// The failure it applies to; `None` for any failure.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub failure: Option<String>,
    /// The node control goes to.
    pub target: String,
}

impl FailureEdge {
    /// An edge taken on any failure.
    pub fn any(target: impl Into<String>) -> FailureEdge {
        FailureEdge {
            failure: None,
            target: target.into(),
        }
    }

    /// An edge taken on one failure (a failure mode's name, `precondition`, …).
    pub fn on(failure: impl Into<String>, target: impl Into<String>) -> FailureEdge {
        FailureEdge {
            failure: Some(failure.into()),
            target: target.into(),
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
