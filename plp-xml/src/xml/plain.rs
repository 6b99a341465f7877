//! A one-pass reader for plain documents, the common case.
//!
//! Documents written by hand or by the original tool's generators use a small
//! part of XML: elements with quoted attributes, whitespace between them,
//! comments, the XML declaration and processing instructions. This reader
//! builds the same [`Element`] tree as the general reader (quick-xml, in the
//! parent module) for such documents, in one pass over the text: the scan
//! counts the line breaks it passes, so a position is its line and the
//! characters since the line's start (no line table, no second pass).
//!
//! It gives up (returns `None`) on anything else — a DOCTYPE, CDATA, an
//! entity or a carriage return in text, an attribute value that quick-xml
//! would normalize and cannot, an attribute whose name an earlier value
//! repeats as ` name=` (the general reader would place it there), a syntax
//! error of any kind — and the general
//! reader then reads the document again and gives its diagnostics. So it
//! accepts only documents the general reader accepts, and for them it gives
//! the identical tree; `tests::plain_agrees_with_general` checks this on
//! chosen documents, `tests::plain_agrees_with_general_on_generated_documents`
//! on generated ones.

use std::borrow::Cow;

use quick_xml::XmlVersion;
use quick_xml::events::attributes::Attribute;
use quick_xml::name::QName;

use super::{Arena, Attr, Element, MAX_DEPTH, Pos};

/// Bytes of the names this reader accepts: ASCII letters, digits, `_`, `-`,
/// `.`, `:`, and any non-ASCII byte (quick-xml takes a name up to the next
/// whitespace, `/` or `>`, so both readers end names at the same place).
const NAME_BYTES: [bool; 256] = {
    let mut t = [false; 256];
    let mut b = 0;
    while b < 256 {
        let c = b as u8;
        t[b] = c.is_ascii_alphanumeric() || matches!(c, b'_' | b'-' | b'.' | b':') || c >= 0x80;
        b += 1;
    }
    t
};

/// A start tag whose element is not closed yet: the element without its
/// children and text, its text so far, and where its children start in
/// [`Plain::done`].
struct Open<'a> {
    el: Element<'a>,
    text: String,
    first_child: usize,
}

/// The reader's state: the text, where it is, the open elements.
struct Plain<'a> {
    text: &'a str,
    /// Where the finished lists go.
    arena: &'a Arena,
    bytes: &'a [u8],
    /// The line of the scan (1-based) and the offset where that line
    /// starts: every line break the scan passes moves both.
    line: usize,
    line_start: usize,
    /// Whether the text is ASCII, so that a column is a byte count.
    ascii: bool,
    /// The last position given (offset, column), from which the next one
    /// on the same line counts on (for text that is not ASCII).
    last: (usize, usize),
    /// The open elements.
    stack: Vec<Open<'a>>,
    /// The finished children of the open elements, in order: an element's
    /// children move into a list in the arena when it closes.
    done: Vec<Element<'a>>,
    root: Option<Element<'a>>,
    /// The attributes of the tag being read, and their names as written.
    attrs: Vec<Attr<'a>>,
    keys: Vec<&'a str>,
    /// Where the tag being read starts, and where (relative to it) the
    /// general reader's search for the next attribute name would start.
    tag_start: usize,
    search_from: usize,
    /// Whether the previous attribute value of the tag holds `=` (only then
    /// can the general reader's search stop inside it, see
    /// [`Plain::attribute`]).
    value_has_eq: bool,
}

/// Reads a plain document into its root element; `None` when the document is
/// not plain (see the module docs).
pub(super) fn parse<'a>(text: &'a str, arena: &'a Arena) -> Option<Element<'a>> {
    let bytes = text.as_bytes();
    let mut r = Plain {
        text,
        arena,
        bytes,
        line: 1,
        line_start: 0,
        ascii: text.is_ascii(),
        last: (0, 1),
        stack: Vec::with_capacity(16),
        done: Vec::with_capacity(32),
        root: None,
        attrs: Vec::with_capacity(8),
        keys: Vec::with_capacity(8),
        tag_start: 0,
        search_from: 0,
        value_has_eq: false,
    };
    let mut i = 0;
    while let Some(lt) = r.text_run(i)? {
        i = match bytes.get(lt + 1) {
            Some(b'/') => r.end_tag(lt)?,
            Some(b'?') => r.instruction(lt)?,
            Some(b'!') => r.comment(lt)?,
            _ => r.start_tag(lt)?,
        };
    }
    if r.stack.is_empty() { r.root } else { None }
}

impl<'a> Plain<'a> {
    /// Notes the line break at `at`.
    fn line_break(&mut self, at: usize) {
        self.line += 1;
        self.line_start = at + 1;
    }

    /// Notes the line breaks in `from..to`, a span scanned without looking
    /// at each byte.
    fn line_breaks(&mut self, from: usize, to: usize) {
        let seg = self.bytes.get(from..to).unwrap_or(&[]);
        if let Some(last) = memchr::memrchr(b'\n', seg) {
            self.line += memchr::memchr_iter(b'\n', seg).count();
            self.line_start = from + last + 1;
        }
    }

