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
//! The markup is emitted by the `xml` module into a buffer that is handed to
//! the output in blocks of about a megabyte; nothing holds the document.
//! The global declarations are rendered into a buffer while the templates
//! are planned (the two run in parallel); the `system` element is streamed.
//! Every text node is escaped (`<`, `>`, `&`, `\r`). Templates, long lists
//! of locations and transitions, and the instantiation lines of the `system`
//! element are rendered **in parallel** (rayon) into parts of about a
//! thousand elements (lines), a bounded batch of them at a time, and written
//! in document order, so the output does not depend on the number of
//! threads.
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
use std::io::{self, Write};
use std::ops::Range;
use std::path::{Path, PathBuf};

use plp_core::diagnostic::{Code, Diagnostic, ModelPath};
use plp_core::ir::print::{write_declarations, write_expr, write_sync, write_updates};
use plp_core::ir::{Automaton, LocationKind, Network, Node};
use rayon::prelude::*;

use crate::layout::{self, Layout};
use crate::share::{self, Template};
use crate::xml::{self, Xml};

/// The DOCTYPE UPPAAL 4.x writes (libutap never loads the DTD).
pub const DOCTYPE: &str = "nta PUBLIC '-//Uppaal Team//DTD Flat System 1.1//EN' 'http://www.it.uu.se/research/group/darts/uppaal/flat-1_2.dtd'";

/// The `system` line is wrapped before it grows past this many bytes.
const SYSTEM_LINE_WIDTH: usize = 100;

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
    mut out: W,
) -> Result<(), WriteError> {
    check_queries(queries)?;
    preflight(net)?;
    let mut xml = Xml::new(&mut out, options.indent);
    let doc = Doc {
        net,
        opts: *options,
    };
    // The global declarations are rendered while the templates are planned.
    let (templates, declarations) = rayon::join(
        || share::plan(net, options.share_templates, options.comments),
        || doc.declarations(),
    );
    doc.document(&mut xml, &templates, declarations?, queries)?;
    xml.finish()?;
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

/// The first automaton's problem (in network order), checked in parallel.
fn preflight(net: &Network) -> Result<(), WriteError> {
    match net
        .automata()
        .par_iter()
        .find_map_first(|a| preflight_automaton(a).err())
    {
        Some(e) => Err(e),
        None => Ok(()),
    }
}

fn preflight_automaton(a: &Automaton) -> Result<(), WriteError> {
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
    Ok(())
}

fn node_exists(a: &Automaton, n: Node) -> bool {
    match n {
        Node::Location(l) => l.index() < a.locations().len(),
        Node::Branchpoint(b) => b.index() < a.branchpoints().len(),
    }
}

/// What the document is rendered from; shared by the threads that render
/// templates and long element lists in parallel.
#[derive(Clone, Copy)]
struct Doc<'n> {
    net: &'n Network,
    opts: WriteOptions,
}

