//! The keys of `#[plp(…)]` as one table: each key is declared once, with
//! the PLP kinds it applies to, whether it may repeat, its value parser, the
//! model field its spans point at and the builder call it becomes. The
//! parser looks keys up here; the in-macro build ([`build`]) and the
//! generated `plp()` ([`Step::tokens`]) both come from the same row, so the
//! macro checks exactly what the generated code will build.

use proc_macro2::TokenStream;
use quote::quote;

use plp_core::builder::{AchieveBuilder, DetectBuilder, IntoPlp, MaintainBuilder, ObserveBuilder};
use plp_core::diagnostic::Diagnostics;
use plp_core::model::{ParameterKind, Plp, PlpKind, Value, VarType};

use super::parse::Parser;
use crate::args::Arg;
use crate::expr::Num;
use crate::values::{self, Dist};

/// One attribute key.
pub struct Key {
    /// As written in the attribute.
    pub name: &'static str,
    /// The PLP kinds that have it.
    pub kinds: &'static [PlpKind],
    /// Whether it may be given more than once.
    pub repeat: bool,
    /// The model field its steps fill (the span table's path to it).
    pub field: &'static str,
    /// Whether each step is an entry of a list in `field`.
    pub indexed: bool,
    /// Reads the key's value into steps.
    pub parse: fn(&mut Parser<'_>, &Arg, &'static Key),
    /// The builder call of one step, on the in-macro builder.
    pub apply: fn(AnyBuilder, &Payload) -> AnyBuilder,
    /// The builder call of one step, as tokens for the generated `plp()`.
    pub tokens: fn(&Payload) -> TokenStream,
}

/// What a step passes to its builder call.
#[derive(Clone)]
pub enum Payload {
    /// Nothing: a flag.
    Flag,
    /// A condition, assignments or a name, as model text.
    Text(String),
    /// A number.
    Number(Num),
    /// A probability, under a condition or not.
    Prob(Option<String>, Num),
    /// A distribution, under a condition or not.
    Dist(Option<String>, Dist),
    /// A parameter: its name, type and (execution parameters) default.
    Param {
        name: String,
        ty: VarType,
        default: Option<(Value, TokenStream)>,
    },
    /// A resource, exclusive (`None`) or a quantity of it.
    Resource(String, Option<Num>),
    /// Another PLP: its name, and the path to its `NAME` for generated code.
    Module(String, TokenStream),
    /// A progress measure: the condition and its frequency.
    Progress(String, Num),
    /// A failure mode.
    Failure(FailureMode),
}

/// A `failure(name = p, effect(…), doc = "…")` key.
#[derive(Clone)]
pub struct FailureMode {
    pub name: String,
    /// Its probabilities, each under a condition or not.
    pub cases: Vec<(Option<String>, Num)>,
    /// Its effects, as model text.
    pub effects: Vec<String>,
    pub doc: String,
}

/// One builder call: a key's row and what it passes.
#[derive(Clone)]
pub struct Step {
    pub key: &'static Key,
    pub payload: Payload,
}

impl Step {
    /// The builder call as tokens (`.success("0.9")`).
    pub fn tokens(&self) -> TokenStream {
        (self.key.tokens)(&self.payload)
    }
}

/// A `plp-core` PLP builder of whichever kind.
pub enum AnyBuilder {
    Achieve(AchieveBuilder),
    Maintain(MaintainBuilder),
    Observe(ObserveBuilder),
    Detect(DetectBuilder),
}

/// Applies `$call` to the builder `$b` (bound to `$x`) if it is of one of
/// the kinds listed; a builder of another kind passes unchanged (the
/// parser only makes steps of the PLP's own kind).
macro_rules! on_kinds {
    ($b:expr, [$($kind:ident),*], $x:ident => $call:expr) => {
        match $b {
            $(AnyBuilder::$kind($x) => AnyBuilder::$kind($call),)*
            #[allow(unreachable_patterns)]
            other => other,
        }
    };
}

