//! A small XML element tree with source positions, read with quick-xml.
//!
//! The readers of this crate work on a whole-document tree: every element
//! knows its local name (namespace prefixes are stripped, as the original
//! tool did), its attributes, its child elements and the line and column of
//! its `<`. Comments, processing instructions, the XML declaration and the
//! document type are skipped; text content is kept only to report stray text.
//! Names and values borrow from the document's text (an attribute value is
//! copied only when it holds an entity or a character reference). The
//! element and attribute lists, and those copied values, live in an
//! [`Arena`] that the caller owns: a tree is freed all at once with its
//! arena, and an arena that is reset for each of many documents reads
//! them without allocating at all once it has grown to the largest.
//!
//! Reading never panics: malformed or truncated input gives one
//! [`Code::XmlSyntax`] diagnostic at the place where the problem was found.
//!
//! Plain documents (the common case) are read in one pass by a small reader
//! of their own (`plain`); anything else, and every document with an error,
//! is read by quick-xml, which also gives the diagnostics. Both give the same
//! tree.
//!
//! ```
//! use plp_xml::xml::{Arena, parse_document};
//! let arena = Arena::new();
//! let root = parse_document("<a x=\"1\">\n  <b/>\n</a>", "t.xml", &arena).unwrap();
//! assert_eq!(root.name, "a");
//! assert_eq!(root.attr("x"), Some("1"));
//! assert_eq!(root.children[0].pos.line, 2);
//! assert_eq!(root.children[0].pos.column, 3);
//! ```

use plp_core::diagnostic::{Code, Diagnostic, SourceLocation};
use quick_xml::XmlVersion;
use quick_xml::events::{BytesStart, Event};
use quick_xml::reader::Reader;

mod plain;

/// The deepest element nesting accepted (the readers recurse over the tree).
pub const MAX_DEPTH: usize = 256;

/// A 1-based line and column (in characters) in a source text.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Pos {
    /// 1-based line.
    pub line: usize,
    /// 1-based column, counted in characters.
    pub column: usize,
}

/// An attribute with where its name starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Attr<'a> {
    /// The local name (a prefix such as `xsi:` is stripped).
    pub name: &'a str,
    /// The value, with entities replaced: a slice of the document, or of
    /// the arena when an entity was replaced.
    pub value: &'a str,
    /// Where the attribute's name starts.
    pub pos: Pos,
}

/// An element with its attributes and children.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Element<'a> {
    /// The local name (`plps:achieve_plp` gives `achieve_plp`).
    pub name: &'a str,
    /// The name as written, with its prefix.
    pub qname: &'a str,
    /// The attributes, in document order.
    pub attrs: &'a [Attr<'a>],
    /// The child elements, in document order.
    pub children: &'a [Element<'a>],
    /// Non-whitespace text directly inside the element, concatenated.
    pub text: &'a str,
    /// Where the element's `<` is.
    pub pos: Pos,
}

/// The memory element trees live in (see the module docs).
///
/// ```
/// use plp_xml::xml::{Arena, parse_document};
/// let mut arena = Arena::new();
/// for doc in ["<a><b/></a>", "<c/>"] {
///     arena.reset();
///     let root = parse_document(doc, "t.xml", &arena).unwrap();
///     assert!(root.children.len() <= 1);
/// }
/// ```
#[derive(Debug, Default)]
pub struct Arena(bumpalo::Bump);

impl Arena {
    /// An empty arena.
    pub fn new() -> Arena {
        Arena::default()
    }

    /// Frees every tree read into this arena, keeping (the largest part
    /// of) its memory for the next.
    pub fn reset(&mut self) {
        self.0.reset();
    }

    /// A copy of the element list.
    pub(crate) fn elements<'a>(&'a self, items: &[Element<'a>]) -> &'a [Element<'a>] {
        if items.is_empty() {
            return &[];
        }
        self.0.alloc_slice_copy(items)
    }

    /// A copy of the attribute list.
    pub(crate) fn attrs<'a>(&'a self, attrs: &[Attr<'a>]) -> &'a [Attr<'a>] {
        if attrs.is_empty() {
            return &[];
        }
        self.0.alloc_slice_copy(attrs)
    }

    /// A copy of a text.
    pub(crate) fn text<'a>(&'a self, text: &str) -> &'a str {
        if text.is_empty() {
            return "";
        }
        self.0.alloc_str(text)
    }
}

