//! One record → one [`Event`]: the checks every container shares.
//!
//! A container (a JSON Lines line, a CSV row, an MCAP message) turns its
//! record into [`Fields`] — the record's fields, each a [`Json`] value
//! borrowed from the container's buffer — and [`to_event`] checks them and
//! builds the event. JSON text is deserialized straight into [`Fields`]
//! (no `serde_json::Value` tree); a CSV row fills the same struct from its
//! cells, so the rules are the same whatever the container.

use std::borrow::Cow;
use std::fmt;

use serde::de::{
    self, Deserialize, DeserializeSeed, Deserializer, IgnoredAny, MapAccess, SeqAccess, Visitor,
};

use plp_core::Code;

use crate::event::{self, Event, EventKind, LoggedOutcome, Value};

/// A JSON value of a record field, borrowed from the record's text when
/// it can be. Arrays are not kept (no field may be one).
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Json<'a> {
    /// `null`.
    Null,
    /// `true` or `false`.
    Bool(bool),
    /// An integer.
    Int(i64),
    /// An integer above `i64::MAX`.
    UInt(u64),
    /// A number with a fraction or an exponent.
    Float(f64),
    /// A string.
    Str(Cow<'a, str>),
    /// An array (its elements are skipped).
    Array,
    /// An object's members, in the order written.
    Object(Vec<(Cow<'a, str>, Json<'a>)>),
}

/// The fields of a record that the readers look at; any other field is
/// skipped. A field written as `null` counts as absent.
#[derive(Debug, Default)]
pub(crate) struct Fields<'a> {
    pub t: Option<Json<'a>>,
    pub event: Option<Json<'a>>,
    pub plp: Option<Json<'a>>,
    pub id: Option<Json<'a>>,
    pub params: Option<Json<'a>>,
    pub vars: Option<Json<'a>>,
    pub outcome: Option<Json<'a>>,
    pub mode: Option<Json<'a>>,
    pub observed: Option<Json<'a>>,
    pub var: Option<Json<'a>>,
    pub value: Option<Json<'a>>,
}

/// Reads one JSON text — one object — into `fields` (in place: the
/// struct is not moved about per record).
pub(crate) fn parse_json<'a>(text: &'a [u8], fields: &mut Fields<'a>) -> Result<(), Bad> {
    let mut de = serde_json::Deserializer::from_slice(text);
    FieldsSeed(fields)
        .deserialize(&mut de)
        .and_then(|()| de.end())
        .map_err(|e| Bad::json(&e))
}

/// The names of [`Fields`], in its order.
const FIELD_NAMES: [&str; 11] = [
    "t", "event", "plp", "id", "params", "vars", "outcome", "mode", "observed", "var", "value",
];

/// Deserializes a JSON object into the [`Fields`] it borrows.
struct FieldsSeed<'f, 'a>(&'f mut Fields<'a>);

impl<'de: 'a, 'a> DeserializeSeed<'de> for FieldsSeed<'_, 'a> {
    type Value = ();

    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        d.deserialize_map(self)
    }
}

impl<'de: 'a, 'a> Visitor<'de> for FieldsSeed<'_, 'a> {
    type Value = ();

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a JSON object")
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<(), A::Error> {
        let f = self.0;
        let mut seen = 0u16;
        while let Some(Key(key)) = map.next_key::<Key<'de>>()? {
            let (i, slot) = match key.as_ref() {
                "t" => (0, &mut f.t),
                "event" => (1, &mut f.event),
                "plp" => (2, &mut f.plp),
                "id" => (3, &mut f.id),
                "params" => (4, &mut f.params),
                "vars" => (5, &mut f.vars),
                "outcome" => (6, &mut f.outcome),
                "mode" => (7, &mut f.mode),
                "observed" => (8, &mut f.observed),
                "var" => (9, &mut f.var),
                "value" => (10, &mut f.value),
                _ => {
                    map.next_value::<IgnoredAny>()?;
                    continue;
                }
            };
            if seen & (1 << i) != 0 {
                return Err(de::Error::duplicate_field(FIELD_NAMES[i]));
            }
            seen |= 1 << i;
            let v = map.next_value::<Json<'de>>()?;
            *slot = (!matches!(v, Json::Null)).then_some(v);
        }
        Ok(())
    }
}

