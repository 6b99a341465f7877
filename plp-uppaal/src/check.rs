//! A structural checker for UPPAAL XML models — ours or anyone's.
//!
//! libutap is lenient where mistakes hide (`uppaal-format.md` §0): it skips
//! unknown elements and label kinds silently, reads children in a fixed order
//! and drops what comes out of order. This checker reports what libutap
//! would silently lose or later reject, each finding a [`Diagnostic`] with a
//! `PLP08xx` code and the line and column in the file:
//!
//! | code | rule |
//! |---|---|
//! | `PLP0801` | the file is well-formed XML (one root, matching tags, known entities, UTF-8) |
//! | `PLP0802` | children come in the order of §1.2's table (`nta`, `template`, `location`, `transition`, `queries`, `query`), each at most as often as allowed; required children (`system`, template `name`, `source`, `target`) are present |
//! | `PLP0803` | (warning) an element libutap does not know, which it skips |
//! | `PLP0804` | `id` attributes are unique across the document and are XML names |
//! | `PLP0805` | every `init`/`source`/`target` ref resolves within its template (`init` to a location) |
//! | `PLP0806` | every template has exactly one `<init>` |
//! | `PLP0807` | every `<label>` kind is one libutap knows for its parent |
//! | `PLP0808` | (SMC) every channel declared (globally, in a template, in `system`) is `broadcast` |
//! | `PLP0809` | (SMC) a normal location with neither invariant nor urgent/committed mark, left by some transition that does not receive (`c?`), has an `exponentialrate` |
//! | `PLP0810` | every query formula is one line (a trailing newline, as the GUI writes, is fine; so is a `\` continuation) |
//! | `PLP0811` | `<system>` is present and not blank |
//! | `PLP0812` | locations and branchpoints have an `id`; `init`, `source` and `target` have a `ref` |
//!
//! The SMC rules (`PLP0808`, `PLP0809`) hold for every file this crate writes;
//! symbolic models in the wild break them legitimately (binary channels).
//! [`SmcRules`] chooses whether they apply: always (the default, our
//! exporter's contract), never, or as libutap does — only when some query is
//! statistical (`Pr`, `E[…]`, `simulate`).
//!
//! The checker streams ([`check_reader`]): it keeps per template only ids and
//! a few flags, so it checks a 500 MB file in bounded memory beyond the ids.
//!
//! ```
//! use plp_uppaal::{check_document, CheckOptions, SmcRules, check_document_with};
//! use plp_core::Code;
//! let xml = r#"<nta><declaration>chan c;</declaration><template><name>P</name>
//!   <location id="id0"><name>A</name></location><init ref="id0"/></template>
//!   <system>system P;</system></nta>"#;
//! let d = check_document(xml);
//! assert!(d.contains(Code::UppaalNonBroadcastChannel));
//! let relaxed = CheckOptions { smc: SmcRules::Never, ..CheckOptions::default() };
//! assert!(check_document_with(xml, &relaxed).is_empty());
//! ```

use std::collections::{HashMap, HashSet};
use std::fs;
use std::io::{self, BufRead, BufReader};
use std::path::Path;

use plp_core::diagnostic::{Code, Diagnostic, Diagnostics, SourceLocation};
use quick_xml::events::{BytesStart, Event};
use quick_xml::{Reader, XmlVersion};

/// When the UPPAAL-SMC-only rules (`PLP0808` broadcast channels, `PLP0809`
/// exponential rates) apply.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SmcRules {
    /// Always (every file `plp-uppaal` writes is meant for SMC).
    #[default]
    Always,
    /// Never (symbolic models with binary channels).
    Never,
    /// When some query formula is statistical, as libutap decides.
    Auto,
}

/// Options of the checker.
///
/// ```
/// use plp_uppaal::{CheckOptions, SmcRules};
/// let o = CheckOptions { smc: SmcRules::Auto, file: Some("model.xml".into()) };
/// assert_eq!(CheckOptions::default().smc, SmcRules::Always);
/// # let _ = o;
/// ```
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct CheckOptions {
    /// Whether the SMC-only rules apply.
    pub smc: SmcRules,
    /// The file name written into each diagnostic's location (`<input>` if none).
    pub file: Option<String>,
}

/// Checks a document held in memory with the default options.
///
/// ```
/// use plp_core::Code;
/// let bad = r#"<nta><template><name>P</name><location id="id0"/><init ref="id9"/></template><system>system P;</system></nta>"#;
/// let d = plp_uppaal::check_document(bad);
/// assert!(d.contains(Code::UppaalDanglingRef));
/// assert_eq!(d.iter().next().and_then(|d| d.source.as_ref()).map(|s| s.line), Some(1));
/// ```
pub fn check_document(xml: &str) -> Diagnostics {
    check_document_with(xml, &CheckOptions::default())
}

