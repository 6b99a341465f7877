//! Writing execution logs: [`Event`]s to JSON Lines, CSV or MCAP, in the
//! shapes [`crate::read`] reads (`plp simulate --log FILE` writes with
//! these; so do tests that need logs).
//!
//! Each writer has `write` for one event and `finish` to complete the
//! file; [`EventSink`] is the same for any of them behind a `Box`, and
//! [`create`] opens one on a path. [`write_log`] writes a whole log.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::{self, BufWriter, Seek, Write};
use std::path::Path;

use std::collections::HashMap;

use plp_core::{Code, Diagnostic};

use crate::event::{Event, EventKind, LoggedOutcome};
use crate::read::Format;

/// What log file to write: its format and, for MCAP, the topic and the
/// message encoding.
///
/// ```
/// use plp_logs::read::Format;
/// use plp_logs::write::{LogFile, McapEncoding};
/// let f = LogFile::new(Format::Mcap);
/// assert_eq!((f.topic.as_str(), f.encoding), ("/plp/events", McapEncoding::Ros2String));
/// ```
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LogFile {
    /// The container.
    pub format: Format,
    /// MCAP only: the topic of the events.
    pub topic: String,
    /// MCAP only: how messages are encoded.
    pub encoding: McapEncoding,
}

impl LogFile {
    /// A file of this format; MCAP on `/plp/events` as ROS 2 strings.
    pub fn new(format: Format) -> LogFile {
        LogFile {
            format,
            topic: "/plp/events".into(),
            encoding: McapEncoding::Ros2String,
        }
    }
}

impl From<Format> for LogFile {
    fn from(format: Format) -> LogFile {
        LogFile::new(format)
    }
}

/// A writer of events in one of the formats, behind a `Box`.
pub trait EventSink {
    /// Writes one event.
    ///
    /// # Errors
    /// What the underlying writer reports; an event the format cannot hold
    /// (a CSV parameter without a column).
    fn write(&mut self, e: &Event) -> io::Result<()>;

    /// Completes the log (the MCAP summary and footer) and flushes it.
    ///
    /// # Errors
    /// What the underlying writer reports.
    fn finish(self: Box<Self>) -> io::Result<()>;
}

/// JSON Lines: each event as one line of JSON ([`Event::write_json`]).
/// The writer is buffered inside.
///
/// ```
/// use plp_logs::write::JsonLinesWriter;
/// use plp_logs::{Event, LoggedOutcome};
/// let mut w = JsonLinesWriter::new(Vec::new());
/// w.write(&Event::start(0.5, "open_door").with_param("destination", 2))?;
/// w.write(&Event::end(3.25, "open_door", LoggedOutcome::Success))?;
/// let text = String::from_utf8(w.finish()?).expect("UTF-8");
/// assert_eq!(text, concat!(
///     r#"{"t":0.5,"plp":"open_door","event":"start","params":{"destination":2}}"#, "\n",
///     r#"{"t":3.25,"plp":"open_door","event":"end","outcome":"success"}"#, "\n",
/// ));
/// # Ok::<(), std::io::Error>(())
/// ```
#[derive(Debug)]
pub struct JsonLinesWriter<W: Write> {
    out: BufWriter<W>,
}

impl<W: Write> JsonLinesWriter<W> {
    /// A writer into `w`.
    pub fn new(w: W) -> Self {
        JsonLinesWriter {
            out: BufWriter::with_capacity(1 << 16, w),
        }
    }

    /// Writes one event as a line.
    ///
    /// # Errors
    /// What `w` reports.
    pub fn write(&mut self, e: &Event) -> io::Result<()> {
        e.write_json(&mut self.out)?;
        self.out.write_all(b"\n")
    }

    /// Flushes and hands back `w`.
    ///
    /// # Errors
    /// What `w` reports when flushed.
    pub fn finish(self) -> io::Result<W> {
        self.out
            .into_inner()
            .map_err(io::IntoInnerError::into_error)
    }
}

impl<W: Write> EventSink for JsonLinesWriter<W> {
    fn write(&mut self, e: &Event) -> io::Result<()> {
        JsonLinesWriter::write(self, e)
    }
    fn finish(self: Box<Self>) -> io::Result<()> {
        JsonLinesWriter::finish(*self)?.flush()
    }
}

/// The fixed columns of a CSV log, before the parameters and variables.
const CSV_COLUMNS: [&str; 9] = [
    "t", "event", "plp", "id", "outcome", "mode", "observed", "var", "value",
];

