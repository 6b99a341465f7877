//! Reading MCAP logs: both encodings, topics, message numbers, bad
//! messages, and containers that cannot be read.

use std::collections::BTreeMap;
use std::io::Cursor;
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};

use plp_core::{Code, Diagnostics, Severity};
use plp_logs::read::{Format, ReadOptions, ReadSummary, read_events_from, read_log};
use plp_logs::write::{McapEncoding, McapWriter, write_log};
use plp_logs::{Event, LoggedOutcome};

fn temp(name: &str) -> PathBuf {
    static NEXT: AtomicUsize = AtomicUsize::new(0);
    let n = NEXT.fetch_add(1, Ordering::Relaxed);
    std::env::temp_dir().join(format!(
        "plp-logs-read-mcap-{}-{n}-{name}",
        std::process::id()
    ))
}

fn sample() -> Vec<Event> {
    let num = |x: f64| plp_logs::event::number(x).expect("finite");
    vec![
        Event::start(0.0, "open_door")
            .with_id("7")
            .with_param("destination", 2)
            .with_param("speed", num(0.25))
            .with_var("door_open", false),
        Event::var(0.5, "battery", num(-0.5)),
        Event::end(1.25, "open_door", LoggedOutcome::failure("stuck"))
            .with_id("7")
            .with_var("door_open", false),
        Event::start(2.0, "look"),
        Event::end(3.0, "look", LoggedOutcome::Success).with_observed(true),
        Event::end(4.0, "look", LoggedOutcome::Failure { mode: None }),
    ]
}