/// Checks a document held in memory.
pub fn check_document_with(xml: &str, options: &CheckOptions) -> Diagnostics {
    check_reader(xml.as_bytes(), options)
}

/// Checks a file, streaming it.
///
/// ```no_run
/// use plp_uppaal::{CheckOptions, check_file};
/// let d = check_file("model.xml", &CheckOptions::default())?;
/// println!("{d}");
/// # Ok::<(), std::io::Error>(())
/// ```
pub fn check_file(path: impl AsRef<Path>, options: &CheckOptions) -> io::Result<Diagnostics> {
    let path = path.as_ref();
    let file = fs::File::open(path)?;
    let mut options = options.clone();
    if options.file.is_none() {
        options.file = Some(path.display().to_string());
    }
    Ok(check_reader(
        BufReader::with_capacity(1 << 16, file),
        &options,
    ))
}

/// Checks a document read from `input`, streaming.
pub fn check_reader<R: BufRead>(input: R, options: &CheckOptions) -> Diagnostics {
    let mut reader = Reader::from_reader(Counting::new(input));
    reader.config_mut().enable_all_checks(true);
    let mut st = State::new(options);
    let mut buf = Vec::with_capacity(4096);
    loop {
        let at = reader.get_ref().here();
        buf.clear();
        match reader.read_event_into(&mut buf) {
            Err(e) => {
                let at = reader.get_ref().here();
                st.push(
                    at,
                    Diagnostic::error(
                        Code::UppaalMalformedXml,
                        format!("not well-formed XML: {e}"),
                    ),
                );
                st.aborted = true;
                break;
            }
            Ok(Event::Eof) => break,
            Ok(ev) => st.event(ev, at),
        }
    }
    st.finish()
}

/// A [`BufRead`] that counts the lines of what has been consumed.
struct Counting<R> {
    inner: R,
    line: usize,
    column: usize,
}

impl<R: BufRead> Counting<R> {
    fn new(inner: R) -> Counting<R> {
        Counting {
            inner,
            line: 1,
            column: 1,
        }
    }
    fn here(&self) -> Pos {
        Pos {
            line: self.line,
            column: self.column,
        }
    }
}

impl<R: BufRead> io::Read for Counting<R> {
    fn read(&mut self, out: &mut [u8]) -> io::Result<usize> {
        let n = {
            let avail = self.fill_buf()?;
            let n = avail.len().min(out.len());
            out[..n].copy_from_slice(&avail[..n]);
            n
        };
        self.consume(n);
        Ok(n)
    }
}

impl<R: BufRead> BufRead for Counting<R> {
    fn fill_buf(&mut self) -> io::Result<&[u8]> {
        self.inner.fill_buf()
    }
    fn consume(&mut self, amt: usize) {
        if let Ok(avail) = self.inner.fill_buf() {
            for &b in &avail[..amt.min(avail.len())] {
                if b == b'\n' {
                    self.line += 1;
                    self.column = 1;
                } else if b & 0xC0 != 0x80 {
                    // count characters, not UTF-8 continuation bytes
                    self.column += 1;
                }
            }
        }
        self.inner.consume(amt);
    }
}

/// A line and column in the file (1-based).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Default)]
struct Pos {
    line: usize,
    column: usize,
}

impl Pos {
    /// The position `text[..offset]` further on.
    fn advance(self, text: &str, offset: usize) -> Pos {
        let mut p = self;
        for c in text.get(..offset).unwrap_or(text).chars() {
            if c == '\n' {
                p.line += 1;
                p.column = 1;
            } else {
                p.column += 1;
            }
        }
        p
    }
}

/// The containers whose children are checked, with their order (§1.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    Root,
    Nta,
    Template,
    Location,
    Transition,
    Queries,
    Query,
    /// An element whose text we read (declaration, name, label, formula, …).
    Text,
    /// An element whose content is not checked (lsc, result, empty elements).
    Opaque,
}

/// `(child, max)`: the order of children; `max` 1 = at most once.
type Order = &'static [(&'static str, usize)];

const NTA: Order = &[
    ("imports", 1),
    ("declaration", 1),
    ("template", usize::MAX),
    ("lsc", usize::MAX),
    ("instantiation", 1),
    ("system", 1),
    ("queries", 1),
];
const TEMPLATE: Order = &[
    ("name", 1),
    ("parameter", 1),
    ("declaration", 1),
    ("location", usize::MAX),
    ("branchpoint", usize::MAX),
    ("init", usize::MAX), // exactly one: PLP0806
    ("transition", usize::MAX),
];
const LOCATION: Order = &[
    ("name", 1),
    ("label", usize::MAX),
    ("urgent", 1),
    ("committed", 1),
];
const TRANSITION: Order = &[
    ("source", 1),
    ("target", 1),
    ("label", usize::MAX),
    ("nail", usize::MAX),
];
const QUERIES: Order = &[("option", usize::MAX), ("query", usize::MAX)];
const QUERY: Order = &[
    ("formula", 1),
    ("comment", 1),
    ("option", usize::MAX),
    ("expect", 1),
    ("result", usize::MAX),
];

