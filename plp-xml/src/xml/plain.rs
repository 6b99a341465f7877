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
//! would normalize and cannot, a syntax error of any kind — and the general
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
fn is_name_byte(b: u8) -> bool {
    b.is_ascii_alphanumeric() || matches!(b, b'_' | b'-' | b'.' | b':') || b >= 0x80
}

/// The local part of a name (after the last `:`), as the general reader
/// computes it.
fn local(qname: &str) -> &str {
    qname.rsplit(':').next().unwrap_or(qname)
}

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
        match seg.iter().rposition(|b| *b == b'\n') {
            Some(last) => {
                self.pos.line += seg.iter().filter(|b| **b == b'\n').count();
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
    stack: Vec<Element<'a>>,
    root: Option<Element<'a>>,
    /// The attribute names of the tag being read, as written.
    keys: Vec<&'a str>,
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
        root: None,
        keys: Vec::new(),
    };
    let mut i = 0;
    loop {
        let lt = text.get(i..)?.find('<').map(|k| i + k);
        r.text_run(i, lt.unwrap_or(bytes.len()))?;
        let Some(lt) = lt else { break };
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
    /// Text between markup: kept (trimmed) inside an element; outside the
    /// root only whitespace is accepted.
    fn text_run(&mut self, from: usize, to: usize) -> Option<()> {
        let trimmed = self.text.get(from..to)?.trim();
        if !trimmed.is_empty() {
            // `&` starts an entity; `\r` is normalized by the general reader.
            if trimmed.contains(['&', '\r']) {
                return None;
            }
            self.stack.last_mut()?.text.push_str(trimmed);
        }
        Some(())
    }

    /// The offset of the first non-whitespace byte from `i`.
    fn skip_space(&self, mut i: usize) -> usize {
        while self.bytes.get(i).copied().is_some_and(is_space) {
            i += 1;
        }
        i
    }

    /// The end of the name starting at `i`.
    fn name_end(&self, mut i: usize) -> usize {
        while self.bytes.get(i).copied().is_some_and(is_name_byte) {
            i += 1;
        }
        i
    }

    /// `<name attr="value" …>` or `<… />` at `lt`; returns the offset after it.
    fn start_tag(&mut self, lt: usize) -> Option<usize> {
        if self.root.is_some() {
            return None;
        }
        let name_end = self.name_end(lt + 1);
        let qname = self.text.get(lt + 1..name_end).filter(|n| !n.is_empty())?;
        let pos = self.cursor.pos(lt);
        let mut attrs: Vec<Attr<'a>> = Vec::new();
        self.keys.clear();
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
                _ if k > i => i = self.attribute(k, &mut attrs)?,
                _ => return None,
            }
        };
        let el = Element {
            name: local(qname),
            qname,
            attrs,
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
            self.stack.push(el);
        }
        Some(i)
    }

    /// `key="value"` at `at`; returns the offset after the closing quote.
    fn attribute(&mut self, at: usize, attrs: &mut Vec<Attr<'a>>) -> Option<usize> {
        let key_end = self.name_end(at);
        let key = self.text.get(at..key_end).filter(|k| !k.is_empty())?;
        let eq = self.skip_space(key_end);
        if self.bytes.get(eq) != Some(&b'=') {
            return None;
        }
        let open = self.skip_space(eq + 1);
        let quote = *self.bytes.get(open).filter(|q| matches!(q, b'"' | b'\''))?;
        let body = self.text.get(open + 1..)?;
        let len = body.find(char::from(quote))?;
        let raw = body.get(..len)?;
        // `<` is not allowed in a value. The general reader finds each
        // attribute by searching the tag for `key=`, which a value holding
        // whitespace and `=` could mislead; quick-xml rejects duplicates.
        if raw.contains('<')
            || (raw.contains('=') && raw.bytes().any(|b| b.is_ascii_whitespace()))
            || self.keys.contains(&key)
        {
            return None;
        }
        let value = if raw
            .bytes()
            .any(|b| matches!(b, b'\t' | b'\r' | b'\n' | b'&'))
        {
            let written = Attribute {
                key: QName(key),
                value: Cow::Borrowed(raw),
            };
            let normalized = written.normalized_value(XmlVersion::Implicit1_0).ok()?;
            if normalized == raw {
                Cow::Borrowed(raw)
            } else {
                Cow::Owned(normalized.into_owned())
            }
        } else {
            Cow::Borrowed(raw)
        };
        self.keys.push(key);
        attrs.push(Attr {
            name: local(key),
            value,
            pos: self.cursor.pos(at),
        });
        Some(open + 1 + len + 1)
    }

    /// Attaches a finished element to its parent, or makes it the root.
    fn close(&mut self, el: Element<'a>) {
        match self.stack.last_mut() {
            Some(parent) => parent.children.push(el),
            None => self.root = Some(el),
        }
    }

    /// `</name>` at `lt`, which must close the open element.
    fn end_tag(&mut self, lt: usize) -> Option<usize> {
        let name_end = self.name_end(lt + 2);
        let name = self.text.get(lt + 2..name_end)?;
        let gt = self.skip_space(name_end);
        if self.bytes.get(gt) != Some(&b'>') || self.stack.last()?.qname != name {
            return None;
        }
        let done = self.stack.pop()?;
        self.close(done);
        Some(gt + 1)
    }

    /// `<?…?>` at `lt` (the XML declaration or an instruction), ended, as
    /// quick-xml ends it, at the first `>` after a `?`.
    fn instruction(&self, lt: usize) -> Option<usize> {
        let mut from = lt + 2;
        loop {
            let gt = from + self.text.get(from..)?.find('>')?;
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
            let gt = from + self.text.get(from..)?.find('>')?;
            if gt - lt > 5 && self.bytes.get(gt - 2..gt) == Some(b"--") {
                return Some(gt + 1);
            }
            from = gt + 1;
        }
    }
}
