//! CSV: a header row naming the fields, then one record per row; each row
//! fills the same [`Fields`] a JSON record does.

use std::borrow::Cow;
use std::io::Read;

use ::csv::{ErrorKind, Position, ReaderBuilder, StringRecord, Trim};

use plp_core::diagnostic::SourceLocation;
use plp_core::{Code, Diagnostic, Diagnostics};

use super::record::{Bad, Fields, Json};
use super::{At, Records};
use crate::event::Event;

/// What a header column holds.
#[derive(Debug, Clone, PartialEq, Eq)]
enum Column {
    T,
    Event,
    Plp,
    Id,
    Outcome,
    Mode,
    Observed,
    Var,
    Value,
    /// `params.<name>`.
    Param(String),
    /// `vars.<name>`.
    VarOf(String),
    /// A column the reader does not know.
    Other,
}

impl Column {
    fn of(name: &str) -> Column {
        match name {
            "t" => Column::T,
            "event" => Column::Event,
            "plp" => Column::Plp,
            "id" => Column::Id,
            "outcome" => Column::Outcome,
            "mode" => Column::Mode,
            "observed" => Column::Observed,
            "var" => Column::Var,
            "value" => Column::Value,
            _ => {
                if let Some(p) = name.strip_prefix("params.") {
                    Column::Param(p.to_owned())
                } else if let Some(v) = name.strip_prefix("vars.") {
                    Column::VarOf(v.to_owned())
                } else {
                    Column::Other
                }
            }
        }
    }
}

/// Reads the header, then every row as a record.
pub(super) fn read<S: FnMut(Event, u64)>(
    input: impl Read,
    records: &mut Records<'_, S>,
) -> Result<(), Diagnostics> {
    let mut reader = ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .trim(Trim::All)
        .from_reader(Tracked {
            inner: input,
            window: Vec::new(),
            start: 0,
        });
    let mut row = StringRecord::new();
    let header_error = |line: u64, message: String| -> Diagnostics {
        Diagnostic::error(Code::LogSyntax, format!("line {line}: {message}"))
            .in_file(SourceLocation {
                file: records.name.to_owned(),
                line: usize::try_from(line).unwrap_or(usize::MAX),
                column: 1,
            })
            .with_help(
                "a CSV log starts with a header row naming its columns: \
                 t,event,plp,id,outcome,mode,observed,var,value, params.<name>, vars.<name>",
            )
            .into()
    };
    let columns = match reader.read_record(&mut row) {
        Ok(true) => {
            let line = line_of(&mut reader, row.position());
            header(&row).map_err(|m| header_error(line, m))?
        }
        Ok(false) => return Err(header_error(1, "the CSV log has no header row".to_owned())),
        Err(e) => {
            let line = line_of(&mut reader, e.position());
            return Err(match e.into_kind() {
                ErrorKind::Io(e) => records.io_error(&e, Some(line)),
                _ => header_error(line, "the header row is not UTF-8".to_owned()),
            });
        }
    };
    loop {
        match reader.read_record(&mut row) {
            Ok(true) => {
                let line = line_of(&mut reader, row.position());
                match fields(&columns, &row) {
                    Ok(mut f) => records.record(At::Line(line), Ok(&mut f))?,
                    Err(bad) => records.record(At::Line(line), Err(bad))?,
                }
            }
            Ok(false) => return Ok(()),
            Err(e) => {
                let line = line_of(&mut reader, e.position());
                let bad = match e.into_kind() {
                    ErrorKind::Io(e) => return Err(records.io_error(&e, Some(line))),
                    ErrorKind::Utf8 { err, .. } => {
                        Bad::syntax(format!("cell {} of the row is not UTF-8", err.field() + 1))
                    }
                    other => Bad::syntax(format!("{other:?}")),
                };
                records.record(At::Line(line), Err(bad))?;
            }
        }
    }
}

/// The input, keeping the bytes the CSV reader has taken but not yet
/// passed: its positions count the blank lines it skips before a row as
/// part of the row, so the row's line is found by looking at them.
struct Tracked<R> {
    inner: R,
    /// The bytes from offset `start` on.
    window: Vec<u8>,
    start: u64,
}

