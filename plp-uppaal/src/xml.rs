//! The XML emitter behind the writer: markup appended to a chain of byte
//! blocks, which the writer hands to the output in order.
//!
//! It writes exactly what [`quick_xml::Writer`] writes for the same events
//! (the document format was fixed with it): with indentation, every tag
//! starts a new line indented by one tab per open element, except the end
//! tag right after a text; text is escaped as
//! [`quick_xml::escape::partial_escape`] does (`<`, `>`, `&`, `\r`).
//! Attribute values are written as given: the writer's are numbers, ids and
//! fixed words, none of which needs escaping.
//!
//! An emitter holds no output: the markup goes into a buffer that becomes a
//! block of its own once it holds about [`BLOCK`] bytes (checked between
//! elements and text pieces), so that no buffer is ever copied to grow
//! large. The document's emitter and the emitters of parts rendered on
//! other threads ([`Fork::part`]) are the same; a part starts at the depth
//! of its parent and, like every element the writer renders, begins and
//! ends on a tag, unless it is text.
//!
//! Numbers, attributes and indentation are assembled in a small array on
//! the stack and appended in one copy of a fixed size.

use std::fmt;
use std::io;

/// A buffer becomes a block once it holds this many bytes.
pub(crate) const BLOCK: usize = 1 << 17;

/// The capacity of a buffer: a block and the element that fills it.
const BLOCK_CAPACITY: usize = BLOCK + BLOCK / 4;

/// Up to this many bytes, what is left in the buffer is copied out rather
/// than the buffer handed over (see [`Xml::take_blocks`]).
const SMALL_REST: usize = 4096;

/// Markup into a chain of blocks (see the module docs).
pub(crate) struct Xml {
    /// Full blocks, in order; `buf` follows them.
    blocks: Vec<Vec<u8>>,
    buf: Vec<u8>,
    indent: bool,
    depth: usize,
    /// Whether the next tag starts a new line (false right after a text).
    line_break: bool,
}

