//! Reading execution logs: JSON Lines, CSV and MCAP into [`Event`]s.
//!
//! Every container carries the same records (the table in [`crate::event`]):
//!
//! - **JSON Lines** (`.jsonl`, `.ndjson`, `.json`): one JSON object per
//!   line. Blank lines are skipped; a UTF-8 byte order mark is allowed.
//! - **CSV** (`.csv`): a header row, then one record per row. The columns
//!   are named as the fields (`t,event,plp,id,outcome,mode,observed,var,value`),
//!   plus one `params.<name>` column per parameter and one `vars.<name>`
//!   column per variable. Cells are trimmed; an empty cell is an absent
//!   field; in a value column (`observed`, `value`, `params.*`, `vars.*`)
//!   `true` and `false` (in any case) are booleans and numbers are
//!   numbers. The header must have `t` and `event`.
//! - **MCAP** (`.mcap`, as `ros2 bag record -s mcap` writes): the messages
//!   on one topic ([`ReadOptions::topic`], default `/plp/events`), each the
//!   JSON text of a record — with `json` message encoding, or as
//!   `std_msgs/msg/String` in CDR (`ros2 topic pub /plp/events
//!   std_msgs/msg/String "data: '{…}'"`). The record's `t` is its time; the
//!   messages' log and publish times are not read. Compressed chunks (zstd,
//!   lz4) need the crate feature `compressed-mcap`.
//!
//! Rules for every record, whatever the container:
//!
//! - fields the table does not name are ignored (robots add their own), and
//!   so are fields that do not belong to the record's event (`params` on an
//!   end, `plp` on a var event), except a `mode` on a success, which is an
//!   error; a JSON `null` is an absent field;
//! - `t` is a number, not negative, and not before the previous good
//!   record's; it is multiplied by [`ReadOptions::time_scale`];
//! - values are booleans or numbers; an `id` is a string or an integer
//!   (kept as a string).
//!
//! A record that breaks a rule is an error — the first one stops reading,
//! and its diagnostic names the file and the record (line, or MCAP message)
//! and quotes the offending value — unless [`ReadOptions::skip_bad`] is set:
//! then it is skipped, counted in [`ReadSummary::skipped`] and reported as a
//! warning with the same code.
//!
//! Codes: PLP0901 the file cannot be opened or read, or its format is not
//! known; PLP0902 a record is malformed in its container (not JSON, a CSV
//! row of the wrong width, a CDR payload that does not decode); PLP0903 a
//! well-formed record is not a valid event; PLP0904 the MCAP container is
//! unreadable or lacks the topic; PLP0907 the time scale is not a positive
//! finite number.

mod csv;
mod jsonl;
mod mcap;
mod record;

use std::fmt;
use std::fs::File;
use std::io::{self, BufReader, Read};
use std::path::Path;
use std::str::FromStr;

use plp_core::diagnostic::SourceLocation;
use plp_core::{Code, Diagnostic, Diagnostics, OmittedWarnings};

use crate::event::Event;
use record::{Bad, Fields, Previous};

/// A log's container format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// One JSON object per line (`.jsonl`, `.ndjson`, `.json`).
    JsonLines,
    /// A header row and one record per row (`.csv`).
    Csv,
    /// MCAP, the container of ROS 2 bags (`.mcap`).
    Mcap,
}

impl Format {
    /// The format a file name's extension says (in any case), if it says one.
    ///
    /// ```
    /// use std::path::Path;
    /// use plp_logs::read::Format;
    /// assert_eq!(Format::from_path(Path::new("runs.ndjson")), Some(Format::JsonLines));
    /// assert_eq!(Format::from_path(Path::new("bag_0.MCAP")), Some(Format::Mcap));
    /// assert_eq!(Format::from_path(Path::new("runs.log")), None);
    /// ```
    pub fn from_path(p: &Path) -> Option<Format> {
        let ext = p.extension()?.to_str()?;
        let is = |e: &str| ext.eq_ignore_ascii_case(e);
        if is("jsonl") || is("ndjson") || is("json") {
            Some(Format::JsonLines)
        } else if is("csv") {
            Some(Format::Csv)
        } else if is("mcap") {
            Some(Format::Mcap)
        } else {
            None
        }
    }

