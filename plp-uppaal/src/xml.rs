//! The XML emitter behind the writer: markup appended to a byte buffer,
//! handed to the output in large blocks.
//!
//! It writes exactly what [`quick_xml::Writer`] writes for the same events
//! (the document format was fixed with it): with indentation, every tag
//! starts a new line indented by one tab per open element, except the end
//! tag right after a text; text is escaped as
//! [`quick_xml::escape::partial_escape`] does (`<`, `>`, `&`, `\r`).
//! Attribute values are written as given: the writer's are numbers, ids and
//! fixed words, none of which needs escaping.
//!
//! An emitter either owns an output (the document) or only its buffer (a
//! part rendered on another thread, appended to the document afterwards).
//! Forked parts start at the depth of their parent and, like every element
//! the writer renders, begin and end on a tag.

use std::fmt;
use std::io::{self, Write};

/// The buffer is handed to the output once it holds this many bytes.
const FLUSH_AT: usize = 1 << 20;

/// The initial capacity of a forked part's buffer (parts of about a thousand
/// elements take a few hundred kilobytes).
const PART_CAPACITY: usize = 1 << 18;

/// Markup into a byte buffer (see the module docs).
pub(crate) struct Xml<'o> {
    buf: Vec<u8>,
    out: Option<&'o mut dyn Write>,
    /// An output error met while formatting (`fmt::Write` cannot carry it).
    error: Option<io::Error>,
    indent: bool,
    depth: usize,
    /// Whether the next tag starts a new line (false right after a text).
    line_break: bool,
}

