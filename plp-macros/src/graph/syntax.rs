//! The grammar of `control_graph!` bodies as `syn::parse::Parse` impls:
//! nodes (`[attrs] kind name { … }`) and their statements (`run …;`,
//! `then n;`, `if c => n;`, `0.5 => n;`, `start n;`, `on_failure -> n;`,
//! `join all;`, `wait t;`, `update x = v;`). Parsing is syntax only; what a
//! statement means, and whether the node's kind has it, is decided where
//! the statements are lowered (the parent module).

use proc_macro2::{Span, TokenStream, TokenTree};
use syn::parse::{Parse, ParseStream};
use syn::{Expr, Ident, Token};

/// The statement words of node bodies.
pub mod kw {
    syn::custom_keyword!(join);
    syn::custom_keyword!(all);
    syn::custom_keyword!(any);
    syn::custom_keyword!(wait);
    syn::custom_keyword!(update);
    syn::custom_keyword!(run);
    syn::custom_keyword!(then);
    syn::custom_keyword!(on_failure);
    syn::custom_keyword!(start);
    syn::custom_keyword!(retry);
    syn::custom_keyword!(end);
}

/// `[attrs] kind name { statements }`, with the statements still as tokens
/// (each node's body is parsed on its own, so that its mistakes do not stop
/// the other nodes).
pub struct NodeDecl {
    pub attrs: Vec<syn::Attribute>,
    pub kind: Ident,
    pub name: Ident,
    pub body: TokenStream,
}

impl Parse for NodeDecl {
    fn parse(input: ParseStream) -> syn::Result<NodeDecl> {
        let attrs = input.call(syn::Attribute::parse_outer)?;
        let kind: Ident = input.parse().map_err(|e| {
            syn::Error::new(
                e.span(),
                "expected a node: `launcher name { … }`, `conditional`, `probabilistic` or `concurrent`",
            )
        })?;
        let name: Ident = input
            .parse()
            .map_err(|_| syn::Error::new(kind.span(), "expected `<kind> <name> { … }`"))?;
        let body;
        let no_body = || {
            syn::Error::new(
                name.span(),
                format!("expected `{{ … }}` after the node name `{name}`"),
            )
        };
        if !input.peek(syn::token::Brace) {
            return Err(no_body());
        }
        syn::braced!(body in input);
        Ok(NodeDecl {
            attrs,
            kind,
            name,
            body: body.parse()?,
        })
    }
}

/// Where an edge goes: a node, or `end` (`None`).
pub struct Target(pub Option<Ident>);

impl Target {
    /// Parses a target; `at` spans the error (the statement's first word).
    fn parse_at(input: ParseStream, at: Span) -> syn::Result<Target> {
        let error = || syn::Error::new(at, TARGET_USAGE);
        if input.peek(kw::end) {
            input.parse::<kw::end>()?;
            return Ok(Target(None));
        }
        input
            .parse::<Ident>()
            .map(|i| Target(Some(i)))
            .map_err(|_| error())
    }
}

/// What a target is.
const TARGET_USAGE: &str = "expected the name of the next node (or `end`)";

/// `x = 1, y = 2`: the assignments of an `update`, up to the statement's end.
pub struct Updates(pub Vec<Expr>);

impl Parse for Updates {
    fn parse(input: ParseStream) -> syn::Result<Updates> {
        let mut out = Vec::new();
        while !input.is_empty() && !input.peek(Token![;]) {
            out.push(input.parse()?);
            if !input.peek(Token![,]) {
                break;
            }
            input.parse::<Token![,]>()?;
        }
        Ok(Updates(out))
    }
}

/// `update …` if it comes next.
fn updates(input: ParseStream) -> syn::Result<Vec<Expr>> {
    if input.peek(kw::update) {
        input.parse::<kw::update>()?;
        return Ok(input.parse::<Updates>()?.0);
    }
    Ok(Vec::new())
}

/// `on_failure -> node` or `on_failure(failure) -> node`.
pub struct Edge {
    pub failure: Option<Ident>,
    pub target: Ident,
}

