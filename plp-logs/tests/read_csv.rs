//! Reading CSV logs: the header, every bad row (as an error, and
//! skipped), cells, line numbers and round trips.

use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};

use plp_core::{Code, Diagnostics, Severity};
use plp_logs::read::{Format, ReadOptions, ReadSummary, read_events_from, read_log};
use plp_logs::write::{CsvWriter, write_log};
use plp_logs::{Event, LoggedOutcome};

fn temp(name: &str) -> PathBuf {
    static NEXT: AtomicUsize = AtomicUsize::new(0);
    let n = NEXT.fetch_add(1, Ordering::Relaxed);
    std::env::temp_dir().join(format!(
        "plp-logs-read-csv-{}-{n}-{name}",
        std::process::id()
    ))
}

fn read(
    text: &[u8],
    opts: &ReadOptions,
) -> Result<(Vec<Event>, Vec<u64>, ReadSummary), Diagnostics> {
    let mut events = Vec::new();
    let mut numbers = Vec::new();
    let summary = read_events_from(text, Format::Csv, "runs.csv", opts, |e, n| {
        events.push(e);
        numbers.push(n);
    })?;
    Ok((events, numbers, summary))
}

fn skipping() -> ReadOptions {
    ReadOptions {
        skip_bad: true,
        ..ReadOptions::default()
    }
}

const HEADER: &str = "t,event,plp,id,outcome,mode,observed,var,value,params.x,vars.y";

/// A row of the header's 11 columns.
fn row(cells: [&str; 11]) -> String {
    cells.join(",")
}

fn good(t: &str, value: &str) -> String {
    row([t, "var", "", "", "", "", "", "v", value, "", ""])
}

/// Each bad row on line 3 (after the header and a good row at t = 1).
fn bad_rows() -> Vec<(String, Code, &'static str)> {
    vec![
        (
            "1,var,,,,,,v,1".to_owned(),
            Code::LogSyntax,
            "the row has 9 cells; the header has 11 columns",
        ),
        (
            "1,var,,,,,,v,1,,,,".to_owned(),
            Code::LogSyntax,
            "the row has 13 cells",
        ),
        (
            row(["", "var", "", "", "", "", "", "v", "1", "", ""]),
            Code::LogField,
            "no `t`",
        ),
        (
            row(["abc", "var", "", "", "", "", "", "v", "1", "", ""]),
            Code::LogField,
            r#"`t` is "abc"; expected a number"#,
        ),
        (
            row(["-2", "var", "", "", "", "", "", "v", "1", "", ""]),
            Code::LogField,
            "`t` is -2; a time is not negative",
        ),
        (
            row(["inf", "var", "", "", "", "", "", "v", "1", "", ""]),
            Code::LogField,
            "`t` is inf; expected a finite number",
        ),
        (
            row(["0.5", "var", "", "", "", "", "", "v", "1", "", ""]),
            Code::LogField,
            "time goes backwards",
        ),
        (
            row(["1", "", "", "", "", "", "", "v", "1", "", ""]),
            Code::LogField,
            "no `event`",
        ),
        (
            row(["1", "stop", "p", "", "", "", "", "", "", "", ""]),
            Code::LogField,
            r#"`event` is "stop""#,
        ),
        (
            row(["1", "start", "", "", "", "", "", "", "", "", ""]),
            Code::LogField,
            "a start has no `plp`",
        ),
        (
            row(["1", "end", "p", "", "", "", "", "", "", "", ""]),
            Code::LogField,
            "an end has no `outcome`",
        ),
        (
            row(["1", "end", "p", "", "succeeded", "", "", "", "", "", ""]),
            Code::LogField,
            r#"`outcome` is "succeeded"; expected "success" or "failure""#,
        ),
        (
            row(["1", "end", "p", "", "success", "stuck", "", "", "", "", ""]),
            Code::LogField,
            r#"`mode` is "stuck" on a success"#,
        ),
        (
            row(["1", "end", "p", "", "success", "", "high", "", "", "", ""]),
            Code::LogField,
            r#"`observed` is "high"; expected a boolean or a number"#,
        ),
        (
            row(["1", "start", "p", "", "", "", "", "", "", "two", ""]),
            Code::LogField,
            r#"`params.x` is "two"; expected a boolean or a number"#,
        ),
        (
            row(["1", "end", "p", "", "failure", "", "", "", "", "", "maybe"]),
            Code::LogField,
            r#"`vars.y` is "maybe""#,
        ),
        (
            row(["1", "var", "", "", "", "", "", "", "1", "", ""]),
            Code::LogField,
            "a var event has no `var`",
        ),
        (
            row(["1", "var", "", "", "", "", "", "v", "", "", ""]),
            Code::LogField,
            "a var event has no `value`",
        ),
        (
            row(["1", "var", "", "", "", "", "", "v", "open", "", ""]),
            Code::LogField,
            r#"`value` is "open"; expected a boolean or a number"#,
        ),
        (
            row(["1", "var", "", "", "", "", "", "v", "NaN", "", ""]),
            Code::LogField,
            "`value` is NaN; it is not a finite number",
        ),
    ]
}

