//! Reading JSON Lines logs: every bad record (as an error, and skipped),
//! round trips, the time scale, readers and paths.

use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};

use plp_core::{Code, Diagnostics, Severity};
use plp_logs::read::{
    Format, Log, ReadOptions, ReadSummary, read_events, read_events_from, read_log,
};
use plp_logs::write::{JsonLinesWriter, write_log};
use plp_logs::{Event, LoggedOutcome};

/// A fresh path in the temporary directory.
fn temp(name: &str) -> PathBuf {
    static NEXT: AtomicUsize = AtomicUsize::new(0);
    let n = NEXT.fetch_add(1, Ordering::Relaxed);
    std::env::temp_dir().join(format!(
        "plp-logs-read-jsonl-{}-{n}-{name}",
        std::process::id()
    ))
}

/// Events of every kind and shape.
fn sample() -> Vec<Event> {
    vec![
        Event::start(0.0, "open_door")
            .with_id("7")
            .with_param("destination", 2)
            .with_param("speed", plp_logs::event::number(0.25).expect("finite"))
            .with_param("careful", true)
            .with_var("door_open", false)
            .with_var("battery", plp_logs::event::number(-1.5).expect("finite")),
        Event::start(0.5, "look"),
        Event::var(1.0, "door_open", true),
        Event::var(1.0, "battery", 3),
        Event::end(2.0, "look", LoggedOutcome::Success)
            .with_observed(true)
            .with_var("door_open", true),
        Event::end(2.5, "open_door", LoggedOutcome::failure("stuck")).with_id("7"),
        Event::start(3.0, "open_door"),
        Event::end(12.125, "open_door", LoggedOutcome::Failure { mode: None }).with_observed(4),
    ]
}

fn from_text(
    text: &str,
    opts: &ReadOptions,
) -> Result<(Vec<Event>, Vec<u64>, ReadSummary), Diagnostics> {
    let mut events = Vec::new();
    let mut numbers = Vec::new();
    let summary = read_events_from(
        text.as_bytes(),
        Format::JsonLines,
        "runs.jsonl",
        opts,
        |e, n| {
            events.push(e);
            numbers.push(n);
        },
    )?;
    Ok((events, numbers, summary))
}

fn skipping() -> ReadOptions {
    ReadOptions {
        skip_bad: true,
        ..ReadOptions::default()
    }
}

const GOOD_1: &str = r#"{"t": 1, "event": "var", "var": "x", "value": 1}"#;
const GOOD_3: &str = r#"{"t": 2, "event": "var", "var": "x", "value": 2}"#;

