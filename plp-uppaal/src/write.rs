//! The streaming writer: a [`Network`] (with queries) as an UPPAAL XML model.
//!
//! The document is laid out exactly as libutap reads it (`uppaal-format.md`
//! §1.2) and as the UPPAAL GUI writes it (tab indentation, the flat-1_2
//! DOCTYPE):
//!
//! ```text
//! <?xml version="1.0" encoding="utf-8"?>
//! <!DOCTYPE nta PUBLIC '-//Uppaal Team//DTD Flat System 1.1//EN' '…/flat-1_2.dtd'>
//! <nta>
//!   <declaration>   global declarations (constants, variables, clocks, broadcast channels)
//!   <template>*     name, parameter?, declaration?, location*, branchpoint*, init, transition*
//!   <system>        instantiations of shared templates, then `system A, B, …;`
//!   <queries>?      one <query><formula/><comment/></query> per query
//! </nta>
//! ```
//!
//! Every event goes straight to the output through [`quick_xml::Writer`]
//! (buffered); nothing holds the document. Long texts (the global
//! declarations, the `system` element) are streamed in chunks. Every text node
//! is escaped by quick-xml (`<`, `>`, `&`).
//!
//! **Ids** are `id0`, `id1`, … in document order — per template its locations,
//! then its branchpoints — unique across the document. **Comments**: the
//! automaton an unshared template comes from is named in a `//` line of its
//! `<declaration>`; each location's origin is a `comments` label; a
//! branchpoint's origin, which UPPAAL has no label for, is a `comments` label
//! on the transitions into it (labels and declarations survive a round trip
//! through the GUI, XML comments do not). Instances of a shared template carry
//! their origin as a `//` comment on their instantiation line.
//!
//! **Process order**: the `system` line lists the automata in IR order, shared
//! or not, because broadcast receivers' updates run in that order.
//!
//! The writer assumes a network that passed [`Network::validate`]; it checks
//! only what it needs to write a well-formed document (every node id resolves,
//! every automaton has an initial location) and every query formula (one line),
//! all before the first byte is written.

use std::fmt;
use std::fs;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

use plp_core::diagnostic::{Code, Diagnostic, ModelPath};
use plp_core::ir::print::{write_declarations, write_expr, write_sync, write_updates};
use plp_core::ir::{Automaton, LocationKind, Network, Node};
use quick_xml::Writer;
use quick_xml::escape::partial_escape;
use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, BytesText, Event};

use crate::layout::{self, Layout};
use crate::share::{self, Template};

/// The DOCTYPE UPPAAL 4.x writes (libutap never loads the DTD).
pub const DOCTYPE: &str = "nta PUBLIC '-//Uppaal Team//DTD Flat System 1.1//EN' 'http://www.it.uu.se/research/group/darts/uppaal/flat-1_2.dtd'";

/// The `system` line is wrapped before it grows past this many bytes.
const SYSTEM_LINE_WIDTH: usize = 100;

/// Long texts are handed to the XML writer in chunks of about this size.
const TEXT_CHUNK: usize = 64 * 1024;

/// One query of the `<queries>` element: a formula in UPPAAL syntax (printed
/// by the query module) and an optional comment.
///
/// ```
/// use plp_uppaal::QueryText;
/// let q = QueryText::new("Pr[<=100](<> P.done)").with_comment("reach done");
/// assert_eq!(q.comment.as_deref(), Some("reach done"));
/// ```
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct QueryText {
    /// The formula, on one line.
    pub formula: String,
    /// What the query asks, in words.
    pub comment: Option<String>,
}

impl QueryText {
    /// A query without comment.
    pub fn new(formula: impl Into<String>) -> QueryText {
        QueryText {
            formula: formula.into(),
            comment: None,
        }
    }

    /// The same query with a comment.
    pub fn with_comment(mut self, comment: impl Into<String>) -> QueryText {
        self.comment = Some(comment.into());
        self
    }
}