const LOCATION_LABELS: &[&str] = &[
    "invariant",
    "exponentialrate",
    "comments",
    "testcodeEnter",
    "testcodeExit",
];
const TRANSITION_LABELS: &[&str] = &[
    "select",
    "guard",
    "synchronisation",
    "assignment",
    "probability",
    "comments",
    "testcode",
];

fn order_of(kind: Kind) -> Order {
    match kind {
        Kind::Nta => NTA,
        Kind::Template => TEMPLATE,
        Kind::Location => LOCATION,
        Kind::Transition => TRANSITION,
        Kind::Queries => QUERIES,
        Kind::Query => QUERY,
        Kind::Root | Kind::Text | Kind::Opaque => &[],
    }
}

/// The kind of a known child.
fn child_kind(parent: Kind, name: &str) -> Kind {
    match (parent, name) {
        (Kind::Nta, "template") => Kind::Template,
        (Kind::Nta, "queries") => Kind::Queries,
        (Kind::Nta, "lsc") => Kind::Opaque,
        (Kind::Template, "location") => Kind::Location,
        (Kind::Template, "transition") => Kind::Transition,
        (Kind::Queries, "query") => Kind::Query,
        (
            _,
            "declaration" | "name" | "parameter" | "label" | "formula" | "comment" | "system"
            | "instantiation" | "imports",
        ) => Kind::Text,
        _ => Kind::Opaque,
    }
}

struct Frame {
    name: String,
    kind: Kind,
    at: Pos,
    /// Index into the order of the last child slot used, and how often.
    slot: usize,
    count: usize,
    seen: Vec<bool>,
    /// Text content (only for `Kind::Text`), and where it starts.
    text: String,
    text_at: Option<Pos>,
    /// `label` kind, when this is a label.
    label_kind: Option<String>,
}

impl Frame {
    fn new(name: &str, kind: Kind, at: Pos) -> Frame {
        Frame {
            name: name.to_owned(),
            kind,
            at,
            slot: 0,
            count: 0,
            seen: vec![false; order_of(kind).len()],
            text: String::new(),
            text_at: None,
            label_kind: None,
        }
    }
}

#[derive(Default)]
struct LocInfo {
    at: Pos,
    id: Option<String>,
    has_invariant: bool,
    has_rate: bool,
    urgent_or_committed: bool,
}

#[derive(Default)]
struct TransInfo {
    at: Pos,
    source: Option<(String, Pos)>,
    target: Option<(String, Pos)>,
    receives: bool,
}

#[derive(Default)]
struct TemplateInfo {
    name: String,
    locations: HashMap<String, usize>,
    loc_flags: Vec<LocInfo>,
    branchpoints: HashSet<String>,
    inits: Vec<(Option<String>, Pos)>,
    transitions: Vec<TransInfo>,
}

struct State {
    smc: SmcRules,
    file: String,
    out: Vec<(Pos, Diagnostic)>,
    /// SMC-rule findings, kept until the queries tell whether they apply.
    smc_out: Vec<(Pos, Diagnostic)>,
    saw_smc_query: bool,
    stack: Vec<Frame>,
    ids: HashMap<String, Pos>,
    template: Option<TemplateInfo>,
    location: Option<LocInfo>,
    transition: Option<TransInfo>,
    root_seen: bool,
    aborted: bool,
}

impl State {
    fn new(options: &CheckOptions) -> State {
        State {
            smc: options.smc,
            file: options.file.clone().unwrap_or_else(|| "<input>".to_owned()),
            out: Vec::new(),
            smc_out: Vec::new(),
            saw_smc_query: false,
            stack: vec![Frame::new("", Kind::Root, Pos::default())],
            ids: HashMap::new(),
            template: None,
            location: None,
            transition: None,
            root_seen: false,
            aborted: false,
        }
    }

    fn push(&mut self, at: Pos, d: Diagnostic) {
        self.out.push((at, d));
    }

    fn push_smc(&mut self, at: Pos, d: Diagnostic) {
        match self.smc {
            SmcRules::Always => self.out.push((at, d)),
            SmcRules::Never => {}
            SmcRules::Auto => self.smc_out.push((at, d)),
        }
    }

