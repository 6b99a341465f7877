//! Coded diagnostics: the one error type of every stage.
//!
//! A [`Diagnostic`] carries a stable [`Code`] (`PLPnnnn`, listed with a failing
//! example in `docs/errors.md`), a [`Severity`], a message, the [`ModelPath`] of
//! the model element it concerns, optionally a [`TextSpan`] inside that element's
//! text (an expression or query), optionally a [`SourceLocation`] in a file, and
//! a hint. Stages collect every diagnostic they find into [`Diagnostics`] rather
//! than stopping at the first.
//!
//! Code ranges: `PLP00xx` expressions, `PLP01xx` model validation, `PLP02xx`
//! queries, `PLP03xx` the PTA network IR, `PLP04xx` input files (the original
//! tool's XML formats, system documents), `PLP05xx` translation, `PLP06xx` macros (checks across items),
//! `PLP07xx` verification, `PLP08xx` UPPAAL export, `PLP09xx` execution logs
//! (reading, learning, monitoring).
//!
//! ```
//! use plp_core::diagnostic::{Code, Diagnostic, ModelPath};
//! let d = Diagnostic::error(Code::ProbabilityOutOfRange, "probability 1.2 is above 1")
//!     .at(ModelPath::plp("open_door").field("success_probability"))
//!     .with_help("a probability lies in [0, 1]");
//! assert_eq!(d.code.as_str(), "PLP0101");
//! assert_eq!(
//!     d.to_string(),
//!     "error[PLP0101]: probability 1.2 is above 1\n  --> plp `open_door` › success_probability\n  = help: a probability lies in [0, 1]"
//! );
//! ```

use std::borrow::Cow;
use std::collections::HashMap;
use std::fmt;
use std::sync::Arc;

use serde::{Deserialize, Serialize};