impl<'a> Element<'a> {
    /// An element without children or text (both readers fill them in
    /// later, if at all).
    pub(crate) fn leaf(name: &'a str, qname: &'a str, attrs: &'a [Attr<'a>], pos: Pos) -> Self {
        Element {
            name,
            qname,
            attrs,
            children: &[],
            text: "",
            pos,
        }
    }

    /// The value of an attribute, by local name.
    pub fn attr(&self, name: &str) -> Option<&'a str> {
        self.attr_entry(name).map(|a| a.value)
    }

    /// The attribute entry, by local name.
    pub fn attr_entry(&self, name: &str) -> Option<&'a Attr<'a>> {
        self.attrs.iter().find(|a| a.name == name)
    }

    /// The first child with that name.
    pub fn child(&self, name: &str) -> Option<&'a Element<'a>> {
        self.children.iter().find(|c| c.name == name)
    }

    /// Every child with that name.
    pub fn children_named<'s>(&self, name: &'s str) -> impl Iterator<Item = &'a Element<'a>> + 's
    where
        'a: 's,
    {
        self.children.iter().filter(move |c| c.name == name)
    }
}

/// Maps byte offsets of a text to lines and columns.
#[derive(Debug, Clone)]
pub struct LineIndex<'a> {
    text: &'a str,
    starts: Vec<usize>,
    /// The last position computed (offset, line index, column), so that
    /// positions computed in increasing order on one long line cost only the
    /// distance between them.
    last: std::cell::Cell<(usize, usize, usize)>,
}

impl<'a> LineIndex<'a> {
    /// Indexes the line starts of `text`.
    pub fn new(text: &'a str) -> LineIndex<'a> {
        let mut starts = vec![0];
        starts.extend(
            text.bytes()
                .enumerate()
                .filter(|(_, b)| *b == b'\n')
                .map(|(i, _)| i + 1),
        );
        LineIndex {
            text,
            starts,
            last: std::cell::Cell::new((0, 0, 1)),
        }
    }

    /// The position of a byte offset (clamped to the text).
    pub fn pos(&self, offset: usize) -> Pos {
        let offset = offset.min(self.text.len());
        let line = match self.starts.binary_search(&offset) {
            Ok(i) => i,
            Err(i) => i.saturating_sub(1),
        };
        let start = self.starts.get(line).copied().unwrap_or(0);
        let mut end = offset;
        while end > start && !self.text.is_char_boundary(end) {
            end -= 1;
        }
        let (last_off, last_line, last_col) = self.last.get();
        let (from, base) = if last_line == line && start <= last_off && last_off <= end {
            (last_off, last_col)
        } else {
            (start, 1)
        };
        let column = self
            .text
            .get(from..end)
            .map_or(1, |s| s.chars().count() + base);
        self.last.set((end, line, column));
        Pos {
            line: line + 1,
            column,
        }
    }
}

/// A source location in `file` at `pos`.
pub fn location(file: &str, pos: Pos) -> SourceLocation {
    SourceLocation {
        file: file.to_string(),
        line: pos.line,
        column: pos.column,
    }
}

fn syntax_error(file: &str, pos: Pos, message: impl Into<String>, help: &str) -> Diagnostic {
    Diagnostic::error(Code::XmlSyntax, message)
        .in_file(location(file, pos))
        .with_help(help)
}

/// Decodes file bytes: UTF-8, with or without a byte-order mark.
///
/// # Errors
/// A [`Code::XmlSyntax`] diagnostic at the first byte that is not UTF-8.
pub fn decode(bytes: &[u8], file: &str) -> Result<String, Diagnostic> {
    match std::str::from_utf8(bytes) {
        Ok(s) => Ok(s.to_string()),
        Err(e) => {
            let good = e.valid_up_to();
            let prefix = std::str::from_utf8(&bytes[..good]).unwrap_or("");
            let pos = LineIndex::new(prefix).pos(good);
            Err(syntax_error(
                file,
                pos,
                format!("the file is not UTF-8 text (invalid byte at offset {good})"),
                "save the file as UTF-8, the encoding the original tool's examples use",
            ))
        }
    }
}

/// Parses a whole document into its root element.
///
/// # Errors
/// A [`Code::XmlSyntax`] diagnostic for malformed XML, mismatched or missing
/// end tags (a truncated file), content after the root, or no root at all.
pub fn parse_document<'a>(
    text: &'a str,
    file: &str,
    arena: &'a Arena,
) -> Result<Element<'a>, Diagnostic> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    match plain::parse(text, arena) {
        Some(root) => Ok(root),
        None => parse_general(text, file, arena),
    }
}