/// How the document is written.
///
/// The default suits a person opening the file in UPPAAL's editor: layout,
/// comments, shared templates, indentation. [`WriteOptions::compact`] suits
/// tools (no layout, no comments, no indentation).
///
/// ```
/// use plp_uppaal::WriteOptions;
/// let o = WriteOptions { layout: false, ..WriteOptions::default() };
/// assert!(o.comments && o.share_templates && !o.layout);
/// assert!(!WriteOptions::compact().layout);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct WriteOptions {
    /// Write `x`/`y` coordinates (see the `layout` module docs); without, the
    /// GUI lays the automata out itself.
    pub layout: bool,
    /// Name the model element of each automaton and location (see the module docs).
    pub comments: bool,
    /// Write automata that differ only by the globals they use as one
    /// parameterised template (see the `share` module docs).
    pub share_templates: bool,
    /// Indent with tabs, one element per line, as the GUI does.
    pub indent: bool,
}

impl Default for WriteOptions {
    fn default() -> WriteOptions {
        WriteOptions {
            layout: true,
            comments: true,
            share_templates: true,
            indent: true,
        }
    }
}

impl WriteOptions {
    /// The smallest file: no layout, no comments, no indentation, shared templates.
    pub fn compact() -> WriteOptions {
        WriteOptions {
            layout: false,
            comments: false,
            share_templates: true,
            indent: false,
        }
    }
}

/// Why a network could not be written.
#[derive(Debug, thiserror::Error)]
pub enum WriteError {
    /// The output failed.
    #[error("writing the UPPAAL model failed: {0}")]
    Io(#[from] io::Error),
    /// A query formula contains a line break (libutap would end the query there).
    #[error("query {} spans several lines; UPPAAL ends a query at a raw newline", index + 1)]
    MultiLineQuery {
        /// The query, counted from 0.
        index: usize,
    },
    /// The network is not well-formed enough to be written (run
    /// [`Network::validate`] first).
    #[error("automaton `{automaton}` cannot be exported: {message}")]
    InvalidNetwork {
        /// The automaton's name.
        automaton: String,
        /// What is wrong.
        message: String,
    },
}

impl WriteError {
    /// The error as a coded diagnostic (`PLP0810`, `PLP0813`; I/O errors are
    /// reported as `PLP0813` with the system as path).
    ///
    /// ```
    /// use plp_uppaal::WriteError;
    /// let d = WriteError::MultiLineQuery { index: 0 }.to_diagnostic();
    /// assert_eq!(d.code.as_str(), "PLP0810");
    /// ```
    pub fn to_diagnostic(&self) -> Diagnostic {
        match self {
            WriteError::MultiLineQuery { index } => {
                Diagnostic::error(Code::UppaalMultiLineQuery, self.to_string())
                    .at(ModelPath::query(*index))
                    .with_help("write one query per formula, on one line")
            }
            WriteError::InvalidNetwork { .. } | WriteError::Io(_) => {
                Diagnostic::error(Code::UppaalInvalidNetwork, self.to_string())
            }
        }
    }
}

impl From<WriteError> for io::Error {
    fn from(e: WriteError) -> io::Error {
        match e {
            WriteError::Io(e) => e,
            other => io::Error::new(io::ErrorKind::InvalidInput, other),
        }
    }
}

/// Writes `net` and `queries` as an UPPAAL XML model to `out`, streaming.
///
/// `out` is buffered internally; pass a plain [`fs::File`], a socket or
/// [`io::sink()`]. Nothing is written when a query or the network is rejected.
///
/// ```
/// use plp_core::ir::*;
/// use plp_uppaal::{QueryText, WriteOptions, write_network};
///
/// let mut net = Network::new();
/// let go = net.add_channel("go");
/// let p = net.add_automaton("P", Origin::Other("example".into()));
/// let a = net.automaton_mut(p).expect("just added");
/// let idle = a.add_location(Location::normal("idle").with_rate(Rate::new(1, 2)));
/// let done = a.add_location(Location::committed("done"));
/// a.set_initial(idle);
/// a.add_edge(Edge::new(idle, done).with_sync(Sync::send(go)));
/// a.add_edge(Edge::new(done, idle));
///
/// let queries = [QueryText::new("Pr[<=10](<> P.done)")];
/// let mut out = Vec::new();
/// write_network(&net, &queries, &WriteOptions::compact(), &mut out)?;
/// let xml = String::from_utf8(out)?;
/// assert!(xml.contains("<label kind=\"exponentialrate\">1:2</label>"));
/// assert!(xml.contains("<formula>Pr[&lt;=10](&lt;&gt; P.done)</formula>"));
/// assert!(plp_uppaal::check_document(&xml).is_empty());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn write_network<W: Write>(
    net: &Network,
    queries: &[QueryText],
    options: &WriteOptions,
    out: W,
) -> Result<(), WriteError> {
    check_queries(queries)?;
    preflight(net)?;
    let templates = share::plan(net, options.share_templates, options.comments);
    let buf = BufWriter::with_capacity(1 << 16, out);
    let xml = if options.indent {
        Writer::new_with_indent(buf, b'\t', 1)
    } else {
        Writer::new(buf)
    };
    let mut doc = Doc {
        xml,
        opts: *options,
        next_id: 0,
        scratch: String::new(),
    };
    doc.document(net, &templates, queries)?;
    doc.xml.get_mut().flush()?;
    Ok(())
}