    fn event(&mut self, ev: Event<'_>, at: Pos) {
        match ev {
            Event::Start(e) => self.open(&e, at, false),
            Event::Empty(e) => self.open(&e, at, true),
            Event::End(_) => self.close(at),
            Event::Text(t) => self.text(&t.xml10_content(), at),
            Event::CData(t) => {
                let s: &str = &t;
                self.text(s, at);
            }
            Event::GeneralRef(r) => {
                let resolved = match r.resolve_char_ref() {
                    Ok(Some(c)) => Some(c.to_string()),
                    Ok(None) => match &*r.xml10_content() {
                        "lt" => Some("<".into()),
                        "gt" => Some(">".into()),
                        "amp" => Some("&".into()),
                        "apos" => Some("'".into()),
                        "quot" => Some("\"".into()),
                        _ => None,
                    },
                    Err(_) => None,
                };
                match resolved {
                    Some(s) => self.text(&s, at),
                    None => self.push(
                        at,
                        Diagnostic::error(
                            Code::UppaalMalformedXml,
                            format!("unknown entity `&{};`", r.xml10_content()),
                        ),
                    ),
                }
            }
            Event::Decl(_) | Event::PI(_) | Event::Comment(_) | Event::DocType(_) | Event::Eof => {}
        }
    }

    fn text(&mut self, s: &str, at: Pos) {
        let Some(top) = self.stack.last_mut() else {
            return;
        };
        match top.kind {
            Kind::Text => {
                if top.text_at.is_none() {
                    top.text_at = Some(at);
                }
                top.text.push_str(s);
            }
            Kind::Root if !s.trim().is_empty() => {
                self.push(
                    at,
                    Diagnostic::error(Code::UppaalMalformedXml, "text outside the root element"),
                );
            }
            _ => {}
        }
    }

    /// Opens element `e` at `at`: checks its attributes, id and place, notes
    /// what it means, and pushes its frame (closed at once if `empty`).
    fn open(&mut self, e: &BytesStart<'_>, at: Pos, empty: bool) {
        let name = e.name().as_ref().to_owned();
        let attrs = self.attributes(e, &name, at);
        if let Some(id) = attr(&attrs, "id") {
            self.id(&id, &name, at);
        }
        let parent = self.stack.last().map_or(Kind::Root, |f| f.kind);
        let kind = match parent {
            Kind::Root => self.root_kind(&name, at),
            Kind::Text | Kind::Opaque => Kind::Opaque,
            p => self.order(p, &name, at),
        };
        self.note_meaning(parent, kind, &name, &attrs, at);
        let mut frame = Frame::new(&name, kind, at);
        if name == "label" {
            frame.label_kind = Some(attr(&attrs, "kind").unwrap_or_default());
        }
        self.stack.push(frame);
        if empty {
            self.close(at);
        }
    }

    /// The attributes of element `e` (named `name`), normalised; malformed
    /// ones are reported and left out.
    fn attributes(&mut self, e: &BytesStart<'_>, name: &str, at: Pos) -> Vec<(String, String)> {
        let mut attrs: Vec<(String, String)> = Vec::new();
        for a in e.attributes() {
            match a {
                Ok(a) => {
                    let key = a.key.as_ref().to_owned();
                    match a.normalized_value(XmlVersion::Implicit1_0) {
                        Ok(v) => attrs.push((key, v.into_owned())),
                        Err(err) => self.push(
                            at,
                            Diagnostic::error(
                                Code::UppaalMalformedXml,
                                format!("attribute `{key}` of <{name}>: {err}"),
                            ),
                        ),
                    }
                }
                Err(err) => self.push(
                    at,
                    Diagnostic::error(
                        Code::UppaalMalformedXml,
                        format!("attributes of <{name}>: {err}"),
                    ),
                ),
            }
        }
        attrs
    }

    /// The kind of a root element named `name`: `<nta>` (or `<project>`);
    /// a second root or another name is reported and opaque.
    fn root_kind(&mut self, name: &str, at: Pos) -> Kind {
        if self.root_seen {
            self.push(
                at,
                Diagnostic::error(
                    Code::UppaalMalformedXml,
                    format!("a second root element <{name}>"),
                ),
            );
            return Kind::Opaque;
        }
        self.root_seen = true;
        if name == "nta" || name == "project" {
            Kind::Nta
        } else {
            self.push(
                at,
                Diagnostic::error(
                    Code::UppaalElementOrder,
                    format!("the root element is <{name}>, not <nta>"),
                ),
            );
            Kind::Opaque
        }
    }

