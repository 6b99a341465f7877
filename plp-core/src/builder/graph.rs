//! The control-graph builder: [`ControlGraphBuilder`] adds nodes, each
//! configured by a closure over a [`NodeBuilder<K>`] whose common methods
//! (join, updates, wait, doc) exist once for every kind and whose
//! kind-specific methods live in impl blocks for [`LauncherKind`],
//! [`ProbabilisticKind`], [`ConditionalKind`], [`ConcurrentKind`] and
//! [`FallbackKind`]; the runs of launchers and fallbacks are added by the
//! same methods (`run`, `run_with`, `invoke`, `then`), and a run's
//! recovery (`retry`, `on_failure`) is set on its [`RunBuilder`].
//!
//! Problems are recorded at the path of the element they concern
//! (`graph `cross_door` › node `decide` › branches[1]`) and reported by
//! [`ControlGraphBuilder::build`] or the system's build.

use super::convert::{IntoAssignments, IntoDecimal, IntoExpr};
use crate::decimal::Decimal;
use crate::diagnostic::{Code, Diagnostic, Diagnostics, ModelPath, PathItem};
use crate::expr::{Assignment, Expr};
use crate::model::{
    Binding, CondBranch, ControlGraph, FailureEdge, Invocation, Join, Node, NodeKind, ProbBranch,
};

/// A fluent builder of one [`ControlGraph`]. The root defaults to the first
/// node added.
///
/// ```
/// use plp_core::prelude::*;
/// let g = ControlGraph::builder("cross_door")
///     .launcher("go_to_door", |l| l.run_with("move_to", [("destination", "doorway")]).run("is_door_open").then("decide"))
///     .conditional("decide", |c| c.branch("door_seen_open", "go_through").branch("!door_seen_open", "open"))
///     .launcher("open", |l| l.run("open_door").then("go_through"))
///     .launcher("go_through", |l| l.run_with("move_to", [("destination", "target")]))
///     .build()?;
/// assert_eq!(g.root, "go_to_door");
/// assert_eq!(g.nodes.len(), 4);
/// # Ok::<(), Diagnostics>(())
/// ```
#[derive(Debug, Clone)]
#[must_use = "a graph builder does nothing until it is added to a system or built"]
pub struct ControlGraphBuilder {
    name: String,
    doc: String,
    root: Option<String>,
    nodes: Vec<Node>,
    /// Errors with paths relative to the graph (starting at a node).
    errors: Diagnostics,
}

impl ControlGraph {
    /// Starts a control graph.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let g = ControlGraph::builder("script").launcher("only", |l| l.run("move")).build()?;
    /// assert_eq!(g.name, "script");
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn builder(name: impl Into<String>) -> ControlGraphBuilder {
        ControlGraphBuilder {
            name: name.into(),
            doc: String::new(),
            root: None,
            nodes: Vec::new(),
            errors: Diagnostics::new(),
        }
    }
}

impl ControlGraphBuilder {
    /// The graph's name.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// assert_eq!(ControlGraph::builder("script").name(), "script");
    /// ```
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Describes what the script does.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let g = ControlGraph::builder("s").doc("Crosses the door.").launcher("a", |l| l.run("p")).build()?;
    /// assert_eq!(g.doc, "Crosses the door.");
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn doc(mut self, text: impl Into<String>) -> Self {
        self.doc = text.into();
        self
    }

    /// Sets the node that starts at time 0 (default: the first node added).
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let g = ControlGraph::builder("s")
    ///     .launcher("second", |l| l.run("q"))
    ///     .launcher("first", |l| l.run("p").then("second"))
    ///     .root("first")
    ///     .build()?;
    /// assert_eq!(g.root, "first");
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn root(mut self, node: impl Into<String>) -> Self {
        self.root = Some(node.into());
        self
    }

    /// Adds a launcher: it runs PLP invocations one after another, then goes
    /// to its `then` node (or ends this branch of the script).
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let g = ControlGraph::builder("s").launcher("n1", |l| l.run("a").run("b")).build()?;
    /// let NodeKind::Launcher { runs, next } = &g.nodes[0].kind else { unreachable!() };
    /// assert_eq!((runs.len(), next.clone()), (2, None));
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn launcher(
        self,
        name: impl Into<String>,
        configure: impl FnOnce(LauncherBuilder) -> LauncherBuilder,
    ) -> Self {
        self.add(name.into(), LauncherKind::default(), configure)
    }