/// CSV: a header `t,event,plp,id,outcome,mode,observed,var,value`, then
/// `params.<p>` for each parameter and `vars.<v>` for each variable, and
/// one row per event. The columns are fixed when the writer is made; an
/// event with a parameter or variable without a column is an error.
///
/// ```
/// use plp_logs::write::CsvWriter;
/// use plp_logs::{Event, LoggedOutcome};
/// let mut w = CsvWriter::new(Vec::new(), &["destination"], &["door_open"]);
/// w.write(&Event::start(0.5, "open_door").with_param("destination", 2))?;
/// w.write(&Event::var(1.0, "door_open", true))?;
/// let text = String::from_utf8(w.finish()?).expect("UTF-8");
/// assert_eq!(text, "\
/// t,event,plp,id,outcome,mode,observed,var,value,params.destination,vars.door_open
/// 0.5,start,open_door,,,,,,,2,
/// 1.0,var,,,,,,door_open,true,,
/// ");
/// # Ok::<(), std::io::Error>(())
/// ```
#[derive(Debug)]
pub struct CsvWriter<W: Write> {
    out: ::csv::Writer<W>,
    header: Option<Vec<String>>,
    params: HashMap<String, usize>,
    vars: HashMap<String, usize>,
    cells: Vec<String>,
}

impl<W: Write> CsvWriter<W> {
    /// A writer into `w` with a column for each of `params` and `vars`
    /// (a name given twice has one column). The header is written with
    /// the first event, or by [`CsvWriter::finish`].
    pub fn new(w: W, params: &[&str], vars: &[&str]) -> Self {
        let mut header: Vec<String> = CSV_COLUMNS.iter().map(|&c| c.to_owned()).collect();
        let columns = |names: &[&str], prefix: &str, header: &mut Vec<String>| {
            let mut map = HashMap::new();
            for &name in names {
                if !map.contains_key(name) {
                    map.insert(name.to_owned(), header.len());
                    header.push(format!("{prefix}{name}"));
                }
            }
            map
        };
        let params = columns(params, "params.", &mut header);
        let vars = columns(vars, "vars.", &mut header);
        CsvWriter {
            out: ::csv::WriterBuilder::new().from_writer(w),
            cells: vec![String::new(); header.len()],
            header: Some(header),
            params,
            vars,
        }
    }

    fn header(&mut self) -> io::Result<()> {
        if let Some(header) = self.header.take() {
            self.out.write_record(&header).map_err(csv_error)?;
        }
        Ok(())
    }

    /// Writes one event as a row.
    ///
    /// # Errors
    /// What `w` reports; [`io::ErrorKind::InvalidInput`] for a parameter or
    /// variable without a column (nothing is written then).
    pub fn write(&mut self, e: &Event) -> io::Result<()> {
        self.header()?;
        for cell in &mut self.cells {
            cell.clear();
        }
        let cells = &mut self.cells;
        cells[0] = format!("{:?}", e.t);
        let (event, plp, id, vars) = match &e.kind {
            EventKind::Start {
                plp,
                id,
                params,
                vars,
            } => {
                for (name, v) in params {
                    let Some(&i) = self.params.get(name.as_str()) else {
                        return Err(no_column("parameter", name));
                    };
                    cells[i] = v.to_string();
                }
                ("start", Some(plp), id, vars.as_slice())
            }
            EventKind::End {
                plp,
                id,
                outcome,
                observed,
                vars,
            } => {
                match outcome {
                    LoggedOutcome::Success => cells[4].push_str("success"),
                    LoggedOutcome::Failure { mode } => {
                        cells[4].push_str("failure");
                        if let Some(mode) = mode {
                            cells[5].push_str(mode);
                        }
                    }
                }
                if let Some(v) = observed {
                    cells[6] = v.to_string();
                }
                ("end", Some(plp), id, vars.as_slice())
            }
            EventKind::Var { var, value } => {
                cells[7].push_str(var);
                cells[8] = value.to_string();
                ("var", None, &None, &[][..])
            }
        };
        cells[1].push_str(event);
        if let Some(plp) = plp {
            cells[2].push_str(plp);
        }
        if let Some(id) = id {
            cells[3].push_str(id);
        }
        for (name, v) in vars {
            let Some(&i) = self.vars.get(name.as_str()) else {
                return Err(no_column("variable", name));
            };
            cells[i] = v.to_string();
        }
        self.out.write_record(&self.cells).map_err(csv_error)
    }

    /// Writes the header if no event did, flushes and hands back `w`.
    ///
    /// # Errors
    /// What `w` reports.
    pub fn finish(mut self) -> io::Result<W> {
        self.header()?;
        self.out
            .into_inner()
            .map_err(|e| io::Error::new(e.error().kind(), e.error().to_string()))
    }
}

impl<W: Write> EventSink for CsvWriter<W> {
    fn write(&mut self, e: &Event) -> io::Result<()> {
        CsvWriter::write(self, e)
    }
    fn finish(self: Box<Self>) -> io::Result<()> {
        CsvWriter::finish(*self)?.flush()
    }
}

