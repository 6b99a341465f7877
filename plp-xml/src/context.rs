//! The reading context of one file: its name, the model path being read, and
//! the diagnostics collected so far.
//!
//! Every diagnostic of this crate names the file, the line and column, and the
//! XML element concerned (in the message, as `<element>`, and as the last
//! field of its [`ModelPath`]), and carries a hint.

use plp_core::diagnostic::{Code, Diagnostic, Diagnostics, ModelPath};

use crate::xml::{Element, Pos, location};

/// Collects the diagnostics of one file.
#[derive(Debug, Clone)]
pub(crate) struct Ctx {
    /// The file name, as given.
    pub file: String,
    /// The model element being read (a PLP, a graph, the system).
    pub path: ModelPath,
    /// Everything found so far.
    pub diags: Diagnostics,
}

impl Ctx {
    pub fn new(file: &str, path: ModelPath) -> Ctx {
        Ctx {
            file: file.to_string(),
            path,
            diags: Diagnostics::new(),
        }
    }

    /// A diagnostic located at `pos` of element `element`.
    pub fn diag(
        &self,
        error: bool,
        code: Code,
        pos: Pos,
        element: &str,
        message: impl Into<String>,
        help: impl Into<String>,
    ) -> Diagnostic {
        let message = message.into();
        let d = if error {
            Diagnostic::error(code, message)
        } else {
            Diagnostic::warning(code, message)
        };
        d.at(self.path.clone().field(element.to_string()))
            .in_file(location(&self.file, pos))
            .with_help(help)
    }

    /// Records an error at an element.
    pub fn error(
        &mut self,
        code: Code,
        el: &Element,
        message: impl Into<String>,
        help: impl Into<String>,
    ) {
        let d = self.diag(true, code, el.pos, el.name, message, help);
        self.diags.push(d);
    }

    /// Records an error at a position inside an element.
    pub fn error_at(
        &mut self,
        code: Code,
        pos: Pos,
        element: &str,
        message: impl Into<String>,
        help: impl Into<String>,
    ) {
        let d = self.diag(true, code, pos, element, message, help);
        self.diags.push(d);
    }

    /// Records a warning at an element.
    pub fn warn(
        &mut self,
        code: Code,
        el: &Element,
        message: impl Into<String>,
        help: impl Into<String>,
    ) {
        let d = self.diag(false, code, el.pos, el.name, message, help);
        self.diags.push(d);
    }

    /// Records a warning at a position inside an element.
    pub fn warn_at(
        &mut self,
        code: Code,
        pos: Pos,
        element: &str,
        message: impl Into<String>,
        help: impl Into<String>,
    ) {
        let d = self.diag(false, code, pos, element, message, help);
        self.diags.push(d);
    }

    /// The value of a required attribute; reports it missing otherwise.
    pub fn required_attr<'e>(&mut self, el: &'e Element, name: &str) -> Option<&'e str> {
        let v = el.attr(name);
        if v.is_none() {
            self.error(
                Code::MissingAttribute,
                el,
                format!("`<{}>` lacks the required attribute `{name}`", el.name),
                format!("write `<{} {name}=\"…\">`", el.name),
            );
        }
        v
    }

    /// Where an attribute is, or the element when it is absent.
    pub fn attr_pos(el: &Element, name: &str) -> Pos {
        el.attr_entry(name).map_or(el.pos, |a| a.pos)
    }

    /// Reports a value that is not one of `allowed`, with a did-you-mean.
    pub fn bad_keyword(&mut self, el: &Element, attr: &str, value: &str, allowed: &[&str]) {
        let help = match plp_core::suggest::suggest(value, allowed.iter().copied()) {
            Some(s) => format!("did you mean `{s}`? allowed: {}", allowed.join(", ")),
            None => format!("allowed: {}", allowed.join(", ")),
        };
        self.error_at(
            Code::InvalidAttribute,
            Ctx::attr_pos(el, attr),
            el.name,
            format!("`{attr}=\"{value}\"` in `<{}>` is not allowed", el.name),
            help,
        );
    }

    /// Whether an error was recorded since `mark` (a length of `diags`).
    pub fn errors_since(&self, mark: usize) -> bool {
        self.diags
            .0
            .get(mark..)
            .is_some_and(|d| d.iter().any(Diagnostic::is_error))
    }

    /// The current number of diagnostics, to compare with [`Ctx::errors_since`].
    pub fn mark(&self) -> usize {
        self.diags.len()
    }
}