/// An element being read by the general reader: its children and text
/// until its end tag.
struct Open<'a> {
    el: Element<'a>,
    children: Vec<Element<'a>>,
    text: String,
}

impl<'a> Open<'a> {
    fn new(el: Element<'a>) -> Self {
        Open {
            el,
            children: Vec::new(),
            text: String::new(),
        }
    }

    /// The element with its children and text, moved into the arena.
    fn finish(self, arena: &'a Arena) -> Element<'a> {
        Element {
            children: arena.elements(&self.children),
            text: arena.text(&self.text),
            ..self.el
        }
    }
}

/// Reads any document with quick-xml: what [`plain`] does not read, and
/// every document with an error, which this reader locates and explains.
fn parse_general<'a>(
    text: &'a str,
    file: &str,
    arena: &'a Arena,
) -> Result<Element<'a>, Diagnostic> {
    let index = LineIndex::new(text);
    let mut reader = Reader::from_str(text);
    {
        let config = reader.config_mut();
        config.check_end_names = true;
        config.expand_empty_elements = false;
        config.trim_text(false);
    }
    let mut stack: Vec<Open<'a>> = Vec::new();
    let mut root: Option<Element<'a>> = None;
    loop {
        let start = usize::try_from(reader.buffer_position()).unwrap_or(usize::MAX);
        let event = match reader.read_event() {
            Ok(ev) => ev,
            Err(e) => {
                let at = usize::try_from(reader.error_position()).unwrap_or(start);
                let detail = e.to_string();
                let (message, help) = if let Some(open) = stack.last() {
                    (
                        format!("malformed XML inside `<{}>`: {detail}", open.el.qname),
                        format!(
                            "check the markup near here; `<{}>` was opened at line {}",
                            open.el.qname, open.el.pos.line
                        ),
                    )
                } else {
                    (
                        format!("malformed XML: {detail}"),
                        "check the markup near here".to_string(),
                    )
                };
                return Err(syntax_error(file, index.pos(at), message, &help));
            }
        };
        let end = usize::try_from(reader.buffer_position()).unwrap_or(usize::MAX);
        match event {
            Event::Start(e) | Event::Empty(e) if root.is_some() => {
                let _ = e;
                return Err(syntax_error(
                    file,
                    index.pos(start),
                    "content after the root element",
                    "an XML document has exactly one root element; remove what follows it",
                ));
            }
            Event::Start(e) => {
                if stack.len() >= MAX_DEPTH {
                    return Err(syntax_error(
                        file,
                        index.pos(start),
                        format!("elements are nested more than {MAX_DEPTH} deep"),
                        "no PLP, graph or configuration document needs this depth; check for unclosed elements",
                    ));
                }
                let el = element(&e, text, start, end, &index, file, arena)?;
                stack.push(Open::new(el));
            }
            Event::Empty(e) => {
                let el = element(&e, text, start, end, &index, file, arena)?;
                match stack.last_mut() {
                    Some(parent) => parent.children.push(el),
                    None => root = Some(el),
                }
            }
            Event::End(_) => {
                let Some(open) = stack.pop() else {
                    return Err(syntax_error(
                        file,
                        index.pos(start),
                        "end tag without a matching start tag",
                        "remove the end tag or add its start tag",
                    ));
                };
                let done = open.finish(arena);
                match stack.last_mut() {
                    Some(parent) => parent.children.push(done),
                    None => root = Some(done),
                }
            }
            Event::Text(t) => {
                let raw = t.xml_content(XmlVersion::Implicit1_0);
                let trimmed = raw.trim();
                if !trimmed.is_empty() {
                    match stack.last_mut() {
                        Some(parent) => parent.text.push_str(trimmed),
                        None => {
                            return Err(syntax_error(
                                file,
                                index.pos(start),
                                format!(
                                    "text `{}` outside the root element",
                                    trimmed.chars().take(20).collect::<String>()
                                ),
                                "only markup may stand outside the root element",
                            ));
                        }
                    }
                }
            }
            Event::CData(t) => {
                if let Some(parent) = stack.last_mut() {
                    parent
                        .text
                        .push_str(t.xml_content(XmlVersion::Implicit1_0).trim());
                }
            }
            Event::GeneralRef(_) => {
                if let Some(parent) = stack.last_mut() {
                    parent.text.push('&');
                }
            }
            Event::Comment(_) | Event::Decl(_) | Event::PI(_) | Event::DocType(_) => {}
            Event::Eof => break,
        }
    }
    if let Some(open) = stack.last() {
        return Err(syntax_error(
            file,
            index.pos(text.len()),
            format!(
                "unexpected end of file: `<{}>` opened at line {}, column {} is never closed",
                open.el.qname, open.el.pos.line, open.el.pos.column
            ),
            "the file looks truncated; add the missing end tags",
        ));
    }
    root.ok_or_else(|| {
        syntax_error(
            file,
            index.pos(text.len()),
            "the document has no root element",
            "the file is empty or holds only comments",
        )
    })
}

