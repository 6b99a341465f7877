//! JSON Lines: one record per line, read into one reused buffer.

use std::io::BufRead;

use plp_core::Diagnostics;

use super::record::{self, Fields};
use super::{At, Records};
use crate::event::Event;

/// Reads every line of `input` as a record.
pub(super) fn read<S: FnMut(Event, u64)>(
    mut input: impl BufRead,
    records: &mut Records<'_, S>,
) -> Result<(), Diagnostics> {
    let mut buf: Vec<u8> = Vec::with_capacity(512);
    let mut line = 0u64;
    loop {
        buf.clear();
        let n = input
            .read_until(b'\n', &mut buf)
            .map_err(|e| records.io_error(&e, Some(line + 1)))?;
        if n == 0 {
            return Ok(());
        }
        line += 1;
        let mut text = &buf[..];
        if line == 1 {
            text = text.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(text);
        }
        if text.iter().all(u8::is_ascii_whitespace) {
            continue;
        }
        let mut fields = Fields::default();
        let parsed = record::parse_json(text, &mut fields).map(|()| &mut fields);
        records.record(At::Line(line), parsed)?;
    }
}