/// What is wrong with a record: the code and the message (without the
/// record number, which the reader adds).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Bad {
    /// [`Code::LogSyntax`] or [`Code::LogField`].
    pub code: Code,
    /// What is wrong.
    pub message: String,
    /// The 1-based column in the line, when the container knows it.
    pub column: Option<usize>,
}

impl Bad {
    /// A record that is not well-formed in its container (PLP0902).
    pub fn syntax(message: impl Into<String>) -> Bad {
        Bad {
            code: Code::LogSyntax,
            message: message.into(),
            column: None,
        }
    }

    /// A JSON text that does not parse as one object (PLP0902).
    pub fn json(e: &serde_json::Error) -> Bad {
        Bad {
            column: (e.column() > 0).then_some(e.column()),
            ..Bad::syntax(format!("not a JSON object: {e}"))
        }
    }

    /// A well-formed record that is not a valid event (PLP0903).
    pub fn field(message: impl Into<String>) -> Bad {
        Bad {
            code: Code::LogField,
            message: message.into(),
            column: None,
        }
    }
}

/// The time of the previous good record: as written, and in model time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Previous {
    /// `t` as written.
    pub raw: f64,
    /// `t` times the time scale.
    pub model: f64,
}

/// Checks a record's fields and builds its event, with `t` multiplied
/// by `scale`. `prev` is the time of the previous good record; it is
/// updated when the record is good.
pub(crate) fn to_event(
    f: &mut Fields<'_>,
    scale: f64,
    prev: &mut Option<Previous>,
) -> Result<Event, Bad> {
    let (raw, t) = time(f.t.as_ref(), scale, *prev)?;
    let kind = match str_field("event", f.event.as_ref()) {
        Ok(Some("start")) => start(f)?,
        Ok(Some("end")) => end(f)?,
        Ok(Some("var")) => var(f)?,
        Ok(None) => {
            return Err(Bad::field(
                "no `event`; expected \"start\", \"end\" or \"var\"",
            ));
        }
        Ok(Some(_)) | Err(_) => {
            return Err(Bad::field(format!(
                "`event` is {}; expected \"start\", \"end\" or \"var\"",
                Quoted(f.event.as_ref())
            )));
        }
    };
    *prev = Some(Previous { raw, model: t });
    Ok(Event { t, kind })
}

/// `t`: present, a number, finite and not negative once scaled, and not
/// before the previous good record's.
fn time(t: Option<&Json<'_>>, scale: f64, prev: Option<Previous>) -> Result<(f64, f64), Bad> {
    let Some(json) = t else {
        return Err(Bad::field("no `t` (the record's time)"));
    };
    let raw = match *json {
        Json::Int(i) => i as f64,
        Json::UInt(u) => u as f64,
        Json::Float(x) => x,
        _ => {
            return Err(Bad::field(format!(
                "`t` is {}; expected a number",
                Quoted(t)
            )));
        }
    };
    if !raw.is_finite() {
        return Err(Bad::field(format!(
            "`t` is {}; expected a finite number",
            Quoted(t)
        )));
    }
    if raw < 0.0 {
        return Err(Bad::field(format!(
            "`t` is {}; a time is not negative",
            Quoted(t)
        )));
    }
    let mut model = raw * scale;
    if !model.is_finite() {
        return Err(Bad::field(format!(
            "`t` is {}; times the time scale {} it is not finite",
            Quoted(t),
            Num(scale)
        )));
    }
    if model == 0.0 {
        // -0 reads as 0.
        model = 0.0;
    }
    if let Some(p) = prev
        && model < p.model
    {
        return Err(Bad::field(format!(
            "time goes backwards: `t` is {}, earlier than the previous record's {}",
            Quoted(t),
            Num(p.raw)
        )));
    }
    Ok((raw, model))
}

fn start(f: &mut Fields<'_>) -> Result<EventKind, Bad> {
    Ok(EventKind::Start {
        plp: plp(f.plp.as_ref(), "start")?,
        id: id(f.id.as_ref())?,
        params: values("params", f.params.take())?,
        vars: values("vars", f.vars.take())?,
    })
}