macro_rules! codes {
    ($( $(#[$doc:meta])* $variant:ident = $num:literal, $title:literal; )*) => {
        /// A stable diagnostic code. Its number never changes meaning once released.
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
        #[non_exhaustive]
        pub enum Code {
            $( $(#[$doc])* $variant, )*
        }

        impl Code {
            /// Every code, in numeric order.
            pub const ALL: &'static [Code] = &[ $( Code::$variant, )* ];

            /// The code as written in messages and docs, e.g. `PLP0101`.
            pub const fn as_str(self) -> &'static str {
                match self { $( Code::$variant => concat!("PLP", $num), )* }
            }

            /// A short title for the code.
            pub fn title(self) -> &'static str {
                match self { $( Code::$variant => $title, )* }
            }

            /// The code with that text (`PLP0101`), if it exists.
            pub fn from_code_str(text: &str) -> Option<Code> {
                Code::ALL.iter().copied().find(|c| c.as_str() == text)
            }
        }
    };
}

codes! {
    // ── expressions: PLP00xx ────────────────────────────────────────────
    /// An expression or assignment text does not follow the syntax.
    ExprSyntax = "0001", "malformed expression";
    /// A name in an expression is not a declared variable, constant or parameter.
    UnknownName = "0002", "unknown name";
    /// An operand has the wrong type (a number where a boolean is needed, …).
    TypeMismatch = "0003", "type mismatch";
    /// An assignment writes to a constant.
    AssignToConstant = "0004", "assignment to a constant";
    /// An assignment's target is not a variable (a literal, a parameter that is read-only, …).
    InvalidAssignTarget = "0005", "invalid assignment target";
    /// A `forall`/`exists` domain is empty, inverted or too large to expand.
    InvalidQuantifierDomain = "0006", "invalid quantifier domain";
    /// A numeric literal cannot be represented exactly.
    InvalidNumber = "0007", "invalid number";
    /// `deadlock` appears in a model condition; it is only meaningful in queries.
    DeadlockInModel = "0008", "deadlock in a model condition";

    // ── model validation: PLP01xx ───────────────────────────────────────
    /// A probability lies outside [0, 1].
    ProbabilityOutOfRange = "0101", "probability out of range";
    /// The probabilities of one choice do not sum to 1 (within 1e-9), or exceed it.
    ProbabilitySum = "0102", "probabilities do not sum to 1";
    /// A distribution has impossible parameters (b < a, sd <= 0, rate <= 0, …).
    InvalidDistribution = "0103", "invalid distribution parameters";
    /// Two items of the same kind share a name.
    DuplicateName = "0104", "duplicate name";
    /// A control graph or concurrent module names a PLP that does not exist.
    UnknownPlp = "0105", "unknown PLP";
    /// A control graph names a node that does not exist.
    UnknownNode = "0106", "unknown node";
    /// A control graph has no root, or its root is not one of its nodes.
    MissingRoot = "0107", "graph without root";
    /// A control node cannot be reached from the root.
    UnreachableNode = "0108", "unreachable node";
    /// A conditional or probabilistic node has no branches, or a launcher runs nothing.
    EmptyNode = "0109", "node without branches";
    /// The same PLP may be started by two concurrently running branches.
    ConcurrentStart = "0110", "PLP started concurrently";
    /// A value lies outside its variable's declared range or resolution.
    ValueOutOfRange = "0111", "value out of range";
    /// A variable declaration is impossible (empty range, resolution <= 0, …).
    InvalidDeclaration = "0112", "invalid variable declaration";
    /// A binding names a parameter the PLP does not declare.
    UnknownParameter = "0113", "unknown parameter";
    /// An invocation leaves an input parameter of the PLP unbound.
    MissingBinding = "0114", "parameter not bound";
    /// A PLP requires a resource the system does not declare.
    UnknownResource = "0115", "unknown resource";
    /// A concurrent module relation is impossible (the PLP itself, or both parallel and mutex).
    InvalidConcurrentModule = "0116", "invalid concurrent module";
    /// A time (wait, time-out, frequency) is negative or zero where it must be positive.
    InvalidTime = "0117", "invalid time";
    /// A name is not an identifier, or is a reserved word.
    InvalidName = "0118", "invalid name";
    /// The system has no control graph, so nothing ever runs.
    NoControlGraph = "0119", "system without control graph";
    /// An observe PLP's output is not a declared output parameter or variable.
    InvalidObservation = "0120", "invalid observation target";
    /// A resource requirement is impossible (a quantity <= 0, or above the resource's capacity).
    InvalidResourceUse = "0121", "invalid resource requirement";
    /// A run's retry is impossible: `retry(0)` or a negative count, or a retry wait without retries.
    InvalidRetry = "0122", "invalid retry";
    /// A failure edge names a failure the PLP does not have.
    UnknownFailure = "0123", "unknown failure";
    /// (warning) A retry or failure edge can never apply: the PLP (or that failure of it) cannot happen.
    RecoveryNeverUsed = "0124", "recovery that never applies";
    /// A failure edge where it cannot be taken: after an edge for any failure, or on a run of a fallback node.
    MisplacedFailureEdge = "0125", "misplaced failure edge";
    /// A builder left a required field unset (an achieve PLP without a runtime, …).
    MissingField = "0150", "required field missing";
    /// A generated system (a benchmark family member) would exceed the supported size.
    TooLarge = "0151", "system too large";

    // ── queries: PLP02xx ────────────────────────────────────────────────
    /// A query does not follow the query syntax.
    QuerySyntax = "0201", "malformed query";
    /// A query bound or threshold is impossible (negative time, θ outside \[0, 1\], zero runs).
    InvalidQueryBound = "0202", "invalid query bound";
    /// `deadlock` is used where UPPAAL forbids it (only inside `E<>` and `A[]`).
    MisplacedDeadlock = "0203", "deadlock outside E<> / A[]";
    /// A query reads a name the model does not define (a variable, constant,
    /// PLP outcome, node, graph or location).
    UnknownQueryName = "0204", "unknown name in query";

    // ── the PTA network IR: PLP03xx ─────────────────────────────────────
    /// An IR name is not an UPPAAL identifier, or is an UPPAAL keyword or built-in.
    IrInvalidName = "0301", "invalid IR name";
    /// Two IR items share a name in UPPAAL's global namespace, or two locations of one automaton share a name.
    IrDuplicateName = "0302", "duplicate IR name";
    /// An IR id (variable, constant, clock, channel, location, branchpoint, automaton) does not resolve.
    IrDanglingId = "0303", "dangling IR reference";
    /// An automaton has no initial location.
    IrMissingInitial = "0304", "automaton without initial location";
    /// An IR expression, guard, assignment or index has the wrong type.
    IrTypeMismatch = "0305", "IR type mismatch";
    /// A clock is used outside a clock constraint of a guard or invariant.
    IrMisplacedClock = "0306", "misplaced clock";
    /// A clock constraint appears under `||`, `!` or `?:`, or is compared with `!=`.
    IrClockDisjunction = "0307", "disjunctive clock constraint";
    /// An invariant is not a conjunction of clock upper bounds.
    IrInvalidInvariant = "0308", "invalid invariant";
    /// A `random*` built-in is used outside the value of an update.
    IrMisplacedRandom = "0309", "random draw outside an update";
    /// An IR declaration is impossible (empty int range, empty array or channel array).
    IrInvalidDeclaration = "0310", "invalid IR declaration";
    /// A constant initial value, assigned value or index lies outside its range, or a clock is reset to a negative value.
    IrValueOutOfRange = "0311", "IR value out of range";
    /// A number cannot be represented in UPPAAL (beyond its 32-bit int, or a non-finite double).
    IrNumberRange = "0312", "number not representable in UPPAAL";
    /// A probability weight is missing or zero on an edge leaving a branchpoint, or present on another edge.
    IrInvalidWeight = "0313", "invalid probability weight";
    /// An edge leaving a branchpoint has a guard or a synchronisation.
    IrBranchpointLabel = "0314", "guard or sync after a branchpoint";
    /// A branchpoint has no outgoing edge.
    IrDeadBranchpoint = "0315", "branchpoint without edges";
    /// A normal location without invariant and with outgoing edges has no exponential rate.
    IrMissingRate = "0316", "unbounded location without rate";
    /// An exponential rate has a zero numerator or denominator.
    IrInvalidRate = "0317", "invalid exponential rate";
    /// A channel array is synchronised on without an index, or a single channel with one.
    IrInvalidSync = "0318", "invalid synchronisation";
    /// An invariant uses a strict bound `t < e` (a warning; UPPAAL warns too).
    IrStrictInvariant = "0319", "strict invariant";
    /// An automaton reads or resets a clock owned by another automaton.
    IrForeignClock = "0320", "clock used outside its owner";

    // ── the original tool's XML formats: PLP04xx ──
    /// A file is not well-formed XML (syntax error, unclosed element, truncated file, bad encoding).
    XmlSyntax = "0401", "malformed XML";
    /// The document's root element is not the kind of document expected.
    WrongRootElement = "0402", "wrong root element";
    /// An element the schema does not allow at this place.
    UnknownElement = "0403", "unknown element";
    /// A required element is absent (or present but empty where content is required).
    MissingElement = "0404", "missing element";
    /// Elements appear in another order than the schema's sequence (read anyway).
    ElementOrder = "0405", "elements out of order";
    /// An element that may appear once appears several times, or two alternatives appear together.
    DuplicateElement = "0406", "duplicate element";
    /// A required attribute is absent.
    MissingAttribute = "0407", "missing attribute";
    /// An attribute value is not one the schema allows (bad number, bad boolean, unknown keyword).
    InvalidAttribute = "0408", "invalid attribute value";
    /// A resource with `frequency` status: the model has no frequency resources.
    FrequencyResource = "0409", "frequency resource not representable";
    /// An `other_dist` distribution: it has no parameters the tools could use.
    UnsupportedDistribution = "0410", "unsupported distribution";
    /// An observation correctness given as a confidence interval: not representable.
    ConfidenceInterval = "0411", "confidence-interval observation not representable";
    /// A condition that cannot be read as an assignment (goal, maintained condition, update).
    NotAssignable = "0412", "condition is not an assignment";
    /// A name declared with conflicting types in different places.
    ConflictingDeclaration = "0413", "conflicting declarations";
    /// A configuration setting the tools do not know (ignored).
    UnknownSetting = "0414", "unknown setting";
    /// A feature of the original format that the model does not represent (`@pre`, `read_frequency`, …).
    UnsupportedFeature = "0415", "unsupported feature";
    /// A file of the PLP directory that is not a PLP document (a glue file, …) was skipped.
    SkippedFile = "0416", "file skipped";
    /// A constant or distribution parameter whose value cannot be determined.
    MissingValue = "0417", "value cannot be determined";
    /// A configuration entry created a variable that no PLP declares.
    UndeclaredVariable = "0418", "variable created by the configuration";
    /// A file or directory cannot be read.
    Io = "0419", "file cannot be read";
    /// A system document (`<name>.plp.json`) is not JSON, not a system document, of another version, or does not describe a system.
    SystemDocument = "0420", "malformed system document";

    // ── translation: PLP05xx ────────────────────────────────────────────
    /// An expression cannot be translated (unknown name, wrong type, not constant where it must be).
    TranslateExpr = "0501", "expression cannot be translated";
    /// A number cannot be represented exactly at the system's scale, or beyond UPPAAL's 32-bit integers.
    InexactNumber = "0502", "number not representable";
    /// An observation's output has too many values to enumerate.
    ObservationDomain = "0503", "observation domain too large";
    /// The conditions of a failure mode's probability do not match those of the success probability.
    ConditionMismatch = "0504", "probability conditions do not match";
    /// A model element that the translated automata do not represent (a warning).
    NotTranslated = "0505", "element not represented in the automata";

    // ── macros, across items: PLP06xx ───────────────────────────────────
    /// A control graph in `system!` runs a PLP, or a PLP names a concurrent
    /// module, that is not in the system's `plps: […]`.
    PlpNotListed = "0601", "PLP not listed in the system";
    /// A PLP or control graph names another world (`world = …`) than the
    /// system it is listed in, or the system names no world.
    WorldMismatch = "0602", "item written against another world";

    // ── UPPAAL export: PLP08xx ──────────────────────────────────────────
    /// An UPPAAL file is not well-formed XML (or not UTF-8).
    UppaalMalformedXml = "0801", "malformed XML";
    /// An element is out of the order libutap reads, repeated where one is allowed, or a required child is missing.
    UppaalElementOrder = "0802", "element out of order";
    /// An element libutap does not know, which it skips silently (a warning).
    UppaalUnknownElement = "0803", "unknown element";
    /// An `id` attribute is used twice in the document, is blank or is not an XML name.
    UppaalDuplicateId = "0804", "duplicate or invalid id";
    /// A `source`, `target` or `init` ref does not name a location (or branchpoint) of its template.
    UppaalDanglingRef = "0805", "dangling ref";
    /// A template has no `<init>`, or more than one.
    UppaalInitial = "0806", "template without exactly one init";
    /// A `<label>` has a kind libutap ignores for its parent (or no kind).
    UppaalUnknownLabelKind = "0807", "unknown label kind";
    /// A channel is declared without `broadcast` (UPPAAL-SMC rejects it).
    UppaalNonBroadcastChannel = "0808", "non-broadcast channel";
    /// A normal location without invariant that can be left without a receive has no `exponentialrate` (SMC).
    UppaalMissingRate = "0809", "unbounded location without rate";
    /// A query formula spans several lines (libutap ends a query at a raw newline).
    UppaalMultiLineQuery = "0810", "multi-line query formula";
    /// The `<system>` element is missing or blank.
    UppaalMissingSystem = "0811", "missing system";
    /// A location or branchpoint has no `id`, or a `source`/`target`/`init` has no `ref`.
    UppaalMissingId = "0812", "missing id or ref";
    /// The network cannot be written: a node id does not resolve, or an automaton has no initial location.
    UppaalInvalidNetwork = "0813", "network cannot be exported";

    // ── execution logs: PLP09xx ─────────────────────────────────────────
    /// A log file cannot be opened or read, or its format cannot be told from its name.
    LogRead = "0901", "log cannot be read";
    /// A record is not well-formed: not JSON, a malformed CSV row, a CDR payload that does not decode.
    LogSyntax = "0902", "malformed log record";
    /// A record lacks a field, has one of the wrong type, or an impossible value (a negative or non-finite time, an unknown event or outcome, a time before the previous record's).
    LogField = "0903", "invalid log record";
    /// An MCAP file is not MCAP, is corrupt, uses a compression this build cannot read, lacks the topic, or carries another encoding or schema.
    LogMcap = "0904", "MCAP container error";
    /// A record names a PLP, parameter, variable or failure mode the system does not have.
    LogUnknownName = "0905", "log names what the system lacks";
    /// An end without a start, a second start of a running PLP, or a run still open when the log ends.
    LogPairing = "0906", "unmatched run in the log";
    /// An option of learning or monitoring is impossible (a confidence outside (0, 1), a negative prior weight, a time scale <= 0, an unknown `--by` name).
    LogOption = "0907", "invalid learning or monitoring option";
    /// Too few runs to estimate a number or fit a runtime (a warning).
    TooFewRuns = "0908", "too few runs";
    /// Learned PLPs cannot be written (`--emit xml DIR`).
    EmitFailed = "0909", "learned PLPs cannot be written";

    // ── verification: PLP07xx ──────────────────────────────────────────
    /// A query predicate reads a name the network does not define (variable, constant, clock, `automaton.location`).
    UnknownPredicateName = "0701", "unknown name in predicate";
    /// A query predicate or expression has the wrong type, or uses a construct the engine cannot evaluate.
    PredicateType = "0702", "ill-typed predicate";
    /// The query form is not answered by this engine (a symbolic query given to the statistical engine, or an unsupported form).
    UnsupportedQuery = "0703", "unsupported query form";
    /// A statistical option is impossible (ε, α, β or δ outside (0, 1), zero runs or threads).
    InvalidOption = "0704", "invalid verification option";
    /// The network cannot be simulated (an invalid network, a guard that cannot be decomposed).
    NotSimulable = "0705", "network cannot be simulated";
    /// A run aborted on a runtime error (division by zero, out-of-range assignment, bad distribution parameter).
    SimulationError = "0706", "runtime error during simulation";
    /// A run reached a time-lock: an invariant or an urgent/committed location forces leaving, but no edge can be taken.
    TimeLock = "0707", "time-lock";
    /// A run made too many discrete transitions without time advancing (Zeno behaviour or a livelock).
    ZenoRun = "0708", "Zeno run";
    /// A predicate never held, or never changed its value, in any run (the result is probably vacuous).
    VacuousPredicate = "0709", "vacuous predicate";
    /// A sequential procedure hit its run limit before deciding.
    RunLimit = "0710", "run limit reached";
    /// Every run that started a PLP ended with it in `trap_precondition`: its preconditions never held when it started.
    PreconditionsNeverHeld = "0711", "preconditions never held";
    /// The network is outside the symbolic (zone) fragment: `double` variables read by guards, invariants or updates (the exact-sampling runtime encoding), non-integer clock bounds, or 32-bit overflow of a clock constant.
    NotSymbolic = "0712", "network outside the symbolic fragment";
    /// A runtime error while exploring the zone graph (division by zero, out-of-range assignment, bad array index).
    SymbolicError = "0713", "runtime error during symbolic exploration";
}

impl fmt::Display for Code {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// How bad a diagnostic is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Severity {
    /// The input is rejected.
    Error,
    /// The input is accepted, but probably not what was meant.
    Warning,
}

/// One step of a [`ModelPath`].
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PathItem {
    /// The system as a whole.
    System,
    /// A variable declaration.
    Variable(String),
    /// A constant declaration.
    Constant(String),
    /// A resource declaration.
    Resource(String),
    /// A PLP (shared: every path into a PLP starts with its name).
    Plp(Arc<str>),
    /// A control graph.
    Graph(String),
    /// A node of a control graph.
    Node(String),
    /// A named field (`success_probability`, `preconditions`, …); fields
    /// named by a literal cost no allocation.
    Field(Cow<'static, str>),
    /// An element of a list field, counted from 0.
    Index(usize),
    /// A query, counted from 0.
    Query(usize),
}

/// Where in the model a diagnostic points: a path from the system down to a field.
///
/// ```
/// use plp_core::diagnostic::ModelPath;
/// let p = ModelPath::plp("move_to").field("failure_modes").index(1);
/// assert_eq!(p.to_string(), "plp `move_to` › failure_modes[1]");
/// ```
#[derive(Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct ModelPath(pub Vec<PathItem>);

/// A copy has room for two more items: paths are cloned to be extended
/// (`base.clone().field("when")`), and extending a copy of exact size would
/// allocate again.
impl Clone for ModelPath {
    fn clone(&self) -> ModelPath {
        let mut items = Vec::with_capacity(self.0.len() + 2);
        items.extend(self.0.iter().cloned());
        ModelPath(items)
    }
}

impl ModelPath {
    /// The empty path (the system).
    pub fn root() -> ModelPath {
        ModelPath(Vec::new())
    }
    /// A path starting at a PLP.
    pub fn plp(name: impl AsRef<str>) -> ModelPath {
        ModelPath(vec![PathItem::Plp(Arc::from(name.as_ref()))])
    }
    /// A path starting at a control graph.
    pub fn graph(name: impl Into<String>) -> ModelPath {
        ModelPath(vec![PathItem::Graph(name.into())])
    }
    /// A path starting at a variable.
    pub fn variable(name: impl Into<String>) -> ModelPath {
        ModelPath(vec![PathItem::Variable(name.into())])
    }
    /// A path starting at a constant.
    pub fn constant(name: impl Into<String>) -> ModelPath {
        ModelPath(vec![PathItem::Constant(name.into())])
    }
    /// A path starting at a query.
    pub fn query(index: usize) -> ModelPath {
        ModelPath(vec![PathItem::Query(index)])
    }
    /// This path extended by one item.
    pub fn push(mut self, item: PathItem) -> ModelPath {
        self.0.push(item);
        self
    }
    /// This path extended by a node.
    pub fn node(self, name: impl Into<String>) -> ModelPath {
        self.push(PathItem::Node(name.into()))
    }
    /// This path extended by a field.
    pub fn field(self, name: impl Into<Cow<'static, str>>) -> ModelPath {
        self.push(PathItem::Field(name.into()))
    }
    /// This path extended by a list index.
    pub fn index(self, i: usize) -> ModelPath {
        self.push(PathItem::Index(i))
    }
    /// Whether the path is empty.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}

impl fmt::Display for ModelPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.0.is_empty() {
            return f.write_str("system");
        }
        let mut first = true;
        for item in &self.0 {
            if let PathItem::Index(i) = item {
                write!(f, "[{i}]")?;
                continue;
            }
            if !first {
                f.write_str(" › ")?;
            }
            first = false;
            match item {
                PathItem::System => f.write_str("system")?,
                PathItem::Variable(n) => write!(f, "variable `{n}`")?,
                PathItem::Constant(n) => write!(f, "constant `{n}`")?,
                PathItem::Resource(n) => write!(f, "resource `{n}`")?,
                PathItem::Plp(n) => write!(f, "plp `{n}`")?,
                PathItem::Graph(n) => write!(f, "graph `{n}`")?,
                PathItem::Node(n) => write!(f, "node `{n}`")?,
                PathItem::Field(n) => f.write_str(n)?,
                PathItem::Query(i) => write!(f, "query {}", i + 1)?,
                PathItem::Index(_) => {}
            }
        }
        Ok(())
    }
}

/// A byte range inside the text of one field (an expression, a query).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct TextSpan {
    /// First byte.
    pub start: usize,
    /// One past the last byte.
    pub end: usize,
}

impl TextSpan {
    /// A span from `start` to `end`.
    pub fn new(start: usize, end: usize) -> TextSpan {
        TextSpan { start, end }
    }
    /// The 1-based column of the span's start in `text` (counted in characters).
    pub fn column(&self, text: &str) -> usize {
        text.get(..self.start.min(text.len()))
            .map_or(self.start, |prefix| prefix.chars().count())
            + 1
    }
}

/// A position in an input file.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct SourceLocation {
    /// The file, as given by the user.
    pub file: String,
    /// 1-based line.
    pub line: usize,
    /// 1-based column.
    pub column: usize,
}