/// The builder call of a step, in the macro (`@apply`) and as tokens
/// (`@tokens`), by the shape of its payload.
macro_rules! call {
    (@apply none() $x:ident $p:ident) => { { let _ = $p; $x } };
    (@apply flag($m:ident) $x:ident $p:ident) => { { let _ = $p; $x.$m() } };
    (@apply text($m:ident) $x:ident $p:ident) => {
        match $p { Payload::Text(t) => $x.$m(t.as_str()), _ => $x }
    };
    (@apply number($m:ident) $x:ident $p:ident) => {
        match $p { Payload::Number(n) => $x.$m(n.text.as_str()), _ => $x }
    };
    (@apply prob($m:ident, $given:ident) $x:ident $p:ident) => {
        match $p {
            Payload::Prob(None, n) => $x.$m(n.text.as_str()),
            Payload::Prob(Some(c), n) => $x.$given(c.as_str(), n.text.as_str()),
            _ => $x,
        }
    };
    (@apply dist($m:ident, $given:ident) $x:ident $p:ident) => {
        match $p {
            Payload::Dist(None, d) => $x.$m(d.model()),
            Payload::Dist(Some(c), d) => $x.$given(c.as_str(), d.model()),
            _ => $x,
        }
    };
    (@apply param($m:ident) $x:ident $p:ident) => {
        match $p { Payload::Param { name, ty, .. } => $x.$m(name, ty.clone()), _ => $x }
    };
    (@apply execution($m:ident) $x:ident $p:ident) => {
        match $p {
            Payload::Param { name, ty, default } => {
                let v = default.as_ref().map_or(Value::Bool(false), |d| d.0);
                $x.$m(name, ty.clone(), v)
            }
            _ => $x,
        }
    };
    (@apply resource($exclusive:ident, $quantity:ident) $x:ident $p:ident) => {
        match $p {
            Payload::Resource(r, None) => $x.$exclusive(r.as_str()),
            Payload::Resource(r, Some(n)) => $x.$quantity(r.as_str(), n.text.as_str()),
            _ => $x,
        }
    };
    (@apply module($m:ident) $x:ident $p:ident) => {
        match $p { Payload::Module(n, _) => $x.$m(n.as_str()), _ => $x }
    };
    (@apply progress($m:ident) $x:ident $p:ident) => {
        match $p { Payload::Progress(t, n) => $x.$m(t.as_str(), n.text.as_str()), _ => $x }
    };
    (@apply failure($m:ident) $x:ident $p:ident) => {
        match $p { Payload::Failure(f) => $x.$m(f.name.as_str(), |m| failure_mode(m, f)), _ => $x }
    };

    (@tokens none() $p:ident) => { { let _ = $p; TokenStream::new() } };
    (@tokens flag($m:ident) $p:ident) => { { let _ = $p; quote!(.$m()) } };
    (@tokens text($m:ident) $p:ident) => {
        match $p { Payload::Text(t) => quote!(.$m(#t)), _ => TokenStream::new() }
    };
    (@tokens number($m:ident) $p:ident) => {
        match $p {
            Payload::Number(n) => { let t = &n.text; quote!(.$m(#t)) }
            _ => TokenStream::new(),
        }
    };
    (@tokens prob($m:ident, $given:ident) $p:ident) => {
        match $p {
            Payload::Prob(None, n) => { let t = &n.text; quote!(.$m(#t)) }
            Payload::Prob(Some(c), n) => { let t = &n.text; quote!(.$given(#c, #t)) }
            _ => TokenStream::new(),
        }
    };
    (@tokens dist($m:ident, $given:ident) $p:ident) => {
        match $p {
            Payload::Dist(None, d) => { let t = d.tokens(); quote!(.$m(#t)) }
            Payload::Dist(Some(c), d) => { let t = d.tokens(); quote!(.$given(#c, #t)) }
            _ => TokenStream::new(),
        }
    };
    (@tokens param($m:ident) $p:ident) => {
        match $p {
            Payload::Param { name, ty, .. } => { let t = values::ty_tokens(ty); quote!(.$m(#name, #t)) }
            _ => TokenStream::new(),
        }
    };
    (@tokens execution($m:ident) $p:ident) => {
        match $p {
            Payload::Param { name, ty, default } => {
                let t = values::ty_tokens(ty);
                let v = default.as_ref().map_or(quote!(false), |d| d.1.clone());
                quote!(.$m(#name, #t, #v))
            }
            _ => TokenStream::new(),
        }
    };
    (@tokens resource($exclusive:ident, $quantity:ident) $p:ident) => {
        match $p {
            Payload::Resource(r, None) => quote!(.$exclusive(#r)),
            Payload::Resource(r, Some(n)) => { let t = &n.text; quote!(.$quantity(#r, #t)) }
            _ => TokenStream::new(),
        }
    };
    (@tokens module($m:ident) $p:ident) => {
        match $p { Payload::Module(_, t) => quote!(.$m(#t)), _ => TokenStream::new() }
    };
    (@tokens progress($m:ident) $p:ident) => {
        match $p {
            Payload::Progress(c, n) => { let t = &n.text; quote!(.$m(#c, #t)) }
            _ => TokenStream::new(),
        }
    };
    (@tokens failure($m:ident) $p:ident) => {
        match $p {
            Payload::Failure(f) => {
                let (name, calls) = (&f.name, failure_tokens(f));
                quote!(.$m(#name, |m| m #calls))
            }
            _ => TokenStream::new(),
        }
    };
}

/// Declares the table: `key [kinds] once|many parser => shape(builder
/// methods) at "field"[..]` (`[..]`: each step is an entry of a list).
macro_rules! keys {
    ($($key:ident [$($kind:ident),*] $repeat:ident $parse:expr =>
        $shape:ident($($m:ident),*) at $field:literal $([$indexed:tt])?;)*) => {
        /// Every key, in the order the "expected one of" hints list them.
        pub const KEYS: &[Key] = &[$(Key {
            name: stringify!($key),
            kinds: &[$(PlpKind::$kind),*],
            repeat: keys!(@repeat $repeat),
            field: $field,
            indexed: keys!(@indexed $($indexed)?),
            parse: |p, a, k| ($parse)(p, a, k),
            apply: |b, p| on_kinds!(b, [$($kind),*], x => call!(@apply $shape($($m),*) x p)),
            tokens: |p| call!(@tokens $shape($($m),*) p),
        },)*];
    };
    (@repeat once) => { false };
    (@repeat many) => { true };
    (@indexed) => { false };
    (@indexed $t:tt) => { true };
}

keys! {
    name [Achieve, Maintain, Observe, Detect] once Parser::name => none() at "name";
    world [Achieve, Maintain, Observe, Detect] once Parser::world => none() at "world";
    input [Achieve, Maintain, Observe, Detect] many
        |p: &mut Parser, a, k| p.param(a, k, ParameterKind::Input) => param(input) at "parameters"[..];
    output_param [Achieve, Maintain, Observe, Detect] many
        |p: &mut Parser, a, k| p.param(a, k, ParameterKind::Output) => param(output_param) at "parameters"[..];
    execution [Achieve, Maintain, Observe, Detect] many
        |p: &mut Parser, a, k| p.param(a, k, ParameterKind::Execution)
        => execution(execution_param) at "parameters"[..];
    non_observable [Achieve, Maintain, Observe, Detect] many
        |p: &mut Parser, a, k| p.param(a, k, ParameterKind::NonObservable)
        => param(non_observable_param) at "parameters"[..];
    resource [Achieve, Maintain, Observe, Detect] many Parser::resource
        => resource(requires_exclusive, requires_quantity) at "resources"[..];
    precondition [Achieve, Maintain, Observe, Detect] many Parser::conditions
        => text(precondition) at "preconditions"[..];
    concurrency [Achieve, Maintain, Observe, Detect] many Parser::conditions
        => text(concurrency_condition) at "concurrency_conditions"[..];
    parallel [Achieve, Maintain, Observe, Detect] many Parser::modules
        => module(parallel_with) at "concurrent_modules"[..];
    mutex [Achieve, Maintain, Observe, Detect] many Parser::modules
        => module(mutex_with) at "concurrent_modules"[..];
    complete_mutex [Achieve, Maintain, Observe, Detect] once Parser::flag
        => flag(complete_mutex) at "complete_mutex";
    side_effect [Achieve, Maintain, Observe, Detect] many Parser::effects
        => text(side_effect) at "side_effects"[..];
    progress [Achieve, Maintain, Observe, Detect] many Parser::progress
        => progress(progress_measure) at "progress_measures"[..];
    repeat [Achieve, Maintain, Observe, Detect] once Parser::conditions
        => text(repeat_while) at "repeat";
    failure_termination [Achieve, Maintain, Observe, Detect] many Parser::conditions
        => text(failure_termination) at "failure_termination"[..];
    success [Achieve, Maintain] once Parser::prob
        => prob(success, success_given) at "success";
    failure [Achieve, Maintain] many Parser::failure
        => failure(failure_mode_with) at "failure_modes"[..];
    general_failure [Achieve, Maintain] once Parser::prob
        => prob(general_failure, general_failure_given) at "general_failure";
    runtime [Achieve, Maintain, Observe] once Parser::dist
        => dist(runtime, runtime_given) at "runtime_success";
    failure_runtime [Achieve, Maintain, Observe] once Parser::dist
        => dist(failure_runtime, failure_runtime_given) at "runtime_failure";
    goal [Achieve] many Parser::assignments => text(goal) at "goal"[..];
    maintained [Maintain] once Parser::conditions => text(maintained) at "maintained";
    initially_true [Maintain] once Parser::flag => flag(initially_true) at "initially";
    true_after [Maintain] once Parser::dist => dist(true_after, true_after_given) at "initially";
    success_termination [Achieve, Maintain] many Parser::conditions
        => text(success_termination) at "success_termination"[..];
    success_timeout [Maintain] many Parser::number
        => number(success_timeout) at "success_termination"[..];
    failure_timeout [Maintain] many Parser::number
        => number(failure_timeout) at "failure_termination"[..];
    output [Observe] once Parser::output => text(output) at "output";
    ground_truth [Observe] once Parser::ground_truth => text(ground_truth) at "ground_truth";
    failure_to_observe [Observe] once Parser::prob
        => prob(failure_to_observe, failure_to_observe_given) at "failure_to_observe";
    correct [Observe] once Parser::prob => prob(correct, correct_given) at "correct";
    condition [Detect] once Parser::conditions => text(condition) at "condition";
    true_positive [Detect] once Parser::prob
        => prob(true_positive, true_positive_given) at "true_positive";
    false_positive_rate [Detect] once Parser::number
        => number(false_positive_rate) at "false_positive_rate";
    detection_time [Detect] once Parser::dist
        => dist(detection_time, detection_time_given) at "detection_time";
}

/// The item's doc comment: a step of every PLP, from no key.
pub static DOC: Key = Key {
    name: "doc",
    kinds: &[],
    repeat: false,
    field: "doc",
    indexed: false,
    parse: |_, _, _| {},
    apply: |b, p| on_kinds!(b, [Achieve, Maintain, Observe, Detect], x => call!(@apply text(doc) x p)),
    tokens: |p| call!(@tokens text(doc) p),
};

/// The keys of one kind of PLP, in table order.
pub fn of_kind(kind: PlpKind) -> Vec<&'static str> {
    KEYS.iter()
        .filter(|k| k.kinds.contains(&kind))
        .map(|k| k.name)
        .collect()
}

/// The row of a key, of any kind.
pub fn find(name: &str) -> Option<&'static Key> {
    KEYS.iter().find(|k| k.name == name)
}

/// A failure mode's own builder calls.
fn failure_mode(
    mut m: plp_core::builder::FailureModeBuilder,
    f: &FailureMode,
) -> plp_core::builder::FailureModeBuilder {
    for (when, n) in &f.cases {
        m = match when {
            Some(c) => m.probability_given(c.as_str(), n.text.as_str()),
            None => m.probability(n.text.as_str()),
        };
    }
    for e in &f.effects {
        m = m.effect(e.as_str());
    }
    if !f.doc.is_empty() {
        m = m.doc(f.doc.as_str());
    }
    m
}

/// The tokens of [`failure_mode`]'s calls.
fn failure_tokens(f: &FailureMode) -> TokenStream {
    let cs = f.cases.iter().map(|(w, n)| {
        let n = &n.text;
        match w {
            Some(c) => quote!(.probability_given(#c, #n)),
            None => quote!(.probability(#n)),
        }
    });
    let effects = &f.effects;
    let doc = (!f.doc.is_empty()).then(|| {
        let d = &f.doc;
        quote!(.doc(#d))
    });
    quote!(#(#cs)* #(.effect(#effects))* #doc)
}

/// Builds the PLP with the `plp-core` builder, as the generated code will:
/// each step's row applies its call.
pub fn build(kind: PlpKind, name: &str, steps: &[Step]) -> (Plp, Diagnostics) {
    let b = match kind {
        PlpKind::Achieve => AnyBuilder::Achieve(Plp::achieve(name)),
        PlpKind::Maintain => AnyBuilder::Maintain(Plp::maintain(name)),
        PlpKind::Observe => AnyBuilder::Observe(Plp::observe(name)),
        PlpKind::Detect => AnyBuilder::Detect(Plp::detect(name)),
    };
    match steps.iter().fold(b, |b, s| (s.key.apply)(b, &s.payload)) {
        AnyBuilder::Achieve(b) => b.into_plp(),
        AnyBuilder::Maintain(b) => b.into_plp(),
        AnyBuilder::Observe(b) => b.into_plp(),
        AnyBuilder::Detect(b) => b.into_plp(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_key_is_declared_once_for_some_kind() {
        for (i, k) in KEYS.iter().enumerate() {
            assert!(!k.kinds.is_empty(), "`{}` applies to no kind", k.name);
            assert!(
                KEYS[i + 1..].iter().all(|o| o.name != k.name),
                "`{}` is declared twice",
                k.name
            );
        }
    }

    #[test]
    fn the_keys_of_a_kind_keep_their_order() {
        let detect = of_kind(PlpKind::Detect);
        let tail = &detect[detect.len() - 4..];
        assert_eq!(
            tail,
            [
                "condition",
                "true_positive",
                "false_positive_rate",
                "detection_time"
            ]
        );
        assert_eq!(detect[0], "name");
    }

    #[test]
    fn a_step_becomes_its_rows_builder_call() {
        let key = find("success").expect("`success` is a key");
        let n = Num {
            text: "0.9".into(),
            value: 0.9,
            span: proc_macro2::Span::call_site(),
        };
        let plain = Step {
            key,
            payload: Payload::Prob(None, n.clone()),
        };
        assert_eq!(
            plain.tokens().to_string(),
            quote!(.success("0.9")).to_string()
        );
        let given = Step {
            key,
            payload: Payload::Prob(Some("busy".into()), n),
        };
        assert_eq!(
            given.tokens().to_string(),
            quote!(.success_given("busy", "0.9")).to_string()
        );
    }
}