/// Writes the model to `path` atomically: into a temporary file in the same
/// directory, renamed over `path` once complete, so a reader (or a build
/// script's consumer) never sees half a file. On error the temporary file is
/// removed and `path` is left as it was. The file is not `fsync`ed: the
/// rename makes it appear whole to readers, which is what build scripts need;
/// durability across a power cut is not attempted.
///
/// ```
/// use plp_core::ir::*;
/// use plp_uppaal::{WriteOptions, write_file};
/// let mut net = Network::new();
/// let p = net.add_automaton("P", Origin::Other(String::new()));
/// let a = net.automaton_mut(p).expect("just added");
/// let l = a.add_location(Location::normal("l"));
/// a.set_initial(l);
/// let path = std::env::temp_dir().join(format!("plp-uppaal-doc-{}.xml", std::process::id()));
/// write_file(&path, &net, &[], &WriteOptions::default())?;
/// let xml = std::fs::read_to_string(&path)?;
/// assert!(plp_uppaal::check_document(&xml).is_empty());
/// std::fs::remove_file(&path)?;
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn write_file(
    path: impl AsRef<Path>,
    net: &Network,
    queries: &[QueryText],
    options: &WriteOptions,
) -> Result<(), WriteError> {
    let path = path.as_ref();
    let tmp = temp_path(path);
    let result = (|| -> Result<(), WriteError> {
        let file = fs::File::create(&tmp)?;
        write_network(net, queries, options, &file)?;
        drop(file);
        fs::rename(&tmp, path)?;
        Ok(())
    })();
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result
}

fn temp_path(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map_or_else(|| "model.xml".into(), |n| n.to_string_lossy().into_owned());
    path.with_file_name(format!(".{name}.{}.tmp", std::process::id()))
}

fn check_queries(queries: &[QueryText]) -> Result<(), WriteError> {
    match queries
        .iter()
        .position(|q| q.formula.contains(['\n', '\r']))
    {
        Some(index) => Err(WriteError::MultiLineQuery { index }),
        None => Ok(()),
    }
}

fn preflight(net: &Network) -> Result<(), WriteError> {
    for a in net.automata() {
        let bad = |message: String| WriteError::InvalidNetwork {
            automaton: a.name().to_owned(),
            message,
        };
        match a.initial() {
            None => return Err(bad("it has no initial location".into())),
            Some(l) if l.index() >= a.locations().len() => {
                return Err(bad(format!("its initial location {l} does not exist")));
            }
            Some(_) => {}
        }
        for (i, e) in a.edges().iter().enumerate() {
            for n in [e.source, e.target] {
                if !node_exists(a, n) {
                    return Err(bad(format!("edge {i} refers to a missing node {n:?}")));
                }
            }
        }
    }
    Ok(())
}

fn node_exists(a: &Automaton, n: Node) -> bool {
    match n {
        Node::Location(l) => l.index() < a.locations().len(),
        Node::Branchpoint(b) => b.index() < a.branchpoints().len(),
    }
}

struct Doc<W: Write> {
    xml: Writer<W>,
    opts: WriteOptions,
    next_id: u64,
    scratch: String,
}

/// Formats a number into a stack buffer (no allocation).
struct NumBuf {
    buf: [u8; 24],
    len: usize,
}

impl NumBuf {
    fn new(prefix: &str, v: i64) -> NumBuf {
        let mut b = NumBuf {
            buf: [0; 24],
            len: 0,
        };
        let mut cursor = io::Cursor::new(&mut b.buf[..]);
        // 24 bytes hold "id" and any i64.
        let _ = write!(cursor, "{prefix}{v}");
        b.len = usize::try_from(cursor.position()).unwrap_or(0);
        b
    }
    fn as_str(&self) -> &str {
        std::str::from_utf8(&self.buf[..self.len]).unwrap_or("")
    }
}