    /// Notes what element `name` (of `kind`, in `parent`) means: a template,
    /// location, branchpoint, initial location, transition, or their parts;
    /// a missing `id` or `ref` is reported.
    fn note_meaning(
        &mut self,
        parent: Kind,
        kind: Kind,
        name: &str,
        attrs: &[(String, String)],
        at: Pos,
    ) {
        match (parent, name) {
            (Kind::Nta, "template") if kind == Kind::Template => {
                self.template = Some(TemplateInfo::default());
            }
            (Kind::Template, "location") => {
                let id = attr(attrs, "id");
                if id.as_deref().is_none_or(|s| s.trim().is_empty()) {
                    self.push(
                        at,
                        Diagnostic::error(Code::UppaalMissingId, "a location without `id`"),
                    );
                }
                self.location = Some(LocInfo {
                    at,
                    id,
                    ..LocInfo::default()
                });
            }
            (Kind::Template, "branchpoint") => match attr(attrs, "id") {
                Some(id) if !id.trim().is_empty() => {
                    if let Some(t) = self.template.as_mut() {
                        t.branchpoints.insert(id);
                    }
                }
                _ => self.push(
                    at,
                    Diagnostic::error(Code::UppaalMissingId, "a branchpoint without `id`"),
                ),
            },
            (Kind::Template, "init") => {
                let r = attr(attrs, "ref");
                if r.is_none() {
                    self.push(
                        at,
                        Diagnostic::error(Code::UppaalMissingId, "<init> without `ref`"),
                    );
                }
                if let Some(t) = self.template.as_mut() {
                    t.inits.push((r, at));
                }
            }
            (Kind::Template, "transition") => {
                self.transition = Some(TransInfo {
                    at,
                    ..TransInfo::default()
                });
            }
            (Kind::Location, "urgent" | "committed") => {
                if let Some(l) = self.location.as_mut() {
                    l.urgent_or_committed = true;
                }
            }
            (Kind::Transition, "source" | "target") => match attr(attrs, "ref") {
                None => self.push(
                    at,
                    Diagnostic::error(Code::UppaalMissingId, format!("<{name}> without `ref`")),
                ),
                Some(r) => {
                    if let Some(t) = self.transition.as_mut() {
                        if name == "source" {
                            t.source = Some((r, at));
                        } else {
                            t.target = Some((r, at));
                        }
                    }
                }
            },
            _ => {}
        }
    }

    fn id(&mut self, id: &str, element: &str, at: Pos) {
        let valid = id
            .chars()
            .next()
            .is_some_and(|c| c.is_alphabetic() || c == '_' || c == ':')
            && id
                .chars()
                .all(|c| c.is_alphanumeric() || matches!(c, '_' | ':' | '-' | '.'));
        if !valid {
            self.push(
                at,
                Diagnostic::error(
                    Code::UppaalDuplicateId,
                    format!("id `{id}` of <{element}> is not an XML name"),
                )
                .with_help("ids must start with a letter or `_`; UPPAAL writes id0, id1, …"),
            );
        }
        if let Some(first) = self.ids.get(id) {
            let first = *first;
            self.push(
                at,
                Diagnostic::error(
                    Code::UppaalDuplicateId,
                    format!(
                        "id `{id}` of <{element}> is already used on line {}",
                        first.line
                    ),
                )
                .with_help("ids must be unique across the whole document"),
            );
        } else {
            self.ids.insert(id.to_owned(), at);
        }
    }

    /// Checks `name`'s place among its parent's children; returns its kind.
    fn order(&mut self, parent: Kind, name: &str, at: Pos) -> Kind {
        let order = order_of(parent);
        let Some(top) = self.stack.last_mut() else {
            return Kind::Opaque;
        };
        let parent_name = top.name.clone();
        let Some(j) = order.iter().position(|(n, _)| *n == name) else {
            let d = Diagnostic::warning(
                Code::UppaalUnknownElement,
                format!("<{name}> is not a child libutap reads in <{parent_name}>; it is skipped"),
            );
            self.push(at, d);
            return Kind::Opaque;
        };
        let mut problem = None;
        if top.count > 0 && j < top.slot {
            let after = order[top.slot].0;
            problem = Some(format!(
                "<{name}> comes after <{after}> in <{parent_name}>; libutap reads {}",
                order
                    .iter()
                    .map(|(n, _)| format!("<{n}>"))
                    .collect::<Vec<_>>()
                    .join(", ")
            ));
        } else if j == top.slot && top.count > 0 {
            top.count += 1;
            if top.count > order[j].1 {
                problem = Some(format!("<{parent_name}> has more than one <{name}>"));
            }
        } else {
            top.slot = j;
            top.count = 1;
        }
        if let Some(s) = top.seen.get_mut(j) {
            *s = true;
        }
        if let Some(msg) = problem {
            self.push(at, Diagnostic::error(Code::UppaalElementOrder, msg));
        }
        child_kind(parent, name)
    }