fn element<'a>(
    e: &BytesStart<'_>,
    text: &'a str,
    start: usize,
    end: usize,
    index: &LineIndex<'_>,
    file: &str,
    arena: &'a Arena,
) -> Result<Element<'a>, Diagnostic> {
    let pos = index.pos(start);
    // The tag as written, `<qname attr="…" …>`: names and plain values are
    // slices of it.
    let tag: &'a str = text.get(start..end.min(text.len())).unwrap_or("");
    let qlen = e.name().as_ref().len();
    let Some(qname) = tag.get(1..1 + qlen) else {
        return Err(syntax_error(
            file,
            pos,
            "malformed start tag",
            "write the element name right after `<`",
        ));
    };
    let name = local(qname);
    let mut attrs = Vec::new();
    let mut search_from = qlen + 1;
    for a in e.attributes() {
        let a = match a {
            Ok(a) => a,
            Err(err) => {
                return Err(syntax_error(
                    file,
                    pos,
                    format!("malformed attribute in `<{qname}>`: {err}"),
                    "attributes are written name=\"value\", each name once",
                ));
            }
        };
        let key_written: &str = a.key.as_ref();
        let value = match a.normalized_value(XmlVersion::Implicit1_0) {
            Ok(v) => v,
            Err(err) => {
                let key = key_written;
                return Err(syntax_error(
                    file,
                    pos,
                    format!("bad value of attribute `{key}` in `<{qname}>`: {err}"),
                    "escape `&` as `&amp;` and `<` as `&lt;`",
                ));
            }
        };
        let found = find_attr(tag, key_written, search_from).map(|at| (at, key_written.len()));
        let (offset, key): (usize, &'a str) = match found {
            Some((at, len)) => {
                search_from = at + len;
                (at, tag.get(at..at + len).unwrap_or(""))
            }
            None => {
                return Err(syntax_error(
                    file,
                    pos,
                    format!("malformed attribute in `<{qname}>`"),
                    "attributes are written name=\"value\", each name once",
                ));
            }
        };
        let value = match raw_value(tag, offset + key.len()) {
            Some(raw) if raw == value.as_ref() => raw,
            _ => arena.text(&value),
        };
        attrs.push(Attr {
            name: local(key),
            value,
            pos: index.pos(start + offset),
        });
    }
    Ok(Element::leaf(name, qname, arena.attrs(&attrs), pos))
}

/// The value as written of the attribute whose name ends at `after_key` in
/// `tag`: what stands between the quotes after `=`.
fn raw_value(tag: &str, after_key: usize) -> Option<&str> {
    let rest = tag
        .get(after_key..)?
        .trim_start()
        .strip_prefix('=')?
        .trim_start();
    let quote = rest.chars().next().filter(|c| *c == '"' || *c == '\'')?;
    let body = rest.get(1..)?;
    body.find(quote).and_then(|end| body.get(..end))
}

/// The offset in `tag` of the attribute name `key` followed by `=`, searching from `from`.
fn find_attr(tag: &str, key: &str, from: usize) -> Option<usize> {
    let bytes = tag.as_bytes();
    let mut i = from.min(tag.len());
    while let Some(rel) = tag.get(i..)?.find(key) {
        let at = i + rel;
        let before_ok = at == 0 || bytes.get(at - 1).is_some_and(|b| b.is_ascii_whitespace());
        let rest = tag.get(at + key.len()..).unwrap_or("");
        let after_ok = rest.trim_start().starts_with('=');
        if before_ok && after_ok {
            return Some(at);
        }
        i = at + key.len().max(1);
    }
    None
}