fn end(f: &mut Fields<'_>) -> Result<EventKind, Bad> {
    let plp = plp(f.plp.as_ref(), "end")?;
    let id = id(f.id.as_ref())?;
    let outcome = match str_field("outcome", f.outcome.as_ref()) {
        Ok(Some("success")) => {
            if f.mode.is_some() {
                return Err(Bad::field(format!(
                    "`mode` is {} on a success; only a failure has a failure mode",
                    Quoted(f.mode.as_ref())
                )));
            }
            LoggedOutcome::Success
        }
        Ok(Some("failure")) => LoggedOutcome::Failure {
            mode: str_field("mode", f.mode.as_ref())?.map(str::to_owned),
        },
        Ok(None) => {
            return Err(Bad::field(
                "an end has no `outcome`; expected \"success\" or \"failure\"",
            ));
        }
        Ok(Some(_)) | Err(_) => {
            return Err(Bad::field(format!(
                "`outcome` is {}; expected \"success\" or \"failure\"",
                Quoted(f.outcome.as_ref())
            )));
        }
    };
    let observed = match &f.observed {
        Some(v) => Some(value("observed", v)?),
        None => None,
    };
    Ok(EventKind::End {
        plp,
        id,
        outcome,
        observed,
        vars: values("vars", f.vars.take())?,
    })
}

fn var(f: &mut Fields<'_>) -> Result<EventKind, Bad> {
    let Some(var) = str_field("var", f.var.as_ref())? else {
        return Err(Bad::field("a var event has no `var` (the variable's name)"));
    };
    let Some(v) = &f.value else {
        return Err(Bad::field(format!(
            "a var event has no `value` (the new value of `{var}`)"
        )));
    };
    Ok(EventKind::Var {
        var: var.to_owned(),
        value: value("value", v)?,
    })
}

/// A string field, `None` when absent.
fn str_field<'j>(name: &str, v: Option<&'j Json<'_>>) -> Result<Option<&'j str>, Bad> {
    match v {
        None => Ok(None),
        Some(Json::Str(s)) => Ok(Some(s)),
        Some(_) => Err(Bad::field(format!(
            "`{name}` is {}; expected a string",
            Quoted(v)
        ))),
    }
}

fn plp(v: Option<&Json<'_>>, event: &str) -> Result<String, Bad> {
    match str_field("plp", v)? {
        Some(s) => Ok(s.to_owned()),
        None => Err(Bad::field(format!(
            "a{} {event} has no `plp` (the PLP's name)",
            if event == "end" { "n" } else { "" }
        ))),
    }
}

fn id(v: Option<&Json<'_>>) -> Result<Option<String>, Bad> {
    match v {
        None => Ok(None),
        Some(Json::Str(s)) => Ok(Some(s.as_ref().to_owned())),
        Some(Json::Int(i)) => Ok(Some(i.to_string())),
        Some(Json::UInt(u)) => Ok(Some(u.to_string())),
        Some(_) => Err(Bad::field(format!(
            "`id` is {}; expected a string or an integer",
            Quoted(v)
        ))),
    }
}

/// A value: a boolean or a number the model can hold exactly.
fn value(name: impl fmt::Display, v: &Json<'_>) -> Result<Value, Bad> {
    let x = match *v {
        Json::Bool(b) => return Ok(Value::Bool(b)),
        Json::Int(i) => return Ok(Value::from(i)),
        Json::UInt(u) => u as f64,
        Json::Float(x) => x,
        _ => {
            return Err(Bad::field(format!(
                "`{name}` is {}; expected a boolean or a number",
                Quoted(Some(v))
            )));
        }
    };
    event::number(x).ok_or_else(|| {
        let why = if x.is_finite() {
            "cannot be represented exactly (at most 18 digits after the point)"
        } else {
            "is not a finite number"
        };
        Bad::field(format!("`{name}` is {}; it {why}", Quoted(Some(v))))
    })
}