    fn close(&mut self, at: Pos) {
        let Some(frame) = self.stack.pop() else {
            return;
        };
        if frame.kind == Kind::Root {
            // unbalanced: quick-xml reports it; keep the root frame
            self.stack.push(frame);
            return;
        }
        let parent = self.stack.last().map_or(Kind::Root, |f| f.kind);
        // Required children.
        let required: &[&str] = match frame.kind {
            Kind::Template => &["name"],
            Kind::Transition => &["source", "target"],
            _ => &[],
        };
        for r in required {
            let idx = order_of(frame.kind).iter().position(|(n, _)| n == r);
            if idx.is_some_and(|i| !frame.seen.get(i).copied().unwrap_or(false)) {
                self.push(
                    frame.at,
                    Diagnostic::error(
                        Code::UppaalElementOrder,
                        format!("<{}> has no <{r}>", frame.name),
                    ),
                );
            }
        }
        match frame.kind {
            Kind::Nta => {
                let sys = order_of(Kind::Nta).iter().position(|(n, _)| *n == "system");
                if sys.is_some_and(|i| !frame.seen.get(i).copied().unwrap_or(false)) {
                    self.push(
                        frame.at,
                        Diagnostic::error(Code::UppaalMissingSystem, "the model has no <system>")
                            .with_help("end the file with <system>system A, B;</system>"),
                    );
                }
            }
            Kind::Template => self.end_template(frame.at),
            Kind::Location => {
                if let (Some(l), Some(t)) = (self.location.take(), self.template.as_mut())
                    && let Some(id) = l.id.clone()
                {
                    t.locations.insert(id, t.loc_flags.len());
                    t.loc_flags.push(l);
                }
            }
            Kind::Transition => {
                if let (Some(tr), Some(t)) = (self.transition.take(), self.template.as_mut()) {
                    t.transitions.push(tr);
                }
            }
            Kind::Text => self.end_text(parent, frame, at),
            _ => {}
        }
    }

    fn end_text(&mut self, parent: Kind, frame: Frame, _at: Pos) {
        let text_at = frame.text_at.unwrap_or(frame.at);
        match (parent, frame.name.as_str()) {
            (Kind::Template, "name") => {
                if let Some(t) = self.template.as_mut() {
                    t.name = frame.text.trim().to_owned();
                }
            }
            (Kind::Nta | Kind::Template, "declaration") => self.channels(&frame.text, text_at),
            (Kind::Nta, "system") => {
                if tokens(&frame.text).next().is_none() {
                    self.push(
                        frame.at,
                        Diagnostic::error(Code::UppaalMissingSystem, "<system> is blank")
                            .with_help("list the processes: system A, B;"),
                    );
                }
                self.channels(&frame.text, text_at);
            }
            (Kind::Query, "formula") => self.formula(&frame.text, text_at),
            (Kind::Location | Kind::Transition, "label") => {
                let kind = frame.label_kind.unwrap_or_default();
                let known = if parent == Kind::Location {
                    LOCATION_LABELS
                } else {
                    TRANSITION_LABELS
                };
                if !known.contains(&kind.as_str()) {
                    let what = if parent == Kind::Location {
                        "location"
                    } else {
                        "transition"
                    };
                    let msg = if kind.is_empty() {
                        format!("a {what} label without `kind`; libutap ignores it")
                    } else {
                        format!("`{kind}` is not a {what} label kind; libutap ignores the label")
                    };
                    let hint = plp_core::suggest::suggest(&kind, known.iter().copied());
                    let mut d = Diagnostic::error(Code::UppaalUnknownLabelKind, msg);
                    d = match hint {
                        Some(h) => d.with_help(format!("did you mean `{h}`?")),
                        None => d.with_help(format!("known kinds: {}", known.join(", "))),
                    };
                    self.push(frame.at, d);
                    return;
                }
                let blank = frame.text.trim().is_empty();
                if parent == Kind::Location {
                    if let Some(l) = self.location.as_mut() {
                        match kind.as_str() {
                            "invariant" if !blank => l.has_invariant = true,
                            "exponentialrate" if !blank => l.has_rate = true,
                            _ => {}
                        }
                    }
                } else if kind == "synchronisation"
                    && let Some(t) = self.transition.as_mut()
                {
                    t.receives = frame.text.trim_end().ends_with('?');
                }
            }
            _ => {}
        }
    }

    fn formula(&mut self, text: &str, at: Pos) {
        let trimmed = text.trim();
        let lead = text.len() - text.trim_start().len();
        let mut bad = None;
        let bytes = trimmed.as_bytes();
        for (i, &b) in bytes.iter().enumerate() {
            if b == b'\n' || b == b'\r' {
                let mut k = i;
                // skip a \r before \n
                if b == b'\n' && k > 0 && bytes[k - 1] == b'\r' {
                    k -= 1;
                }
                let continued = k > 0 && bytes[..k].trim_ascii_end().last() == Some(&b'\\');
                if !continued {
                    bad = Some(i);
                    break;
                }
            }
        }
        if let Some(i) = bad {
            let p = at.advance(text, lead + i);
            self.push(
                p,
                Diagnostic::error(
                    Code::UppaalMultiLineQuery,
                    "the query formula continues on another line; libutap ends the query at the newline",
                )
                .with_help("keep each formula on one line, or end the line with `\\`"),
            );
        }
        if is_statistical(trimmed) {
            self.saw_smc_query = true;
        }
    }