impl fmt::Display for SourceLocation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}:{}", self.file, self.line, self.column)
    }
}

/// One finding of a stage.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Diagnostic {
    /// The stable code.
    pub code: Code,
    /// Error or warning.
    pub severity: Severity,
    /// What is wrong, in one sentence.
    pub message: String,
    /// The model element concerned.
    pub path: ModelPath,
    /// The offending part of the element's text, when it is an expression or query.
    pub span: Option<TextSpan>,
    /// The text the span points into, to show the offending part.
    pub text: Option<String>,
    /// Where in an input file, when the model came from one.
    pub source: Option<SourceLocation>,
    /// How to fix it.
    pub help: Option<String>,
}

impl Diagnostic {
    /// A new error.
    pub fn error(code: Code, message: impl Into<String>) -> Diagnostic {
        Diagnostic::new(code, Severity::Error, message)
    }

    /// A new warning.
    pub fn warning(code: Code, message: impl Into<String>) -> Diagnostic {
        Diagnostic::new(code, Severity::Warning, message)
    }

    fn new(code: Code, severity: Severity, message: impl Into<String>) -> Diagnostic {
        Diagnostic {
            code,
            severity,
            message: message.into(),
            path: ModelPath::root(),
            span: None,
            text: None,
            source: None,
            help: None,
        }
    }