impl Parse for Edge {
    fn parse(input: ParseStream) -> syn::Result<Edge> {
        let key: kw::on_failure = input.parse()?;
        let usage = || {
            syn::Error::new(
                key.span,
                "write `on_failure -> node` (any failure) or `on_failure(failure) -> node` (one failure, e.g. a failure mode)",
            )
        };
        let rest = |input: ParseStream| -> syn::Result<(Option<Ident>, Ident)> {
            let failure = if input.peek(syn::token::Paren) {
                let c;
                syn::parenthesized!(c in input);
                let f: Ident = c.parse()?;
                if !c.is_empty() {
                    return Err(c.error("expected `)`"));
                }
                Some(f)
            } else {
                None
            };
            input.parse::<Token![->]>()?;
            Ok((failure, input.parse()?))
        };
        let (failure, target) = rest(input).map_err(|_| usage())?;
        Ok(Edge { failure, target })
    }
}

/// `retry(n)` or `retry(n, wait = w)`, its arguments unchecked.
pub struct Retry {
    /// The parentheses' span.
    pub span: Span,
    pub args: Vec<Expr>,
}

impl Parse for Retry {
    fn parse(input: ParseStream) -> syn::Result<Retry> {
        let key: kw::retry = input.parse()?;
        if !input.peek(syn::token::Paren) {
            return Err(syn::Error::new(key.span, RETRY_USAGE));
        }
        let c;
        let p = syn::parenthesized!(c in input);
        let args = syn::punctuated::Punctuated::<Expr, Token![,]>::parse_terminated(&c)?;
        Ok(Retry {
            span: p.span.join(),
            args: args.into_iter().collect(),
        })
    }
}

/// How `retry` is written.
pub const RETRY_USAGE: &str =
    "write `retry(n)` or `retry(n, wait = seconds)`, with n the number of attempts after the first";

/// A clause of a run, after the PLP and its bindings.
pub enum Clause {
    /// `wait t`.
    Wait(Expr),
    Retry(Retry),
    OnFailure(Edge),
    /// `update …`, to the end of the statement.
    Update(Vec<Expr>),
}

/// `wait <number>`; `at` spans the error.
fn wait_value(input: ParseStream, at: Span) -> syn::Result<Expr> {
    input
        .parse()
        .map_err(|_| syn::Error::new(at, "expected a number of time units after `wait`"))
}

impl Parse for Clause {
    fn parse(input: ParseStream) -> syn::Result<Clause> {
        let look = input.lookahead1();
        if look.peek(kw::wait) {
            let w: kw::wait = input.parse()?;
            Ok(Clause::Wait(wait_value(input, w.span)?))
        } else if look.peek(kw::retry) {
            input.parse().map(Clause::Retry)
        } else if look.peek(kw::on_failure) {
            input.parse().map(Clause::OnFailure)
        } else if look.peek(kw::update) {
            updates(input).map(Clause::Update)
        } else {
            Err(look.error())
        }
    }
}

/// `run plp(param = value, …) [clauses]`.
pub struct RunStmt {
    pub path: syn::Path,
    /// The bindings as written, `None` without parentheses.
    pub bindings: Option<Vec<Expr>>,
    pub clauses: Vec<Clause>,
}

impl Parse for RunStmt {
    fn parse(input: ParseStream) -> syn::Result<RunStmt> {
        input.parse::<kw::run>()?;
        let path: syn::Path = input.parse()?;
        let bindings = if input.peek(syn::token::Paren) {
            let c;
            syn::parenthesized!(c in input);
            let list = syn::punctuated::Punctuated::<Expr, Token![,]>::parse_terminated(&c)?;
            Some(list.into_iter().collect())
        } else {
            None
        };
        let mut clauses = Vec::new();
        while !input.is_empty() && !input.peek(Token![;]) {
            clauses.push(input.parse()?);
        }
        Ok(RunStmt {
            path,
            bindings,
            clauses,
        })
    }
}

/// A branch: `if cond => node [update …]` or `p => node [update …]`.
pub struct Branch {
    /// The condition or the probability.
    pub on: Expr,
    pub target: Target,
    pub updates: Vec<Expr>,
}