    /// Adds a probabilistic node: it picks one branch by probability.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let g = ControlGraph::builder("s")
    ///     .probabilistic("pick", |p| p.branch(0.75, "room_b").end(0.25))
    ///     .launcher("room_b", |l| l.run("go_b"))
    ///     .build()?;
    /// let NodeKind::Probabilistic { branches } = &g.nodes[0].kind else { unreachable!() };
    /// assert_eq!(branches[1].target, None);
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn probabilistic(
        self,
        name: impl Into<String>,
        configure: impl FnOnce(ProbabilisticBuilder) -> ProbabilisticBuilder,
    ) -> Self {
        self.add(name.into(), ProbabilisticKind::default(), configure)
    }

    /// Adds a conditional node: it takes a branch whose guard holds.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let g = ControlGraph::builder("s")
    ///     .conditional("decide", |c| c.branch("door_open", "go").end("!door_open"))
    ///     .launcher("go", |l| l.run("move"))
    ///     .build()?;
    /// let NodeKind::Conditional { branches } = &g.nodes[0].kind else { unreachable!() };
    /// assert_eq!(branches.len(), 2);
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn conditional(
        self,
        name: impl Into<String>,
        configure: impl FnOnce(ConditionalBuilder) -> ConditionalBuilder,
    ) -> Self {
        self.add(name.into(), ConditionalKind::default(), configure)
    }

    /// Adds a concurrent node: it starts all its targets at once.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let g = ControlGraph::builder("s")
    ///     .concurrent("both", |c| c.target("hold").target("walk"))
    ///     .launcher("hold", |l| l.run("hold_key"))
    ///     .launcher("walk", |l| l.run("move"))
    ///     .build()?;
    /// assert_eq!(g.nodes[0].successors(), vec!["hold", "walk"]);
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn concurrent(
        self,
        name: impl Into<String>,
        configure: impl FnOnce(ConcurrentBuilder) -> ConcurrentBuilder,
    ) -> Self {
        self.add(name.into(), ConcurrentKind::default(), configure)
    }

    /// Adds a fallback node: it tries its runs in order until one
    /// succeeds, then goes to its `then` node; when every run failed (each
    /// after its retries), to its `on_failure` node, or it stops there.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let g = ControlGraph::builder("s")
    ///     .fallback("route", |f| f
    ///         .run_with("navigate", [("via", 1)])
    ///         .invoke("navigate", |r| r.bind("via", 2).retry(1))
    ///         .then("deliver")
    ///         .on_failure("give_up"))
    ///     .launcher("deliver", |l| l.run("drop_off"))
    ///     .launcher("give_up", |l| l.run("call_for_help"))
    ///     .build()?;
    /// let NodeKind::Fallback { runs, next, on_failure } = &g.nodes[0].kind else { unreachable!() };
    /// assert_eq!((runs.len(), next.as_deref(), on_failure.as_deref()), (2, Some("deliver"), Some("give_up")));
    /// assert_eq!(runs[1].recovery.retry, Some(1));
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn fallback(
        self,
        name: impl Into<String>,
        configure: impl FnOnce(FallbackBuilder) -> FallbackBuilder,
    ) -> Self {
        self.add(name.into(), FallbackKind::default(), configure)
    }

    /// Adds a ready-made node.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let node = Node::new("n", NodeKind::Concurrent { targets: vec![] });
    /// let g = ControlGraph::builder("s").node(node).build()?;
    /// assert_eq!(g.root, "n");
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn node(mut self, node: Node) -> Self {
        self.nodes.push(node);
        self
    }

    fn add<K: IntoNodeKind>(
        mut self,
        name: String,
        kind: K,
        configure: impl FnOnce(NodeBuilder<K>) -> NodeBuilder<K>,
    ) -> Self {
        let (node, errors) = finish_node(configure(NodeBuilder::new(name, kind)));
        self.errors.extend(errors);
        self.nodes.push(node);
        self
    }

    /// Finishes the graph alone. Only the builder's own checks run here
    /// (syntax, numbers, a root); names are checked by
    /// [`SystemBuilder::build`](super::SystemBuilder::build).
    ///
    /// # Errors
    /// Every problem recorded while building.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let err = ControlGraph::builder("s").launcher("a", |l| l.run("p").wait(f64::NAN)).build().unwrap_err();
    /// assert_eq!(err.iter().next().unwrap().path.to_string(), "graph `s` › node `a` › wait");
    /// ```
    pub fn build(self) -> Result<ControlGraph, Diagnostics> {
        let (graph, errors) = self.finish();
        errors.into_result(graph)
    }