    /// The format's name as `--format` takes it: `jsonl`, `csv` or `mcap`.
    pub fn name(self) -> &'static str {
        match self {
            Format::JsonLines => "jsonl",
            Format::Csv => "csv",
            Format::Mcap => "mcap",
        }
    }
}

impl fmt::Display for Format {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Format {
    type Err = String;

    /// `jsonl` (or `json`, `ndjson`), `csv` or `mcap`, in any case.
    ///
    /// ```
    /// use plp_logs::read::Format;
    /// assert_eq!("ndjson".parse::<Format>(), Ok(Format::JsonLines));
    /// assert!("xml".parse::<Format>().is_err_and(|e| e.contains("jsonl, csv or mcap")));
    /// ```
    fn from_str(s: &str) -> Result<Format, String> {
        let is = |e: &str| s.eq_ignore_ascii_case(e);
        if is("jsonl") || is("json") || is("ndjson") {
            Ok(Format::JsonLines)
        } else if is("csv") {
            Ok(Format::Csv)
        } else if is("mcap") {
            Ok(Format::Mcap)
        } else {
            Err(format!(
                "unknown log format `{s}`; expected jsonl, csv or mcap (json and ndjson mean jsonl)"
            ))
        }
    }
}

/// How to read a log.
#[derive(Debug, Clone)]
pub struct ReadOptions {
    /// The container; `None`: told from the file's extension.
    pub format: Option<Format>,
    /// MCAP: the topic the records are published on (default `/plp/events`).
    pub topic: String,
    /// A record's `t` times this is its time in the model's units (default
    /// 1; e.g. `1e-9` for a log in nanoseconds and a model in seconds).
    /// It must be positive and finite (else PLP0907).
    pub time_scale: f64,
    /// Skip bad records (counting them, with a warning each) instead of
    /// stopping at the first one.
    pub skip_bad: bool,
}

impl Default for ReadOptions {
    fn default() -> ReadOptions {
        ReadOptions {
            format: None,
            topic: "/plp/events".to_owned(),
            time_scale: 1.0,
            skip_bad: false,
        }
    }
}

/// What reading a log found besides its events.
#[derive(Debug, Clone, Default)]
pub struct ReadSummary {
    /// Records read, good and bad (blank JSON Lines lines and the CSV
    /// header are not records).
    pub records: u64,
    /// Bad records skipped ([`ReadOptions::skip_bad`]).
    pub skipped: u64,
    /// One warning per skipped record, with the code its error would have
    /// had. The first 1,000 are held; the rest are counted
    /// ([`Diagnostics::omitted`]) so that a log of bad records does not
    /// fill memory.
    pub warnings: Diagnostics,
}

/// A whole log in memory ([`read_log`]).
#[derive(Debug, Clone, Default)]
pub struct Log {
    /// The good records' events, in the log's order.
    pub events: Vec<Event>,
    /// Each event's record number (as [`read_events`] gives it).
    pub numbers: Vec<u64>,
    /// The counts and warnings.
    pub summary: ReadSummary,
}

/// The name messages give standard input.
const STDIN: &str = "<stdin>";

/// How many skip warnings a summary holds (the rest are counted).
const HELD_WARNINGS: usize = 1000;

/// Reads the log at `path` (`-`: standard input, with
/// [`ReadOptions::format`] given), calling `sink` with each good
/// record's event and its record number: the 1-based line for JSON Lines
/// and CSV (a CSV row's line in the file), the 1-based index among the
/// topic's messages for MCAP.
///
/// # Errors
/// PLP0901 when the file cannot be opened or read, or its format is not
/// given and its extension does not tell it; the first bad record
/// (PLP0902, PLP0903) unless [`ReadOptions::skip_bad`]; PLP0904 for an
/// unreadable MCAP container; PLP0907 for an impossible time scale.
/// Events read before an error have been given to `sink`.
pub fn read_events(
    path: &Path,
    opts: &ReadOptions,
    sink: impl FnMut(Event, u64),
) -> Result<ReadSummary, Diagnostics> {
    let stdin = path == Path::new("-");
    let name = if stdin {
        STDIN.to_owned()
    } else {
        path.display().to_string()
    };
    let Some(format) = opts.format.or_else(|| Format::from_path(path)) else {
        let d = if stdin {
            Diagnostic::error(Code::LogRead, "cannot tell the format of standard input")
                .with_help("pass --format jsonl|csv|mcap")
        } else {
            Diagnostic::error(
                Code::LogRead,
                format!("cannot tell the format of `{name}` from its extension"),
            )
            .with_help("name it .jsonl, .csv or .mcap, or pass --format jsonl|csv|mcap")
        };
        return Err(d.into());
    };
    if stdin {
        return read_events_from(io::stdin().lock(), format, STDIN, opts, sink);
    }
    if path.is_dir() {
        return Err(Diagnostic::error(
            Code::LogRead,
            format!("`{name}` is a directory, not a log file"),
        )
        .into());
    }
    let cannot = |e: io::Error| {
        Diagnostics::from(Diagnostic::error(
            Code::LogRead,
            format!("cannot read `{name}`: {}", io_message(&e)),
        ))
    };
    if format == Format::Mcap {
        // Whole, in one allocation of the file's size.
        check_time_scale(opts)?;
        let bytes = std::fs::read(path).map_err(cannot)?;
        let mut records = Records::new(&name, opts, sink);
        mcap::read(&bytes, &mut records)?;
        return Ok(records.summary);
    }
    let file = File::open(path).map_err(cannot)?;
    read_events_from(file, format, &name, opts, sink)
}

/// Reads a log from `reader` in `format`, as [`read_events`] does; `name`
/// is the log's name in messages. MCAP is read whole into memory first.
///
/// ```
/// use plp_logs::read::{Format, ReadOptions, read_events_from};
/// use plp_logs::{Event, LoggedOutcome};
/// let log = br#"{"t": 1.5, "plp": "open_door", "event": "start", "params": {"destination": 2}}
/// {"t": 4.0, "plp": "open_door", "event": "end", "outcome": "success", "robot": "r2"}
/// {"t": 4.0, "plp": "open_door", "event": "end", "outcome": "succeeded"}
/// "#;
/// let mut events = Vec::new();
/// let opts = ReadOptions { skip_bad: true, ..ReadOptions::default() };
/// let summary = read_events_from(&log[..], Format::JsonLines, "runs.jsonl", &opts, |e, line| {
///     events.push((line, e))
/// })?;
/// assert_eq!(events, [
///     (1, Event::start(1.5, "open_door").with_param("destination", 2)),
///     (2, Event::end(4.0, "open_door", LoggedOutcome::Success)),
/// ]);
/// assert_eq!((summary.records, summary.skipped), (3, 1));
/// let warning = &summary.warnings.0[0];
/// assert_eq!(warning.code.as_str(), "PLP0903");
/// assert_eq!(
///     warning.message,
///     r#"line 3: `outcome` is "succeeded"; expected "success" or "failure""#
/// );
/// # Ok::<(), plp_core::Diagnostics>(())
/// ```
///
/// # Errors
/// As [`read_events`].
pub fn read_events_from(
    reader: impl Read,
    format: Format,
    name: &str,
    opts: &ReadOptions,
    sink: impl FnMut(Event, u64),
) -> Result<ReadSummary, Diagnostics> {
    check_time_scale(opts)?;
    let mut records = Records::new(name, opts, sink);
    match format {
        Format::JsonLines => {
            jsonl::read(BufReader::with_capacity(1 << 16, reader), &mut records)?;
        }
        Format::Csv => csv::read(reader, &mut records)?,
        Format::Mcap => {
            let mut bytes = Vec::new();
            let mut reader = reader;
            reader
                .read_to_end(&mut bytes)
                .map_err(|e| records.io_error(&e, None))?;
            mcap::read(&bytes, &mut records)?;
        }
    }
    Ok(records.summary)
}

/// PLP0907 unless the time scale is a positive finite number.
fn check_time_scale(opts: &ReadOptions) -> Result<(), Diagnostics> {
    if opts.time_scale.is_finite() && opts.time_scale > 0.0 {
        return Ok(());
    }
    Err(Diagnostic::error(
        Code::LogOption,
        format!(
            "the time scale (`--time-scale`) is {}; it must be a positive finite number",
            opts.time_scale
        ),
    )
    .with_help("a record's `t` times the scale is its model time, e.g. 1e-9 for nanoseconds")
    .into())
}

/// Reads the whole log at `path` into memory ([`read_events`]).
///
/// # Errors
/// As [`read_events`].
pub fn read_log(path: &Path, opts: &ReadOptions) -> Result<Log, Diagnostics> {
    let mut events = Vec::new();
    let mut numbers = Vec::new();
    let summary = read_events(path, opts, |e, n| {
        events.push(e);
        numbers.push(n);
    })?;
    Ok(Log {
        events,
        numbers,
        summary,
    })
}

/// Where a record is in its container.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum At {
    /// A JSON Lines line or the line a CSV row starts on.
    Line(u64),
    /// The index of an MCAP message among the topic's.
    Message(u64),
}