    /// PLP0808 on every non-broadcast `chan` declaration in `text`.
    fn channels(&mut self, text: &str, at: Pos) {
        let mut broadcast = false;
        let toks: Vec<(usize, &str)> = tokens(text).collect();
        for (i, &(off, tok)) in toks.iter().enumerate() {
            match tok {
                ";" | "{" | "}" => broadcast = false,
                "broadcast" => broadcast = true,
                "chan" => {
                    let priority = toks.get(i + 1).is_some_and(|(_, t)| *t == "priority");
                    // `chan &c` in a function's parameter list declares nothing
                    let in_params = toks[..i]
                        .iter()
                        .rev()
                        .take_while(|(_, t)| !matches!(*t, ";" | "{" | "}"))
                        .any(|(_, t)| *t == "(");
                    if !broadcast && !priority && !in_params {
                        let names = declared_names(&toks[i + 1..]);
                        let msg = match names.as_slice() {
                            [one] => format!("channel `{one}` is not broadcast"),
                            many => format!(
                                "channels {} are not broadcast",
                                many.iter()
                                    .map(|n| format!("`{n}`"))
                                    .collect::<Vec<_>>()
                                    .join(", ")
                            ),
                        };
                        let d = Diagnostic::error(
                            Code::UppaalNonBroadcastChannel,
                            format!("{msg}; UPPAAL-SMC requires every channel to be"),
                        )
                        .with_help("declare them `broadcast chan`");
                        self.push_smc(at.advance(text, off), d);
                    }
                }
                _ => {}
            }
        }
    }

    fn end_template(&mut self, at: Pos) {
        let Some(t) = self.template.take() else {
            return;
        };
        let name = if t.name.is_empty() {
            "?".to_owned()
        } else {
            t.name.clone()
        };
        match t.inits.len() {
            0 => self.push(
                at,
                Diagnostic::error(
                    Code::UppaalInitial,
                    format!("template `{name}` has no <init>"),
                )
                .with_help("add <init ref=\"…\"/> naming its initial location"),
            ),
            1 => {}
            n => {
                let p = t.inits.get(1).map_or(at, |(_, p)| *p);
                self.push(
                    p,
                    Diagnostic::error(
                        Code::UppaalInitial,
                        format!("template `{name}` has {n} <init> elements"),
                    ),
                );
            }
        }
        for (r, p) in &t.inits {
            if let Some(r) = r
                && !t.locations.contains_key(r)
            {
                let msg = if t.branchpoints.contains(r) {
                    format!(
                        "<init> of template `{name}` refers to branchpoint `{r}`, not a location"
                    )
                } else {
                    format!(
                        "<init> of template `{name}` refers to `{r}`, which is no location of it"
                    )
                };
                self.push(*p, Diagnostic::error(Code::UppaalDanglingRef, msg));
            }
        }
        let mut needs_rate: Vec<bool> = vec![false; t.loc_flags.len()];
        for tr in &t.transitions {
            for (what, end) in [("source", &tr.source), ("target", &tr.target)] {
                if let Some((r, p)) = end
                    && !t.locations.contains_key(r)
                    && !t.branchpoints.contains(r)
                {
                    self.push(
                        *p,
                        Diagnostic::error(
                            Code::UppaalDanglingRef,
                            format!("transition {what} `{r}` is no location or branchpoint of template `{name}`"),
                        ),
                    );
                }
            }
            if let Some((r, _)) = &tr.source
                && let Some(&i) = t.locations.get(r)
                && !tr.receives
                && let Some(n) = needs_rate.get_mut(i)
            {
                *n = true;
            }
            let _ = tr.at;
        }
        for (i, l) in t.loc_flags.iter().enumerate() {
            if needs_rate[i] && !l.has_invariant && !l.has_rate && !l.urgent_or_committed {
                let id = l.id.as_deref().unwrap_or("?");
                let d = Diagnostic::error(
                    Code::UppaalMissingRate,
                    format!(
                        "location `{id}` of template `{name}` lets time pass unbounded but has no exponentialrate"
                    ),
                )
                .with_help("add <label kind=\"exponentialrate\">1</label>, an invariant, or make it urgent");
                self.push_smc(l.at, d);
            }
        }
    }

