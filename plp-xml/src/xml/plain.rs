//! A one-pass reader for plain documents, the common case.
//!
//! Documents written by hand or by the original tool's generators use a small
//! part of XML: elements with quoted attributes, whitespace between them,
//! comments, the XML declaration and processing instructions. This reader
//! builds the same [`Element`] tree as the general reader (quick-xml, in the
//! parent module) for such documents, in one pass over the text, with
//! positions tracked incrementally instead of through a line table.
//!
//! It gives up (returns `None`) on anything else — a DOCTYPE, CDATA, an
//! entity or a carriage return in text, an attribute value that quick-xml
//! would normalize and cannot, an attribute whose name an earlier value
//! repeats as ` name=` (the general reader would place it there), a syntax
//! error of any kind — and the general
//! reader then reads the document again and gives its diagnostics. So it
//! accepts only documents the general reader accepts, and for them it gives
//! the identical tree; `tests::plain_agrees_with_general` checks this.

use std::borrow::Cow;

use quick_xml::XmlVersion;
use quick_xml::events::attributes::Attribute;
use quick_xml::name::QName;

use super::{Attr, Element, MAX_DEPTH, Pos};

/// Whitespace as XML (and quick-xml) defines it.
fn is_space(b: u8) -> bool {
    matches!(b, b' ' | b'\t' | b'\n' | b'\r')
}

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

/// Line and column of increasing byte offsets, each computed from the
/// previous one (so the whole text is scanned once).
struct Cursor<'a> {
    bytes: &'a [u8],
    offset: usize,
    pos: Pos,
}

impl Cursor<'_> {
    /// The position of `to`, which must not be before the previous offset.
    fn pos(&mut self, to: usize) -> Pos {
        let seg = self.bytes.get(self.offset..to).unwrap_or(&[]);
        // Characters are counted as the bytes that do not continue one.
        let chars = |s: &[u8]| s.iter().filter(|b| (**b as i8) >= -0x40).count();
        match memchr::memrchr(b'\n', seg) {
            Some(last) => {
                self.pos.line += memchr::memchr_iter(b'\n', seg).count();
                self.pos.column = 1 + chars(seg.get(last + 1..).unwrap_or(&[]));
            }
            None => self.pos.column += chars(seg),
        }
        self.offset = to;
        self.pos
    }
}

/// The reader's state: the text, where it is, the open elements.
struct Plain<'a> {
    text: &'a str,
    bytes: &'a [u8],
    cursor: Cursor<'a>,
    /// The open elements, each with where its children start in `done`.
    stack: Vec<(Element<'a>, usize)>,
    /// The finished children of the open elements, in order: an element's
    /// children move into a list of their exact size when it closes.
    done: Vec<Element<'a>>,
    root: Option<Element<'a>>,
    /// The attributes of the tag being read, and their names as written.
    attrs: Vec<Attr<'a>>,
    keys: Vec<&'a str>,
    /// Where the tag being read starts, and where (relative to it) the
    /// general reader's search for the next attribute name would start.
    tag_start: usize,
    search_from: usize,
}