impl<R: Read> Read for Tracked<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = self.inner.read(buf)?;
        self.window.extend_from_slice(&buf[..n]);
        Ok(n)
    }
}

/// The line of the row that starts at `pos` (after any blank lines),
/// forgetting the bytes before the reader's position.
fn line_of<R: Read>(reader: &mut ::csv::Reader<Tracked<R>>, pos: Option<&Position>) -> u64 {
    let after = reader.position().byte();
    let tracked = reader.get_mut();
    let line = pos.map_or(1, |pos| {
        let from = usize::try_from(pos.byte().saturating_sub(tracked.start)).unwrap_or(usize::MAX);
        let blank = tracked
            .window
            .get(from..)
            .unwrap_or_default()
            .iter()
            .take_while(|&&b| b == b'\n' || b == b'\r')
            .filter(|&&b| b == b'\n')
            .count();
        pos.line() + blank as u64
    });
    let done = usize::try_from(after.saturating_sub(tracked.start))
        .unwrap_or(usize::MAX)
        .min(tracked.window.len());
    // Compacted now and then, not per row: amortised, each byte moves
    // at most once or twice.
    if done >= 1 << 13 && done * 2 >= tracked.window.len() {
        tracked.window.drain(..done);
        tracked.start += done as u64;
    }
    line
}

/// The header's columns: `t` and `event` present, no name twice.
fn header(row: &StringRecord) -> Result<Vec<Column>, String> {
    let mut columns = Vec::with_capacity(row.len());
    for (i, name) in row.iter().enumerate() {
        if row.iter().take(i).any(|n| n == name) {
            return Err(format!("the header names the column `{name}` twice"));
        }
        let column = Column::of(name);
        if matches!(&column, Column::Param(n) | Column::VarOf(n) if n.is_empty()) {
            return Err(format!(
                "the header's column `{name}` names no parameter or variable"
            ));
        }
        columns.push(column);
    }
    for (needed, column) in [("t", Column::T), ("event", Column::Event)] {
        if !columns.contains(&column) {
            return Err(format!("the header has no `{needed}` column"));
        }
    }
    Ok(columns)
}

/// A row's fields; an empty cell is an absent field.
fn fields<'a>(columns: &'a [Column], row: &'a StringRecord) -> Result<Fields<'a>, Bad> {
    if row.len() != columns.len() {
        return Err(Bad::syntax(format!(
            "the row has {} cells; the header has {} columns",
            row.len(),
            columns.len()
        )));
    }
    let mut f = Fields::default();
    let mut params = Vec::new();
    let mut vars = Vec::new();
    for (column, cell) in columns.iter().zip(row.iter()) {
        if cell.is_empty() {
            continue;
        }
        let text = || Some(Json::Str(Cow::Borrowed(cell)));
        match column {
            Column::T => f.t = Some(number(cell)),
            Column::Event => f.event = text(),
            Column::Plp => f.plp = text(),
            Column::Id => f.id = text(),
            Column::Outcome => f.outcome = text(),
            Column::Mode => f.mode = text(),
            Column::Observed => f.observed = Some(value(cell)),
            Column::Var => f.var = text(),
            Column::Value => f.value = Some(value(cell)),
            Column::Param(name) => params.push((Cow::Borrowed(name.as_str()), value(cell))),
            Column::VarOf(name) => vars.push((Cow::Borrowed(name.as_str()), value(cell))),
            Column::Other => {}
        }
    }
    if !params.is_empty() {
        f.params = Some(Json::Object(params));
    }
    if !vars.is_empty() {
        f.vars = Some(Json::Object(vars));
    }
    Ok(f)
}

/// A cell that should be a number: the number, or the text (which the
/// checks then reject).
fn number(cell: &str) -> Json<'_> {
    match cell.parse::<f64>() {
        Ok(x) => Json::Float(x),
        Err(_) => Json::Str(Cow::Borrowed(cell)),
    }
}

/// A cell of a value column: a boolean, a number, or the text.
fn value(cell: &str) -> Json<'_> {
    if cell.eq_ignore_ascii_case("true") {
        Json::Bool(true)
    } else if cell.eq_ignore_ascii_case("false") {
        Json::Bool(false)
    } else {
        number(cell)
    }
}