fn no_column(what: &str, name: &str) -> io::Error {
    io::Error::new(
        io::ErrorKind::InvalidInput,
        format!(
            "the CSV log has no column for the {what} `{name}` (its columns are fixed when it is created)"
        ),
    )
}

fn csv_error(e: ::csv::Error) -> io::Error {
    match e.into_kind() {
        ::csv::ErrorKind::Io(e) => e,
        other => io::Error::other(format!("{other:?}")),
    }
}

/// How MCAP messages carry the records.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum McapEncoding {
    /// Message encoding `json`, no schema: the message is the JSON text.
    Json,
    /// `std_msgs/msg/String` in CDR, as ROS 2 publishes it: the JSON text
    /// in `data` (schema encoding `ros2msg`, profile `ros2`).
    Ros2String,
}

/// MCAP: one channel on `topic`, one message per event. A message's log
/// and publish times are the event's `t` in nanoseconds (taking `t` in
/// seconds), its sequence the count of messages before it.
///
/// ```
/// use std::io::Cursor;
/// use plp_logs::read::{Format, ReadOptions, read_events_from};
/// use plp_logs::write::{McapEncoding, McapWriter};
/// use plp_logs::{Event, LoggedOutcome};
/// let mut w = McapWriter::new(Cursor::new(Vec::new()), "/plp/events", McapEncoding::Ros2String, false)?;
/// w.write(&Event::start(0.5, "open_door"))?;
/// w.write(&Event::end(3.25, "open_door", LoggedOutcome::Success))?;
/// let bytes = w.finish()?.into_inner();
/// let mut n = 0;
/// read_events_from(&bytes[..], Format::Mcap, "bag.mcap", &ReadOptions::default(), |_, _| n += 1)?;
/// assert_eq!(n, 2);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub struct McapWriter<W: Write + Seek> {
    out: ::mcap::Writer<W>,
    channel: u16,
    encoding: McapEncoding,
    sequence: u32,
    buf: Vec<u8>,
}

impl<W: Write + Seek> std::fmt::Debug for McapWriter<W> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("McapWriter")
            .field("channel", &self.channel)
            .field("encoding", &self.encoding)
            .field("sequence", &self.sequence)
            .finish_non_exhaustive()
    }
}

impl<W: Write + Seek> McapWriter<W> {
    /// A writer into `w` with one channel on `topic`. Chunks are
    /// zstd-compressed when `compressed` and the crate feature
    /// `compressed-mcap` is on; without the feature `compressed` is
    /// ignored and the file is uncompressed.
    ///
    /// # Errors
    /// PLP0419 when the MCAP header cannot be written.
    pub fn new(
        w: W,
        topic: &str,
        encoding: McapEncoding,
        compressed: bool,
    ) -> Result<Self, Diagnostic> {
        let failed = |e: ::mcap::McapError| {
            Diagnostic::error(Code::Io, format!("cannot start the MCAP log: {e}"))
        };
        let profile = match encoding {
            McapEncoding::Json => "",
            McapEncoding::Ros2String => "ros2",
        };
        let mut out = ::mcap::WriteOptions::new()
            .compression(compression(compressed))
            .profile(profile)
            .create(w)
            .map_err(failed)?;
        let (schema, message_encoding) = match encoding {
            McapEncoding::Json => (0, "json"),
            McapEncoding::Ros2String => (
                out.add_schema("std_msgs/msg/String", "ros2msg", b"string data")
                    .map_err(failed)?,
                "cdr",
            ),
        };
        let channel = out
            .add_channel(schema, topic, message_encoding, &BTreeMap::new())
            .map_err(failed)?;
        Ok(McapWriter {
            out,
            channel,
            encoding,
            sequence: 0,
            buf: Vec::with_capacity(256),
        })
    }

    /// Writes one event as a message.
    ///
    /// # Errors
    /// What `w` reports, or the MCAP writer.
    pub fn write(&mut self, e: &Event) -> io::Result<()> {
        self.buf.clear();
        match self.encoding {
            McapEncoding::Json => e.write_json(&mut self.buf)?,
            McapEncoding::Ros2String => {
                // CDR little-endian, no options; the length comes later.
                self.buf.extend_from_slice(&[0, 1, 0, 0, 0, 0, 0, 0]);
                e.write_json(&mut self.buf)?;
                self.buf.push(0);
                let len = u32::try_from(self.buf.len() - 8).map_err(io::Error::other)?;
                self.buf[4..8].copy_from_slice(&len.to_le_bytes());
            }
        }
        // Saturating: a negative or huge time is clamped.
        let nanos = (e.t * 1e9).round() as u64;
        let header = ::mcap::records::MessageHeader {
            channel_id: self.channel,
            sequence: self.sequence,
            log_time: nanos,
            publish_time: nanos,
        };
        self.sequence = self.sequence.wrapping_add(1);
        self.out
            .write_to_known_channel(&header, &self.buf)
            .map_err(mcap_error)
    }