    /// The graph and every problem recorded, with full paths.
    pub(crate) fn finish(self) -> (ControlGraph, Diagnostics) {
        let ControlGraphBuilder {
            name,
            doc,
            root,
            nodes,
            errors,
        } = self;
        let mut out = Diagnostics::new();
        for mut d in errors {
            d.path.0.insert(0, PathItem::Graph(name.clone()));
            out.push(d);
        }
        let root = match root.or_else(|| nodes.first().map(|n| n.name.clone())) {
            Some(r) => r,
            None => {
                out.push(
                    Diagnostic::error(
                        Code::MissingRoot,
                        format!("control graph `{name}` has no nodes"),
                    )
                    .at(ModelPath::graph(name.clone()))
                    .with_help("add a node with `.launcher(…)`, `.conditional(…)`, …"),
                );
                String::new()
            }
        };
        (
            ControlGraph {
                name,
                doc,
                root,
                nodes,
            },
            out,
        )
    }
}

/// Turns a kind's collected state into the model's [`NodeKind`].
trait IntoNodeKind {
    fn into_node_kind(self) -> NodeKind;
}

/// State of a launcher being built.
///
/// ```
/// use plp_core::prelude::*;
/// let g = ControlGraph::builder("s").launcher("n", |l: LauncherBuilder| l.run("p")).build()?;
/// # Ok::<(), Diagnostics>(())
/// ```
#[derive(Debug, Clone, Default)]
pub struct LauncherKind {
    runs: Vec<Invocation>,
    next: Option<String>,
}

/// State of a probabilistic node being built.
///
/// ```
/// use plp_core::prelude::*;
/// let g = ControlGraph::builder("s").probabilistic("n", |p: ProbabilisticBuilder| p.end(1.0)).build()?;
/// # Ok::<(), Diagnostics>(())
/// ```
#[derive(Debug, Clone, Default)]
pub struct ProbabilisticKind {
    branches: Vec<ProbBranch>,
}

/// State of a conditional node being built.
///
/// ```
/// use plp_core::prelude::*;
/// let g = ControlGraph::builder("s").conditional("n", |c: ConditionalBuilder| c.end("true")).build()?;
/// # Ok::<(), Diagnostics>(())
/// ```
#[derive(Debug, Clone, Default)]
pub struct ConditionalKind {
    branches: Vec<CondBranch>,
}

/// State of a concurrent node being built.
///
/// ```
/// use plp_core::prelude::*;
/// let g = ControlGraph::builder("s").concurrent("n", |c: ConcurrentBuilder| c.targets(["a", "b"]))
///     .launcher("a", |l| l.run("p")).launcher("b", |l| l.run("q")).build()?;
/// # Ok::<(), Diagnostics>(())
/// ```
#[derive(Debug, Clone, Default)]
pub struct ConcurrentKind {
    targets: Vec<String>,
}

impl IntoNodeKind for LauncherKind {
    fn into_node_kind(self) -> NodeKind {
        NodeKind::Launcher {
            runs: self.runs,
            next: self.next,
        }
    }
}

impl IntoNodeKind for ProbabilisticKind {
    fn into_node_kind(self) -> NodeKind {
        NodeKind::Probabilistic {
            branches: self.branches,
        }
    }
}

impl IntoNodeKind for ConditionalKind {
    fn into_node_kind(self) -> NodeKind {
        NodeKind::Conditional {
            branches: self.branches,
        }
    }
}

impl IntoNodeKind for ConcurrentKind {
    fn into_node_kind(self) -> NodeKind {
        NodeKind::Concurrent {
            targets: self.targets,
        }
    }
}

/// State of a fallback node being built.
///
/// ```
/// use plp_core::prelude::*;
/// let g = ControlGraph::builder("s").fallback("n", |f: FallbackBuilder| f.run("a").run("b")).build()?;
/// # Ok::<(), Diagnostics>(())
/// ```
#[derive(Debug, Clone, Default)]
pub struct FallbackKind {
    runs: Vec<Invocation>,
    next: Option<String>,
    on_failure: Option<String>,
}

impl IntoNodeKind for FallbackKind {
    fn into_node_kind(self) -> NodeKind {
        NodeKind::Fallback {
            runs: self.runs,
            next: self.next,
            on_failure: self.on_failure,
        }
    }
}

/// The node kinds made of PLP runs: launchers and fallbacks.
pub trait RunsKind {
    /// The runs so far.
    #[doc(hidden)]
    fn runs_mut(&mut self) -> &mut Vec<Invocation>;
    /// The successor once the runs are done.
    #[doc(hidden)]
    fn next_mut(&mut self) -> &mut Option<String>;
}