    /// The position of offset `to`, on the line of the scan: the scan has
    /// passed every line break before `to` and none after it. Offsets are
    /// asked for in increasing order.
    fn pos(&mut self, to: usize) -> Pos {
        let column = if self.ascii {
            to.saturating_sub(self.line_start) + 1
        } else {
            let (from, base) = if self.last.0 >= self.line_start && self.last.0 <= to {
                self.last
            } else {
                (self.line_start, 1)
            };
            // Characters are counted as the bytes that do not continue one.
            let seg = self.bytes.get(from..to).unwrap_or(&[]);
            base + seg.iter().filter(|b| (**b as i8) >= -0x40).count()
        };
        self.last = (to, column);
        Pos {
            line: self.line,
            column,
        }
    }

    /// Text from `from` to the next markup: kept (trimmed) inside an
    /// element; outside the root only whitespace is accepted. Gives where
    /// the next markup starts, `Some(None)` at the end of the text.
    fn text_run(&mut self, from: usize) -> Option<Option<usize>> {
        // Mostly only whitespace (as `str::trim` sees it) stands between tags.
        let mut i = from;
        while let Some(&b) = self.bytes.get(i) {
            match b {
                b'<' => return Some(Some(i)),
                // Indentation: runs of spaces, skipped eight at a time.
                b' ' => i += spaces(self.bytes.get(i..).unwrap_or_default()),
                b'\n' => {
                    self.line_break(i);
                    i += 1;
                }
                b'\t'..=b'\r' => i += 1,
                _ => break,
            }
        }
        let lt = memchr::memchr(b'<', self.bytes.get(i..)?).map(|k| i + k);
        let end = lt.unwrap_or(self.bytes.len());
        self.line_breaks(i, end);
        let trimmed = self.text.get(from..end)?.trim();
        if !trimmed.is_empty() {
            // `&` starts an entity; `\r` is normalized by the general reader.
            if trimmed.contains(['&', '\r']) {
                return None;
            }
            self.stack.last_mut()?.text.push_str(trimmed);
        }
        Some(lt)
    }

    /// The offset of the first byte from `i` that is not whitespace as XML
    /// (and quick-xml) defines it.
    fn skip_space(&mut self, mut i: usize) -> usize {
        while let Some(&b) = self.bytes.get(i) {
            match b {
                b'\n' => self.line_break(i),
                b' ' | b'\t' | b'\r' => {}
                _ => break,
            }
            i += 1;
        }
        i
    }

    /// The end of the name starting at `i`, and where its local part
    /// starts (after its last `:`, as [`super::local`] takes it).
    fn name_end(&self, i: usize) -> (usize, usize) {
        let mut end = i;
        let mut local = i;
        while let Some(&b) = self.bytes.get(end) {
            if !NAME_BYTES[usize::from(b)] {
                break;
            }
            if b == b':' {
                local = end + 1;
            }
            end += 1;
        }
        (end, local)
    }

    /// `<name attr="value" …>` or `<… />` at `lt`; returns the offset after it.
    fn start_tag(&mut self, lt: usize) -> Option<usize> {
        if self.root.is_some() {
            return None;
        }
        let (name_end, local) = self.name_end(lt + 1);
        let qname = self.text.get(lt + 1..name_end).filter(|n| !n.is_empty())?;
        let name = self.text.get(local..name_end)?;
        let pos = self.pos(lt);
        self.keys.clear();
        self.tag_start = lt;
        self.search_from = qname.len() + 1;
        self.value_has_eq = false;
        let mut i = name_end;
        let empty = loop {
            let k = self.skip_space(i);
            match self.bytes.get(k)? {
                b'>' => {
                    i = k + 1;
                    break false;
                }
                b'/' if self.bytes.get(k + 1) == Some(&b'>') => {
                    i = k + 2;
                    break true;
                }
                _ if k > i => i = self.attribute(k)?,
                _ => return None,
            }
        };
        let attrs = self.arena.attrs(&self.attrs);
        self.attrs.clear();
        if empty {
            self.close(Element::leaf(name, qname, attrs, pos));
        } else {
            if self.stack.len() >= MAX_DEPTH {
                return None;
            }
            self.stack.push(Open {
                el: Element::leaf(name, qname, attrs, pos),
                text: String::new(),
                first_child: self.done.len(),
            });
        }
        Some(i)
    }