    /// Writes the summary and footer, and hands back `w`.
    ///
    /// # Errors
    /// What `w` reports, or the MCAP writer.
    pub fn finish(mut self) -> io::Result<W> {
        self.out.finish().map_err(mcap_error)?;
        Ok(self.out.into_inner())
    }
}

impl<W: Write + Seek> EventSink for McapWriter<W> {
    fn write(&mut self, e: &Event) -> io::Result<()> {
        McapWriter::write(self, e)
    }
    fn finish(self: Box<Self>) -> io::Result<()> {
        McapWriter::finish(*self)?.flush()
    }
}

#[cfg(feature = "compressed-mcap")]
fn compression(compressed: bool) -> Option<::mcap::Compression> {
    compressed.then_some(::mcap::Compression::Zstd)
}

#[cfg(not(feature = "compressed-mcap"))]
fn compression(_compressed: bool) -> Option<::mcap::Compression> {
    None
}

fn mcap_error(e: ::mcap::McapError) -> io::Error {
    match e {
        ::mcap::McapError::Io(e) => e,
        other => io::Error::other(other.to_string()),
    }
}

/// Opens a writer of `format` on `path` (`-`: standard output, for JSON
/// Lines and CSV). CSV has a column for each of `params` and `vars`; MCAP
/// publishes on `/plp/events` as [`McapEncoding::Ros2String`], compressed
/// when the feature `compressed-mcap` is on.
///
/// # Errors
/// PLP0419 when the file cannot be created, or MCAP is asked for on
/// standard output (MCAP needs a seekable file).
pub fn create(
    path: &Path,
    file: &LogFile,
    params: &[&str],
    vars: &[&str],
) -> Result<Box<dyn EventSink>, Diagnostic> {
    let format = file.format;
    let (topic, encoding) = (file.topic.as_str(), file.encoding);
    if path == Path::new("-") {
        let out = io::stdout();
        return match format {
            Format::JsonLines => Ok(Box::new(JsonLinesWriter::new(out))),
            Format::Csv => Ok(Box::new(CsvWriter::new(out, params, vars))),
            Format::Mcap => Err(Diagnostic::error(
                Code::Io,
                "an MCAP log cannot be written to standard output",
            )
            .with_help("give a file name ending in .mcap")),
        };
    }
    let out = File::create(path).map_err(|e| {
        Diagnostic::error(Code::Io, format!("cannot create `{}`: {e}", path.display()))
    })?;
    Ok(match format {
        Format::JsonLines => Box::new(JsonLinesWriter::new(out)),
        Format::Csv => Box::new(CsvWriter::new(BufWriter::new(out), params, vars)),
        Format::Mcap => Box::new(McapWriter::new(BufWriter::new(out), topic, encoding, true)?),
    })
}

/// Writes `events` to `path` in `format` ([`create`]); for CSV the
/// parameters and variables are collected first, in the order they first
/// appear.
///
/// # Errors
/// PLP0419 when the file cannot be created or written, or an event
/// cannot be written.
pub fn write_log(
    path: &Path,
    file: impl Into<LogFile>,
    events: impl IntoIterator<Item = Event>,
) -> Result<(), Diagnostic> {
    let file = file.into();
    let format = file.format;
    let cannot = |e: io::Error| {
        Diagnostic::error(Code::Io, format!("cannot write `{}`: {e}", path.display()))
    };
    if format == Format::Csv {
        let events: Vec<Event> = events.into_iter().collect();
        let mut params: Vec<&str> = Vec::new();
        let mut vars: Vec<&str> = Vec::new();
        for e in &events {
            let (ps, vs) = match &e.kind {
                EventKind::Start { params, vars, .. } => (params.as_slice(), vars.as_slice()),
                EventKind::End { vars, .. } => (&[][..], vars.as_slice()),
                EventKind::Var { .. } => (&[][..], &[][..]),
            };
            for (name, _) in ps {
                if !params.contains(&name.as_str()) {
                    params.push(name);
                }
            }
            for (name, _) in vs {
                if !vars.contains(&name.as_str()) {
                    vars.push(name);
                }
            }
        }
        let mut sink = create(path, &file, &params, &vars)?;
        for e in &events {
            sink.write(e).map_err(cannot)?;
        }
        return sink.finish().map_err(cannot);
    }
    let mut sink = create(path, &file, &[], &[])?;
    for e in events {
        sink.write(&e).map_err(cannot)?;
    }
    sink.finish().map_err(cannot)
}