fn push_xy(s: &mut BytesStart<'_>, x: i32, y: i32) {
    s.push_attribute(("x", NumBuf::new("", i64::from(x)).as_str()));
    s.push_attribute(("y", NumBuf::new("", i64::from(y)).as_str()));
}

fn push_id(s: &mut BytesStart<'_>, key: &str, id: u64) {
    let id = i64::try_from(id).unwrap_or(i64::MAX);
    s.push_attribute((key, NumBuf::new("id", id).as_str()));
}

/// A start tag with optional coordinates.
fn tag<'a>(name: &'a str, pos: Option<(i32, i32)>) -> BytesStart<'a> {
    let mut s = BytesStart::new(name);
    if let Some((x, y)) = pos {
        push_xy(&mut s, x, y);
    }
    s
}

fn label<'a>(kind: &'a str, pos: Option<(i32, i32)>) -> BytesStart<'a> {
    let mut s = BytesStart::new("label");
    s.push_attribute(("kind", kind));
    if let Some((x, y)) = pos {
        push_xy(&mut s, x, y);
    }
    s
}

impl<W: Write> Doc<W> {
    fn start(&mut self, s: BytesStart<'_>) -> io::Result<()> {
        self.xml.write_event(Event::Start(s))
    }

    fn end(&mut self, name: &str) -> io::Result<()> {
        self.xml.write_event(Event::End(BytesEnd::new(name)))
    }

    fn empty(&mut self, s: BytesStart<'_>) -> io::Result<()> {
        self.xml.write_event(Event::Empty(s))
    }

    /// `<name …>text</name>`, the text escaped.
    fn text_elem(&mut self, s: BytesStart<'_>, text: &str) -> io::Result<()> {
        let name = s.name().as_ref().to_owned();
        self.start(s)?;
        self.xml
            .write_event(Event::Text(BytesText::from_escaped(partial_escape(text))))?;
        self.end(&name)
    }

    /// A label whose text is printed by `f` into the scratch buffer.
    fn label_with(
        &mut self,
        kind: &str,
        pos: Option<(i32, i32)>,
        f: impl FnOnce(&mut String) -> fmt::Result,
    ) -> io::Result<()> {
        let mut text = std::mem::take(&mut self.scratch);
        text.clear();
        // Printing into a String cannot fail.
        let _ = f(&mut text);
        let r = self.text_elem(label(kind, pos), &text);
        self.scratch = text;
        r
    }

    fn newline_if_flat(&mut self) -> io::Result<()> {
        if !self.opts.indent {
            self.xml.get_mut().write_all(b"\n")?;
        }
        Ok(())
    }

    /// Streams a long text as the content of `<name>`, in escaped chunks.
    fn stream_elem(
        &mut self,
        name: &str,
        f: impl FnOnce(&mut dyn fmt::Write) -> fmt::Result,
    ) -> io::Result<()> {
        self.start(BytesStart::new(name))?;
        let mut sink = TextSink {
            xml: &mut self.xml,
            buf: String::with_capacity(TEXT_CHUNK + 256),
            error: None,
        };
        let r = f(&mut sink).and_then(|()| sink.flush_chunk());
        if r.is_err() {
            return Err(sink
                .error
                .take()
                .unwrap_or_else(|| io::Error::other("formatting failed")));
        }
        self.end(name)
    }

    fn document(
        &mut self,
        net: &Network,
        templates: &[Template],
        queries: &[QueryText],
    ) -> io::Result<()> {
        self.xml
            .write_event(Event::Decl(BytesDecl::new("1.0", Some("utf-8"), None)))?;
        self.newline_if_flat()?;
        self.xml
            .write_event(Event::DocType(BytesText::from_escaped(DOCTYPE)))?;
        self.newline_if_flat()?;
        self.start(BytesStart::new("nta"))?;
        let comments = self.opts.comments;
        self.stream_elem("declaration", |w| {
            if comments {
                w.write_str("// Generated by plp-uppaal from a PLP system. All channels are broadcast (UPPAAL-SMC).\n")?;
            }
            write_declarations(w, net)
        })?;
        self.newline_if_flat()?;
        for t in templates {
            self.template(net, t)?;
            self.newline_if_flat()?;
        }
        self.system(net, templates)?;
        self.newline_if_flat()?;
        if !queries.is_empty() {
            self.start(BytesStart::new("queries"))?;
            for q in queries {
                self.start(BytesStart::new("query"))?;
                self.text_elem(BytesStart::new("formula"), &q.formula)?;
                self.text_elem(
                    BytesStart::new("comment"),
                    q.comment.as_deref().unwrap_or(""),
                )?;
                self.end("query")?;
            }
            self.end("queries")?;
            self.newline_if_flat()?;
        }
        self.end("nta")?;
        self.xml.get_mut().write_all(b"\n")
    }