impl<'o> Xml<'o> {
    /// An emitter writing to `out`.
    pub(crate) fn new(out: &'o mut dyn Write, indent: bool) -> Xml<'o> {
        Xml {
            buf: Vec::with_capacity(FLUSH_AT + FLUSH_AT / 4),
            out: Some(out),
            error: None,
            indent,
            depth: 0,
            line_break: false,
        }
    }

    /// Where parts of this document rendered elsewhere start (see [`Fork`]).
    pub(crate) fn fork(&self) -> Fork {
        Fork {
            indent: self.indent,
            depth: self.depth,
        }
    }

    /// The bytes of a forked part.
    pub(crate) fn into_bytes(self) -> Vec<u8> {
        self.buf
    }

    /// Appends a forked part (which began and ended on a tag); a large one
    /// goes to the output as it is, without a copy.
    pub(crate) fn append(&mut self, part: &[u8]) -> io::Result<()> {
        self.line_break = true;
        match self.out.as_mut() {
            Some(out) if part.len() >= PART_CAPACITY => {
                out.write_all(&self.buf)?;
                self.buf.clear();
                out.write_all(part)
            }
            _ => {
                self.buf.extend_from_slice(part);
                self.flush_if_full()
            }
        }
    }

    /// Hands the buffer to the output when it is full (a forked part keeps
    /// everything).
    pub(crate) fn flush_if_full(&mut self) -> io::Result<()> {
        if self.buf.len() < FLUSH_AT {
            return Ok(());
        }
        match self.out.as_mut() {
            Some(out) => {
                out.write_all(&self.buf)?;
                self.buf.clear();
                Ok(())
            }
            None => Ok(()),
        }
    }

    /// Writes what is left and flushes the output.
    pub(crate) fn finish(mut self) -> io::Result<()> {
        if let Some(out) = self.out.as_mut() {
            out.write_all(&self.buf)?;
            self.buf.clear();
            out.flush()?;
        }
        Ok(())
    }

    #[inline]
    fn new_line(&mut self) {
        if self.indent && self.line_break {
            self.buf.push(b'\n');
            self.buf.resize(self.buf.len() + self.depth, b'\t');
        }
    }

    /// Bytes as they are (declarations, line breaks of the flat layout).
    pub(crate) fn raw(&mut self, s: &[u8]) {
        self.buf.extend_from_slice(s);
    }

    /// A markup item other than an element (`<?xml …?>`, `<!DOCTYPE …>`),
    /// placed like a tag.
    pub(crate) fn markup(&mut self, s: &str) {
        self.new_line();
        self.buf.extend_from_slice(s.as_bytes());
        self.line_break = true;
    }

    /// `<name` — attributes follow, then [`Xml::open`] or [`Xml::close`].
    #[inline]
    pub(crate) fn begin(&mut self, name: &str) {
        self.new_line();
        self.buf.push(b'<');
        self.buf.extend_from_slice(name.as_bytes());
    }

    /// ` key="value"`; `value` must need no escaping.
    #[inline]
    pub(crate) fn attr(&mut self, key: &str, value: &str) {
        self.attr_key(key);
        self.buf.extend_from_slice(value.as_bytes());
        self.buf.push(b'"');
    }

    /// ` key="v"`.
    #[inline]
    pub(crate) fn attr_int(&mut self, key: &str, v: i32) {
        self.attr_key(key);
        if v < 0 {
            self.buf.push(b'-');
        }
        push_u64(&mut self.buf, u64::from(v.unsigned_abs()));
        self.buf.push(b'"');
    }

    /// ` key="idN"`.
    #[inline]
    pub(crate) fn attr_id(&mut self, key: &str, id: u64) {
        self.attr_key(key);
        self.buf.extend_from_slice(b"id");
        push_u64(&mut self.buf, id);
        self.buf.push(b'"');
    }

    /// ` x="…" y="…"` when there is a position.
    #[inline]
    pub(crate) fn xy(&mut self, pos: Option<(i32, i32)>) {
        if let Some((x, y)) = pos {
            self.attr_int("x", x);
            self.attr_int("y", y);
        }
    }

    #[inline]
    fn attr_key(&mut self, key: &str) {
        self.buf.push(b' ');
        self.buf.extend_from_slice(key.as_bytes());
        self.buf.extend_from_slice(b"=\"");
    }

    /// Ends a start tag: `>`.
    #[inline]
    pub(crate) fn open(&mut self) {
        self.buf.push(b'>');
        self.depth += 1;
        self.line_break = true;
    }

    /// Ends an empty element: `/>`.
    #[inline]
    pub(crate) fn close(&mut self) {
        self.buf.extend_from_slice(b"/>");
        self.line_break = true;
    }

    /// `<name>`.
    #[inline]
    pub(crate) fn start(&mut self, name: &str) {
        self.begin(name);
        self.open();
    }

    /// `<name/>`.
    #[inline]
    pub(crate) fn empty(&mut self, name: &str) {
        self.begin(name);
        self.close();
    }

    /// `</name>`.
    #[inline]
    pub(crate) fn end(&mut self, name: &str) {
        self.depth = self.depth.saturating_sub(1);
        self.new_line();
        self.buf.extend_from_slice(b"</");
        self.buf.extend_from_slice(name.as_bytes());
        self.buf.push(b'>');
        self.line_break = true;
    }

    /// Escaped text (even an empty one keeps the end tag on its line).
    pub(crate) fn text(&mut self, s: &str) {
        escape_into(&mut self.buf, s);
        self.line_break = false;
    }

    /// Escaped text printed by `f` (even an empty one keeps the end tag on
    /// its line).
    pub(crate) fn text_with(
        &mut self,
        f: impl FnOnce(&mut dyn fmt::Write) -> fmt::Result,
    ) -> io::Result<()> {
        let r = self.stream(f);
        self.line_break = false;
        r
    }

    /// Escaped text printed by `f`, handed to the output as it grows (no
    /// text at all when `f` prints nothing).
    pub(crate) fn stream(
        &mut self,
        f: impl FnOnce(&mut dyn fmt::Write) -> fmt::Result,
    ) -> io::Result<()> {
        f(self).map_err(|fmt::Error| {
            self.error
                .take()
                .unwrap_or_else(|| io::Error::other("formatting failed"))
        })
    }

    /// Text escaped elsewhere ([`escaped_text_of`]), as [`Xml::stream`]
    /// would have written it: no text at all when it is empty; a large one
    /// goes to the output as it is.
    pub(crate) fn escaped_text(&mut self, escaped: &[u8]) -> io::Result<()> {
        if escaped.is_empty() {
            return Ok(());
        }
        self.append(escaped)?;
        self.line_break = false;
        Ok(())
    }

    /// `<name x=… y=…>text</name>`, the text escaped.
    pub(crate) fn text_elem(&mut self, name: &str, pos: Option<(i32, i32)>, text: &str) {
        self.begin(name);
        self.xy(pos);
        self.open();
        self.text(text);
        self.end(name);
    }
}

/// The state a part of the document starts from: it can be sent to the
/// threads that render parts in parallel.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Fork {
    indent: bool,
    depth: usize,
}

impl Fork {
    /// An emitter for one part, rendered into its own buffer.
    pub(crate) fn part(self) -> Xml<'static> {
        Xml {
            buf: Vec::with_capacity(PART_CAPACITY),
            out: None,
            error: None,
            indent: self.indent,
            depth: self.depth,
            line_break: true,
        }
    }
}

/// Escaped text, flushed as it grows: an empty string writes no text at all
/// (so that the end tag of a long element that stays empty goes on its own
/// line, as for an element without text).
impl fmt::Write for Xml<'_> {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        if s.is_empty() {
            return Ok(());
        }
        escape_into(&mut self.buf, s);
        self.line_break = false;
        self.flush_if_full().map_err(|e| {
            self.error = Some(e);
            fmt::Error
        })
    }
}