/// `params` or `vars`: an object of values, each name once.
fn values(name: &str, v: Option<Json<'_>>) -> Result<Vec<(String, Value)>, Bad> {
    let members = match v {
        None => return Ok(Vec::new()),
        Some(Json::Object(members)) => members,
        Some(other) => {
            return Err(Bad::field(format!(
                "`{name}` is {}; expected an object of values",
                Quoted(Some(&other))
            )));
        }
    };
    let mut out: Vec<(String, Value)> = Vec::with_capacity(members.len());
    for (key, v) in &members {
        if out.iter().any(|(k, _)| k == key) {
            return Err(Bad::field(format!("`{name}` gives `{key}` twice")));
        }
        let value = value(format_args!("{name}.{key}"), v)?;
        out.push((key.as_ref().to_owned(), value));
    }
    Ok(out)
}

/// A field's value as quoted in messages: JSON text, long strings cut.
struct Quoted<'j, 'a>(Option<&'j Json<'a>>);

impl fmt::Display for Quoted<'_, '_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        const LONGEST: usize = 60;
        match self.0 {
            None | Some(Json::Null) => f.write_str("null"),
            Some(Json::Bool(b)) => write!(f, "{b}"),
            Some(Json::Int(i)) => write!(f, "{i}"),
            Some(Json::UInt(u)) => write!(f, "{u}"),
            Some(Json::Float(x)) => write!(f, "{}", Num(*x)),
            Some(Json::Array) => f.write_str("an array"),
            Some(Json::Object(_)) => f.write_str("an object"),
            Some(Json::Str(s)) => {
                let cut = match s.char_indices().nth(LONGEST) {
                    Some((i, _)) => &s[..i],
                    None => s,
                };
                let quoted = serde_json::to_string(cut).map_err(|_| fmt::Error)?;
                if cut.len() < s.len() {
                    // `"abc…"`: the closing quote after the ellipsis.
                    write!(f, "{}…\"", &quoted[..quoted.len() - 1])
                } else {
                    f.write_str(&quoted)
                }
            }
        }
    }
}

/// A number as messages show it: plainly, or with an exponent when very
/// large or small.
struct Num(f64);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let a = self.0.abs();
        if a != 0.0 && a.is_finite() && !(1e-6..1e16).contains(&a) {
            write!(f, "{:e}", self.0)
        } else {
            write!(f, "{}", self.0)
        }
    }
}

impl<'de: 'a, 'a> Deserialize<'de> for Json<'a> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Json<'a>, D::Error> {
        d.deserialize_any(JsonVisitor)
    }
}

struct JsonVisitor;

impl<'de> Visitor<'de> for JsonVisitor {
    type Value = Json<'de>;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a JSON value")
    }

    fn visit_unit<E: de::Error>(self) -> Result<Json<'de>, E> {
        Ok(Json::Null)
    }

    fn visit_none<E: de::Error>(self) -> Result<Json<'de>, E> {
        Ok(Json::Null)
    }

    fn visit_some<D: Deserializer<'de>>(self, d: D) -> Result<Json<'de>, D::Error> {
        d.deserialize_any(self)
    }

    fn visit_bool<E: de::Error>(self, b: bool) -> Result<Json<'de>, E> {
        Ok(Json::Bool(b))
    }

    fn visit_i64<E: de::Error>(self, i: i64) -> Result<Json<'de>, E> {
        Ok(Json::Int(i))
    }

    fn visit_u64<E: de::Error>(self, u: u64) -> Result<Json<'de>, E> {
        Ok(i64::try_from(u).map_or(Json::UInt(u), Json::Int))
    }

    fn visit_f64<E: de::Error>(self, x: f64) -> Result<Json<'de>, E> {
        Ok(Json::Float(x))
    }

    fn visit_borrowed_str<E: de::Error>(self, s: &'de str) -> Result<Json<'de>, E> {
        Ok(Json::Str(Cow::Borrowed(s)))
    }

    fn visit_str<E: de::Error>(self, s: &str) -> Result<Json<'de>, E> {
        Ok(Json::Str(Cow::Owned(s.to_owned())))
    }

    fn visit_string<E: de::Error>(self, s: String) -> Result<Json<'de>, E> {
        Ok(Json::Str(Cow::Owned(s)))
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Json<'de>, A::Error> {
        while seq.next_element::<IgnoredAny>()?.is_some() {}
        Ok(Json::Array)
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Json<'de>, A::Error> {
        let mut members = Vec::with_capacity(map.size_hint().unwrap_or(4).min(64));
        while let Some(Key(k)) = map.next_key::<Key<'de>>()? {
            let v = map.next_value::<Json<'de>>()?;
            members.push((k, v));
        }
        Ok(Json::Object(members))
    }
}