fn read(
    bytes: &[u8],
    opts: &ReadOptions,
) -> Result<(Vec<Event>, Vec<u64>, ReadSummary), Diagnostics> {
    let mut events = Vec::new();
    let mut numbers = Vec::new();
    let summary = read_events_from(bytes, Format::Mcap, "bag.mcap", opts, |e, n| {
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

fn written(encoding: McapEncoding, compressed: bool, events: &[Event]) -> Vec<u8> {
    let mut w = McapWriter::new(Cursor::new(Vec::new()), "/plp/events", encoding, compressed)
        .expect("started");
    for e in events {
        w.write(e).expect("written");
    }
    w.finish().expect("finished").into_inner()
}

/// CDR `std_msgs/msg/String`, little-endian.
fn cdr(text: &str) -> Vec<u8> {
    let mut v = vec![0, 1, 0, 0];
    v.extend_from_slice(&u32::try_from(text.len() + 1).expect("short").to_le_bytes());
    v.extend_from_slice(text.as_bytes());
    v.push(0);
    v
}

/// An MCAP file with channels `(topic, encoding, schema name)` and
/// messages `(channel index, data)`, written by the mcap crate.
fn raw_mcap(channels: &[(&str, &str, Option<&str>)], messages: &[(usize, Vec<u8>)]) -> Vec<u8> {
    let mut w = mcap::WriteOptions::new()
        .compression(None)
        .create(Cursor::new(Vec::new()))
        .expect("started");
    let ids: Vec<u16> = channels
        .iter()
        .map(|&(topic, encoding, schema)| {
            let schema = match schema {
                Some(name) => w
                    .add_schema(name, "ros2msg", b"string data")
                    .expect("schema"),
                None => 0,
            };
            w.add_channel(schema, topic, encoding, &BTreeMap::new())
                .expect("channel")
        })
        .collect();
    for (seq, (c, data)) in messages.iter().enumerate() {
        let header = mcap::records::MessageHeader {
            channel_id: ids[*c],
            sequence: u32::try_from(seq).expect("few"),
            log_time: 0,
            publish_time: 0,
        };
        w.write_to_known_channel(&header, data).expect("message");
    }
    w.finish().expect("finished");
    w.into_inner().into_inner()
}

#[test]
fn round_trip_in_both_encodings() {
    for encoding in [McapEncoding::Json, McapEncoding::Ros2String] {
        let bytes = written(encoding, false, &sample());
        let (events, numbers, summary) = read(&bytes, &ReadOptions::default()).expect("read");
        assert_eq!(events, sample(), "{encoding:?}");
        assert_eq!(numbers, (1..=6).collect::<Vec<u64>>());
        assert_eq!((summary.records, summary.skipped), (6, 0));
    }
}

#[test]
fn the_writer_sets_times_sequences_and_schemas() {
    let bytes = written(McapEncoding::Ros2String, false, &sample());
    let messages: Vec<_> = mcap::MessageStream::new(&bytes)
        .expect("stream")
        .collect::<Result<_, _>>()
        .expect("messages");
    assert_eq!(messages.len(), 6);
    let m = &messages[2];
    assert_eq!(
        (m.log_time, m.publish_time, m.sequence),
        (1_250_000_000, 1_250_000_000, 2)
    );
    assert_eq!(m.channel.topic, "/plp/events");
    assert_eq!(m.channel.message_encoding, "cdr");
    let schema = m.channel.schema.as_ref().expect("a schema");
    assert_eq!(
        (schema.name.as_str(), schema.encoding.as_str()),
        ("std_msgs/msg/String", "ros2msg")
    );
    assert_eq!(&schema.data[..], b"string data");
    assert_eq!(&m.data[..4], &[0, 1, 0, 0]);
    assert_eq!(*m.data.last().expect("bytes"), 0);
    let json = written(McapEncoding::Json, false, &sample()[..1]);
    let messages: Vec<_> = mcap::MessageStream::new(&json)
        .expect("stream")
        .collect::<Result<_, _>>()
        .expect("messages");
    assert_eq!(messages[0].channel.message_encoding, "json");
    assert!(messages[0].channel.schema.is_none());
    assert_eq!(messages[0].data[..], *sample()[0].to_json_line().as_bytes());
}

#[test]
fn round_trip_through_a_file() {
    let path = temp("bag.mcap");
    write_log(&path, Format::Mcap, sample()).expect("written");
    let log = read_log(&path, &ReadOptions::default()).expect("read");
    assert_eq!(log.events, sample());
    assert_eq!(log.numbers, (1..=6).collect::<Vec<u64>>());
    let _ = std::fs::remove_file(path);
}

#[test]
fn messages_are_numbered_among_the_topic_and_other_topics_are_skipped() {
    let e = |t: f64| Event::var(t, "v", 1).to_json_line().into_bytes();
    let bytes = raw_mcap(
        &[
            ("/rosout", "json", None),
            ("/plp/events", "json", None),
            ("/plp/events", "cdr", Some("std_msgs/msg/String")),
        ],
        &[
            (0, b"not a record".to_vec()),
            (1, e(1.0)),
            (0, b"{}".to_vec()),
            (2, cdr(&Event::var(2.0, "v", 1).to_json_line())),
            (1, e(3.0)),
        ],
    );
    let (events, numbers, _) = read(&bytes, &ReadOptions::default()).expect("read");
    assert_eq!(numbers, [1, 2, 3]);
    let times: Vec<f64> = events.iter().map(|e| e.t).collect();
    assert_eq!(times, [1.0, 2.0, 3.0]);
}

#[test]
fn another_topic_is_read_when_asked_and_a_missing_one_lists_the_topics() {
    let bytes = raw_mcap(
        &[("/rosout", "json", None), ("/robot/events", "json", None)],
        &[
            (1, Event::start(1.0, "p").to_json_line().into_bytes()),
            (0, b"x".to_vec()),
        ],
    );
    let err = read(&bytes, &ReadOptions::default()).expect_err("no topic");
    let d = &err.0[0];
    assert_eq!(d.code, Code::LogMcap);
    assert_eq!(
        d.message,
        "`bag.mcap` has no channel on topic `/plp/events`"
    );
    assert_eq!(
        d.help.as_deref(),
        Some("its topics are: /robot/events, /rosout; pass --topic")
    );
    let opts = ReadOptions {
        topic: "/robot/events".into(),
        ..ReadOptions::default()
    };
    let (events, _, _) = read(&bytes, &opts).expect("read");
    assert_eq!(events, [Event::start(1.0, "p")]);
    // A channel without messages is in the summary only.
    let quiet = raw_mcap(
        &[("/plp/events", "json", None), ("/tf", "json", None)],
        &[(1, b"{}".to_vec())],
    );
    let (events, _, summary) = read(&quiet, &ReadOptions::default()).expect("an empty log");
    assert!(events.is_empty() && summary.records == 0);
    let err = read(&quiet, &opts).expect_err("no topic");
    assert_eq!(
        err.0[0].help.as_deref(),
        Some("its topics are: /plp/events, /tf; pass --topic")
    );
    // No channels at all.
    let empty = raw_mcap(&[], &[]);
    let err = read(&empty, &ReadOptions::default()).expect_err("no topic");
    assert_eq!(err.0[0].help.as_deref(), Some("it has no channels"));
}

#[test]
fn other_encodings_and_schemas_on_the_topic_are_refused() {
    for (encoding, schema, part) in [
        (
            "protobuf",
            Some("plp.Event"),
            "message encoding `protobuf` and schema `plp.Event`",
        ),
        (
            "cdr",
            Some("geometry_msgs/msg/Pose"),
            "message encoding `cdr` and schema `geometry_msgs/msg/Pose`",
        ),
        ("cdr", None, "message encoding `cdr` and no schema"),
    ] {
        let bytes = raw_mcap(&[("/plp/events", encoding, schema)], &[(0, b"x".to_vec())]);
        // Not a bad record: skipping does not skip it.
        let err = read(&bytes, &skipping()).expect_err(encoding);
        let d = &err.0[0];
        assert_eq!(d.code, Code::LogMcap);
        assert!(d.message.contains(part), "{d}");
        assert!(
            d.message
                .contains("expected `json`, or `cdr` with the schema `std_msgs/msg/String`"),
            "{d}"
        );
    }
}

#[test]
fn files_that_are_not_mcap_or_are_cut() {
    let err = read(
        b"{\"t\": 1, \"event\": \"start\"}\n",
        &ReadOptions::default(),
    )
    .expect_err("not MCAP");
    assert_eq!(err.0[0].code, Code::LogMcap);
    assert!(
        err.0[0]
            .message
            .starts_with("`bag.mcap` is not MCAP or is corrupt: "),
        "{err}"
    );
    let bytes = written(McapEncoding::Json, false, &sample());
    for cut in [10, bytes.len() / 2, bytes.len() - 3] {
        let err = read(&bytes[..cut], &ReadOptions::default()).expect_err("cut");
        assert_eq!(err.0[0].code, Code::LogMcap, "{cut}: {err}");
        assert!(
            err.0[0].message.contains("is not MCAP or is corrupt"),
            "{err}"
        );
    }
    let err = read(b"", &ReadOptions::default()).expect_err("empty");
    assert_eq!(err.0[0].code, Code::LogMcap);
}

/// Each bad message is the 2nd of three on the topic.
#[test]
fn bad_messages_stop_reading_or_are_skipped() {
    let good = |t: f64| Event::var(t, "v", 1).to_json_line();
    let full = cdr(&good(1.5));
    let len = good(1.5).len() + 1;
    let truncated = format!(
        "the CDR string's length is {len} but only {} byte(s) follow it (truncated payload)",
        len - 4
    );
    let cases: Vec<(&str, Vec<u8>, Code, &str)> = vec![
        (
            "cdr",
            full[..full.len() - 4].to_vec(),
            Code::LogSyntax,
            &truncated,
        ),
        (
            "cdr",
            full[..6].to_vec(),
            Code::LogSyntax,
            "ends before the string's length",
        ),
        (
            "cdr",
            vec![0, 9, 0, 0, 1, 0, 0, 0, 0],
            Code::LogSyntax,
            "the CDR encapsulation is 00 09",
        ),
        (
            "cdr",
            cdr("{\"t\": 1.5"),
            Code::LogSyntax,
            "not a JSON object: EOF while parsing",
        ),
        (
            "cdr",
            cdr(r#"{"t": 1.5, "event": "end", "plp": "p", "outcome": "won"}"#),
            Code::LogField,
            r#"`outcome` is "won""#,
        ),
        ("json", b"[]".to_vec(), Code::LogSyntax, "not a JSON object"),
        (
            "json",
            br#"{"t": 0.5, "event": "var", "var": "v", "value": 1}"#.to_vec(),
            Code::LogField,
            "time goes backwards",
        ),
    ];
    for (encoding, bad, code, part) in cases {
        let data = |t: f64| match encoding {
            "cdr" => cdr(&good(t)),
            _ => good(t).into_bytes(),
        };
        let schema = (encoding == "cdr").then_some("std_msgs/msg/String");
        let bytes = raw_mcap(
            &[("/plp/events", encoding, schema)],
            &[(0, data(1.0)), (0, bad), (0, data(2.0))],
        );
        let err = read(&bytes, &ReadOptions::default()).expect_err(part);
        let d = &err.0[0];
        assert_eq!((d.code, d.severity), (code, Severity::Error), "{d}");
        assert!(d.message.starts_with("message 2 of `bag.mcap`: "), "{d}");
        assert!(d.message.contains(part), "{}", d.message);
        let (events, numbers, summary) = read(&bytes, &skipping()).expect(part);
        assert_eq!(numbers, [1, 3]);
        assert_eq!(events[1], Event::var(2.0, "v", 1));
        assert_eq!((summary.records, summary.skipped), (3, 1));
        let w = &summary.warnings.0[0];
        assert_eq!(
            (w.code, w.severity, &w.message),
            (code, Severity::Warning, &d.message)
        );
    }
}

#[test]
fn the_time_scale_applies_to_mcap() {
    let events = [Event::var(2_500_000_000.0, "v", 1)];
    let bytes = written(McapEncoding::Json, false, &events);
    let opts = ReadOptions {
        time_scale: 1e-9,
        ..ReadOptions::default()
    };
    let (events, _, _) = read(&bytes, &opts).expect("read");
    assert!((events[0].t - 2.5).abs() < 1e-12);
}

/// A file with one chunk compressed with `compression` (its bytes are
/// not a valid stream of it).
fn crafted(compression: &str) -> Vec<u8> {
    fn record(out: &mut Vec<u8>, op: u8, body: &[u8]) {
        out.push(op);
        out.extend_from_slice(&u64::try_from(body.len()).expect("short").to_le_bytes());
        out.extend_from_slice(body);
    }
    fn string(out: &mut Vec<u8>, s: &str) {
        out.extend_from_slice(&u32::try_from(s.len()).expect("short").to_le_bytes());
        out.extend_from_slice(s.as_bytes());
    }
    let mut file = mcap::MAGIC.to_vec();
    let mut header = Vec::new();
    string(&mut header, "");
    string(&mut header, "test");
    record(&mut file, 0x01, &header);
    let mut chunk = Vec::new();
    chunk.extend_from_slice(&0u64.to_le_bytes());
    chunk.extend_from_slice(&0u64.to_le_bytes());
    chunk.extend_from_slice(&100u64.to_le_bytes());
    chunk.extend_from_slice(&0u32.to_le_bytes());
    string(&mut chunk, compression);
    chunk.extend_from_slice(&16u64.to_le_bytes());
    chunk.extend_from_slice(&[0x5a; 16]);
    record(&mut file, 0x06, &chunk);
    record(&mut file, 0x0f, &0u32.to_le_bytes());
    let mut footer = Vec::new();
    footer.extend_from_slice(&0u64.to_le_bytes());
    footer.extend_from_slice(&0u64.to_le_bytes());
    footer.extend_from_slice(&0u32.to_le_bytes());
    record(&mut file, 0x02, &footer);
    file.extend_from_slice(mcap::MAGIC);
    file
}

#[test]
fn a_compression_the_build_lacks() {
    let err = read(&crafted("bz2"), &ReadOptions::default()).expect_err("bz2");
    let d = &err.0[0];
    assert_eq!(d.code, Code::LogMcap);
    assert_eq!(
        d.message,
        "`bag.mcap` has chunks compressed with `bz2`, which this build cannot read"
    );
    let err = read(&crafted("zstd"), &ReadOptions::default()).expect_err("zstd");
    let d = &err.0[0];
    assert_eq!(d.code, Code::LogMcap);
    if cfg!(feature = "compressed-mcap") {
        // Read, but the bytes are not zstd.
        assert!(d.message.contains("is not MCAP or is corrupt"), "{d}");
    } else {
        assert_eq!(
            d.message,
            "`bag.mcap` has chunks compressed with `zstd`, which this build cannot read"
        );
        assert_eq!(
            d.help.as_deref(),
            Some(
                "this build reads uncompressed MCAP only; build plp-logs with the \
                 `compressed-mcap` feature (the `plp` command has it), or record with compression off"
            )
        );
    }
}

#[cfg(feature = "compressed-mcap")]
#[test]
fn zstd_compressed_files_are_read() {
    // Enough events for a chunk worth compressing.
    let events: Vec<Event> = (0..5000)
        .map(|i| Event::var(f64::from(i), "v", i64::from(i % 3)))
        .collect();
    for encoding in [McapEncoding::Json, McapEncoding::Ros2String] {
        let bytes = written(encoding, true, &events);
        let summary = mcap::Summary::read(&bytes)
            .expect("summary")
            .expect("present");
        assert!(
            summary
                .chunk_indexes
                .iter()
                .all(|c| c.compression == "zstd")
        );
        let plain = written(encoding, false, &events);
        assert!(
            bytes.len() * 3 < plain.len() * 2,
            "{} bytes, {} plain",
            bytes.len(),
            plain.len()
        );
        let (read_back, _, _) = read(&bytes, &ReadOptions::default()).expect("read");
        assert_eq!(read_back, events);
    }
    // The files `write_log` makes are compressed too.
    let path = temp("compressed.mcap");
    write_log(&path, Format::Mcap, events.clone()).expect("written");
    let bytes = std::fs::read(&path).expect("read");
    let summary = mcap::Summary::read(&bytes)
        .expect("summary")
        .expect("present");
    assert!(
        summary
            .chunk_indexes
            .iter()
            .all(|c| c.compression == "zstd")
    );
    assert_eq!(
        read_log(&path, &ReadOptions::default())
            .expect("read")
            .events,
        events
    );
    let _ = std::fs::remove_file(path);
}