    /// Points the diagnostic at a model element.
    pub fn at(mut self, path: ModelPath) -> Diagnostic {
        self.path = path;
        self
    }

    /// Points the diagnostic at a part of a text.
    pub fn in_text(mut self, text: impl Into<String>, span: TextSpan) -> Diagnostic {
        self.text = Some(text.into());
        self.span = Some(span);
        self
    }

    /// Adds a hint.
    pub fn with_help(mut self, help: impl Into<String>) -> Diagnostic {
        self.help = Some(help.into());
        self
    }

    /// Places the diagnostic in a file.
    pub fn in_file(mut self, source: SourceLocation) -> Diagnostic {
        self.source = Some(source);
        self
    }

    /// Whether this is an error.
    pub fn is_error(&self) -> bool {
        self.severity == Severity::Error
    }

    /// The 1-based column of the span in its text, when both are known.
    pub fn column(&self) -> Option<usize> {
        Some(self.span?.column(self.text.as_deref()?))
    }
}

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let kind = match self.severity {
            Severity::Error => "error",
            Severity::Warning => "warning",
        };
        write!(f, "{kind}[{}]: {}", self.code, self.message)?;
        match (&self.source, self.path.is_empty()) {
            (Some(src), true) => write!(f, "\n  --> {src}")?,
            (Some(src), false) => write!(f, "\n  --> {src} ({})", self.path)?,
            (None, false) => write!(f, "\n  --> {}", self.path)?,
            (None, true) => {}
        }
        if let (Some(text), Some(span)) = (&self.text, self.span) {
            let col = span.column(text);
            let width = text
                .get(span.start.min(text.len())..span.end.min(text.len()))
                .map_or(1, |s| s.chars().count().max(1));
            write!(
                f,
                "\n   | {text}\n   | {}{}",
                " ".repeat(col - 1),
                "^".repeat(width)
            )?;
        }
        if let Some(help) = &self.help {
            write!(f, "\n  = help: {help}")?;
        }
        Ok(())
    }
}