impl RunsKind for LauncherKind {
    fn runs_mut(&mut self) -> &mut Vec<Invocation> {
        &mut self.runs
    }
    fn next_mut(&mut self) -> &mut Option<String> {
        &mut self.next
    }
}

impl RunsKind for FallbackKind {
    fn runs_mut(&mut self) -> &mut Vec<Invocation> {
        &mut self.runs
    }
    fn next_mut(&mut self) -> &mut Option<String> {
        &mut self.next
    }
}

/// A builder of a launcher node (see [`ControlGraphBuilder::launcher`]).
///
/// ```
/// use plp_core::prelude::*;
/// let configure = |l: LauncherBuilder| l.run("open_door").then("go_through");
/// let g = ControlGraph::builder("s").launcher("open", configure).launcher("go_through", |l| l.run("move")).build()?;
/// # Ok::<(), Diagnostics>(())
/// ```
pub type LauncherBuilder = NodeBuilder<LauncherKind>;
/// A builder of a probabilistic node (see [`ControlGraphBuilder::probabilistic`]).
///
/// ```
/// use plp_core::prelude::*;
/// let configure = |p: ProbabilisticBuilder| p.branch(0.5, "a").end(0.5);
/// let g = ControlGraph::builder("s").probabilistic("n", configure).launcher("a", |l| l.run("p")).build()?;
/// # Ok::<(), Diagnostics>(())
/// ```
pub type ProbabilisticBuilder = NodeBuilder<ProbabilisticKind>;
/// A builder of a conditional node (see [`ControlGraphBuilder::conditional`]).
///
/// ```
/// use plp_core::prelude::*;
/// let configure = |c: ConditionalBuilder| c.branch("x", "a").end("!x");
/// let g = ControlGraph::builder("s").conditional("n", configure).launcher("a", |l| l.run("p")).build()?;
/// # Ok::<(), Diagnostics>(())
/// ```
pub type ConditionalBuilder = NodeBuilder<ConditionalKind>;
/// A builder of a concurrent node (see [`ControlGraphBuilder::concurrent`]).
///
/// ```
/// use plp_core::prelude::*;
/// let configure = |c: ConcurrentBuilder| c.target("a");
/// let g = ControlGraph::builder("s").concurrent("n", configure).launcher("a", |l| l.run("p")).build()?;
/// # Ok::<(), Diagnostics>(())
/// ```
pub type ConcurrentBuilder = NodeBuilder<ConcurrentKind>;
/// A builder of a fallback node (see [`ControlGraphBuilder::fallback`]).
///
/// ```
/// use plp_core::prelude::*;
/// let configure = |f: FallbackBuilder| f.run("grasp_left").run("grasp_right").on_failure("ask");
/// let g = ControlGraph::builder("s").fallback("n", configure).launcher("ask", |l| l.run("p")).build()?;
/// # Ok::<(), Diagnostics>(())
/// ```
pub type FallbackBuilder = NodeBuilder<FallbackKind>;

/// A builder of one node: the fields every node has (join, updates, wait,
/// doc) for any kind `K`, plus the kind's own methods.
///
/// ```
/// use plp_core::prelude::*;
/// let g = ControlGraph::builder("s")
///     .launcher("n", |l| l.join(Join::All).update("tries = tries + 1").wait(0.5).doc("Retry.").run("p"))
///     .build()?;
/// let n = &g.nodes[0];
/// assert_eq!((n.join, n.updates.len(), n.doc.as_str()), (Join::All, 1, "Retry."));
/// # Ok::<(), Diagnostics>(())
/// ```
#[derive(Debug, Clone)]
#[must_use]
pub struct NodeBuilder<K> {
    name: String,
    join: Join,
    updates: Vec<Assignment>,
    wait: Option<Decimal>,
    doc: String,
    kind: K,
    /// Errors with paths starting at this node.
    errors: Diagnostics,
}

impl<K> NodeBuilder<K> {
    fn new(name: String, kind: K) -> NodeBuilder<K> {
        NodeBuilder {
            name,
            join: Join::Any,
            updates: Vec::new(),
            wait: None,
            doc: String::new(),
            kind,
            errors: Diagnostics::new(),
        }
    }

    fn path(&self) -> ModelPath {
        ModelPath(vec![PathItem::Node(self.name.clone())])
    }

    fn fail(&mut self, d: Diagnostic, path: impl FnOnce(ModelPath) -> ModelPath) {
        let at = path(self.path());
        self.errors.push(d.at(at));
    }