/// Reads a plain document into its root element; `None` when the document is
/// not plain (see the module docs).
pub(super) fn parse(text: &str) -> Option<Element<'_>> {
    let bytes = text.as_bytes();
    let mut r = Plain {
        text,
        bytes,
        cursor: Cursor {
            bytes,
            offset: 0,
            pos: Pos { line: 1, column: 1 },
        },
        stack: Vec::new(),
        done: Vec::new(),
        root: None,
        attrs: Vec::new(),
        keys: Vec::new(),
        tag_start: 0,
        search_from: 0,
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
    /// Text from `from` to the next markup: kept (trimmed) inside an
    /// element; outside the root only whitespace is accepted. Gives where
    /// the next markup starts, `Some(None)` at the end of the text.
    fn text_run(&mut self, from: usize) -> Option<Option<usize>> {
        // Mostly only whitespace (as `str::trim` sees it) stands between tags.
        let mut i = from;
        while let Some(b) = self.bytes.get(i) {
            match b {
                b'<' => return Some(Some(i)),
                b' ' | b'\t'..=b'\r' => i += 1,
                _ => break,
            }
        }
        let lt = memchr::memchr(b'<', self.bytes.get(i..)?).map(|k| i + k);
        let trimmed = self.text.get(from..lt.unwrap_or(self.bytes.len()))?.trim();
        if !trimmed.is_empty() {
            // `&` starts an entity; `\r` is normalized by the general reader.
            if trimmed.contains(['&', '\r']) {
                return None;
            }
            self.stack.last_mut()?.0.text.push_str(trimmed);
        }
        Some(lt)
    }

    /// The offset of the first non-whitespace byte from `i`.
    fn skip_space(&self, mut i: usize) -> usize {
        while self.bytes.get(i).copied().is_some_and(is_space) {
            i += 1;
        }
        i
    }

    /// The end of the name starting at `i`.
    fn name_end(&self, i: usize) -> usize {
        let rest = self.bytes.get(i..).unwrap_or(&[]);
        i + rest
            .iter()
            .position(|b| !NAME_BYTES[usize::from(*b)])
            .unwrap_or(rest.len())
    }

    /// `<name attr="value" …>` or `<… />` at `lt`; returns the offset after it.
    fn start_tag(&mut self, lt: usize) -> Option<usize> {
        if self.root.is_some() {
            return None;
        }
        let name_end = self.name_end(lt + 1);
        let qname = self.text.get(lt + 1..name_end).filter(|n| !n.is_empty())?;
        let pos = self.cursor.pos(lt);
        self.keys.clear();
        self.tag_start = lt;
        self.search_from = qname.len() + 1;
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
        let el = Element {
            name: super::local(qname),
            qname,
            attrs: self.attrs.drain(..).collect(),
            children: Vec::new(),
            text: String::new(),
            pos,
        };
        if empty {
            self.close(el);
        } else {
            if self.stack.len() >= MAX_DEPTH {
                return None;
            }
            self.stack.push((el, self.done.len()));
        }
        Some(i)
    }

    /// `key="value"` at `at`; returns the offset after the closing quote.
    fn attribute(&mut self, at: usize) -> Option<usize> {
        let key_end = self.name_end(at);
        let key = self.text.get(at..key_end).filter(|k| !k.is_empty())?;
        let eq = self.skip_space(key_end);
        if self.bytes.get(eq) != Some(&b'=') {
            return None;
        }
        let open = self.skip_space(eq + 1);
        let quote = *self.bytes.get(open).filter(|q| matches!(q, b'"' | b'\''))?;
        let len = memchr::memchr(quote, self.bytes.get(open + 1..)?)?;
        let raw = self.text.get(open + 1..open + 1 + len)?;
        // `<` is not allowed in a value; quick-xml rejects duplicates. The
        // general reader finds each attribute by searching the tag for
        // `key=` after the previous key, which a value holding ` key=` could
        // mislead: take the attribute only where that search finds it too.
        if raw.contains('<') || self.keys.contains(&key) {
            return None;
        }
        let found = super::find_attr(self.text.get(self.tag_start..)?, key, self.search_from);
        if found != Some(at - self.tag_start) {
            return None;
        }
        self.search_from = at - self.tag_start + key.len();
        let value = if raw
            .bytes()
            .any(|b| matches!(b, b'\t' | b'\r' | b'\n' | b'&'))
        {
            let written = Attribute {
                key: QName(key),
                value: Cow::Borrowed(raw),
            };
            // A tab, line break or entity always changes when normalised.
            Cow::Owned(
                written
                    .normalized_value(XmlVersion::Implicit1_0)
                    .ok()?
                    .into_owned(),
            )
        } else {
            Cow::Borrowed(raw)
        };
        self.keys.push(key);
        self.attrs.push(Attr {
            name: super::local(key),
            value,
            pos: self.cursor.pos(at),
        });
        Some(open + 1 + len + 1)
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
        let name_end = self.name_end(lt + 2);
        let name = self.text.get(lt + 2..name_end)?;
        let gt = self.skip_space(name_end);
        if self.bytes.get(gt) != Some(&b'>') || self.stack.last()?.0.qname != name {
            return None;
        }
        let (mut el, first) = self.stack.pop()?;
        el.children = self.done.drain(first..).collect();
        self.close(el);
        Some(gt + 1)
    }

    /// `<?…?>` at `lt` (the XML declaration or an instruction), ended, as
    /// quick-xml ends it, at the first `>` after a `?`.
    fn instruction(&self, lt: usize) -> Option<usize> {
        let mut from = lt + 2;
        loop {
            let gt = from + memchr::memchr(b'>', self.bytes.get(from..)?)?;
            if self.bytes.get(gt - 1) == Some(&b'?') {
                // quick-xml rejects `<?>`; `<??>` is the shortest accepted.
                return (gt - lt >= 3).then_some(gt + 1);
            }
            from = gt + 1;
        }
    }

    /// `<!--…-->` at `lt`, ended, as quick-xml ends it, at the first `>`
    /// after `--` at least six bytes after the `<`.
    fn comment(&self, lt: usize) -> Option<usize> {
        if !self.bytes.get(lt..)?.starts_with(b"<!--") {
            return None;
        }
        let mut from = lt + 4;
        loop {
            let gt = from + memchr::memchr(b'>', self.bytes.get(from..)?)?;
            if gt - lt > 5 && self.bytes.get(gt - 2..gt) == Some(b"--") {
                return Some(gt + 1);
            }
            from = gt + 1;
        }
    }
}