    fn finish(mut self) -> Diagnostics {
        if !self.aborted {
            if !self.root_seen {
                self.push(
                    Pos { line: 1, column: 1 },
                    Diagnostic::error(Code::UppaalMalformedXml, "the document has no root element"),
                );
            } else if self.stack.len() > 1 {
                let names: Vec<String> = self.stack[1..]
                    .iter()
                    .map(|f| format!("<{}>", f.name))
                    .collect();
                let at = self.stack.last().map_or(Pos::default(), |f| f.at);
                self.push(
                    at,
                    Diagnostic::error(
                        Code::UppaalMalformedXml,
                        format!("the document ends inside {}", names.join(" ")),
                    ),
                );
            }
        }
        if self.smc == SmcRules::Auto && self.saw_smc_query {
            let deferred = std::mem::take(&mut self.smc_out);
            self.out.extend(deferred);
        }
        let file = self.file;
        let mut out = self.out;
        out.sort_by_key(|(p, _)| *p);
        out.into_iter()
            .map(|(p, d)| {
                d.in_file(SourceLocation {
                    file: file.clone(),
                    line: p.line,
                    column: p.column,
                })
            })
            .collect()
    }
}

/// The names a declaration introduces: `a[N], b, c[2][3];` → `a`, `b`, `c`.
fn declared_names<'t>(toks: &[(usize, &'t str)]) -> Vec<&'t str> {
    let mut names = Vec::new();
    let mut depth = 0usize;
    let mut expect = true;
    for &(_, t) in toks {
        match t {
            ";" | "{" | "}" if depth == 0 => break,
            "[" | "(" => depth += 1,
            "]" | ")" => depth = depth.saturating_sub(1),
            "," if depth == 0 => expect = true,
            _ if expect && depth == 0 && t.starts_with(|c: char| c.is_alphabetic() || c == '_') => {
                names.push(t);
                expect = false;
            }
            _ => {}
        }
    }
    names
}

/// Whether a formula is statistical (libutap then applies the SMC rules).
fn is_statistical(f: &str) -> bool {
    let f = f.trim_start();
    if f.starts_with("Pr") || f.starts_with("simulate") {
        return true;
    }
    if let Some(rest) = f.strip_prefix('E') {
        let rest = rest.trim_start();
        if let Some(inside) = rest.strip_prefix('[') {
            return !inside.trim_start().starts_with(']');
        }
    }
    false
}

/// The tokens of an UPPAAL declaration text (identifiers, numbers, single
/// punctuation characters), without comments and string literals, each with
/// its byte offset.
fn tokens(text: &str) -> impl Iterator<Item = (usize, &str)> {
    let b = text.as_bytes();
    let mut i = 0;
    std::iter::from_fn(move || {
        loop {
            if i >= b.len() {
                return None;
            }
            let c = b[i];
            if c.is_ascii_whitespace() {
                i += 1;
            } else if c == b'/' && b.get(i + 1) == Some(&b'/') {
                while i < b.len() && b[i] != b'\n' {
                    i += 1;
                }
            } else if c == b'/' && b.get(i + 1) == Some(&b'*') {
                i += 2;
                while i < b.len() && !(b[i] == b'*' && b.get(i + 1) == Some(&b'/')) {
                    i += 1;
                }
                i = (i + 2).min(b.len());
            } else if c == b'"' {
                i += 1;
                while i < b.len() && b[i] != b'"' {
                    if b[i] == b'\\' {
                        i += 1;
                    }
                    i += 1;
                }
                i = (i + 1).min(b.len());
            } else if c.is_ascii_alphanumeric() || c == b'_' {
                let s = i;
                while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_') {
                    i += 1;
                }
                return text.get(s..i).map(|t| (s, t));
            } else {
                let s = i;
                // one character (possibly multi-byte)
                i += 1;
                while i < b.len() && (b[i] & 0xC0) == 0x80 {
                    i += 1;
                }
                return text.get(s..i).map(|t| (s, t));
            }
        }
    })
}

/// The value of attribute `k` in `attrs`, if given.
fn attr(attrs: &[(String, String)], k: &str) -> Option<String> {
    attrs
        .iter()
        .find(|(key, _)| key == k)
        .map(|(_, v)| v.clone())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn statistical_queries() {
        assert!(is_statistical("Pr[<=10](<> P.a)"));
        assert!(is_statistical("E[<=10; 100](max: x)"));
        assert!(is_statistical("simulate [<=10] {x}"));
        assert!(!is_statistical("E[] P.a"));
        assert!(!is_statistical("E<> P.a"));
        assert!(!is_statistical("A[] not deadlock"));
    }

    #[test]
    fn tokenizer_skips_comments_and_strings() {
        let t: Vec<&str> =
            tokens("// chan x;\n/* chan y; */ const string s = \"chan\"; broadcast chan z;")
                .map(|(_, t)| t)
                .collect();
        assert_eq!(
            t,
            [
                "const",
                "string",
                "s",
                "=",
                ";",
                "broadcast",
                "chan",
                "z",
                ";"
            ]
        );
    }
}