/// The local part of a qualified name (after the last `:`).
pub(crate) fn local(qname: &str) -> &str {
    match qname.bytes().rposition(|b| b == b':') {
        Some(colon) => qname.get(colon + 1..).unwrap_or(qname),
        None => qname,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn positions_of_elements_and_attributes() {
        let arena = Arena::new();
        let t = "\u{feff}<?xml version=\"1.0\"?>\n<r:a  k='v'\n   b=\"2\">\n <c/><!-- x --></r:a>";
        let root = parse_document(t, "f", &arena).expect("parses");
        assert_eq!(root.name, "a");
        assert_eq!(root.qname, "r:a");
        assert_eq!(root.pos, Pos { line: 2, column: 1 });
        assert_eq!(
            root.attr_entry("k").map(|a| a.pos),
            Some(Pos { line: 2, column: 7 })
        );
        assert_eq!(
            root.attr_entry("b").map(|a| a.pos),
            Some(Pos { line: 3, column: 4 })
        );
        assert_eq!(root.children[0].pos, Pos { line: 4, column: 2 });
    }

    #[test]
    fn values_borrow_unless_an_entity_is_replaced() {
        let arena = Arena::new();
        let t = "<p:a v=\"x &amp; y\" p:w = 'q' z=\"&#65;\" e=\"\"/>";
        let root = parse_document(t, "f", &arena).expect("parses");
        assert_eq!(root.name, "a");
        assert_eq!(root.attr("v"), Some("x & y"));
        let in_text = |v: &str| t.as_bytes().as_ptr_range().contains(&v.as_ptr());
        assert!(!in_text(root.attrs[0].value));
        assert_eq!(root.attr("w"), Some("q"));
        assert!(in_text(root.attrs[1].value));
        assert_eq!(
            root.attrs[1].pos,
            Pos {
                line: 1,
                column: 20
            }
        );
        assert_eq!(root.attr("z"), Some("A"));
        assert_eq!(root.attr("e"), Some(""));
    }

    #[test]
    fn truncated_file_names_the_open_element() {
        let arena = Arena::new();
        let err = parse_document("<a>\n  <b>\n", "f.xml", &arena).expect_err("truncated");
        assert_eq!(err.code, Code::XmlSyntax);
        assert!(err.message.contains("`<b>`"), "{}", err.message);
        assert_eq!(err.source.map(|s| s.line), Some(3));
    }

    #[test]
    fn mismatched_end_tag_is_located() {
        let arena = Arena::new();
        let err = parse_document("<a>\n<b></c>\n</a>", "f.xml", &arena).expect_err("mismatch");
        assert_eq!(err.code, Code::XmlSyntax);
        assert_eq!(err.source.map(|s| s.line), Some(2));
    }

    #[test]
    fn empty_and_trailing_content() {
        let arena = Arena::new();
        assert!(parse_document("", "f", &arena).is_err());
        assert!(parse_document("<!-- only -->", "f", &arena).is_err());
        assert!(parse_document("<a/><b/>", "f", &arena).is_err());
        assert!(parse_document("<a/>junk", "f", &arena).is_err());
    }

    #[test]
    fn deep_nesting_is_rejected() {
        let arena = Arena::new();
        let deep = "<a>".repeat(100_000);
        let err = parse_document(&deep, "f", &arena).expect_err("too deep");
        assert!(err.message.contains("nested"), "{}", err.message);
    }

    #[test]
    fn plain_agrees_with_general() {
        let arena = Arena::new();
        let docs = [
            "<a/>",
            "\n<?xml version=\"1.0\"?>\n<!-- c -->\n<p:a x='1' p:y = \"2\">\n  <b/> t <!-- > -- --> u\n  <c z=\"&lt;=\"></c >\n</p:a>\n<?pi x?>\n",
            "<a v=\"x\ty\"  w=\"a&amp;b\" e=''>é<b\r\nk=\"1\"/></a>",
            "<a x=\"a = b\" b=\"1\"/>",
            "<a x=\"t b=1\" b=\"2\"/>",
            "<a x=\"t  b =1\"\n b='2' c=\"b= c=\" d=\"3\"/>",
            "<c key_description=\"true == observe_goal_1\" k=\"v = w\"/>",
            "<a>text &amp; more</a>",
            "<a><![CDATA[x]]></a>",
            "<!DOCTYPE a><a/>",
            "<a x=\"1\" x=\"2\"/>",
            "<a x=\"<\"/>",
            "<a><b></a>",
            "<a></b>",
            "<a/><b/>",
            "<a/>junk",
            "junk<a/>",
            "<?><a/>",
            "<??><a/>",
            "<!---><a/>-->",
            "<!----><a/>",
            "<a b=1/>",
            "<a b/>",
            "<a b=\"1\"c=\"2\"/>",
            "< a/>",
            "<a\u{85}b/>",
            "<a>\r\n x\r\n</a>",
            "<a>",
            "",
            "<a x=\"=\" b=\"2\"/>",
            "<a x=\"a b =\" b=\"2\"/>",
            "<a x=\" b\u{a0}=\" b=\"2\"/>",
            "<a x=\"q\u{85}b=\" \u{85}b=\"2\"/>",
            "<p:a\n  p:x=\"1\"\n\tq:y='é'>\né<b:c é:d=\"2\"\n/></p:a>",
        ];
        for d in docs {
            let general = parse_general(d, "f", &arena);
            if let Some(p) = plain::parse(d, &arena) {
                assert_eq!(Ok(&p), general.as_ref(), "{d:?}");
            }
        }
        // The plain reader takes the common documents, values holding `=`
        // included, and leaves a value that looks like a later attribute to
        // the general reader.
        assert!(plain::parse(docs[1], &arena).is_some());
        assert!(plain::parse(docs[2], &arena).is_some());
        assert!(plain::parse(docs[3], &arena).is_some());
        assert!(plain::parse(docs[4], &arena).is_none());
        assert!(plain::parse(docs[6], &arena).is_some());
    }

    use proptest::prelude::*;

    /// Well-formed documents (mostly): prefixed names, attributes whose
    /// values hold `=`, names of other attributes, breaks, tabs, entities
    /// and non-ASCII text, whitespace and breaks between everything,
    /// comments and text.
    fn document() -> impl Strategy<Value = String> {
        let name = "[aé](:?[ab]){0,2}";
        let space = "[ \t\n]{0,2}";
        let value = "[ab =é\t\n]{0,6}(&amp;)?";
        let attr = (space, name, space, space, value, any::<bool>()).prop_map(
            |(s, k, s1, s2, v, single)| {
                let q = if single { '\'' } else { '"' };
                format!(" {s}{k}{s1}={s2}{q}{v}{q}")
            },
        );
        let leaf = ("\n? {0,19}(é|<!--a\n?-->|x\n?é?y|<\\?p\n?\\?>)?[ \n]{0,2}").boxed();
        let element = leaf.prop_recursive(4, 24, 4, move |inner| {
            (
                name,
                proptest::collection::vec(attr.clone(), 0..4),
                proptest::collection::vec(inner, 0..4),
                any::<bool>(),
                "[ \n]?",
            )
                .prop_map(|(n, attrs, children, empty, s)| {
                    let attrs = attrs.concat();
                    if empty && children.is_empty() {
                        format!("<{n}{attrs}{s}/>")
                    } else {
                        format!("<{n}{attrs}{s}>{}</{n}{s}>", children.concat())
                    }
                })
        });
        ("(<\\?xml version=\"1\\.0\"\\?>)?\n?", element, "\n?").prop_map(|(a, b, c)| a + &b + &c)
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 1024, ..ProptestConfig::default() })]

        /// Whatever the plain reader accepts, it reads as the general
        /// reader does.
        #[test]
        fn plain_agrees_with_general_on_generated_documents(d in document()) {
            let arena = Arena::new();
            let general = parse_general(&d, "f", &arena);
            if let Some(p) = plain::parse(&d, &arena) {
                prop_assert_eq!(Ok(&p), general.as_ref(), "{:?}", d);
            }
        }
    }

    #[test]
    fn bad_utf8_is_located() {
        let err = decode(b"<a>\n\xff</a>", "f").expect_err("not utf-8");
        assert_eq!(err.source.map(|s| (s.line, s.column)), Some((2, 1)));
    }
}