/// Each bad record on line 2 between two good ones: its code and a part
/// of its message.
const BAD: &[(&str, Code, &str)] = &[
    (
        r#"{"t": 1.0, "plp": "open_door", "event": "start""#,
        Code::LogSyntax,
        "not a JSON object: EOF while parsing an object",
    ),
    (
        r#"[1, 2]"#,
        Code::LogSyntax,
        "not a JSON object: invalid type: sequence",
    ),
    (r#"42"#, Code::LogSyntax, "not a JSON object"),
    (
        r#"{"t": 1} trailing"#,
        Code::LogSyntax,
        "trailing characters",
    ),
    (
        r#"{"t": 1, "t": 2, "event": "var"}"#,
        Code::LogSyntax,
        "duplicate field `t`",
    ),
    (
        r#"{"event": "var", "var": "x", "value": 1}"#,
        Code::LogField,
        "no `t`",
    ),
    (
        r#"{"t": "1.5", "event": "var", "var": "x", "value": 1}"#,
        Code::LogField,
        r#"`t` is "1.5"; expected a number"#,
    ),
    (
        r#"{"t": -1, "event": "var", "var": "x", "value": 1}"#,
        Code::LogField,
        "`t` is -1; a time is not negative",
    ),
    (
        r#"{"t": 0.5, "event": "var", "var": "x", "value": 1}"#,
        Code::LogField,
        "time goes backwards: `t` is 0.5, earlier than the previous record's 1",
    ),
    (
        r#"{"t": 1, "var": "x", "value": 1}"#,
        Code::LogField,
        "no `event`",
    ),
    (
        r#"{"t": 1, "event": "stop", "plp": "p"}"#,
        Code::LogField,
        r#"`event` is "stop"; expected "start", "end" or "var""#,
    ),
    (r#"{"t": 1, "event": 3}"#, Code::LogField, "`event` is 3;"),
    (
        r#"{"t": 1, "event": "start"}"#,
        Code::LogField,
        "a start has no `plp`",
    ),
    (
        r#"{"t": 1, "event": "end", "outcome": "success"}"#,
        Code::LogField,
        "an end has no `plp`",
    ),
    (
        r#"{"t": 1, "event": "start", "plp": 5}"#,
        Code::LogField,
        "`plp` is 5; expected a string",
    ),
    (
        r#"{"t": 1, "event": "start", "plp": "p", "id": 1.5}"#,
        Code::LogField,
        "`id` is 1.5; expected a string or an integer",
    ),
    (
        r#"{"t": 1, "event": "start", "plp": "p", "id": {"a": 1}}"#,
        Code::LogField,
        "`id` is an object",
    ),
    (
        r#"{"t": 1, "event": "end", "plp": "p"}"#,
        Code::LogField,
        "an end has no `outcome`",
    ),
    (
        r#"{"t": 1, "event": "end", "plp": "p", "outcome": "succeeded"}"#,
        Code::LogField,
        r#"`outcome` is "succeeded"; expected "success" or "failure""#,
    ),
    (
        r#"{"t": 1, "event": "end", "plp": "p", "outcome": true}"#,
        Code::LogField,
        "`outcome` is true",
    ),
    (
        r#"{"t": 1, "event": "end", "plp": "p", "outcome": "success", "mode": "stuck"}"#,
        Code::LogField,
        r#"`mode` is "stuck" on a success"#,
    ),
    (
        r#"{"t": 1, "event": "end", "plp": "p", "outcome": "failure", "mode": 2}"#,
        Code::LogField,
        "`mode` is 2; expected a string",
    ),
    (
        r#"{"t": 1, "event": "end", "plp": "p", "outcome": "success", "observed": "high"}"#,
        Code::LogField,
        r#"`observed` is "high"; expected a boolean or a number"#,
    ),
    (
        r#"{"t": 1, "event": "start", "plp": "p", "params": 5}"#,
        Code::LogField,
        "`params` is 5; expected an object of values",
    ),
    (
        r#"{"t": 1, "event": "start", "plp": "p", "params": {"destination": "two"}}"#,
        Code::LogField,
        r#"`params.destination` is "two"; expected a boolean or a number"#,
    ),
    (
        r#"{"t": 1, "event": "start", "plp": "p", "vars": {"a": null}}"#,
        Code::LogField,
        "`vars.a` is null",
    ),
    (
        r#"{"t": 1, "event": "end", "plp": "p", "outcome": "success", "vars": {"a": [1]}}"#,
        Code::LogField,
        "`vars.a` is an array",
    ),
    (
        r#"{"t": 1, "event": "start", "plp": "p", "vars": {"a": 1, "a": 2}}"#,
        Code::LogField,
        "`vars` gives `a` twice",
    ),
    (
        r#"{"t": 1, "event": "var", "value": 1}"#,
        Code::LogField,
        "a var event has no `var`",
    ),
    (
        r#"{"t": 1, "event": "var", "var": 7, "value": 1}"#,
        Code::LogField,
        "`var` is 7; expected a string",
    ),
    (
        r#"{"t": 1, "event": "var", "var": "x"}"#,
        Code::LogField,
        "a var event has no `value` (the new value of `x`)",
    ),
    (
        r#"{"t": 1, "event": "var", "var": "x", "value": "open"}"#,
        Code::LogField,
        r#"`value` is "open"; expected a boolean or a number"#,
    ),
    (
        r#"{"t": 1, "event": "var", "var": "x", "value": 1e-30}"#,
        Code::LogField,
        "cannot be represented exactly",
    ),
];

#[test]
fn every_bad_record_stops_reading_or_is_skipped() {
    for &(bad, code, part) in BAD {
        let text = format!("{GOOD_1}\n{bad}\n{GOOD_3}\n");
        // As an error: the first bad record, named by file and line.
        let err = from_text(&text, &ReadOptions::default()).expect_err(bad);
        assert_eq!(err.len(), 1, "{bad}");
        let d = &err.0[0];
        assert_eq!(d.code, code, "{bad}: {d}");
        assert_eq!(d.severity, Severity::Error);
        assert!(d.message.starts_with("line 2: "), "{bad}: {d}");
        assert!(d.message.contains(part), "{bad}: {}", d.message);
        let source = d.source.as_ref().expect("a location");
        assert_eq!((source.file.as_str(), source.line), ("runs.jsonl", 2));
        assert!(d.to_string().contains("--> runs.jsonl:2:"), "{d}");
        // Skipped: counted, warned with the same code, and reading goes on.
        let (events, numbers, summary) = from_text(&text, &skipping()).expect(bad);
        assert_eq!(
            events,
            [Event::var(1.0, "x", 1), Event::var(2.0, "x", 2)],
            "{bad}"
        );
        assert_eq!(numbers, [1, 3]);
        assert_eq!((summary.records, summary.skipped), (3, 1), "{bad}");
        assert_eq!(summary.warnings.len(), 1);
        let w = &summary.warnings.0[0];
        assert_eq!((w.code, w.severity), (code, Severity::Warning));
        assert_eq!(w.message, d.message);
    }
}

#[test]
fn syntax_errors_point_at_the_column() {
    let err = from_text(r#"{"t": 1, "event" "var"}"#, &ReadOptions::default()).expect_err("bad");
    let source = err.0[0].source.as_ref().expect("a location");
    assert_eq!((source.line, source.column), (1, 18));
}

#[test]
fn the_first_bad_record_is_reported_and_the_good_ones_before_it_are_read() {
    let text = format!("{GOOD_1}\n{{\"t\": 3}}\n{{\"t\": 4}}\n{GOOD_3}\n");
    let mut seen = Vec::new();
    let err = read_events_from(
        text.as_bytes(),
        Format::JsonLines,
        "runs.jsonl",
        &ReadOptions::default(),
        |_, n| seen.push(n),
    )
    .expect_err("bad");
    assert_eq!(seen, [1]);
    assert_eq!(err.len(), 1);
    assert!(err.0[0].message.starts_with("line 2: no `event`"));
    // Skipping, a bad record does not move the time on.
    let text = format!("{GOOD_1}\n{{\"t\": 9}}\n{GOOD_3}\n");
    let (events, _, summary) = from_text(&text, &skipping()).expect("skipped");
    assert_eq!(events.len(), 2);
    assert_eq!(summary.skipped, 1);
}

#[test]
fn unknown_fields_blank_lines_byte_order_mark_and_crlf() {
    let text = "\u{feff}{\"t\": 1, \"event\": \"start\", \"plp\": \"p\", \"robot\": {\"name\": \"r2\", \"ok\": [1, {}]}, \"seq\": 4}\r\n\
                \r\n   \n\
                {\"t\": 2, \"plp\": \"p\", \"event\": \"end\", \"outcome\": \"failure\", \"mode\": null, \"note\": \"x\"}\r\n\
                {\"t\": 2, \"event\": \"var\", \"var\": \"v\", \"value\": false, \"plp\": \"ignored\", \"params\": \"ignored\"}";
    let (events, numbers, summary) = from_text(text, &ReadOptions::default()).expect("good");
    assert_eq!(
        events,
        [
            Event::start(1.0, "p"),
            Event::end(2.0, "p", LoggedOutcome::Failure { mode: None }),
            Event::var(2.0, "v", false),
        ]
    );
    assert_eq!(numbers, [1, 4, 5]);
    assert_eq!((summary.records, summary.skipped), (3, 0));
    assert!(summary.warnings.is_empty());
}

#[test]
fn ids_are_strings_or_integers() {
    let text = r#"{"t": 1, "event": "start", "plp": "p", "id": 12}
{"t": 2, "event": "end", "plp": "p", "id": "12", "outcome": "success"}"#;
    let (events, _, _) = from_text(text, &ReadOptions::default()).expect("good");
    assert_eq!(
        events,
        [
            Event::start(1.0, "p").with_id("12"),
            Event::end(2.0, "p", LoggedOutcome::Success).with_id("12"),
        ]
    );
}

#[test]
fn round_trip_through_a_file() {
    let path = temp("runs.jsonl");
    write_log(&path, Format::JsonLines, sample()).expect("written");
    let Log {
        events,
        numbers,
        summary,
    } = read_log(&path, &ReadOptions::default()).expect("read");
    assert_eq!(events, sample());
    assert_eq!(numbers, (1..=8).collect::<Vec<u64>>());
    assert_eq!((summary.records, summary.skipped), (8, 0));
    // The same through the streaming reader, with the format given and
    // another extension.
    let other = temp("runs.log");
    std::fs::copy(&path, &other).expect("copied");
    let mut n = 0;
    let opts = ReadOptions {
        format: Some(Format::JsonLines),
        ..ReadOptions::default()
    };
    read_events(&other, &opts, |_, _| n += 1).expect("read");
    assert_eq!(n, 8);
    for p in [path, other] {
        let _ = std::fs::remove_file(p);
    }
}

#[test]
fn round_trip_in_memory() {
    let mut w = JsonLinesWriter::new(Vec::new());
    for e in sample() {
        w.write(&e).expect("written");
    }
    let bytes = w.finish().expect("finished");
    let mut events = Vec::new();
    read_events_from(
        &bytes[..],
        Format::JsonLines,
        "mem",
        &ReadOptions::default(),
        |e, _| events.push(e),
    )
    .expect("read");
    assert_eq!(events, sample());
}

#[test]
fn the_time_scale_multiplies_t() {
    let text = r#"{"t": 1500000000, "event": "var", "var": "x", "value": 1}
{"t": 2250000000, "event": "start", "plp": "p"}"#;
    let opts = ReadOptions {
        time_scale: 1e-9,
        ..ReadOptions::default()
    };
    let (events, _, _) = from_text(text, &opts).expect("good");
    let times: Vec<f64> = events.iter().map(|e| e.t).collect();
    assert!(
        (times[0] - 1.5).abs() < 1e-12 && (times[1] - 2.25).abs() < 1e-12,
        "{times:?}"
    );
    // A time that overflows once scaled.
    let opts = ReadOptions {
        time_scale: 1e300,
        ..ReadOptions::default()
    };
    let err = from_text(r#"{"t": 1e10, "event": "start", "plp": "p"}"#, &opts).expect_err("inf");
    assert!(err.0[0].message.contains("not finite"), "{}", err);
    // An impossible scale.
    for scale in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let opts = ReadOptions {
            time_scale: scale,
            ..ReadOptions::default()
        };
        let err = from_text(GOOD_1, &opts).expect_err("bad scale");
        assert_eq!(err.0[0].code, Code::LogOption);
    }
}

#[test]
fn warnings_beyond_a_thousand_are_counted() {
    let mut text = String::from(GOOD_1);
    for _ in 0..1500 {
        text.push_str("\nnot json");
    }
    let (events, _, summary) = from_text(&text, &skipping()).expect("skipped");
    assert_eq!(events.len(), 1);
    assert_eq!((summary.records, summary.skipped), (1501, 1500));
    assert_eq!(summary.warnings.len(), 1000);
    assert_eq!(summary.warnings.warning_count(), 1500);
    assert_eq!(summary.warnings.omitted().count(Code::LogSyntax), 500);
}

#[test]
fn formats_from_names() {
    use std::path::Path;
    for (name, format) in [
        ("a.jsonl", Some(Format::JsonLines)),
        ("a.ndjson", Some(Format::JsonLines)),
        ("a.json", Some(Format::JsonLines)),
        ("dir/a.CSV", Some(Format::Csv)),
        ("a.mcap", Some(Format::Mcap)),
        ("a.log", None),
        ("jsonl", None),
    ] {
        assert_eq!(Format::from_path(Path::new(name)), format, "{name}");
    }
    for (text, format) in [
        ("jsonl", Format::JsonLines),
        ("json", Format::JsonLines),
        ("ndjson", Format::JsonLines),
        ("csv", Format::Csv),
        ("mcap", Format::Mcap),
    ] {
        assert_eq!(text.parse::<Format>(), Ok(format));
        assert_eq!(format.to_string().parse::<Format>(), Ok(format));
    }
    let err = "yaml".parse::<Format>().expect_err("unknown");
    assert!(
        err.contains("`yaml`") && err.contains("jsonl, csv or mcap"),
        "{err}"
    );
}

#[test]
fn files_that_cannot_be_read() {
    // An extension that names no format.
    let path = temp("runs.log");
    std::fs::write(&path, GOOD_1).expect("written");
    let err = read_log(&path, &ReadOptions::default()).expect_err("unknown format");
    let d = &err.0[0];
    assert_eq!(d.code, Code::LogRead);
    assert!(
        d.message.starts_with("cannot tell the format of `") && d.message.contains("runs.log"),
        "{d}"
    );
    assert_eq!(
        d.help.as_deref(),
        Some("name it .jsonl, .csv or .mcap, or pass --format jsonl|csv|mcap")
    );
    let _ = std::fs::remove_file(&path);
    // A file that does not exist.
    let err = read_log(&temp("missing.jsonl"), &ReadOptions::default()).expect_err("missing");
    assert_eq!(err.0[0].code, Code::LogRead);
    assert!(err.0[0].message.contains("no such file"), "{err}");
    // A directory.
    let dir = temp("dir.jsonl");
    std::fs::create_dir_all(&dir).expect("made");
    let err = read_log(&dir, &ReadOptions::default()).expect_err("directory");
    assert_eq!(err.0[0].code, Code::LogRead);
    assert!(err.0[0].message.contains("is a directory"), "{err}");
    let _ = std::fs::remove_dir(&dir);
    // Standard input needs a format.
    let err = read_log(std::path::Path::new("-"), &ReadOptions::default()).expect_err("stdin");
    assert_eq!(err.0[0].code, Code::LogRead);
    assert_eq!(err.0[0].message, "cannot tell the format of standard input");
}

#[test]
fn a_line_that_is_not_utf8_is_malformed() {
    let mut bytes = GOOD_1.as_bytes().to_vec();
    bytes.extend_from_slice(b"\n{\"t\": 1, \"event\": \"var\", \"var\": \"\xff\", \"value\": 1}\n");
    bytes.extend_from_slice(GOOD_3.as_bytes());
    let mut n = 0;
    let summary = read_events_from(&bytes[..], Format::JsonLines, "x", &skipping(), |_, _| {
        n += 1
    })
    .expect("skipped");
    assert_eq!((n, summary.skipped), (2, 1));
    assert_eq!(summary.warnings.0[0].code, Code::LogSyntax);
}