    fn template(&mut self, net: &Network, t: &Template) -> io::Result<()> {
        let Some(rep) = net.automaton(t.rep) else {
            return Ok(());
        };
        match &t.shared {
            None => {
                let decl = self.opts.comments.then(|| format!("// {}\n", rep.origin()));
                self.template_body(net, rep, rep.name(), None, decl.as_deref())
            }
            Some(s) => {
                let (mini, a, params) = share::template_view(net, rep, s);
                let decl = self.opts.comments.then(|| {
                    format!(
                        "// Shared by {} automata (see their instantiations in <system>), e.g. {}\n",
                        t.members.len(),
                        rep.origin()
                    )
                });
                self.template_body(&mini, &a, &s.name, Some(&params), decl.as_deref())
            }
        }
    }

    fn template_body(
        &mut self,
        net: &Network,
        a: &Automaton,
        name: &str,
        params: Option<&str>,
        decl: Option<&str>,
    ) -> io::Result<()> {
        let lay = self.opts.layout.then(|| Layout::of(a));
        let base = self.next_id;
        let nl = a.locations().len() as u64;
        self.next_id += nl + a.branchpoints().len() as u64;
        let id_of = |n: Node| -> u64 {
            match n {
                Node::Location(l) => base + u64::from(l.0),
                Node::Branchpoint(b) => base + nl + u64::from(b.0),
            }
        };

        self.start(BytesStart::new("template"))?;
        self.text_elem(tag("name", lay.as_ref().map(|_| (5, 5))), name)?;
        if let Some(p) = params.filter(|p| !p.is_empty()) {
            self.text_elem(BytesStart::new("parameter"), p)?;
        }
        if let Some(d) = decl {
            self.text_elem(BytesStart::new("declaration"), d)?;
        }
        for (i, l) in a.locations().iter().enumerate() {
            let pos = lay.as_ref().map(|ly| ly.location(i));
            let mut s = BytesStart::new("location");
            push_id(&mut s, "id", base + i as u64);
            if let Some((x, y)) = pos {
                push_xy(&mut s, x, y);
            }
            self.start(s)?;
            self.text_elem(tag("name", pos.map(layout::location_name_pos)), l.name())?;
            let mut k = 0;
            let mut next_pos = || {
                let p = pos.map(|p| layout::location_label_pos(p, k));
                k += 1;
                p
            };
            if let Some(inv) = &l.invariant {
                self.label_with("invariant", next_pos(), |w| write_expr(w, inv, net))?;
            }
            if let Some(rate) = l.rate {
                self.label_with("exponentialrate", next_pos(), |w| {
                    fmt::Write::write_fmt(w, format_args!("{rate}"))
                })?;
            }
            if self.opts.comments {
                let o = l.origin.to_string();
                if !o.is_empty() {
                    self.text_elem(label("comments", next_pos()), &o)?;
                }
            }
            match l.kind {
                LocationKind::Normal => {}
                LocationKind::Urgent => self.empty(BytesStart::new("urgent"))?,
                LocationKind::Committed => self.empty(BytesStart::new("committed"))?,
            }
            self.end("location")?;
        }
        for (i, _) in a.branchpoints().iter().enumerate() {
            let mut s = BytesStart::new("branchpoint");
            push_id(&mut s, "id", base + nl + i as u64);
            if let Some((x, y)) = lay.as_ref().map(|ly| ly.branchpoint(i)) {
                push_xy(&mut s, x, y);
            }
            self.empty(s)?;
        }
        if let Some(init) = a.initial() {
            let mut s = BytesStart::new("init");
            push_id(&mut s, "ref", id_of(Node::Location(init)));
            self.empty(s)?;
        }
        for (i, e) in a.edges().iter().enumerate() {
            let el = lay.as_ref().and_then(|ly| ly.edge(i));
            self.start(BytesStart::new("transition"))?;
            let mut s = BytesStart::new("source");
            push_id(&mut s, "ref", id_of(e.source));
            self.empty(s)?;
            let mut s = BytesStart::new("target");
            push_id(&mut s, "ref", id_of(e.target));
            self.empty(s)?;
            let mut k = 0;
            let mut next_pos = || {
                let p = el.map(|el| layout::edge_label_pos(el.label, k));
                k += 1;
                p
            };
            if let Some(g) = &e.guard {
                self.label_with("guard", next_pos(), |w| write_expr(w, g, net))?;
            }
            if let Some(sy) = &e.sync {
                self.label_with("synchronisation", next_pos(), |w| write_sync(w, sy, net))?;
            }
            if !e.updates.is_empty() {
                self.label_with("assignment", next_pos(), |w| {
                    write_updates(w, &e.updates, net)
                })?;
            }
            if self.opts.comments
                && let Node::Branchpoint(b) = e.target
                && let Some(bp) = a.branchpoint(b)
                && !bp.origin.role.is_empty()
            {
                let text = format!("to branchpoint: {}", bp.origin);
                self.text_elem(label("comments", next_pos()), &text)?;
            }
            if let Some(wt) = e.weight {
                self.label_with("probability", next_pos(), |w| {
                    fmt::Write::write_fmt(w, format_args!("{wt}"))
                })?;
            }
            if let Some(el) = el {
                for &(x, y) in &el.nails {
                    self.empty(tag("nail", Some((x, y))))?;
                }
            }
            self.end("transition")?;
        }
        self.end("template")
    }

