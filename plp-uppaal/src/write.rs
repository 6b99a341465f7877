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
//! The markup is emitted by the `xml` module into blocks of about 128 KB;
//! nothing holds the document. Every text node is escaped (`<`, `>`, `&`,
//! `\r`). The global declarations, the templates (consecutive small ones
//! together, a large one's locations and transitions in lists of about a
//! thousand), the instantiation lines of the `system` element and the
//! `system` line are **parts** rendered on the rayon pool; the thread that
//! called the writer plans the templates (while the declarations render),
//! emits the little markup between parts, and writes each part as soon as
//! it and everything before it are done — the output is written while later
//! parts render, at most a fixed number of parts are outstanding (bounded
//! memory), and the bytes are the same whatever the number of threads.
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

use std::collections::VecDeque;
use std::fmt;
use std::fs;
use std::io::{self, Write};
use std::ops::Range;
use std::panic;
use std::path::{Path, PathBuf};
use std::sync::mpsc;

use plp_core::diagnostic::{Code, Diagnostic, ModelPath};
use plp_core::ir::print::{write_declarations, write_expr, write_sync, write_updates};
use plp_core::ir::{Automaton, LocationKind, Network, Node};
use rayon::ScopeFifo;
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
/// `out` is buffered internally and written on the calling thread (it
/// need not be `Send`); pass a plain [`fs::File`], a socket or
/// [`io::sink()`]. Nothing is written when a query or the network is
/// rejected; when `out` fails, the error is returned once the parts being
/// rendered are done. May be called from inside a rayon pool (of any size).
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
    let mut out = io::BufWriter::with_capacity(SMALL_WRITES, out);
    let mut sink = Sink::new(&mut out, options.indent);
    let doc = Doc {
        net,
        opts: *options,
    };
    rayon::in_place_scope_fifo(|scope| doc.document(scope, &mut sink, queries))?;
    sink.finish()?;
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
        .find_map_first(|a| preflight_automaton(net, a).err())
    {
        Some(e) => Err(e),
        None => Ok(()),
    }
}

fn preflight_automaton(net: &Network, a: &Automaton) -> Result<(), WriteError> {
    if net.base_of(a).is_some() {
        // Its base (in the network, so checked too) has the same nodes.
        return Ok(());
    }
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

/// The id bases of the templates and the parts of the `system` element,
/// computed once the templates are planned.
struct Plan<'t> {
    templates: &'t [Template],
    /// Per template, its first id (ids are numbered in document order).
    bases: Vec<u64>,
    /// The instantiation lines of shared templates, in parts of
    /// [`INSTANCES_PER_PART`] lines: template, its shared form, members.
    instances: Vec<(&'t Template, &'t share::SharedTemplate, Range<usize>)>,
}

impl<'n> Doc<'n> {
    fn newline_if_flat(&self, xml: &mut Xml) {
        if !self.opts.indent {
            xml.raw(b"\n");
        }
    }

    /// The global `<declaration>` element (its text printed whole, then
    /// escaped).
    fn declaration(&self, xml: &mut Xml) -> io::Result<()> {
        xml.start("declaration");
        let text = xml::escaped_text_of(|w| {
            if self.opts.comments {
                w.write_str("// Generated by plp-uppaal from a PLP system. All channels are broadcast (UPPAAL-SMC).\n")?;
            }
            write_declarations(w, self.net)
        })?;
        xml.escaped_text(text);
        xml.end("declaration");
        self.newline_if_flat(xml);
        Ok(())
    }