impl Xml {
    /// The emitter of a document.
    pub(crate) fn new(indent: bool) -> Xml {
        Xml {
            blocks: Vec::new(),
            buf: Vec::with_capacity(BLOCK_CAPACITY),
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

    /// The blocks of a part, in order.
    pub(crate) fn into_blocks(mut self) -> Vec<Vec<u8>> {
        if !self.buf.is_empty() {
            self.blocks.push(self.buf);
        }
        self.blocks
    }

    /// Whether any full block waits to be taken.
    pub(crate) fn has_blocks(&self) -> bool {
        !self.blocks.is_empty()
    }

    /// Everything emitted so far, in order, leaving the emitter empty (at
    /// the same depth and line state).
    pub(crate) fn take_blocks(&mut self) -> Vec<Vec<u8>> {
        let mut blocks = std::mem::take(&mut self.blocks);
        if self.buf.len() > SMALL_REST {
            blocks.push(std::mem::replace(
                &mut self.buf,
                Vec::with_capacity(BLOCK_CAPACITY),
            ));
        } else if !self.buf.is_empty() {
            blocks.push(self.buf.clone());
            self.buf.clear();
        }
        blocks
    }

    /// Records that a part rendered elsewhere was placed here: it ended on
    /// a tag (the next tag starts a new line), or on a text.
    pub(crate) fn after_part(&mut self, ends_on_text: bool) {
        self.line_break = !ends_on_text;
    }

    /// Makes the buffer a block once it is full.
    #[inline]
    pub(crate) fn flush_if_full(&mut self) {
        if self.buf.len() >= BLOCK {
            self.push_buffer();
        }
    }

    #[cold]
    fn push_buffer(&mut self) {
        let full = std::mem::replace(&mut self.buf, Vec::with_capacity(BLOCK_CAPACITY));
        self.blocks.push(full);
    }

    #[inline(always)]
    fn new_line(&mut self) {
        if self.indent && self.line_break {
            if self.depth < NEW_LINE.len() {
                // A fixed-size copy, cut to the line break and `depth` tabs.
                let end = self.buf.len() + 1 + self.depth;
                self.buf.extend_from_slice(&NEW_LINE);
                self.buf.truncate(end);
            } else {
                self.buf.push(b'\n');
                self.buf.resize(self.buf.len() + self.depth, b'\t');
            }
        }
    }

    /// Bytes as they are (line breaks of the flat layout).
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
    #[inline(always)]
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
    #[inline(always)]
    pub(crate) fn attr_int(&mut self, key: &str, v: i32) {
        let mut s = Short::new();
        if s.attr_int(key.as_bytes(), v) {
            s.append_to(&mut self.buf);
        } else {
            self.attr_key(key);
            self.buf.extend_from_slice(v.to_string().as_bytes());
            self.buf.push(b'"');
        }
    }

    /// ` key="idN"`.
    #[inline(always)]
    pub(crate) fn attr_id(&mut self, key: &str, id: u64) {
        let mut s = Short::new();
        if s.attr_key(key.as_bytes(), ID_ROOM) {
            s.push(b'i');
            s.push(b'd');
            s.push_u64(id);
            s.push(b'"');
            s.append_to(&mut self.buf);
        } else {
            self.attr_key(key);
            self.buf.extend_from_slice(format!("id{id}").as_bytes());
            self.buf.push(b'"');
        }
    }

    /// ` x="…" y="…"` when there is a position.
    #[inline(always)]
    pub(crate) fn xy(&mut self, pos: Option<(i32, i32)>) {
        if let Some((x, y)) = pos {
            let mut s = Short::new();
            // Two attributes with one-letter keys always fit.
            if s.attr_int(b"x", x) && s.attr_int(b"y", y) {
                s.append_to(&mut self.buf);
            } else {
                self.attr_int("x", x);
                self.attr_int("y", y);
            }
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
    #[inline(always)]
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

    /// Escaped text printed by `f`, made into blocks as it grows (no text
    /// at all when `f` prints nothing).
    pub(crate) fn stream(
        &mut self,
        f: impl FnOnce(&mut dyn fmt::Write) -> fmt::Result,
    ) -> io::Result<()> {
        f(self).map_err(|fmt::Error| formatting_failed())
    }

    /// Text escaped elsewhere ([`escaped_text_of`]), as [`Xml::stream`]
    /// would have written it: no text at all when it is empty; its blocks
    /// are placed as they are.
    pub(crate) fn escaped_text(&mut self, escaped: Vec<Vec<u8>>) {
        for block in escaped {
            if block.is_empty() {
                continue;
            }
            self.line_break = false;
            if block.len() < SMALL_REST {
                self.buf.extend_from_slice(&block);
                self.flush_if_full();
            } else {
                if !self.buf.is_empty() {
                    self.push_buffer();
                }
                self.blocks.push(block);
            }
        }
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

/// A line break and tabs, as a new line at depth `d` starts: its first
/// `1 + d` bytes.
const NEW_LINE: [u8; 16] = *b"\n\t\t\t\t\t\t\t\t\t\t\t\t\t\t\t";

/// The state a part of the document starts from: it can be sent to the
/// threads that render parts in parallel.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Fork {
    indent: bool,
    depth: usize,
}

impl Fork {
    /// An emitter for one part, rendered into blocks of its own.
    pub(crate) fn part(self) -> Xml {
        Xml {
            blocks: Vec::new(),
            buf: Vec::with_capacity(BLOCK_CAPACITY),
            indent: self.indent,
            depth: self.depth,
            line_break: true,
        }
    }
}

/// Escaped text, made into blocks as it grows: an empty string writes no
/// text at all (so that the end tag of a long element that stays empty
/// goes on its own line, as for an element without text).
impl fmt::Write for Xml {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        if s.is_empty() {
            return Ok(());
        }
        escape_into(&mut self.buf, s);
        self.line_break = false;
        self.flush_if_full();
        Ok(())
    }
}

fn formatting_failed() -> io::Error {
    io::Error::other("formatting failed")
}

/// Unescaped text in blocks of about [`BLOCK`] bytes (a piece is never
/// split).
struct TextBlocks {
    blocks: Vec<Vec<u8>>,
    buf: Vec<u8>,
}

impl fmt::Write for TextBlocks {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        if self.buf.len() >= BLOCK {
            let full = std::mem::replace(&mut self.buf, Vec::with_capacity(BLOCK_CAPACITY));
            self.blocks.push(full);
        }
        self.buf.extend_from_slice(s.as_bytes());
        Ok(())
    }
}

/// The text printed by `f`, escaped, in blocks of about [`BLOCK`] bytes.
/// It is printed whole, then escaped block by block: cheaper than escaping
/// each of many small pieces.
pub(crate) fn escaped_text_of(
    f: impl FnOnce(&mut dyn fmt::Write) -> fmt::Result,
) -> io::Result<Vec<Vec<u8>>> {
    let mut text = TextBlocks {
        blocks: Vec::new(),
        buf: Vec::with_capacity(BLOCK_CAPACITY),
    };
    f(&mut text).map_err(|fmt::Error| formatting_failed())?;
    let mut blocks = text.blocks;
    blocks.push(text.buf);
    for block in &mut blocks {
        if needs_escaping(block) {
            let mut out = Vec::with_capacity(block.len() + block.len() / 8);
            escape_all_into(&mut out, block);
            *block = out;
        }
    }
    Ok(blocks)
}

/// Whether `b` is escaped in text: `<`, `>`, `&` or `\r` (`<` and `>`
/// differ only in bit 1).
fn needs_escape(b: u8) -> bool {
    (b | 2) == b'>' || b == b'&' || b == b'\r'
}

/// Whether any byte of `bytes` is escaped (one pass without branches;
/// texts are mostly short pieces, for which this beats word-wise tests).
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

/// The decimal digits of 0 to 99, two bytes each.
const DIGIT_PAIRS: &[u8; 200] = b"\
    0001020304050607080910111213141516171819\
    2021222324252627282930313233343536373839\
    4041424344454647484950515253545556575859\
    6061626364656667686970717273747576777879\
    8081828384858687888990919293949596979899";

/// A few attributes assembled on the stack and appended to a buffer in one
/// copy of a fixed size (then cut to length).
struct Short {
    bytes: [u8; SHORT],
    len: usize,
}

/// The room of a [`Short`]: two ` k="-2147483648"` attributes with keys of
/// up to [`SHORT_KEY`] bytes, or one ` key="id18446744073709551615"`.
const SHORT: usize = 48;

/// The longest key a [`Short`] takes (longer ones take the slow path).
const SHORT_KEY: usize = 6;

/// The longest `i32` value (`-2147483648`).
const INT_ROOM: usize = 11;

/// The longest id value (`id18446744073709551615`).
const ID_ROOM: usize = 22;

impl Short {
    #[inline(always)]
    fn new() -> Short {
        Short {
            bytes: [0; SHORT],
            len: 0,
        }
    }

    #[inline(always)]
    fn push(&mut self, b: u8) {
        self.bytes[self.len] = b;
        self.len += 1;
    }

    /// ` key="`, if the key is short enough and the attribute, with a
    /// value of up to `room` bytes, fits (else nothing).
    #[inline(always)]
    fn attr_key(&mut self, key: &[u8], room: usize) -> bool {
        if key.len() > SHORT_KEY || self.len + key.len() + room + 4 > SHORT {
            return false;
        }
        self.push(b' ');
        for &b in key {
            self.push(b);
        }
        self.push(b'=');
        self.push(b'"');
        true
    }

    /// ` key="v"`, if the key is short enough (else nothing).
    #[inline(always)]
    fn attr_int(&mut self, key: &[u8], v: i32) -> bool {
        if !self.attr_key(key, INT_ROOM) {
            return false;
        }
        if v < 0 {
            self.push(b'-');
        }
        self.push_u64(u64::from(v.unsigned_abs()));
        self.push(b'"');
        true
    }

    /// The decimal digits of `v`, written in place from the last, two at a
    /// time.
    #[inline(always)]
    fn push_u64(&mut self, mut v: u64) {
        let digits = v.checked_ilog10().map_or(1, |l| l as usize + 1);
        let end = self.len + digits;
        let mut i = end;
        while v >= 100 {
            // `v % 100` is below 100.
            let r = (v % 100) as usize * 2;
            v /= 100;
            i -= 2;
            self.bytes[i] = DIGIT_PAIRS[r];
            self.bytes[i + 1] = DIGIT_PAIRS[r + 1];
        }
        if v >= 10 {
            // `v` is below 100.
            let r = v as usize * 2;
            self.bytes[i - 2] = DIGIT_PAIRS[r];
            self.bytes[i - 1] = DIGIT_PAIRS[r + 1];
        } else {
            // `v` is a single digit.
            self.bytes[i - 1] = b'0' + v as u8;
        }
        self.len = end;
    }

    /// Appends what was assembled.
    #[inline(always)]
    fn append_to(&self, buf: &mut Vec<u8>) {
        let end = buf.len() + self.len;
        buf.extend_from_slice(&self.bytes);
        buf.truncate(end);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use quick_xml::escape::partial_escape;

    fn bytes(blocks: Vec<Vec<u8>>) -> String {
        String::from_utf8(blocks.concat()).expect("utf-8")
    }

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
            assert_eq!(bytes(out), partial_escape(s));
        }
        assert!(escaped_text_of(|_| Err(fmt::Error)).is_err());
    }

    #[test]
    fn long_text_in_blocks() {
        let piece = "x < y && z;\n";
        let n = 3 * BLOCK / piece.len();
        let out = escaped_text_of(|w| (0..n).try_for_each(|_| w.write_str(piece))).expect("prints");
        assert!(out.len() >= 3, "{} blocks", out.len());
        assert_eq!(bytes(out), partial_escape(piece.repeat(n)));
    }

    #[test]
    fn escaped_words() {
        // every escaped byte at every position among harmless ones, and
        // bytes close to the escaped ones
        for len in 0..20 {
            for pos in 0..len {
                for b in [
                    b'<', b'>', b'&', b'\r', b'=', b'?', b';', b'%', b'\n', b'\x0c', 0x80, 0xbe, 0,
                ] {
                    let mut v = vec![b'a'; len];
                    v[pos] = b;
                    assert_eq!(needs_escaping(&v), needs_escape(b), "{len} {pos} {b}");
                }
            }
        }
        for b in 0..=u8::MAX {
            for other in [0u8, b'a', 0xff, 0x3d, 0x3f, 0x27, 0x0c] {
                let mut v = [other; 8];
                v[3] = b;
                let expected = needs_escape(b) || needs_escape(other);
                assert_eq!(needs_escaping(&v), expected, "{b} among {other}");
            }
        }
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
        let mut values = vec![
            0,
            1,
            -1,
            9,
            10,
            -10,
            99,
            100,
            -100,
            12345,
            i32::MAX,
            i32::MIN,
        ];
        values.extend((0..31).flat_map(|p| [1 << p, (1 << p) - 1, -(1 << p)]));
        for v in values {
            let mut x = Xml::new(false);
            x.begin("n");
            x.attr_int("v", v);
            x.xy(Some((v, -v.saturating_add(7))));
            x.attr_int("a_long_key", v);
            x.close();
            assert_eq!(
                bytes(x.into_blocks()),
                format!(
                    "<n v=\"{v}\" x=\"{v}\" y=\"{}\" a_long_key=\"{v}\"/>",
                    -v.saturating_add(7)
                )
            );
        }
        for id in [
            0,
            7,
            10,
            99,
            100,
            123_456_789,
            u64::from(u32::MAX) + 1,
            u64::MAX,
        ] {
            let mut x = Xml::new(false);
            x.begin("n");
            x.attr_id("ref", id);
            x.attr_id("a_long_key", id);
            x.close();
            assert_eq!(
                bytes(x.into_blocks()),
                format!("<n ref=\"id{id}\" a_long_key=\"id{id}\"/>")
            );
        }
    }

    #[test]
    fn indentation_at_any_depth() {
        let mut x = Xml::new(true);
        for d in 0..40 {
            x.start(&format!("e{d}"));
        }
        for d in (0..40).rev() {
            x.end(&format!("e{d}"));
        }
        let s = bytes(x.into_blocks());
        assert!(s.starts_with("<e0>\n\t<e1>"));
        assert!(s.ends_with("\n\t</e1>\n</e0>"));
        for d in 1..40 {
            let tabs = "\t".repeat(d);
            assert!(s.contains(&format!("\n{tabs}<e{d}>")), "{d}");
            assert!(s.contains(&format!("\n{tabs}</e{d}>")), "{d}");
        }
    }

    #[test]
    fn blocks_are_bounded() {
        let mut x = Xml::new(true);
        x.start("a");
        for i in 0..100_000 {
            x.begin("b");
            x.attr_int("v", i);
            x.close();
            x.flush_if_full();
        }
        x.end("a");
        let blocks = x.into_blocks();
        assert!(blocks.len() > 10);
        assert!(blocks.iter().all(|b| b.len() < BLOCK_CAPACITY));
    }
}
