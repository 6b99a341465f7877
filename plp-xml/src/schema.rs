//! Checks of an element's children against the schema: unknown elements,
//! duplicates, missing required elements, and order.
//!
//! A [`Slot`] list describes an `xs:sequence`: each child name with its rank
//! (alternatives of an `xs:choice` share a rank) and how often it may occur.
//! The readers then look children up by name, so content in the wrong order
//! is still read: the original tool's DOM loader did not care about order, so
//! existing files in another order keep working, with a
//! [`Code::ElementOrder`] warning. Unknown elements (typos such as
//! `<preconditons>`) are errors with a did-you-mean, since their content would
//! otherwise be lost.

use plp_core::diagnostic::Code;

use crate::context::Ctx;
use crate::xml::Element;

/// How often a child may occur.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Occurs {
    /// Exactly once.
    Required,
    /// At most once.
    Optional,
    /// Any number of times.
    Many,
}

/// One child of a sequence.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Slot {
    pub name: &'static str,
    pub rank: u8,
    pub occurs: Occurs,
}

/// Shorthand for a [`Slot`].
pub(crate) const fn slot(name: &'static str, rank: u8, occurs: Occurs) -> Slot {
    Slot { name, rank, occurs }
}

/// Checks `el`'s children against `slots`; returns `false` when an error was reported.
pub(crate) fn check_sequence(cx: &mut Ctx, el: &Element, slots: &[Slot]) -> bool {
    let mark = cx.mark();
    let mut counts = vec![0usize; slots.len()];
    let mut last_rank: Option<(u8, &str)> = None;
    for child in el.children {
        let Some(i) = slots.iter().position(|s| s.name == child.name) else {
            unknown(cx, el, child, slots.iter().map(|s| s.name));
            continue;
        };
        counts[i] += 1;
        let s = slots[i];
        if counts[i] == 2 && s.occurs != Occurs::Many {
            cx.error(
                Code::DuplicateElement,
                child,
                format!(
                    "`<{}>` appears more than once in `<{}>`",
                    child.name, el.name
                ),
                "keep one of them; the schema allows it once",
            );
        }
        if let Some((rank, prev)) = last_rank
            && s.rank < rank
        {
            cx.warn(
                Code::ElementOrder,
                child,
                format!(
                    "`<{}>` should come before `<{prev}>` in `<{}>`",
                    child.name, el.name
                ),
                "the schema fixes the order of these elements; it is read anyway",
            );
        }
        if last_rank.is_none_or(|(r, _)| s.rank >= r) {
            last_rank = Some((s.rank, s.name));
        }
    }
    for (i, s) in slots.iter().enumerate() {
        if s.occurs == Occurs::Required && counts[i] == 0 {
            cx.error(
                Code::MissingElement,
                el,
                format!("`<{}>` lacks the required element `<{}>`", el.name, s.name),
                format!("add `<{}>` (see the schema for its content)", s.name),
            );
        }
    }
    !cx.errors_since(mark)
}

/// Checks that every child of `el` is one of `allowed` (any order, any number).
pub(crate) fn check_allowed(cx: &mut Ctx, el: &Element, allowed: &[&str]) -> bool {
    let mark = cx.mark();
    for child in el.children {
        if !allowed.contains(&child.name) {
            unknown(cx, el, child, allowed.iter().copied());
        }
    }
    !cx.errors_since(mark)
}

/// Reports that `el` should have no children.
pub(crate) fn check_empty(cx: &mut Ctx, el: &Element) -> bool {
    check_allowed(cx, el, &[])
}

fn unknown<'a>(
    cx: &mut Ctx,
    parent: &Element,
    child: &Element,
    allowed: impl Iterator<Item = &'a str>,
) {
    let allowed: Vec<&str> = allowed.collect();
    let help = if allowed.is_empty() {
        format!("`<{}>` has no child elements", parent.name)
    } else {
        match plp_core::suggest::suggest(child.name, allowed.iter().copied()) {
            Some(s) => format!("did you mean `<{s}>`?"),
            None => format!("allowed here: {}", allowed.join(", ")),
        }
    };
    cx.error(
        Code::UnknownElement,
        child,
        format!("unknown element `<{}>` in `<{}>`", child.name, parent.name),
        help,
    );
}