    /// The document. The global declarations are rendered on another thread
    /// while the templates are planned; everything after them is rendered
    /// in parts, on other threads, and written in order.
    fn document<'s>(
        self,
        scope: &ScopeFifo<'s>,
        sink: &mut Sink<'_>,
        queries: &[QueryText],
    ) -> io::Result<()>
    where
        'n: 's,
    {
        let xml = &mut sink.xml;
        xml.markup(r#"<?xml version="1.0" encoding="utf-8"?>"#);
        self.newline_if_flat(xml);
        xml.markup(&format!("<!DOCTYPE {DOCTYPE}>"));
        self.newline_if_flat(xml);
        xml.start("nta");
        sink.spawn(scope, false, move |x| self.declaration(x))?;
        let templates = share::plan(self.net, self.opts.share_templates, self.opts.comments);
        let plan = self.plan(&templates);
        rayon::in_place_scope_fifo(|scope| {
            self.templates(scope, sink, &plan)?;
            self.system(scope, sink, &plan)
        })?;
        let xml = &mut sink.xml;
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

    /// Ids and parts of the document once the templates are known.
    fn plan<'t>(&self, templates: &'t [Template]) -> Plan<'t> {
        let mut bases = Vec::with_capacity(templates.len());
        let mut next = 0u64;
        for t in templates {
            bases.push(next);
            if let Some(a) = self.net.automaton(t.rep) {
                next += (a.location_count() + a.branchpoint_count()) as u64;
            }
        }
        let mut instances = Vec::new();
        for t in templates {
            if let Some(s) = &t.shared {
                for start in (0..t.members.len()).step_by(INSTANCES_PER_PART) {
                    let end = t.members.len().min(start + INSTANCES_PER_PART);
                    instances.push((t, s, start..end));
                }
            }
        }
        Plan {
            templates,
            bases,
            instances,
        }
    }

    /// Every template, in order. Consecutive small templates are rendered
    /// in parts of about [`CHUNK_WEIGHT`] elements; a large one is written
    /// directly, its locations and transitions in parts, so that no part
    /// held in memory is large.
    fn templates<'s, 't: 's>(
        self,
        scope: &ScopeFifo<'s>,
        sink: &mut Sink<'_>,
        plan: &'t Plan<'t>,
    ) -> io::Result<()>
    where
        'n: 's,
    {
        let templates = plan.templates;
        let chunk = |sink: &mut Sink<'_>, r: Range<usize>| {
            sink.spawn(scope, false, move |x| {
                for i in r {
                    self.template(x, &templates[i], plan.bases[i])?;
                    self.newline_if_flat(x);
                    x.flush_if_full();
                }
                Ok(())
            })
        };
        let mut start = 0;
        let mut weight = 0;
        for (i, t) in templates.iter().enumerate() {
            let w = self.net.automaton(t.rep).map_or(0, |a| {
                a.location_count() + a.branchpoint_count() + a.edge_count()
            });
            if w >= LARGE_TEMPLATE {
                if start < i {
                    chunk(sink, start..i)?;
                }
                self.large_template(sink, t, plan.bases[i])?;
                start = i + 1;
                weight = 0;
                continue;
            }
            weight += w + 1;
            if weight >= CHUNK_WEIGHT {
                chunk(sink, start..i + 1)?;
                start = i + 1;
                weight = 0;
            }
        }
        if start < templates.len() {
            chunk(sink, start..templates.len())?;
        }
        Ok(())
    }

    /// One template; its ids start at `base`.
    fn template(&self, xml: &mut Xml, t: &Template, base: u64) -> io::Result<()> {
        let Some(rep) = self.net.automaton(t.rep) else {
            return Ok(());
        };
        match &t.shared {
            None => {
                // An instance's renamed tables are built for this template
                // only: written once, they need not stay.
                let rep = rep.standalone();
                let body = self.body(self.net, &rep, base);
                self.template_head(xml, &body, rep.name(), None, &|w| unshared_comment(w, &rep))?;
                body.locations(xml, 0..rep.locations().len())?;
                body.branchpoints(xml, 0..rep.branchpoints().len());
                body.init(xml);
                body.edges(xml, 0..rep.edges().len())?;
            }
            Some(s) => {
                let (mini, a, params) = share::template_view(self.net, rep, s);
                let body = self.body(&mini, &a, base);
                self.template_head(xml, &body, &s.name, Some(&params), &|w| {
                    shared_comment(w, t, rep)
                })?;
                body.locations(xml, 0..a.locations().len())?;
                body.branchpoints(xml, 0..a.branchpoints().len());
                body.init(xml);
                body.edges(xml, 0..a.edges().len())?;
            }
        }
        xml.end("template");
        Ok(())
    }

    /// A large template, written directly: its locations, branchpoints and
    /// transitions in parts rendered in parallel. Its ids start at `base`.
    fn large_template(&self, sink: &mut Sink<'_>, t: &Template, base: u64) -> io::Result<()> {
        let Some(rep) = self.net.automaton(t.rep) else {
            return Ok(());
        };
        match &t.shared {
            None => {
                let body = self.body(self.net, rep, base);
                self.template_head(&mut sink.xml, &body, rep.name(), None, &|w| {
                    unshared_comment(w, rep)
                })?;
                large_body(sink, &body)?;
            }
            Some(s) => {
                let (mini, a, params) = share::template_view(self.net, rep, s);
                let body = self.body(&mini, &a, base);
                self.template_head(&mut sink.xml, &body, &s.name, Some(&params), &|w| {
                    shared_comment(w, t, rep)
                })?;
                large_body(sink, &body)?;
            }
        }
        sink.xml.end("template");
        self.newline_if_flat(&mut sink.xml);
        sink.flush_emitted()
    }

    /// What a template's elements are rendered from: `a` over `net`, its
    /// layout, ids from `base`.
    fn body<'a>(&self, net: &'a Network, a: &'a Automaton, base: u64) -> Body<'a> {
        Body {
            net,
            a,
            lay: self.opts.layout.then(|| Layout::of(a)),
            base,
            comments: self.opts.comments,
        }
    }

    /// `<template>`, its name, parameters and (when comments are written)
    /// the `<declaration>` printed by `decl`.
    fn template_head(
        &self,
        xml: &mut Xml,
        body: &Body<'_>,
        name: &str,
        params: Option<&str>,
        decl: &dyn Fn(&mut dyn fmt::Write) -> fmt::Result,
    ) -> io::Result<()> {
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
        Ok(())
    }

    /// The `<system>` element: the instantiations of shared templates and
    /// the `system` line, rendered in parts in parallel.
    fn system<'s, 't: 's>(
        self,
        scope: &ScopeFifo<'s>,
        sink: &mut Sink<'_>,
        plan: &'t Plan<'t>,
    ) -> io::Result<()>
    where
        'n: 's,
    {
        let net = self.net;
        let comments = self.opts.comments;
        sink.xml.start("system");
        let any_shared = !plan.instances.is_empty();
        if any_shared && comments {
            sink.xml.stream(|w| {
                w.write_str("// Instances of shared templates: process = template(its globals);\n")
            })?;
        }
        for (t, s, members) in &plan.instances {
            let members = members.clone();
            sink.spawn(scope, true, move |x| {
                let text = xml::escaped_text_of(|w| {
                    members.clone().try_for_each(|m| self.instance(w, t, s, m))
                })?;
                x.escaped_text(text);
                Ok(())
            })?;
        }
        sink.spawn(scope, true, move |x| {
            x.stream(|w| {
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
        })?;
        sink.xml.end("system");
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
            w.write_str(" // ")?;
            write!(w, "{}", a.origin())?;
        }
        w.write_char('\n')
    }
}