    fn expr(&mut self, e: impl IntoExpr, path: impl FnOnce(ModelPath) -> ModelPath) -> Expr {
        e.into_expr().unwrap_or_else(|d| {
            self.fail(d, path);
            Expr::Bool(false)
        })
    }

    fn decimal(
        &mut self,
        v: impl IntoDecimal,
        path: impl FnOnce(ModelPath) -> ModelPath,
    ) -> Decimal {
        v.into_decimal().unwrap_or_else(|d| {
            self.fail(d, path);
            Decimal::ZERO
        })
    }

    fn assignments(
        &mut self,
        a: impl IntoAssignments,
        path: impl FnOnce(ModelPath) -> ModelPath,
    ) -> Vec<Assignment> {
        a.into_assignments().unwrap_or_else(|d| {
            self.fail(d, path);
            Vec::new()
        })
    }

    /// The node's name.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let g = ControlGraph::builder("s").launcher("n1", |l| { assert_eq!(l.name(), "n1"); l.run("p") }).build()?;
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Sets how the node joins its predecessors (default [`Join::Any`]).
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let g = ControlGraph::builder("s").launcher("n", |l| l.join(Join::All).run("p")).build()?;
    /// assert_eq!(g.nodes[0].join, Join::All);
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn join(mut self, join: Join) -> Self {
        self.join = join;
        self
    }

    /// Adds assignments made when the node starts.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let g = ControlGraph::builder("s").launcher("n", |l| l.update("attempts = 0").run("p")).build()?;
    /// assert_eq!(g.nodes[0].updates[0].target, "attempts");
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn update(mut self, assignments: impl IntoAssignments) -> Self {
        let a = self.assignments(assignments, |p| p.field("updates"));
        self.updates.extend(a);
        self
    }

    /// Sets a delay, in time units, between the node starting and its work.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let g = ControlGraph::builder("s").launcher("n", |l| l.wait(2).run("p")).build()?;
    /// assert_eq!(g.nodes[0].wait, Some(Decimal::from(2)));
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn wait(mut self, time: impl IntoDecimal) -> Self {
        let t = self.decimal(time, |p| p.field("wait"));
        self.wait = Some(t);
        self
    }

    /// Describes the step.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let g = ControlGraph::builder("s").launcher("n", |l| l.doc("Go to the door.").run("p")).build()?;
    /// assert_eq!(g.nodes[0].doc, "Go to the door.");
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn doc(mut self, text: impl Into<String>) -> Self {
        self.doc = text.into();
        self
    }
}

/// The node and the problems recorded while building it.
fn finish_node<K: IntoNodeKind>(b: NodeBuilder<K>) -> (Node, Diagnostics) {
    (
        Node {
            name: b.name,
            join: b.join,
            kind: b.kind.into_node_kind(),
            updates: b.updates,
            wait: b.wait,
            doc: b.doc,
        },
        b.errors,
    )
}

impl<K: RunsKind> NodeBuilder<K> {
    /// Runs a PLP with no bindings.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let g = ControlGraph::builder("s").launcher("n", |l| l.run("is_door_open")).build()?;
    /// let NodeKind::Launcher { runs, .. } = &g.nodes[0].kind else { unreachable!() };
    /// assert_eq!(runs[0].plp, "is_door_open");
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn run(mut self, plp: impl Into<String>) -> Self {
        self.kind.runs_mut().push(Invocation::new(plp));
        self
    }

    /// Runs a PLP with parameter bindings `(param, value)`; values are
    /// expressions (`"doorway"`, `"x + 1"`, `4`).
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let g = ControlGraph::builder("s")
    ///     .launcher("n", |l| l.run_with("move_to", [("destination", "doorway")]))
    ///     .build()?;
    /// let NodeKind::Launcher { runs, .. } = &g.nodes[0].kind else { unreachable!() };
    /// assert_eq!(runs[0].bindings[0].value, Expr::var("doorway"));
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn run_with<P, V>(
        mut self,
        plp: impl Into<String>,
        bindings: impl IntoIterator<Item = (P, V)>,
    ) -> Self
    where
        P: Into<String>,
        V: IntoExpr,
    {
        let i = self.kind.runs_mut().len();
        let mut invocation = Invocation::new(plp);
        for (j, (param, value)) in bindings.into_iter().enumerate() {
            let value = self.expr(value, |p| {
                p.field("runs").index(i).field("bindings").index(j)
            });
            invocation.bindings.push(Binding {
                param: param.into(),
                value,
            });
        }
        self.kind.runs_mut().push(invocation);
        self
    }