impl std::error::Error for Diagnostic {}

/// A collection of diagnostics, in the order they were found.
///
/// ```
/// use plp_core::diagnostic::{Code, Diagnostic, Diagnostics};
/// let mut all = Diagnostics::new();
/// all.push(Diagnostic::warning(Code::UnreachableNode, "node `n3` is never reached"));
/// assert!(!all.has_errors());
/// all.push(Diagnostic::error(Code::UnknownPlp, "no PLP named `opn_door`"));
/// assert!(all.has_errors());
/// assert_eq!(all.len(), 2);
/// ```
///
/// A collection can also count warnings it does not hold
/// ([`Diagnostics::keep_per_code`]): they are counted wherever warnings
/// are, in its display among them.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Diagnostics(
    pub Vec<Diagnostic>,
    /// Warnings counted but not held.
    #[serde(default)]
    OmittedWarnings,
);

impl Diagnostics {
    /// No diagnostics.
    pub fn new() -> Diagnostics {
        Diagnostics(Vec::new(), OmittedWarnings::new())
    }
    /// Adds one.
    pub fn push(&mut self, d: Diagnostic) {
        self.0.push(d);
    }
    /// Adds all of another collection (the diagnostics; to keep another
    /// collection's count of warnings it does not hold, use
    /// [`Diagnostics::append`]).
    pub fn extend(&mut self, other: impl IntoIterator<Item = Diagnostic>) {
        self.0.extend(other);
    }
    /// Adds another collection: its diagnostics and the warnings it counts
    /// without holding them.
    pub fn append(&mut self, other: Diagnostics) {
        let Diagnostics(items, omitted) = other;
        self.0.extend(items);
        self.1.merge(&omitted);
    }
    /// Whether any is an error.
    pub fn has_errors(&self) -> bool {
        self.0.iter().any(Diagnostic::is_error)
    }
    /// The errors.
    pub fn errors(&self) -> impl Iterator<Item = &Diagnostic> {
        self.0.iter().filter(|d| d.is_error())
    }
    /// The warnings.
    pub fn warnings(&self) -> impl Iterator<Item = &Diagnostic> {
        self.0.iter().filter(|d| !d.is_error())
    }
    /// How many there are (held; see [`Diagnostics::omitted`] for the
    /// warnings counted without being held).
    pub fn len(&self) -> usize {
        self.0.len()
    }
    /// The warnings counted but not held, per code.
    pub fn omitted(&self) -> &OmittedWarnings {
        &self.1
    }
    /// Counts warnings as left out, without holding them.
    pub fn count_omitted(&mut self, omitted: &OmittedWarnings) {
        self.1.merge(omitted);
    }
    /// How many warnings there were: held, and counted without being held.
    pub fn warning_count(&self) -> usize {
        self.warnings().count() + self.1.total()
    }
    /// Whether there are none (held or counted).
    pub fn is_empty(&self) -> bool {
        self.0.is_empty() && self.1.is_empty()
    }
    /// Iterates over them.
    pub fn iter(&self) -> std::slice::Iter<'_, Diagnostic> {
        self.0.iter()
    }
    /// Whether one with this code is present.
    pub fn contains(&self, code: Code) -> bool {
        self.0.iter().any(|d| d.code == code)
    }
    /// `Err(self)` when there are errors, else `Ok(value)`.
    pub fn into_result<T>(self, value: T) -> Result<T, Diagnostics> {
        if self.has_errors() {
            Err(self)
        } else {
            Ok(value)
        }
    }
}