    fn system(&mut self, net: &Network, templates: &[Template]) -> io::Result<()> {
        let comments = self.opts.comments;
        self.stream_elem("system", |w| {
            let mut any_shared = false;
            for t in templates {
                let Some(s) = &t.shared else { continue };
                if !any_shared && comments {
                    w.write_str(
                        "// Instances of shared templates: process = template(its globals);\n",
                    )?;
                }
                any_shared = true;
                for (m, id) in t.members.iter().enumerate() {
                    let Some(a) = net.automaton(*id) else {
                        continue;
                    };
                    write!(w, "{} = {}(", a.name(), s.name)?;
                    for (k, arg) in share::argument_names(net, s, m).iter().enumerate() {
                        if k > 0 {
                            w.write_str(", ")?;
                        }
                        w.write_str(arg)?;
                    }
                    w.write_str(");")?;
                    if comments {
                        write!(w, " // {}", a.origin())?;
                    }
                    w.write_char('\n')?;
                }
            }
            if any_shared {
                w.write_char('\n')?;
            }
            if comments {
                w.write_str(
                    "// Processes in IR order: broadcast receivers update in this order.\n",
                )?;
            }
            w.write_str("system ")?;
            let mut col = "system ".len();
            for (i, a) in net.automata().iter().enumerate() {
                if i > 0 {
                    w.write_char(',')?;
                    col += 1;
                    if col + 1 + a.name().len() > SYSTEM_LINE_WIDTH {
                        w.write_str("\n       ")?;
                        col = 7;
                    } else {
                        w.write_char(' ')?;
                        col += 1;
                    }
                }
                w.write_str(a.name())?;
                col += a.name().len();
            }
            w.write_str(";\n")
        })
    }
}

/// A [`fmt::Write`] that hands its text to the XML writer in escaped chunks.
struct TextSink<'a, W: Write> {
    xml: &'a mut Writer<W>,
    buf: String,
    error: Option<io::Error>,
}

impl<W: Write> TextSink<'_, W> {
    fn flush_chunk(&mut self) -> fmt::Result {
        if self.buf.is_empty() {
            return Ok(());
        }
        let r = self
            .xml
            .write_event(Event::Text(BytesText::from_escaped(partial_escape(
                self.buf.as_str(),
            ))));
        self.buf.clear();
        r.map_err(|e| {
            self.error = Some(e);
            fmt::Error
        })
    }
}

impl<W: Write> fmt::Write for TextSink<'_, W> {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        self.buf.push_str(s);
        if self.buf.len() >= TEXT_CHUNK {
            self.flush_chunk()?;
        }
        Ok(())
    }
}