/// The `<declaration>` comment of an unshared template.
fn unshared_comment(w: &mut dyn fmt::Write, rep: &Automaton) -> fmt::Result {
    w.write_str("// ")?;
    write!(w, "{}", rep.origin())?;
    w.write_char('\n')
}

/// The `<declaration>` comment of a shared template.
fn shared_comment(w: &mut dyn fmt::Write, t: &Template, rep: &Automaton) -> fmt::Result {
    writeln!(
        w,
        "// Shared by {} automata (see their instantiations in <system>), e.g. {}",
        t.members.len(),
        rep.origin()
    )
}

/// The locations, branchpoints, initial location and transitions of a
/// large template, the long lists in parts rendered in parallel.
fn large_body(sink: &mut Sink<'_>, body: &Body<'_>) -> io::Result<()> {
    let a = body.a;
    let locations = |x: &mut Xml, r| body.locations(x, r);
    let branchpoints = |x: &mut Xml, r| {
        body.branchpoints(x, r);
        Ok(())
    };
    let edges = |x: &mut Xml, r| body.edges(x, r);
    rayon::in_place_scope_fifo(|scope| {
        sink.each(scope, a.locations().len(), &locations)?;
        sink.each(scope, a.branchpoints().len(), &branchpoints)?;
        body.init(&mut sink.xml);
        sink.each(scope, a.edges().len(), &edges)
    })
}

/// The instantiation lines of the `<system>` are rendered in parallel parts
/// of this many.
const INSTANCES_PER_PART: usize = 1024;

/// A template is written directly (not as a part of a parallel chunk) from
/// this many elements (locations, branchpoints, transitions) on.
const LARGE_TEMPLATE: usize = 4096;

/// Parts rendered in parallel hold about this many elements each.
const CHUNK_WEIGHT: usize = 1024;