#[test]
fn every_bad_row_stops_reading_or_is_skipped() {
    for (bad, code, part) in bad_rows() {
        let text = format!("{HEADER}\n{}\n{bad}\n{}\n", good("1", "1"), good("2", "2"));
        let err = read(text.as_bytes(), &ReadOptions::default()).expect_err(&bad);
        assert_eq!(err.len(), 1);
        let d = &err.0[0];
        assert_eq!((d.code, d.severity), (code, Severity::Error), "{bad}: {d}");
        assert!(d.message.starts_with("line 3: "), "{bad}: {d}");
        assert!(d.message.contains(part), "{bad}: {}", d.message);
        let source = d.source.as_ref().expect("a location");
        assert_eq!((source.file.as_str(), source.line), ("runs.csv", 3));
        let (events, numbers, summary) = read(text.as_bytes(), &skipping()).expect(&bad);
        assert_eq!(
            events,
            [Event::var(1.0, "v", 1), Event::var(2.0, "v", 2)],
            "{bad}"
        );
        assert_eq!(numbers, [2, 4]);
        assert_eq!((summary.records, summary.skipped), (3, 1));
        let w = &summary.warnings.0[0];
        assert_eq!((w.code, w.severity), (code, Severity::Warning));
        assert_eq!(w.message, d.message);
    }
}

#[test]
fn a_row_that_is_not_utf8_is_malformed() {
    let mut text = format!("{HEADER}\n{}\n", good("1", "1")).into_bytes();
    text.extend_from_slice(b"1,var,,,,,,\xff,1,,\n");
    text.extend_from_slice(good("2", "2").as_bytes());
    let err = read(&text, &ReadOptions::default()).expect_err("bad");
    assert_eq!(err.0[0].code, Code::LogSyntax);
    assert!(err.0[0].message.starts_with("line 3: "), "{err}");
    let (events, numbers, summary) = read(&text, &skipping()).expect("skipped");
    assert_eq!(events.len(), 2);
    assert_eq!(numbers, [2, 4]);
    assert_eq!(summary.skipped, 1);
}

#[test]
fn the_header_must_name_t_and_event_once() {
    for (text, part) in [
        ("", "no header row"),
        ("event,plp\n1,start", "the header has no `t` column"),
        ("t,plp\n1,p", "the header has no `event` column"),
        (
            "t,event,plp,t\n1,start,p,2",
            "the header names the column `t` twice",
        ),
        (
            "t,event,params.\n1,start,",
            "names no parameter or variable",
        ),
    ] {
        // Skipping bad records does not skip a bad header.
        let err = read(text.as_bytes(), &skipping()).expect_err(text);
        let d = &err.0[0];
        assert_eq!(d.code, Code::LogSyntax, "{text}");
        assert!(
            d.message.starts_with("line 1: ") && d.message.contains(part),
            "{d}"
        );
        assert!(d.help.as_deref().is_some_and(|h| h.contains("header row")));
    }
    // A header and no rows: no events.
    let (events, _, summary) = read(b"t,event\n", &ReadOptions::default()).expect("empty");
    assert!(events.is_empty() && summary.records == 0);
}

#[test]
fn cells_empty_booleans_numbers_and_trimmed() {
    let text = "\
t, event ,plp,id,outcome,mode,observed,var,value,params.speed,params.careful,vars.door_open,robot
0.5,start,open_door,7,,,,,,0.25, TRUE ,false,r2
1,var,,,,,,door_open,True,,,,r2
2.0,end,open_door,7,success,,3,,,,,,
3,end,open_door,,failure,stuck,,,,,,,
";
    let (events, numbers, _) = read(text.as_bytes(), &ReadOptions::default()).expect("good");
    let num = |x: f64| plp_logs::event::number(x).expect("finite");
    assert_eq!(
        events,
        [
            Event::start(0.5, "open_door")
                .with_id("7")
                .with_param("speed", num(0.25))
                .with_param("careful", true)
                .with_var("door_open", false),
            Event::var(1.0, "door_open", true),
            Event::end(2.0, "open_door", LoggedOutcome::Success)
                .with_id("7")
                .with_observed(3),
            Event::end(3.0, "open_door", LoggedOutcome::failure("stuck")),
        ]
    );
    assert_eq!(numbers, [2, 3, 4, 5]);
}