/// The text printed by `f`, escaped. It is printed whole, then escaped in
/// one pass: cheaper than escaping each of many small pieces.
pub(crate) fn escaped_text_of(
    f: impl FnOnce(&mut dyn fmt::Write) -> fmt::Result,
) -> io::Result<Vec<u8>> {
    let mut text = String::new();
    f(&mut text).map_err(|fmt::Error| io::Error::other("formatting failed"))?;
    if !needs_escaping(text.as_bytes()) {
        return Ok(text.into_bytes());
    }
    let mut out = Vec::with_capacity(text.len() + text.len() / 8);
    escape_all_into(&mut out, text.as_bytes());
    Ok(out)
}

/// Whether `b` is escaped in text: `<`, `>`, `&` or `\r` (`<` and `>`
/// differ only in bit 1).
fn needs_escape(b: u8) -> bool {
    (b | 2) == b'>' || b == b'&' || b == b'\r'
}

/// Whether any byte of `bytes` is escaped (one pass without branches).
fn needs_escaping(bytes: &[u8]) -> bool {
    bytes.iter().fold(false, |any, &b| any | needs_escape(b))
}

/// Appends `s` with `<`, `>`, `&` and `\r` escaped.
fn escape_into(buf: &mut Vec<u8>, s: &str) {
    let bytes = s.as_bytes();
    // Most texts need nothing: one pass finds out.
    if needs_escaping(bytes) {
        escape_all_into(buf, bytes);
    } else {
        buf.extend_from_slice(bytes);
    }
}

/// Appends `bytes` with `<`, `>`, `&` and `\r` escaped, without first
/// looking whether any is there.
fn escape_all_into(buf: &mut Vec<u8>, bytes: &[u8]) {
    let mut done = 0;
    for (i, &b) in bytes.iter().enumerate() {
        let escaped: &[u8] = match b {
            b'<' => b"&lt;",
            b'>' => b"&gt;",
            b'&' => b"&amp;",
            b'\r' => b"&#13;",
            _ => continue,
        };
        buf.extend_from_slice(&bytes[done..i]);
        buf.extend_from_slice(escaped);
        done = i + 1;
    }
    buf.extend_from_slice(&bytes[done..]);
}

/// Appends the decimal digits of `v`.
#[inline]
fn push_u64(buf: &mut Vec<u8>, mut v: u64) {
    let mut digits = [0u8; 20];
    let mut i = digits.len();
    loop {
        i -= 1;
        // `v % 10` is a single digit.
        digits[i] = b'0' + (v % 10) as u8;
        v /= 10;
        if v == 0 {
            break;
        }
    }
    buf.extend_from_slice(&digits[i..]);
}

#[cfg(test)]
mod tests {
    use super::*;
    use quick_xml::escape::partial_escape;

    #[test]
    fn escapes_as_quick_xml() {
        for s in ["", "a < b && c > d\r\n", "plain", "é & ü", "&&", "<"] {
            let mut buf = Vec::new();
            escape_into(&mut buf, s);
            assert_eq!(String::from_utf8(buf).expect("utf-8"), partial_escape(s));
        }
    }

    #[test]
    fn text_printed_whole_escapes_as_quick_xml() {
        for s in ["", "a < b && c > d\r\n", "plain", "é & ü"] {
            let out = escaped_text_of(|w| {
                // in pieces, as the printers write
                s.split_inclusive(' ').try_for_each(|p| w.write_str(p))
            })
            .expect("prints");
            assert_eq!(String::from_utf8(out).expect("utf-8"), partial_escape(s));
        }
        assert!(escaped_text_of(|_| Err(fmt::Error)).is_err());
    }

    #[test]
    fn escaped_bytes() {
        for b in 0..=u8::MAX {
            assert_eq!(
                needs_escape(b),
                matches!(b, b'<' | b'>' | b'&' | b'\r'),
                "{b}"
            );
        }
    }

    #[test]
    fn numbers() {
        for v in [0, 1, -1, 9, 10, -10, 12345, i32::MAX, i32::MIN] {
            let mut out = Vec::new();
            let mut x = Xml::new(&mut out, false);
            x.begin("n");
            x.attr_int("v", v);
            x.close();
            x.finish().expect("in memory");
            assert_eq!(
                String::from_utf8(out).expect("utf-8"),
                format!("<n v=\"{v}\"/>")
            );
        }
        let mut buf = Vec::new();
        push_u64(&mut buf, u64::MAX);
        assert_eq!(buf, u64::MAX.to_string().as_bytes());
    }
}