/// At most this many parts are rendered, or wait to be written, at once.
const IN_FLIGHT: usize = 16;

/// The output: small writes are gathered up to this many bytes (blocks are
/// larger and written as they are).
const SMALL_WRITES: usize = 1 << 16;

/// What a part rendered on another thread gives: its blocks, or why it
/// failed, or the panic it raised.
type PartResult = std::thread::Result<io::Result<Vec<Vec<u8>>>>;

/// What goes to the output, in document order.
enum Slot {
    /// Markup emitted by the writer's own thread.
    Bytes(Vec<Vec<u8>>),
    /// The next part rendered on another thread (see [`Sink::spawn`]).
    Part,
}

/// The document's emitter and its output, and the parts rendered on other
/// threads: each part is numbered as it is spawned and written in that
/// order, together with the markup emitted around it, as soon as it and
/// everything before it are done. At most [`IN_FLIGHT`] parts are
/// outstanding (rendering, or done and waiting for an earlier one), so the
/// memory held stays bounded while the output is written on this thread
/// and the parts are rendered on the others.
struct Sink<'o> {
    out: &'o mut dyn Write,
    /// The document's emitter (the markup between parts).
    xml: Xml,
    queue: VecDeque<Slot>,
    /// The results of the outstanding parts, the oldest first.
    done: VecDeque<Option<io::Result<Vec<Vec<u8>>>>>,
    /// The number of the oldest outstanding part.
    first: u64,
    tx: mpsc::Sender<(u64, PartResult)>,
    rx: mpsc::Receiver<(u64, PartResult)>,
}

impl<'o> Sink<'o> {
    fn new(out: &'o mut dyn Write, indent: bool) -> Sink<'o> {
        let (tx, rx) = mpsc::channel();
        Sink {
            out,
            xml: Xml::new(indent),
            queue: VecDeque::new(),
            done: VecDeque::new(),
            first: 0,
            tx,
            rx,
        }
    }

    /// Renders a part with `render` on another thread, placed here in the
    /// document; it ends on a tag, or on a text (`ends_on_text`).
    fn spawn<'s, F>(
        &mut self,
        scope: &ScopeFifo<'s>,
        ends_on_text: bool,
        render: F,
    ) -> io::Result<()>
    where
        F: FnOnce(&mut Xml) -> io::Result<()> + Send + 's,
    {
        self.queue_emitted();
        while self.done.len() >= IN_FLIGHT {
            self.wait()?;
        }
        let number = self.first + self.done.len() as u64;
        let fork = self.xml.fork();
        let tx = self.tx.clone();
        scope.spawn_fifo(move |_| {
            let result = panic::catch_unwind(panic::AssertUnwindSafe(|| {
                let mut part = fork.part();
                render(&mut part).map(|()| part.into_blocks())
            }));
            // The sink outlives the scope: it receives every part.
            let _ = tx.send((number, result));
        });
        self.queue.push_back(Slot::Part);
        self.done.push_back(None);
        self.xml.after_part(ends_on_text);
        self.poll()
    }

    /// Renders items `0..n` in order with `render` (given a range of
    /// items): a long list in parts of [`CHUNK_WEIGHT`] items on other
    /// threads, a short one here.
    fn each<'s, F>(&mut self, scope: &ScopeFifo<'s>, n: usize, render: &'s F) -> io::Result<()>
    where
        F: Fn(&mut Xml, Range<usize>) -> io::Result<()> + Sync,
    {
        if n < 2 * CHUNK_WEIGHT {
            render(&mut self.xml, 0..n)?;
            return self.flush_emitted();
        }
        for start in (0..n).step_by(CHUNK_WEIGHT) {
            let r = start..n.min(start + CHUNK_WEIGHT);
            self.spawn(scope, false, move |x| render(x, r))?;
        }
        Ok(())
    }

    /// Queues the markup emitted so far.
    fn queue_emitted(&mut self) {
        let blocks = self.xml.take_blocks();
        if !blocks.is_empty() {
            self.queue.push_back(Slot::Bytes(blocks));
        }
    }

    /// Writes the full blocks emitted here, and whatever is ready.
    fn flush_emitted(&mut self) -> io::Result<()> {
        if self.xml.has_blocks() {
            self.queue_emitted();
        }
        self.poll()
    }