impl From<Diagnostic> for Diagnostics {
    fn from(d: Diagnostic) -> Self {
        Diagnostics(vec![d], OmittedWarnings::new())
    }
}

impl IntoIterator for Diagnostics {
    type Item = Diagnostic;
    type IntoIter = std::vec::IntoIter<Diagnostic>;
    fn into_iter(self) -> Self::IntoIter {
        self.0.into_iter()
    }
}

impl<'a> IntoIterator for &'a Diagnostics {
    type Item = &'a Diagnostic;
    type IntoIter = std::slice::Iter<'a, Diagnostic>;
    fn into_iter(self) -> Self::IntoIter {
        self.0.iter()
    }
}

impl FromIterator<Diagnostic> for Diagnostics {
    fn from_iter<I: IntoIterator<Item = Diagnostic>>(iter: I) -> Self {
        Diagnostics(iter.into_iter().collect(), OmittedWarnings::new())
    }
}

impl fmt::Display for Diagnostics {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        // Every one of them: nothing is folded.
        self.folded(usize::MAX).fmt(f)
    }
}

impl std::error::Error for Diagnostics {}

impl Diagnostics {
    /// Displays every error, but at most `per_code` warnings of each code:
    /// the rest of a code's warnings are folded into one line that counts
    /// them (a system of 90,000 generated PLPs can give 90,000 copies of one
    /// warning). The closing count line counts all of them.
    ///
    /// ```
    /// use plp_core::diagnostic::{Code, Diagnostic, Diagnostics};
    /// let ds: Diagnostics = (0..10)
    ///     .map(|i| Diagnostic::warning(Code::UnknownName, format!("`x{i}` is unknown")))
    ///     .collect();
    /// let text = ds.folded(2).to_string();
    /// assert!(text.contains("`x0`") && text.contains("`x1`") && !text.contains("`x2`"));
    /// assert!(text.contains("8 more PLP0002 warnings"));
    /// assert!(text.ends_with("0 error(s), 10 warning(s)"));
    /// ```
    pub fn folded(&self, per_code: usize) -> Folded<'_> {
        Folded {
            all: self,
            per_code,
        }
    }

    /// Keeps every error and the first `per_code` warnings of each code,
    /// in order, and counts the rest as omitted ([`Diagnostics::omitted`]):
    /// the display shows the same, the memory is given back.
    ///
    /// ```
    /// use plp_core::diagnostic::{Code, Diagnostic, Diagnostics};
    /// let all: Diagnostics = (0..10)
    ///     .map(|i| Diagnostic::warning(Code::UnknownName, format!("`x{i}` is unknown")))
    ///     .chain([Diagnostic::error(Code::UnknownPlp, "no PLP named `go`")])
    ///     .collect();
    /// let mut kept = all.clone();
    /// kept.keep_per_code(3);
    /// assert_eq!(kept.len(), 4);
    /// assert_eq!(kept.omitted().count(Code::UnknownName), 7);
    /// assert_eq!(kept.warning_count(), 10);
    /// assert_eq!(kept.folded(3).to_string(), all.folded(3).to_string());
    /// ```
    pub fn keep_per_code(&mut self, per_code: usize) {
        let mut kept: HashMap<Code, usize> = HashMap::new();
        let mut omitted = OmittedWarnings::new();
        self.0.retain(|d| {
            if d.is_error() {
                return true;
            }
            let n = kept.entry(d.code).or_insert(0);
            if *n < per_code {
                *n += 1;
                true
            } else {
                omitted.add(d.code, 1);
                false
            }
        });
        if !omitted.is_empty() {
            self.0.shrink_to_fit();
            self.1.merge(&omitted);
        }
    }
}