/// An object member's name, borrowed when it has no escapes.
struct Key<'a>(Cow<'a, str>);

impl<'de: 'a, 'a> Deserialize<'de> for Key<'a> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Key<'a>, D::Error> {
        struct KeyVisitor;
        impl<'de> Visitor<'de> for KeyVisitor {
            type Value = Key<'de>;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a string")
            }
            fn visit_borrowed_str<E: de::Error>(self, s: &'de str) -> Result<Key<'de>, E> {
                Ok(Key(Cow::Borrowed(s)))
            }
            fn visit_str<E: de::Error>(self, s: &str) -> Result<Key<'de>, E> {
                Ok(Key(Cow::Owned(s.to_owned())))
            }
            fn visit_string<E: de::Error>(self, s: String) -> Result<Key<'de>, E> {
                Ok(Key(Cow::Owned(s)))
            }
        }
        d.deserialize_str(KeyVisitor)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Event, Bad> {
        let mut f = Fields::default();
        parse_json(text.as_bytes(), &mut f)?;
        to_event(&mut f, 1.0, &mut None)
    }

    #[test]
    fn strings_without_escapes_are_borrowed() {
        let mut f = Fields::default();
        parse_json(
            br#"{"plp":"a","var":"b\n","params":{"k":1},"x":[{}]}"#,
            &mut f,
        )
        .expect("parses");
        assert!(matches!(f.plp, Some(Json::Str(Cow::Borrowed("a")))));
        assert!(matches!(f.var, Some(Json::Str(Cow::Owned(_)))));
        match f.params {
            Some(Json::Object(m)) => assert!(matches!(m[0].0, Cow::Borrowed("k"))),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn messages_quote_the_value() {
        let e = parse(r#"{"t":1,"event":"end","plp":"p","outcome":"succeeded"}"#)
            .expect_err("bad outcome");
        assert_eq!(
            e.message,
            "`outcome` is \"succeeded\"; expected \"success\" or \"failure\""
        );
        let long = format!(r#"{{"t":1,"event":"{}"}}"#, "x".repeat(100));
        let e = parse(&long).expect_err("bad event");
        assert!(
            e.message.contains(&format!("\"{}…\"", "x".repeat(60))),
            "{}",
            e.message
        );
        let e = parse(r#"{"t":1,"event":"start","plp":"p","params":{"a":1,"a":2}}"#)
            .expect_err("twice");
        assert_eq!(e.message, "`params` gives `a` twice");
        let e = parse(r#"{"t":1,"event":"var","var":"v","value":1e-30}"#).expect_err("inexact");
        assert!(
            e.message.contains("cannot be represented exactly"),
            "{}",
            e.message
        );
    }

    #[test]
    fn not_one_object_is_malformed() {
        for (text, part) in [
            ("[1]", "expected a JSON object"),
            (r#"{"t":1,"t":2}"#, "duplicate field `t`"),
            (r#"{"t":1} {}"#, "trailing characters"),
            (r#"{"t":1"#, "EOF while parsing"),
        ] {
            let e = parse(text).expect_err(text);
            assert_eq!(e.code, Code::LogSyntax, "{text}");
            assert!(
                e.message.starts_with("not a JSON object: "),
                "{}",
                e.message
            );
            assert!(e.message.contains(part), "{}", e.message);
        }
        // A null is an absent field.
        let e = parse(r#"{"t":1,"event":"end","plp":"p","outcome":"success","mode":null}"#);
        assert!(e.is_ok());
    }

    #[test]
    fn integers_stay_exact() {
        let e =
            parse(r#"{"t":1,"event":"start","plp":"p","id":18446744073709551615}"#).expect("good");
        assert_eq!(
            e.kind,
            EventKind::Start {
                plp: "p".into(),
                id: Some("18446744073709551615".into()),
                params: vec![],
                vars: vec![],
            }
        );
    }
}