/// The state of one read: the previous good time, the counts, the sink.
struct Records<'o, S> {
    name: &'o str,
    opts: &'o ReadOptions,
    prev: Option<Previous>,
    summary: ReadSummary,
    held: usize,
    sink: S,
}

impl<'o, S: FnMut(Event, u64)> Records<'o, S> {
    fn new(name: &'o str, opts: &'o ReadOptions, sink: S) -> Self {
        Records {
            name,
            opts,
            prev: None,
            summary: ReadSummary::default(),
            held: 0,
            sink,
        }
    }

    /// One record: its fields as the container read them, or what is
    /// wrong with it there.
    #[inline]
    fn record(&mut self, at: At, fields: Result<&mut Fields<'_>, Bad>) -> Result<(), Diagnostics> {
        self.summary.records += 1;
        let event = fields.and_then(|f| record::to_event(f, self.opts.time_scale, &mut self.prev));
        match event {
            Ok(e) => {
                let n = match at {
                    At::Line(n) | At::Message(n) => n,
                };
                (self.sink)(e, n);
                Ok(())
            }
            Err(bad) => self.bad(at, bad),
        }
    }

    /// A bad record: an error, or a warning when bad records are skipped.
    #[cold]
    fn bad(&mut self, at: At, bad: Bad) -> Result<(), Diagnostics> {
        if !self.opts.skip_bad {
            let d = self
                .diagnostic(at, bad, Diagnostic::error)
                .with_help("fix the record, or pass --skip-bad to skip bad records and go on");
            return Err(d.into());
        }
        self.summary.skipped += 1;
        if self.held < HELD_WARNINGS {
            self.held += 1;
            let d = self.diagnostic(at, bad, Diagnostic::warning);
            self.summary
                .warnings
                .push(d.with_help("the record is skipped"));
        } else {
            let mut one = OmittedWarnings::new();
            one.add(bad.code, 1);
            self.summary.warnings.count_omitted(&one);
        }
        Ok(())
    }

