//! MCAP: the messages on one topic, each the JSON text of a record — with
//! `json` message encoding, or a CDR-encoded `std_msgs/msg/String`.

use std::error::Error;

use ::mcap::read::RawMessageStream;
use ::mcap::{Channel, McapError, Summary};

use plp_core::{Code, Diagnostic, Diagnostics};

use super::record::{self, Bad, Fields};
use super::{At, Records};
use crate::event::Event;

/// How a channel's messages are read.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    /// Another topic.
    Skip,
    /// `json`: the message is the record's JSON text.
    Json,
    /// `cdr` with `std_msgs/msg/String`: the record's JSON text in `data`.
    Cdr,
}

/// The schema that carries records in CDR.
const STRING_SCHEMA: &str = "std_msgs/msg/String";

/// Reads the messages of the topic in file order.
pub(super) fn read<S: FnMut(Event, u64)>(
    bytes: &[u8],
    records: &mut Records<'_, S>,
) -> Result<(), Diagnostics> {
    let name = records.name;
    let topic = records.opts.topic.as_str();
    let mut stream = RawMessageStream::new(bytes).map_err(|e| container(name, e))?;
    // Few channels: a list is faster than a map.
    let mut channels: Vec<(u16, Kind)> = Vec::new();
    let mut topics: Vec<String> = Vec::new();
    let mut on_topic = false;
    let mut index = 0u64;
    while let Some(message) = stream.next() {
        let message = message.map_err(|e| container(name, e))?;
        let id = message.header.channel_id;
        let kind = match channels.iter().find(|(c, _)| *c == id) {
            Some(&(_, kind)) => kind,
            None => {
                let Some(channel) = stream.get_channel(id) else {
                    return Err(container(
                        name,
                        McapError::UnknownChannel(message.header.sequence, id),
                    ));
                };
                let kind = classify(&channel, topic, name)?;
                on_topic |= kind != Kind::Skip;
                if !topics.contains(&channel.topic) {
                    topics.push(channel.topic.clone());
                }
                channels.push((id, kind));
                kind
            }
        };
        let text = match kind {
            Kind::Skip => continue,
            Kind::Json => Ok(&message.data[..]),
            Kind::Cdr => cdr_string(&message.data).map(str::as_bytes),
        };
        index += 1;
        let mut fields = Fields::default();
        let parsed = text.and_then(|text| record::parse_json(text, &mut fields));
        records.record(At::Message(index), parsed.map(|()| &mut fields))?;
    }
    if on_topic {
        return Ok(());
    }
    // Channels without messages are only in the summary.
    if let Ok(Some(summary)) = Summary::read(bytes) {
        for channel in summary.channels.values() {
            if channel.topic == topic {
                return Ok(());
            }
            if !topics.contains(&channel.topic) {
                topics.push(channel.topic.clone());
            }
        }
    }
    topics.sort();
    let help = if topics.is_empty() {
        "it has no channels".to_owned()
    } else {
        format!("its topics are: {}; pass --topic", topics.join(", "))
    };
    Err(Diagnostic::error(
        Code::LogMcap,
        format!("`{name}` has no channel on topic `{topic}`"),
    )
    .with_help(help)
    .into())
}

/// How the channel's messages are read: skipped (another topic), or as
/// JSON or CDR; any other encoding on the topic is an error.
fn classify(channel: &Channel<'_>, topic: &str, name: &str) -> Result<Kind, Diagnostics> {
    if channel.topic != topic {
        return Ok(Kind::Skip);
    }
    let schema = channel.schema.as_ref().map(|s| s.name.as_str());
    match (channel.message_encoding.as_str(), schema) {
        ("json", _) => Ok(Kind::Json),
        ("cdr", Some(STRING_SCHEMA)) => Ok(Kind::Cdr),
        (encoding, schema) => {
            let schema = schema.map_or_else(|| "no schema".to_owned(), |s| format!("schema `{s}`"));
            Err(Diagnostic::error(
                Code::LogMcap,
                format!(
                    "`{name}`: the channel on topic `{topic}` has message encoding `{encoding}` \
                     and {schema}; expected `json`, or `cdr` with the schema `{STRING_SCHEMA}`"
                ),
            )
            .with_help(
                "publish the records as std_msgs/msg/String (the JSON text in `data`) \
                 or with json message encoding",
            )
            .into())
        }
    }
}