    /// Runs a PLP configured by a closure: bindings, a wait before it
    /// starts, updates made just before.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let g = ControlGraph::builder("s")
    ///     .launcher("n", |l| l.invoke("move_to", |r| r.bind("destination", "target").wait(1.5).update("moving = true")))
    ///     .build()?;
    /// let NodeKind::Launcher { runs, .. } = &g.nodes[0].kind else { unreachable!() };
    /// assert_eq!(runs[0].wait, Some("1.5".parse().unwrap()));
    /// assert_eq!(runs[0].updates[0].target, "moving");
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn invoke(
        mut self,
        plp: impl Into<String>,
        configure: impl FnOnce(RunBuilder) -> RunBuilder,
    ) -> Self {
        let base = self.path().field("runs").index(self.kind.runs_mut().len());
        let run = configure(RunBuilder {
            invocation: Invocation::new(plp),
            base,
            errors: Diagnostics::new(),
        });
        self.errors.extend(run.errors);
        self.kind.runs_mut().push(run.invocation);
        self
    }

    /// Sets the node that follows once every invocation has finished (without
    /// one, this branch of the script ends here).
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let g = ControlGraph::builder("s").launcher("a", |l| l.run("p").then("b")).launcher("b", |l| l.run("q")).build()?;
    /// assert_eq!(g.nodes[0].successors(), vec!["b"]);
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn then(mut self, next: impl Into<String>) -> Self {
        *self.kind.next_mut() = Some(next.into());
        self
    }
}

impl NodeBuilder<FallbackKind> {
    /// Sets the node that follows when every run has failed (without one,
    /// such a failure is final: the node stops).
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let g = ControlGraph::builder("s")
    ///     .fallback("grasp", |f| f.run("grasp_top").run("grasp_side").on_failure("ask"))
    ///     .launcher("ask", |l| l.run("call_for_help"))
    ///     .build()?;
    /// assert_eq!(g.nodes[0].successors(), vec!["ask"]);
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn on_failure(mut self, node: impl Into<String>) -> Self {
        self.kind.on_failure = Some(node.into());
        self
    }
}

/// Configures one invocation inside [`LauncherBuilder::invoke`].
///
/// ```
/// use plp_core::prelude::*;
/// let g = ControlGraph::builder("s")
///     .launcher("n", |l| l.invoke("move_to", |r: RunBuilder| r.bind("destination", 3)))
///     .build()?;
/// # Ok::<(), Diagnostics>(())
/// ```
#[derive(Debug, Clone)]
#[must_use]
pub struct RunBuilder {
    invocation: Invocation,
    base: ModelPath,
    errors: Diagnostics,
}

impl RunBuilder {
    /// Binds a parameter to a value (an input: any expression; an output: the
    /// variable that receives it).
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let g = ControlGraph::builder("s")
    ///     .launcher("n", |l| l.invoke("look", |r| r.bind("result", "door_seen_open")))
    ///     .build()?;
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn bind(mut self, param: impl Into<String>, value: impl IntoExpr) -> Self {
        let j = self.invocation.bindings.len();
        let value = match value.into_expr() {
            Ok(e) => e,
            Err(d) => {
                self.errors
                    .push(d.at(self.base.clone().field("bindings").index(j)));
                Expr::Bool(false)
            }
        };
        self.invocation.bindings.push(Binding {
            param: param.into(),
            value,
        });
        self
    }

    /// Sets a delay, in time units, before the PLP is started.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let g = ControlGraph::builder("s").launcher("n", |l| l.invoke("p", |r| r.wait(0.25))).build()?;
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn wait(mut self, time: impl IntoDecimal) -> Self {
        match time.into_decimal() {
            Ok(t) => self.invocation.wait = Some(t),
            Err(d) => self.errors.push(d.at(self.base.clone().field("wait"))),
        }
        self
    }

    /// Adds assignments made just before the PLP is started.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let g = ControlGraph::builder("s").launcher("n", |l| l.invoke("p", |r| r.update("tries = tries + 1"))).build()?;
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn update(mut self, assignments: impl IntoAssignments) -> Self {
        match assignments.into_assignments() {
            Ok(a) => self.invocation.updates.extend(a),
            Err(d) => self.errors.push(d.at(self.base.clone().field("updates"))),
        }
        self
    }