/// How many warnings of each code were left out of a collection of
/// diagnostics ([`Diagnostics::keep_per_code`], or a loader told to keep
/// only the first few of each code), with the codes in the order they
/// were first left out.
///
/// ```
/// use plp_core::diagnostic::{Code, OmittedWarnings};
/// let mut o = OmittedWarnings::new();
/// o.add(Code::UnknownName, 5);
/// o.add(Code::TypeMismatch, 1);
/// o.add(Code::UnknownName, 2);
/// assert_eq!(o.count(Code::UnknownName), 7);
/// assert_eq!(o.total(), 8);
/// ```
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct OmittedWarnings(Vec<(Code, usize)>);

impl OmittedWarnings {
    /// None left out.
    pub fn new() -> OmittedWarnings {
        OmittedWarnings(Vec::new())
    }
    /// Counts `n` more warnings of `code` as left out.
    pub fn add(&mut self, code: Code, n: usize) {
        if n == 0 {
            return;
        }
        match self.0.iter_mut().find(|(c, _)| *c == code) {
            Some((_, k)) => *k += n,
            None => self.0.push((code, n)),
        }
    }
    /// Adds the counts of another.
    pub fn merge(&mut self, other: &OmittedWarnings) {
        for &(code, n) in &other.0 {
            self.add(code, n);
        }
    }
    /// How many warnings of `code` were left out.
    pub fn count(&self, code: Code) -> usize {
        self.0
            .iter()
            .find(|(c, _)| *c == code)
            .map_or(0, |(_, n)| *n)
    }
    /// How many warnings were left out in all.
    pub fn total(&self) -> usize {
        self.0.iter().map(|(_, n)| n).sum()
    }
    /// Whether none was left out.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
    /// Each code with its count, in the order the codes were first left out.
    pub fn iter(&self) -> impl Iterator<Item = (Code, usize)> + '_ {
        self.0.iter().copied()
    }
}