    /// Takes the parts done so far and writes what is ready.
    fn poll(&mut self) -> io::Result<()> {
        while let Ok(message) = self.rx.try_recv() {
            self.record(message);
        }
        self.write_ready()
    }

    /// Waits for a part to be done (working on the thread pool's parts
    /// meanwhile when this thread belongs to it), then writes what is ready.
    fn wait(&mut self) -> io::Result<()> {
        let message = loop {
            if let Ok(m) = self.rx.try_recv() {
                break Some(m);
            }
            match rayon::yield_now() {
                Some(rayon::Yield::Executed) => {}
                // Not a pool thread, or nothing left to take: the parts
                // are rendering on the pool's other threads.
                Some(rayon::Yield::Idle) | None => break self.rx.recv().ok(),
            }
        };
        if let Some(m) = message {
            self.record(m);
        }
        self.write_ready()
    }

    /// Keeps a part that is done (a panic while rendering it is raised here).
    fn record(&mut self, (number, result): (u64, PartResult)) {
        let result = result.unwrap_or_else(|p| panic::resume_unwind(p));
        let slot = usize::try_from(number - self.first)
            .ok()
            .and_then(|i| self.done.get_mut(i));
        if let Some(slot) = slot {
            *slot = Some(result);
        }
    }

    /// Writes the queue up to the first part not done yet.
    fn write_ready(&mut self) -> io::Result<()> {
        loop {
            match self.queue.front() {
                Some(Slot::Bytes(_)) => {
                    if let Some(Slot::Bytes(blocks)) = self.queue.pop_front() {
                        write_blocks(self.out, &blocks)?;
                    }
                }
                Some(Slot::Part) if matches!(self.done.front(), Some(Some(_))) => {
                    self.queue.pop_front();
                    self.first += 1;
                    if let Some(Some(result)) = self.done.pop_front() {
                        write_blocks(self.out, &result?)?;
                    }
                }
                Some(Slot::Part) | None => return Ok(()),
            }
        }
    }

    /// Writes everything (every part was spawned in a scope that has
    /// ended, so all are done) and flushes the output.
    fn finish(mut self) -> io::Result<()> {
        self.queue_emitted();
        self.write_ready()?;
        while !self.queue.is_empty() {
            self.wait()?;
        }
        self.out.flush()
    }
}

fn write_blocks(out: &mut dyn Write, blocks: &[Vec<u8>]) -> io::Result<()> {
    blocks.iter().try_for_each(|b| out.write_all(b))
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

    /// Locations `r`, in order.
    fn locations(&self, xml: &mut Xml, r: Range<usize>) -> io::Result<()> {
        for i in r {
            self.location(xml, i)?;
            xml.flush_if_full();
        }
        Ok(())
    }

    /// Branchpoints `r`, in order.
    fn branchpoints(&self, xml: &mut Xml, r: Range<usize>) {
        for i in r {
            xml.begin("branchpoint");
            xml.attr_id("id", self.base + (self.a.locations().len() + i) as u64);
            xml.xy(self.lay.as_ref().map(|ly| ly.branchpoint(i)));
            xml.close();
            xml.flush_if_full();
        }
    }

    /// The `<init>` element.
    fn init(&self, xml: &mut Xml) {
        if let Some(init) = self.a.initial() {
            xml.begin("init");
            xml.attr_id("ref", self.id_of(Node::Location(init)));
            xml.close();
        }
    }

    /// Transitions `r`, in order.
    fn edges(&self, xml: &mut Xml, r: Range<usize>) -> io::Result<()> {
        for i in r {
            self.edge(xml, i)?;
            xml.flush_if_full();
        }
        Ok(())
    }

    fn location(&self, xml: &mut Xml, i: usize) -> io::Result<()> {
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
        if self.comments && !l.origin.is_empty() {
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

    fn edge(&self, xml: &mut Xml, i: usize) -> io::Result<()> {
        let Some(e) = self.a.edges().get(i) else {
            return Ok(());
        };
        let el = self.lay.as_ref().and_then(|ly| ly.edge(i, e));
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
                w.write_str("to branchpoint: ")?;
                write!(w, "{}", bp.origin)
            })?;
        }
        if let Some(wt) = e.weight {
            label(xml, "probability", next_pos(), |w| write!(w, "{wt}"))?;
        }
        if let Some(el) = el {
            for &(x, y) in el.nails() {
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
    xml: &mut Xml,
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