    /// Starts the PLP again when it fails, up to `n` more times (`n + 1`
    /// attempts in all), before the failure edges apply; `n` is at least
    /// 1 (validation reports `retry(0)` and negative counts).
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let g = ControlGraph::builder("s").launcher("n", |l| l.invoke("grasp", |r| r.retry(2))).build()?;
    /// let NodeKind::Launcher { runs, .. } = &g.nodes[0].kind else { unreachable!() };
    /// assert_eq!(runs[0].recovery.retry, Some(2));
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn retry(mut self, n: i64) -> Self {
        self.invocation.recovery.retry = Some(n);
        self
    }

    /// Waits this long, in time units, before each new attempt.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let g = ControlGraph::builder("s").launcher("n", |l| l.invoke("grasp", |r| r.retry(2).retry_wait(0.5))).build()?;
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn retry_wait(mut self, time: impl IntoDecimal) -> Self {
        match time.into_decimal() {
            Ok(t) => self.invocation.recovery.retry_wait = Some(t),
            Err(d) => self
                .errors
                .push(d.at(self.base.clone().field("retry_wait"))),
        }
        self
    }

    /// When the PLP has failed (after its retries), goes to `node` instead
    /// of stopping: the rest of the launcher is skipped. Edges for one
    /// failure ([`RunBuilder::on_failure_of`]) are tried first.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let g = ControlGraph::builder("s")
    ///     .launcher("go", |l| l.invoke("navigate", |r| r.on_failure("go_home")).then("work"))
    ///     .launcher("work", |l| l.run("grasp"))
    ///     .launcher("go_home", |l| l.run("return_home"))
    ///     .build()?;
    /// assert_eq!(g.nodes[0].successors(), vec!["work", "go_home"]);
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn on_failure(mut self, node: impl Into<String>) -> Self {
        self.invocation
            .recovery
            .on_failure
            .push(FailureEdge::any(node));
        self
    }

    /// When the PLP has failed with `failure` (a failure mode's name, or
    /// `precondition`, `concurrent`, `resource`, `termination`, …: see
    /// [`Plp::failure_names`](crate::model::Plp::failure_names)), goes to
    /// `node`.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let g = ControlGraph::builder("s")
    ///     .launcher("pick", |l| l.invoke("grasp", |r| r.retry(1).on_failure_of("slip", "regrasp")))
    ///     .launcher("regrasp", |l| l.run("grasp_slowly"))
    ///     .build()?;
    /// let NodeKind::Launcher { runs, .. } = &g.nodes[0].kind else { unreachable!() };
    /// assert_eq!(runs[0].recovery.on_failure[0].failure.as_deref(), Some("slip"));
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn on_failure_of(mut self, failure: impl Into<String>, node: impl Into<String>) -> Self {
        self.invocation
            .recovery
            .on_failure
            .push(FailureEdge::on(failure, node));
        self
    }
}

impl NodeBuilder<ProbabilisticKind> {
    fn prob_branch(
        mut self,
        probability: impl IntoDecimal,
        target: Option<String>,
        updates: Result<Vec<Assignment>, Diagnostic>,
    ) -> Self {
        let i = self.kind.branches.len();
        let probability = self.decimal(probability, |p| {
            p.field("branches").index(i).field("probability")
        });
        let updates = match updates {
            Ok(a) => a,
            Err(d) => {
                self.fail(d, |p| p.field("branches").index(i).field("updates"));
                Vec::new()
            }
        };
        self.kind.branches.push(ProbBranch {
            probability,
            target,
            updates,
        });
        self
    }

    /// Adds a branch to `target` taken with `probability`.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let g = ControlGraph::builder("s")
    ///     .probabilistic("pick", |p| p.branch(0.75, "b").branch(0.25, "c"))
    ///     .launcher("b", |l| l.run("p")).launcher("c", |l| l.run("q")).build()?;
    /// let NodeKind::Probabilistic { branches } = &g.nodes[0].kind else { unreachable!() };
    /// assert_eq!(branches[0].probability.to_string(), "0.75");
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn branch(self, probability: impl IntoDecimal, target: impl Into<String>) -> Self {
        self.prob_branch(probability, Some(target.into()), Ok(Vec::new()))
    }

    /// Adds a branch with no successor: the script ends on it.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let g = ControlGraph::builder("s").probabilistic("pick", |p| p.end(1.0)).build()?;
    /// let NodeKind::Probabilistic { branches } = &g.nodes[0].kind else { unreachable!() };
    /// assert_eq!(branches[0].target, None);
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn end(self, probability: impl IntoDecimal) -> Self {
        self.prob_branch(probability, None, Ok(Vec::new()))
    }