    fn diagnostic(&self, at: At, bad: Bad, make: fn(Code, String) -> Diagnostic) -> Diagnostic {
        match at {
            At::Line(line) => {
                make(bad.code, format!("line {line}: {}", bad.message)).in_file(SourceLocation {
                    file: self.name.to_owned(),
                    line: usize::try_from(line).unwrap_or(usize::MAX),
                    column: bad.column.unwrap_or(1),
                })
            }
            At::Message(n) => make(
                bad.code,
                format!("message {n} of `{}`: {}", self.name, bad.message),
            ),
        }
    }

    /// The log cannot be read (on `line`, when known).
    #[cold]
    fn io_error(&self, e: &io::Error, line: Option<u64>) -> Diagnostics {
        let at = line.map_or_else(String::new, |l| format!(" (line {l})"));
        Diagnostic::error(
            Code::LogRead,
            format!("cannot read `{}`{at}: {}", self.name, io_message(e)),
        )
        .into()
    }
}

/// An I/O error as messages show it: its text, lower-case first, without
/// the OS error number.
fn io_message(e: &io::Error) -> String {
    let text = e.to_string();
    let text = match text.find(" (os error") {
        Some(i) => &text[..i],
        None => &text,
    };
    let mut chars = text.chars();
    match chars.next() {
        Some(c) => c.to_lowercase().chain(chars).collect(),
        None => text.to_owned(),
    }
}