    /// `key="value"` at `at`; returns the offset after the closing quote.
    fn attribute(&mut self, at: usize) -> Option<usize> {
        let pos = self.pos(at);
        let (key_end, local) = self.name_end(at);
        let key = self.text.get(at..key_end).filter(|k| !k.is_empty())?;
        let eq = self.skip_space(key_end);
        if self.bytes.get(eq) != Some(&b'=') {
            return None;
        }
        let open = self.skip_space(eq + 1);
        let quote = *self.bytes.get(open).filter(|q| matches!(q, b'"' | b'\''))?;
        // The value, up to the closing quote. `<` is not allowed in it; a
        // tab, line break or entity always changes when normalised.
        let (mut close, mut normalize, mut has_eq) = (open + 1, false, false);
        loop {
            match *self.bytes.get(close)? {
                b if b == quote => break,
                b'<' => return None,
                b'\n' => {
                    normalize = true;
                    self.line_break(close);
                }
                b'\t' | b'\r' | b'&' => normalize = true,
                b'=' => has_eq = true,
                _ => {}
            }
            close += 1;
        }
        let raw = self.text.get(open + 1..close)?;
        // quick-xml rejects duplicates.
        if self.keys.contains(&key) {
            return None;
        }
        // The general reader finds each attribute by searching the tag for
        // `key=` after the previous key, which a value holding ` key=` could
        // mislead: take the attribute only where that search finds it too.
        // Between the previous key and this one stand only `=`, quotes,
        // whitespace and the previous value, and a name holds none of the
        // first three, so the search can stop early only inside a previous
        // value, followed there by `=`: without one, it finds this key.
        if self.value_has_eq {
            let found = super::find_attr(self.text.get(self.tag_start..)?, key, self.search_from);
            if found != Some(at - self.tag_start) {
                return None;
            }
        }
        self.value_has_eq = has_eq;
        self.search_from = at - self.tag_start + key.len();
        let value = if normalize {
            let written = Attribute {
                key: QName(key),
                value: Cow::Borrowed(raw),
            };
            self.arena
                .text(&written.normalized_value(XmlVersion::Implicit1_0).ok()?)
        } else {
            raw
        };
        self.keys.push(key);
        self.attrs.push(Attr {
            name: self.text.get(local..key_end)?,
            value,
            pos,
        });
        Some(close + 1)
    }

    /// Attaches a finished element to its parent, or makes it the root.
    fn close(&mut self, el: Element<'a>) {
        if self.stack.is_empty() {
            self.root = Some(el);
        } else {
            self.done.push(el);
        }
    }

    /// `</name>` at `lt`, which must close the open element.
    fn end_tag(&mut self, lt: usize) -> Option<usize> {
        // The name must be the open element's, and end there.
        let qname = self.stack.last()?.el.qname;
        let name_end = lt + 2 + qname.len();
        let named = self
            .bytes
            .get(lt + 2..name_end)
            .is_some_and(|n| n == qname.as_bytes());
        if !named
            || self
                .bytes
                .get(name_end)
                .is_some_and(|b| NAME_BYTES[usize::from(*b)])
        {
            return None;
        }
        let gt = self.skip_space(name_end);
        if self.bytes.get(gt) != Some(&b'>') {
            return None;
        }
        let open = self.stack.pop()?;
        let arena = self.arena;
        let first = open.first_child.min(self.done.len());
        let el = Element {
            children: arena.elements(self.done.get(first..).unwrap_or_default()),
            text: arena.text(&open.text),
            ..open.el
        };
        self.done.truncate(first);
        self.close(el);
        Some(gt + 1)
    }

    /// `<?…?>` at `lt` (the XML declaration or an instruction), ended, as
    /// quick-xml ends it, at the first `>` after a `?`.
    fn instruction(&mut self, lt: usize) -> Option<usize> {
        let mut from = lt + 2;
        loop {
            let gt = from + memchr::memchr(b'>', self.bytes.get(from..)?)?;
            if self.bytes.get(gt - 1) == Some(&b'?') {
                // quick-xml rejects `<?>`; `<??>` is the shortest accepted.
                if gt - lt < 3 {
                    return None;
                }
                self.line_breaks(lt, gt);
                return Some(gt + 1);
            }
            from = gt + 1;
        }
    }

    /// `<!--…-->` at `lt`, ended, as quick-xml ends it, at the first `>`
    /// after `--` at least six bytes after the `<`.
    fn comment(&mut self, lt: usize) -> Option<usize> {
        if !self.bytes.get(lt..)?.starts_with(b"<!--") {
            return None;
        }
        let mut from = lt + 4;
        loop {
            let gt = from + memchr::memchr(b'>', self.bytes.get(from..)?)?;
            if gt - lt > 5 && self.bytes.get(gt - 2..gt) == Some(b"--") {
                self.line_breaks(lt, gt);
                return Some(gt + 1);
            }
            from = gt + 1;
        }
    }
}

/// The number of spaces (`' '`) `rest` starts with, counted eight bytes at
/// a time.
fn spaces(rest: &[u8]) -> usize {
    let mut n = 0;
    let mut chunks = rest.chunks_exact(8);
    for chunk in &mut chunks {
        let mut word = [0; 8];
        word.copy_from_slice(chunk);
        // The bytes that are not spaces become non-zero; the lowest such
        // byte is the first one (little-endian).
        let other = u64::from_le_bytes(word) ^ 0x2020_2020_2020_2020;
        if other != 0 {
            return n + (other.trailing_zeros() / 8) as usize;
        }
        n += 8;
    }
    n + chunks
        .remainder()
        .iter()
        .take_while(|b| **b == b' ')
        .count()
}