    /// Adds a branch to `target` that also makes assignments when taken.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let g = ControlGraph::builder("s")
    ///     .probabilistic("pick", |p| p.branch_with(0.75, "b", "door = 1").branch_with(0.25, "b", "door = 2"))
    ///     .launcher("b", |l| l.run("p")).build()?;
    /// let NodeKind::Probabilistic { branches } = &g.nodes[0].kind else { unreachable!() };
    /// assert_eq!(branches[1].updates[0].to_string(), "door = 2");
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn branch_with(
        self,
        probability: impl IntoDecimal,
        target: impl Into<String>,
        updates: impl IntoAssignments,
    ) -> Self {
        self.prob_branch(probability, Some(target.into()), updates.into_assignments())
    }

    /// Adds a terminal branch that makes assignments when taken.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let g = ControlGraph::builder("s").probabilistic("pick", |p| p.end_with(1.0, "gave_up = true")).build()?;
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn end_with(self, probability: impl IntoDecimal, updates: impl IntoAssignments) -> Self {
        self.prob_branch(probability, None, updates.into_assignments())
    }
}

impl NodeBuilder<ConditionalKind> {
    fn cond_branch(
        mut self,
        condition: impl IntoExpr,
        target: Option<String>,
        updates: Result<Vec<Assignment>, Diagnostic>,
    ) -> Self {
        let i = self.kind.branches.len();
        let condition = self.expr(condition, |p| {
            p.field("branches").index(i).field("condition")
        });
        let updates = match updates {
            Ok(a) => a,
            Err(d) => {
                self.fail(d, |p| p.field("branches").index(i).field("updates"));
                Vec::new()
            }
        };
        self.kind.branches.push(CondBranch {
            condition,
            target,
            updates,
        });
        self
    }

    /// Adds a branch to `target` guarded by `condition`.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let g = ControlGraph::builder("s")
    ///     .conditional("decide", |c| c.branch("door_open", "go").branch("!door_open", "open"))
    ///     .launcher("go", |l| l.run("p")).launcher("open", |l| l.run("q")).build()?;
    /// let NodeKind::Conditional { branches } = &g.nodes[0].kind else { unreachable!() };
    /// assert_eq!(branches[1].condition.to_string(), "!door_open");
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn branch(self, condition: impl IntoExpr, target: impl Into<String>) -> Self {
        self.cond_branch(condition, Some(target.into()), Ok(Vec::new()))
    }

    /// Adds a guarded branch with no successor: the script ends on it.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let g = ControlGraph::builder("s").conditional("decide", |c| c.end("battery_low")).build()?;
    /// let NodeKind::Conditional { branches } = &g.nodes[0].kind else { unreachable!() };
    /// assert_eq!(branches[0].target, None);
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn end(self, condition: impl IntoExpr) -> Self {
        self.cond_branch(condition, None, Ok(Vec::new()))
    }

    /// Adds a guarded branch to `target` that also makes assignments.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let g = ControlGraph::builder("s")
    ///     .conditional("decide", |c| c.branch_with("door_open", "go", "route = 1"))
    ///     .launcher("go", |l| l.run("p")).build()?;
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn branch_with(
        self,
        condition: impl IntoExpr,
        target: impl Into<String>,
        updates: impl IntoAssignments,
    ) -> Self {
        self.cond_branch(condition, Some(target.into()), updates.into_assignments())
    }

    /// Adds a terminal guarded branch that makes assignments.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let g = ControlGraph::builder("s").conditional("decide", |c| c.end_with("battery_low", "gave_up = true")).build()?;
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn end_with(self, condition: impl IntoExpr, updates: impl IntoAssignments) -> Self {
        self.cond_branch(condition, None, updates.into_assignments())
    }
}

impl NodeBuilder<ConcurrentKind> {
    /// Adds a node started with the others.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let g = ControlGraph::builder("s").concurrent("both", |c| c.target("a"))
    ///     .launcher("a", |l| l.run("p")).build()?;
    /// assert_eq!(g.nodes[0].successors(), vec!["a"]);
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn target(mut self, node: impl Into<String>) -> Self {
        self.kind.targets.push(node.into());
        self
    }

    /// Adds several nodes started together.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let g = ControlGraph::builder("s").concurrent("both", |c| c.targets(["a", "b"]))
    ///     .launcher("a", |l| l.run("p")).launcher("b", |l| l.run("q")).build()?;
    /// assert_eq!(g.nodes[0].successors().len(), 2);
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn targets<S: Into<String>>(mut self, nodes: impl IntoIterator<Item = S>) -> Self {
        self.kind.targets.extend(nodes.into_iter().map(Into::into));
        self
    }
}