impl Branch {
    /// Parses the rest of a branch after its `if`, if any; `at` is the
    /// statement's first token, `usage` the message for a missing `=>`.
    fn parse_at(input: ParseStream, at: Span, usage: &str) -> syn::Result<Branch> {
        let on = Expr::parse_without_eager_brace(input)?;
        if !input.peek(Token![=>]) {
            return Err(syn::Error::new(at, usage));
        }
        input.parse::<Token![=>]>()?;
        let target = Target::parse_at(input, at)?;
        Ok(Branch {
            on,
            target,
            updates: updates(input)?,
        })
    }
}

/// One statement of a node body.
pub enum Stmt {
    Join(plp_core::model::Join),
    Wait(Expr),
    Update(Vec<Expr>),
    Run(RunStmt),
    Then(Target),
    OnFailure(Edge),
    Start(Ident),
    If(Branch),
    /// A probabilistic branch.
    Weighted(Branch),
}

impl Parse for Stmt {
    fn parse(input: ParseStream) -> syn::Result<Stmt> {
        let at = input.span();
        if input.peek(kw::join) {
            input.parse::<kw::join>()?;
            let usage = || syn::Error::new(at, "write `join all;` or `join any;`");
            let join = if input.peek(kw::all) {
                input.parse::<kw::all>()?;
                plp_core::model::Join::All
            } else if input.peek(kw::any) {
                input.parse::<kw::any>()?;
                plp_core::model::Join::Any
            } else {
                return Err(usage());
            };
            if !end_of_statement(input) {
                return Err(usage());
            }
            Ok(Stmt::Join(join))
        } else if input.peek(kw::wait) {
            input.parse::<kw::wait>()?;
            Ok(Stmt::Wait(wait_value(input, at)?))
        } else if input.peek(kw::update) {
            updates(input).map(Stmt::Update)
        } else if input.peek(kw::run) {
            input.parse().map(Stmt::Run)
        } else if input.peek(kw::then) {
            input.parse::<kw::then>()?;
            let t = Target::parse_at(input, at)?;
            if !end_of_statement(input) {
                return Err(syn::Error::new(at, TARGET_USAGE));
            }
            Ok(Stmt::Then(t))
        } else if input.peek(kw::on_failure) {
            input.parse().map(Stmt::OnFailure)
        } else if input.peek(kw::start) {
            input.parse::<kw::start>()?;
            let usage = || syn::Error::new(at, "write `start node_name;`");
            let t: Ident = input.parse().map_err(|_| usage())?;
            if !end_of_statement(input) {
                return Err(usage());
            }
            Ok(Stmt::Start(t))
        } else if input.peek(Token![if]) {
            input.parse::<Token![if]>()?;
            Branch::parse_at(input, at, "write `if condition => next_node;`").map(Stmt::If)
        } else {
            Branch::parse_at(input, at, "write `probability => next_node;`").map(Stmt::Weighted)
        }
    }
}

/// Whether the statement ends here (at its `;` or the end of the body).
fn end_of_statement(input: ParseStream) -> bool {
    input.is_empty() || input.peek(Token![;])
}

/// The first word of the statement ahead, if it starts with one.
pub fn first_word(input: ParseStream) -> Option<Ident> {
    let fork = input.fork();
    syn::ext::IdentExt::parse_any(&fork).ok()
}

/// Skips to just after the next `;` (after a statement with an error).
pub fn skip_statement(input: ParseStream) -> syn::Result<()> {
    input.step(|cursor| {
        let mut rest = *cursor;
        while let Some((tt, next)) = rest.token_tree() {
            rest = next;
            if matches!(&tt, TokenTree::Punct(p) if p.as_char() == ';') {
                break;
            }
        }
        Ok(((), rest))
    })
}

/// Reads the `;` after a statement: an error if something else follows.
pub fn semicolon(input: ParseStream) -> syn::Result<()> {
    if input.is_empty() {
        return Ok(());
    }
    input.parse::<Token![;]>().map(|_| ())
}