#[test]
fn record_numbers_are_file_lines() {
    // A quoted cell over two lines, and a blank line (which csv skips).
    let text = "t,event,var,value,note\n1,var,v,1,\"two\nlines\"\n\n2,var,v,2,x\n3,var,v,oops,x\n";
    let (events, numbers, summary) = read(text.as_bytes(), &skipping()).expect("read");
    assert_eq!(events.len(), 2);
    assert_eq!(numbers, [2, 5]);
    assert!(
        summary.warnings.0[0].message.starts_with("line 6: "),
        "{}",
        summary.warnings
    );
    // The same with CRLF line ends, blank lines before the header, and
    // many rows (past the reader's buffers).
    let mut text =
        String::from("\r\n\r\nt,event,var,value,note\r\n1,var,v,1,\"two\r\nlines\"\r\n\r\n");
    for i in 0..5000 {
        text.push_str(&format!(
            "{},var,v,{i},some text to fill the buffers\r\n",
            i + 2
        ));
        if i % 1000 == 0 {
            text.push_str("\r\n\n");
        }
    }
    text.push_str("9999,var,v,oops,x\r\n");
    let (events, numbers, summary) = read(text.as_bytes(), &skipping()).expect("read");
    assert_eq!(events.len(), 5001);
    let lines: Vec<&str> = text.split('\n').collect();
    for (e, &n) in events.iter().zip(&numbers).skip(1) {
        let line = lines[usize::try_from(n).expect("small") - 1];
        assert!(
            line.starts_with(&format!("{},", e.t)),
            "line {n} is {line:?} for {e:?}"
        );
    }
    assert_eq!(numbers[0], 4);
    let bad = &summary.warnings.0[0];
    let n = bad.source.as_ref().expect("a location").line;
    assert!(lines[n - 1].starts_with("9999,"), "{bad}");
}

/// Events of every kind, with the parameters and variables of a CSV log.
fn sample() -> Vec<Event> {
    let num = |x: f64| plp_logs::event::number(x).expect("finite");
    vec![
        Event::start(0.0, "open_door")
            .with_id("run 1")
            .with_param("destination", 2)
            .with_param("speed", num(0.125))
            .with_var("door_open", false),
        Event::var(0.1, "battery", num(-0.75)),
        Event::end(
            1e-7 + 0.1,
            "open_door",
            LoggedOutcome::failure("stuck, badly"),
        )
        .with_id("run 1")
        .with_var("battery", num(12.5)),
        Event::start(2.0, "look").with_param("careful", true),
        Event::end(3.0, "look", LoggedOutcome::Success).with_observed(false),
        Event::end(4.0, "look", LoggedOutcome::Failure { mode: None }),
        Event::var(1234567.25, "door_open", true),
    ]
}

#[test]
fn round_trip_through_a_file() {
    let path = temp("runs.csv");
    write_log(&path, Format::Csv, sample()).expect("written");
    let header = std::fs::read_to_string(&path).expect("read");
    assert!(header.starts_with(
        "t,event,plp,id,outcome,mode,observed,var,value,params.destination,params.speed,params.careful,vars.door_open,vars.battery\n"
    ), "{header}");
    let log = read_log(&path, &ReadOptions::default()).expect("read");
    assert_eq!(log.events, sample());
    assert_eq!(log.numbers, (2..=8).collect::<Vec<u64>>());
    let _ = std::fs::remove_file(path);
}

#[test]
fn the_writer_needs_a_column_for_each_name() {
    let mut w = CsvWriter::new(Vec::new(), &["a", "a"], &["v"]);
    w.write(&Event::start(1.0, "p").with_param("a", 1))
        .expect("has a column");
    let err = w
        .write(&Event::start(2.0, "p").with_param("b", 1))
        .expect_err("no column");
    assert_eq!(err.kind(), std::io::ErrorKind::InvalidInput);
    assert!(err.to_string().contains("parameter `b`"), "{err}");
    let err = w
        .write(&Event::end(2.0, "p", LoggedOutcome::Success).with_var("u", 1))
        .expect_err("no column");
    assert!(err.to_string().contains("variable `u`"), "{err}");
    let text = String::from_utf8(w.finish().expect("finished")).expect("UTF-8");
    assert_eq!(
        text,
        "t,event,plp,id,outcome,mode,observed,var,value,params.a,vars.v\n1.0,start,p,,,,,,,1,\n"
    );
    // With no events, the header alone.
    let w = CsvWriter::new(Vec::new(), &[], &[]);
    let text = String::from_utf8(w.finish().expect("finished")).expect("UTF-8");
    assert_eq!(text, "t,event,plp,id,outcome,mode,observed,var,value\n");
}

#[test]
fn time_scale_applies_to_csv() {
    let text = "t,event,var,value\n2500000,var,v,1\n";
    let opts = ReadOptions {
        time_scale: 1e-6,
        ..ReadOptions::default()
    };
    let (events, _, _) = read(text.as_bytes(), &opts).expect("read");
    assert!((events[0].t - 2.5).abs() < 1e-12);
}