impl Doc<'_> {
    fn newline_if_flat(&self, xml: &mut Xml<'_>) {
        if !self.opts.indent {
            xml.raw(b"\n");
        }
    }

    /// The text of the global `<declaration>`, escaped.
    fn declarations(&self) -> io::Result<Vec<u8>> {
        xml::escaped_text_of(|w| {
            if self.opts.comments {
                w.write_str("// Generated by plp-uppaal from a PLP system. All channels are broadcast (UPPAAL-SMC).\n")?;
            }
            write_declarations(w, self.net)
        })
    }

    /// The document; `declarations` is the escaped text of the global
    /// `<declaration>` (see [`Doc::declarations`]).
    fn document(
        &self,
        xml: &mut Xml<'_>,
        templates: &[Template],
        declarations: Vec<u8>,
        queries: &[QueryText],
    ) -> io::Result<()> {
        xml.markup(r#"<?xml version="1.0" encoding="utf-8"?>"#);
        self.newline_if_flat(xml);
        xml.markup(&format!("<!DOCTYPE {DOCTYPE}>"));
        self.newline_if_flat(xml);
        xml.start("nta");
        xml.start("declaration");
        xml.escaped_text(&declarations)?;
        drop(declarations);
        xml.end("declaration");
        self.newline_if_flat(xml);
        self.templates(xml, templates)?;
        self.system(xml, templates)?;
        self.newline_if_flat(xml);
        if !queries.is_empty() {
            xml.start("queries");
            for q in queries {
                xml.start("query");
                xml.text_elem("formula", None, &q.formula);
                xml.text_elem("comment", None, q.comment.as_deref().unwrap_or(""));
                xml.end("query");
            }
            xml.end("queries");
            self.newline_if_flat(xml);
        }
        xml.end("nta");
        xml.raw(b"\n");
        Ok(())
    }

    /// Every template, in order. Consecutive small templates are rendered in
    /// parallel, in chunks of about [`CHUNK_WEIGHT`] elements; a large one
    /// is written directly (its locations and transitions in parallel), so
    /// that no part held in memory is large.
    fn templates(&self, xml: &mut Xml<'_>, templates: &[Template]) -> io::Result<()> {
        // Ids are numbered in document order: each template's first id.
        let mut bases = Vec::with_capacity(templates.len());
        let mut next = 0u64;
        for t in templates {
            bases.push(next);
            if let Some(a) = self.net.automaton(t.rep) {
                next += (a.locations().len() + a.branchpoints().len()) as u64;
            }
        }
        let render = |x: &mut Xml<'_>, i: usize| -> io::Result<()> {
            self.template(x, &templates[i], bases[i])?;
            self.newline_if_flat(x);
            Ok(())
        };
        let mut chunks = Vec::new();
        let mut start = 0;
        let mut weight = 0;
        for (i, t) in templates.iter().enumerate() {
            let w = self.net.automaton(t.rep).map_or(0, |a| {
                a.locations().len() + a.branchpoints().len() + a.edges().len()
            });
            if w >= LARGE_TEMPLATE {
                if start < i {
                    chunks.push(start..i);
                }
                in_parallel(xml, &chunks, &render)?;
                chunks.clear();
                render(xml, i)?;
                xml.flush_if_full()?;
                start = i + 1;
                weight = 0;
                continue;
            }
            weight += w + 1;
            if weight >= CHUNK_WEIGHT {
                chunks.push(start..i + 1);
                start = i + 1;
                weight = 0;
                if chunks.len() == BATCH {
                    in_parallel(xml, &chunks, &render)?;
                    chunks.clear();
                }
            }
        }
        if start < templates.len() {
            chunks.push(start..templates.len());
        }
        in_parallel(xml, &chunks, &render)
    }

    /// One template; its ids start at `base`.
    fn template(&self, xml: &mut Xml<'_>, t: &Template, base: u64) -> io::Result<()> {
        let Some(rep) = self.net.automaton(t.rep) else {
            return Ok(());
        };
        match &t.shared {
            None => self.template_body(xml, self.net, rep, rep.name(), None, base, &|w| {
                writeln!(w, "// {}", rep.origin())
            }),
            Some(s) => {
                let (mini, a, params) = share::template_view(self.net, rep, s);
                self.template_body(xml, &mini, &a, &s.name, Some(&params), base, &|w| {
                    writeln!(
                        w,
                        "// Shared by {} automata (see their instantiations in <system>), e.g. {}",
                        t.members.len(),
                        rep.origin()
                    )
                })
            }
        }
    }

    /// A template: `a` over `net`, named `name`, with the `<declaration>`
    /// printed by `decl` when comments are written.
    #[allow(clippy::too_many_arguments)]
    fn template_body(
        &self,
        xml: &mut Xml<'_>,
        net: &Network,
        a: &Automaton,
        name: &str,
        params: Option<&str>,
        base: u64,
        decl: &dyn Fn(&mut dyn fmt::Write) -> fmt::Result,
    ) -> io::Result<()> {
        let body = Body {
            net,
            a,
            lay: self.opts.layout.then(|| Layout::of(a)),
            base,
            comments: self.opts.comments,
        };
        xml.start("template");
        xml.text_elem("name", body.lay.as_ref().map(|_| (5, 5)), name);
        if let Some(p) = params.filter(|p| !p.is_empty()) {
            xml.text_elem("parameter", None, p);
        }
        if self.opts.comments {
            xml.start("declaration");
            xml.text_with(decl)?;
            xml.end("declaration");
        }
        each(xml, a.locations().len(), |x, i| body.location(x, i))?;
        for i in 0..a.branchpoints().len() {
            xml.begin("branchpoint");
            xml.attr_id("id", base + (a.locations().len() + i) as u64);
            xml.xy(body.lay.as_ref().map(|ly| ly.branchpoint(i)));
            xml.close();
        }
        if let Some(init) = a.initial() {
            xml.begin("init");
            xml.attr_id("ref", body.id_of(Node::Location(init)));
            xml.close();
        }
        each(xml, a.edges().len(), |x, i| body.edge(x, i))?;
        xml.end("template");
        Ok(())
    }

    fn system(&self, xml: &mut Xml<'_>, templates: &[Template]) -> io::Result<()> {
        let net = self.net;
        let comments = self.opts.comments;
        xml.start("system");
        // The instantiations of shared templates, rendered in parallel in
        // parts of [`INSTANCES_PER_PART`] lines, a batch at a time.
        let mut parts = Vec::new();
        for t in templates {
            if let Some(s) = &t.shared {
                for start in (0..t.members.len()).step_by(INSTANCES_PER_PART) {
                    parts.push((t, s, start..t.members.len().min(start + INSTANCES_PER_PART)));
                }
            }
        }
        let any_shared = !parts.is_empty();
        if any_shared && comments {
            xml.stream(|w| {
                w.write_str("// Instances of shared templates: process = template(its globals);\n")
            })?;
        }
        for batch in parts.chunks(BATCH) {
            let texts: Vec<io::Result<Vec<u8>>> = batch
                .par_iter()
                .map(|(t, s, members)| {
                    xml::escaped_text_of(|w| {
                        members.clone().try_for_each(|m| self.instance(w, t, s, m))
                    })
                })
                .collect();
            for text in texts {
                xml.escaped_text(&text?)?;
            }
        }
        xml.stream(|w| {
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
        })?;
        xml.end("system");
        Ok(())
    }

    /// The instantiation line of member `m` of shared template `t`.
    fn instance(
        &self,
        w: &mut dyn fmt::Write,
        t: &Template,
        s: &share::SharedTemplate,
        m: usize,
    ) -> fmt::Result {
        let Some(a) = t.members.get(m).and_then(|id| self.net.automaton(*id)) else {
            return Ok(());
        };
        w.write_str(a.name())?;
        w.write_str(" = ")?;
        w.write_str(&s.name)?;
        w.write_char('(')?;
        for (k, arg) in share::argument_names(self.net, s, m).enumerate() {
            if k > 0 {
                w.write_str(", ")?;
            }
            w.write_str(arg)?;
        }
        w.write_str(");")?;
        if self.opts.comments {
            write!(w, " // {}", a.origin())?;
        }
        w.write_char('\n')
    }
}