/// [`Diagnostics::folded`]: the display with repeated warnings counted.
#[derive(Debug, Clone, Copy)]
pub struct Folded<'a> {
    all: &'a Diagnostics,
    per_code: usize,
}

impl fmt::Display for Folded<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut shown: HashMap<Code, usize> = HashMap::new();
        // Warnings not shown, per code, in the order they were first left
        // out; then those the collection counts without holding them.
        let mut folded = OmittedWarnings::new();
        let mut first = true;
        for d in &self.all.0 {
            if !d.is_error() {
                let n = shown.entry(d.code).or_insert(0);
                *n += 1;
                if *n > self.per_code {
                    folded.add(d.code, 1);
                    continue;
                }
            }
            if !first {
                f.write_str("\n\n")?;
            }
            first = false;
            write!(f, "{d}")?;
        }
        folded.merge(&self.all.1);
        for (code, k) in folded.iter() {
            if !first {
                f.write_str("\n\n")?;
            }
            first = false;
            write!(
                f,
                "warning[{code}]: {k} more {code} warnings like the ones above are not shown \
                 (pass --all-warnings to list them)"
            )?;
        }
        let errors = self.all.errors().count();
        let warnings = self.all.warning_count();
        if !first {
            write!(f, "\n\n{errors} error(s), {warnings} warning(s)")?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kept_warnings_display_as_all_of_them() {
        // Errors between warnings of several codes, codes first folded in
        // another order than they first appear.
        let w = |code, i: usize| Diagnostic::warning(code, format!("w{i}"));
        let mut all = Diagnostics::new();
        for i in 0..12 {
            all.push(w(Code::UnknownName, i));
            if i % 4 == 0 {
                all.push(Diagnostic::error(Code::UnknownPlp, format!("e{i}")));
            }
            if i > 6 {
                all.push(w(Code::TypeMismatch, i));
            }
        }
        all.push(w(Code::SkippedFile, 99));
        for k in [0, 1, 2, 3, 5, 100] {
            let mut kept = all.clone();
            kept.keep_per_code(k);
            assert_eq!(kept.errors().count(), 3);
            assert_eq!(kept.warning_count(), all.warning_count());
            assert_eq!(kept.to_string().matches("error[").count(), 3);
            assert_eq!(
                kept.folded(k).to_string(),
                all.folded(k).to_string(),
                "k = {k}"
            );
            // Cutting again keeps the count.
            let mut again = kept.clone();
            again.keep_per_code(k);
            assert_eq!(again, kept);
            // Appended to another collection, the count goes along.
            let mut other = Diagnostics::from(Diagnostic::error(Code::UnknownPlp, "first"));
            other.append(kept.clone());
            assert_eq!(other.warning_count(), all.warning_count());
        }
        let mut none = all.clone();
        none.keep_per_code(0);
        assert!(none.warnings().next().is_none() && !none.is_empty());
        assert!(
            none.folded(3)
                .to_string()
                .ends_with("3 error(s), 18 warning(s)")
        );
    }

    #[test]
    fn a_cloned_path_extends_in_place_and_equals_the_original() {
        let base = ModelPath::plp("move").field("failure_modes");
        let copy = base.clone();
        assert_eq!(copy, base);
        assert!(copy.0.capacity() >= base.0.len() + 2);
        let before = copy.0.as_ptr();
        let extended = copy.index(0).field("effects");
        assert_eq!(
            extended.0.as_ptr(),
            before,
            "extending the copy reallocated"
        );
        assert_eq!(
            extended.to_string(),
            "plp `move` › failure_modes[0] › effects"
        );
        // A field named at run time is kept as written.
        let named = ModelPath::root().field(format!("failure_modes[{}].effects", 2));
        assert_eq!(named.to_string(), "failure_modes[2].effects");
    }

    #[test]
    fn codes_are_unique_and_well_formed() {
        let mut seen = std::collections::HashSet::new();
        for c in Code::ALL {
            let s = c.as_str();
            assert!(seen.insert(s), "duplicate code {s}");
            assert_eq!(s.len(), 7);
            assert!(s.starts_with("PLP") && s[3..].bytes().all(|b| b.is_ascii_digit()));
            assert_eq!(Code::from_code_str(s), Some(*c));
        }
    }

    #[test]
    fn display_shows_caret_under_span() {
        let d = Diagnostic::error(Code::UnknownName, "unknown variable `dor_open`")
            .at(ModelPath::plp("open_door").field("preconditions").index(0))
            .in_text("at_door && !dor_open", TextSpan::new(12, 20))
            .with_help("did you mean `door_open`?");
        let text = d.to_string();
        assert!(
            text.contains("plp `open_door` › preconditions[0]"),
            "{text}"
        );
        assert!(
            text.contains("   | at_door && !dor_open\n   |             ^^^^^^^^"),
            "{text}"
        );
        assert_eq!(d.column(), Some(13));
    }
}