/// The text of a CDR-encoded `std_msgs/msg/String`: a 4-byte
/// encapsulation header (`00 01` little-endian, `00 00` big-endian, then
/// two option bytes), a `uint32` length counting the terminating NUL, the
/// bytes and the NUL.
fn cdr_string(data: &[u8]) -> Result<&str, Bad> {
    let little = match data.get(..2) {
        Some([0, 1]) => true,
        Some([0, 0]) => false,
        Some(&[a, b]) => {
            return Err(Bad::syntax(format!(
                "the CDR encapsulation is {a:02x} {b:02x}; expected 00 01 \
                 (little-endian) or 00 00 (big-endian)"
            )));
        }
        _ => {
            return Err(Bad::syntax(format!(
                "the CDR payload has {} byte(s), too few for its header",
                data.len()
            )));
        }
    };
    let Some(&[a, b, c, d]) = data.get(4..8) else {
        return Err(Bad::syntax(format!(
            "the CDR payload has {} bytes and ends before the string's length",
            data.len()
        )));
    };
    let len = if little {
        u32::from_le_bytes([a, b, c, d])
    } else {
        u32::from_be_bytes([a, b, c, d])
    };
    if len == 0 {
        return Err(Bad::syntax(
            "the CDR string's length is 0; it must count the terminating NUL",
        ));
    }
    let body = &data[8..];
    let Some(s) = usize::try_from(len).ok().and_then(|n| body.get(..n)) else {
        return Err(Bad::syntax(format!(
            "the CDR string's length is {len} but only {} byte(s) follow it (truncated payload)",
            body.len()
        )));
    };
    let Some((&0, text)) = s.split_last() else {
        return Err(Bad::syntax("the CDR string does not end with NUL"));
    };
    std::str::from_utf8(text).map_err(|e| Bad::syntax(format!("the CDR string is not UTF-8: {e}")))
}

/// An unreadable container: not MCAP, corrupt, or compressed beyond this
/// build.
#[cold]
fn container(name: &str, e: McapError) -> Diagnostics {
    if let McapError::UnsupportedCompression(compression) = &e {
        let built = cfg!(feature = "compressed-mcap");
        let known = matches!(compression.as_str(), "zstd" | "lz4");
        let help = if !built && known {
            "this build reads uncompressed MCAP only; build plp-logs with the \
             `compressed-mcap` feature (the `plp` command has it), or record with compression off"
        } else if built {
            "MCAP chunks can be read uncompressed or compressed with zstd or lz4"
        } else {
            "this build reads uncompressed MCAP only"
        };
        return Diagnostic::error(
            Code::LogMcap,
            format!(
                "`{name}` has chunks compressed with `{compression}`, which this build cannot read"
            ),
        )
        .with_help(help)
        .into();
    }
    let mut message = e.to_string();
    let mut source = e.source();
    while let Some(s) = source {
        let more = s.to_string();
        if !message.contains(&more) {
            message.push_str(": ");
            message.push_str(&more);
        }
        source = s.source();
    }
    Diagnostic::error(
        Code::LogMcap,
        format!("`{name}` is not MCAP or is corrupt: {message}"),
    )
    .into()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn le(text: &[u8]) -> Vec<u8> {
        let mut v = vec![0, 1, 0, 0];
        v.extend_from_slice(&u32::try_from(text.len() + 1).expect("short").to_le_bytes());
        v.extend_from_slice(text);
        v.push(0);
        v
    }

    #[test]
    fn cdr_strings_decode_in_both_byte_orders() {
        assert_eq!(cdr_string(&le(b"{}")), Ok("{}"));
        let mut be = vec![0, 0, 0, 0];
        be.extend_from_slice(&3u32.to_be_bytes());
        be.extend_from_slice(b"{}\0\0\0");
        assert_eq!(cdr_string(&be), Ok("{}"));
    }

    #[test]
    fn bad_cdr_is_reported() {
        let message = |data: &[u8]| cdr_string(data).expect_err("bad").message;
        assert!(message(&[0]).contains("too few for its header"));
        assert!(message(&[0, 7, 0, 0, 1, 0, 0, 0]).contains("00 07"));
        assert!(message(&[0, 1, 0, 0, 1]).contains("ends before"));
        assert!(message(&[0, 1, 0, 0, 0, 0, 0, 0]).contains("length is 0"));
        let full = le(b"{\"t\":1}");
        assert!(message(&full[..full.len() - 2]).contains("truncated"));
        let mut no_nul = full.clone();
        *no_nul.last_mut().expect("bytes") = b'x';
        assert!(message(&no_nul).contains("NUL"));
        assert!(message(&le(b"\xff")).contains("UTF-8"));
    }
}