/// The instantiation lines of the `<system>` are rendered in parallel parts
/// of this many.
const INSTANCES_PER_PART: usize = 1024;

/// A template is written directly (not as a part of a parallel chunk) from
/// this many elements (locations, branchpoints, transitions) on.
const LARGE_TEMPLATE: usize = 4096;

/// Parts rendered in parallel hold about this many elements each.
const CHUNK_WEIGHT: usize = 1024;

/// At most this many parts are held in memory at once.
const BATCH: usize = 4;

/// Renders the items of `chunks` (ranges of item indices, in order) in
/// parallel, one part per chunk, and appends the parts in order.
fn in_parallel<F>(xml: &mut Xml<'_>, chunks: &[Range<usize>], render: &F) -> io::Result<()>
where
    F: Fn(&mut Xml<'_>, usize) -> io::Result<()> + Sync,
{
    let fork = xml.fork();
    let parts: Vec<io::Result<Vec<u8>>> = chunks
        .par_iter()
        .map(|r| {
            let mut part = fork.part();
            for i in r.clone() {
                render(&mut part, i)?;
            }
            Ok(part.into_bytes())
        })
        .collect();
    for p in parts {
        xml.append(&p?)?;
    }
    Ok(())
}

/// Renders items `0..n` in order: a long list in parallel, in batches of
/// parts of [`CHUNK_WEIGHT`] items.
fn each<F>(xml: &mut Xml<'_>, n: usize, render: F) -> io::Result<()>
where
    F: Fn(&mut Xml<'_>, usize) -> io::Result<()> + Sync,
{
    if n < 2 * CHUNK_WEIGHT {
        for i in 0..n {
            render(xml, i)?;
        }
        return xml.flush_if_full();
    }
    let chunks: Vec<Range<usize>> = (0..n)
        .step_by(CHUNK_WEIGHT)
        .map(|s| s..n.min(s + CHUNK_WEIGHT))
        .collect();
    for batch in chunks.chunks(BATCH) {
        in_parallel(xml, batch, &render)?;
    }
    Ok(())
}

/// The parts of one template's body: its automaton (over the network whose
/// names it prints), layout and first id.
struct Body<'a> {
    net: &'a Network,
    a: &'a Automaton,
    lay: Option<Layout>,
    base: u64,
    comments: bool,
}

impl Body<'_> {
    fn id_of(&self, n: Node) -> u64 {
        match n {
            Node::Location(l) => self.base + u64::from(l.0),
            Node::Branchpoint(b) => self.base + self.a.locations().len() as u64 + u64::from(b.0),
        }
    }

    fn location(&self, xml: &mut Xml<'_>, i: usize) -> io::Result<()> {
        let Some(l) = self.a.locations().get(i) else {
            return Ok(());
        };
        let pos = self.lay.as_ref().map(|ly| ly.location(i));
        xml.begin("location");
        xml.attr_id("id", self.base + i as u64);
        xml.xy(pos);
        xml.open();
        xml.text_elem("name", pos.map(layout::location_name_pos), l.name());
        let mut k = 0;
        let mut next_pos = || {
            let p = pos.map(|p| layout::location_label_pos(p, k));
            k += 1;
            p
        };
        if let Some(inv) = &l.invariant {
            label(xml, "invariant", next_pos(), |w| {
                write_expr(w, inv, self.net)
            })?;
        }
        if let Some(rate) = l.rate {
            label(xml, "exponentialrate", next_pos(), |w| write!(w, "{rate}"))?;
        }
        if self.comments && prints_something(&l.origin) {
            label(xml, "comments", next_pos(), |w| write!(w, "{}", l.origin))?;
        }
        match l.kind {
            LocationKind::Normal => {}
            LocationKind::Urgent => xml.empty("urgent"),
            LocationKind::Committed => xml.empty("committed"),
        }
        xml.end("location");
        Ok(())
    }

    fn edge(&self, xml: &mut Xml<'_>, i: usize) -> io::Result<()> {
        let Some(e) = self.a.edges().get(i) else {
            return Ok(());
        };
        let el = self.lay.as_ref().and_then(|ly| ly.edge(i));
        xml.start("transition");
        xml.begin("source");
        xml.attr_id("ref", self.id_of(e.source));
        xml.close();
        xml.begin("target");
        xml.attr_id("ref", self.id_of(e.target));
        xml.close();
        let mut k = 0;
        let mut next_pos = || {
            let p = el.map(|el| layout::edge_label_pos(el.label, k));
            k += 1;
            p
        };
        let net = self.net;
        if let Some(g) = &e.guard {
            label(xml, "guard", next_pos(), |w| write_expr(w, g, net))?;
        }
        if let Some(sy) = &e.sync {
            label(xml, "synchronisation", next_pos(), |w| {
                write_sync(w, sy, net)
            })?;
        }
        if !e.updates.is_empty() {
            label(xml, "assignment", next_pos(), |w| {
                write_updates(w, &e.updates, net)
            })?;
        }
        if self.comments
            && let Node::Branchpoint(b) = e.target
            && let Some(bp) = self.a.branchpoint(b)
            && !bp.origin.role.is_empty()
        {
            label(xml, "comments", next_pos(), |w| {
                write!(w, "to branchpoint: {}", bp.origin)
            })?;
        }
        if let Some(wt) = e.weight {
            label(xml, "probability", next_pos(), |w| write!(w, "{wt}"))?;
        }
        if let Some(el) = el {
            for &(x, y) in &el.nails {
                xml.begin("nail");
                xml.xy(Some((x, y)));
                xml.close();
            }
        }
        xml.end("transition");
        Ok(())
    }
}

/// `<label kind=… x=… y=…>text</label>`, the text printed by `f`.
fn label(
    xml: &mut Xml<'_>,
    kind: &str,
    pos: Option<(i32, i32)>,
    f: impl FnOnce(&mut dyn fmt::Write) -> fmt::Result,
) -> io::Result<()> {
    xml.begin("label");
    xml.attr("kind", kind);
    xml.xy(pos);
    xml.open();
    xml.text_with(f)?;
    xml.end("label");
    Ok(())
}

/// Whether `v` prints as a non-empty text (a location without origin gets
/// no comment).
fn prints_something(v: &impl fmt::Display) -> bool {
    struct Probe(bool);
    impl fmt::Write for Probe {
        fn write_str(&mut self, s: &str) -> fmt::Result {
            self.0 |= !s.is_empty();
            Ok(())
        }
    }
    let mut p = Probe(false);
    // The probe never fails.
    let _ = fmt::Write::write_fmt(&mut p, format_args!("{v}"));
    p.0
}
