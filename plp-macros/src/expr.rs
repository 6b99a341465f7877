//! Rust expressions in attributes → the model's expression text.
//!
//! Conditions (`robot_location == doorway && !door_open`), assignments
//! (`door_open = true`) and conditional effects (`if battery < 10.0 { low = true }`)
//! are written as Rust and printed in the model's C-like syntax, which
//! `plp-core` parses (at expansion time, to validate; and again at run time,
//! by the builder the generated code calls). Only the subset both languages
//! share is accepted; anything else is a spanned error naming the construct.

use proc_macro2::Span;
use syn::spanned::Spanned;
use syn::{BinOp, Expr, Lit, UnOp};

use crate::diag::Ctxt;

/// A number written in an attribute: its exact text and its span.
#[derive(Clone)]
pub struct Num {
    /// Decimal text, as `plp-core` parses it (`0.95`, `-3`).
    pub text: String,
    /// The value as a float (for distributions).
    pub value: f64,
    /// Where it was written.
    pub span: Span,
}

impl Num {
    /// The number as an `f64` literal token.
    pub fn f64_lit(&self) -> proc_macro2::Literal {
        let mut l = proc_macro2::Literal::f64_unsuffixed(self.value);
        l.set_span(self.span);
        l
    }
}

/// Reads a numeric literal, possibly negated.
pub fn num(e: &Expr, errors: &mut Ctxt) -> Option<Num> {
    match e {
        Expr::Lit(l) => match &l.lit {
            Lit::Int(i) => {
                let text = i.base10_digits().to_string();
                let value = text.parse().ok()?;
                Some(Num {
                    text,
                    value,
                    span: e.span(),
                })
            }
            Lit::Float(f) => {
                let text = f.base10_digits().to_string();
                let value = text.parse().ok()?;
                Some(Num {
                    text,
                    value,
                    span: e.span(),
                })
            }
            _ => {
                errors.at(e.span(), "expected a number");
                None
            }
        },
        Expr::Unary(u) if matches!(u.op, UnOp::Neg(_)) => {
            let n = num(&u.expr, errors)?;
            Some(Num {
                text: format!("-{}", n.text),
                value: -n.value,
                span: e.span(),
            })
        }
        Expr::Paren(p) => num(&p.expr, errors),
        Expr::Group(g) => num(&g.expr, errors),
        _ => {
            errors.at(e.span(), "expected a number literal (like `0.9` or `3`)");
            None
        }
    }
}

/// Prints a condition or value.
pub fn text(e: &Expr, errors: &mut Ctxt) -> Option<String> {
    let mut out = String::new();
    let before = errors.len();
    print(e, &mut out, errors);
    (errors.len() == before).then_some(out)
}

/// Prints an assignment `x = e` (several may be separated by `,` in the key).
pub fn assignment(e: &Expr, errors: &mut Ctxt) -> Option<String> {
    match e {
        Expr::Assign(a) => {
            let target = single_ident(&a.left);
            let Some(target) = target else {
                errors.at(
                    a.left.span(),
                    "the target of an assignment must be a variable name",
                );
                return None;
            };
            let value = text(&a.right, errors)?;
            Some(format!("{target} = {value}"))
        }
        _ => {
            errors.at(
                e.span(),
                "expected an assignment `variable = value` (use `==` only in conditions)",
            );
            None
        }
    }
}

/// Prints an effect: an assignment, or `if cond { assignments }`.
pub fn effect(e: &Expr, errors: &mut Ctxt) -> Option<String> {
    match e {
        Expr::If(i) => {
            if let Some((_, els)) = &i.else_branch {
                errors.at(els.span(), "conditional effects have no `else`; add a second `if` with the negated condition");
                return None;
            }
            let cond = text(&i.cond, errors)?;
            let mut inner = Vec::new();
            for stmt in &i.then_branch.stmts {
                match stmt {
                    syn::Stmt::Expr(e, _) => inner.push(effect(e, errors)?),
                    other => {
                        errors.at(other.span(), "expected an assignment");
                        return None;
                    }
                }
            }
            Some(format!("if ({cond}) {{ {} }}", inner.join("; ")))
        }
        _ => assignment(e, errors),
    }
}

/// `name = value`: the name and the value; else an error, `usage` when it
/// is no assignment and "expected a {what} name" when its left side is no
/// name.
pub fn named<'e>(
    e: &'e Expr,
    usage: &str,
    what: &str,
    errors: &mut Ctxt,
) -> Option<(syn::Ident, &'e Expr)> {
    let Expr::Assign(asg) = e else {
        errors.at(e.span(), usage);
        return None;
    };
    let Some(id) = single_ident(&asg.left).cloned() else {
        errors.at(asg.left.span(), format!("expected a {what} name"));
        return None;
    };
    Some((id, &asg.right))
}

/// The identifier of a one-segment path expression.
pub fn single_ident(e: &Expr) -> Option<&syn::Ident> {
    match e {
        Expr::Path(p) if p.qself.is_none() && p.path.segments.len() == 1 && p.attrs.is_empty() => {
            let s = &p.path.segments[0];
            s.arguments.is_none().then_some(&s.ident)
        }
        Expr::Group(g) => single_ident(&g.expr),
        _ => None,
    }
}

fn binop(op: &BinOp) -> Option<&'static str> {
    Some(match op {
        BinOp::Add(_) => "+",
        BinOp::Sub(_) => "-",
        BinOp::Mul(_) => "*",
        BinOp::Div(_) => "/",
        BinOp::Rem(_) => "%",
        BinOp::And(_) => "&&",
        BinOp::Or(_) => "||",
        BinOp::Eq(_) => "==",
        BinOp::Ne(_) => "!=",
        BinOp::Lt(_) => "<",
        BinOp::Le(_) => "<=",
        BinOp::Gt(_) => ">",
        BinOp::Ge(_) => ">=",
        _ => return None,
    })
}

fn print(e: &Expr, out: &mut String, errors: &mut Ctxt) {
    match e {
        Expr::Lit(l) => match &l.lit {
            Lit::Bool(b) => out.push_str(if b.value { "true" } else { "false" }),
            Lit::Int(i) => out.push_str(i.base10_digits()),
            Lit::Float(f) => out.push_str(f.base10_digits()),
            _ => errors.at(e.span(), "only numbers and `true`/`false` can appear in a condition"),
        },
        Expr::Path(_) => match single_ident(e) {
            Some(i) => out.push_str(&i.to_string()),
            None => errors.at(
                e.span(),
                "a name in a condition must be a variable, constant or parameter of the world (one identifier)",
            ),
        },
        // A PLP's outcome: `grasp.succeeded`, `grasp.failed_slip`.
        Expr::Field(f) => match (single_ident(&f.base), &f.member) {
            (Some(plp), syn::Member::Named(outcome)) => {
                out.push_str(&format!("{plp}.{outcome}"));
            }
            _ => errors.at(
                e.span(),
                "only a PLP's outcome can be read with `.` in a condition (`grasp.succeeded`, `grasp.failed_slip`)",
            ),
        },
        Expr::Paren(p) => {
            out.push('(');
            print(&p.expr, out, errors);
            out.push(')');
        }
        Expr::Group(g) => print(&g.expr, out, errors),
        Expr::Unary(u) => {
            match u.op {
                UnOp::Not(_) => out.push('!'),
                UnOp::Neg(_) => out.push('-'),
                _ => {
                    errors.at(u.op.span(), "this operator has no meaning in a condition");
                    return;
                }
            }
            let atomic = matches!(
                &*u.expr,
                Expr::Lit(_) | Expr::Path(_) | Expr::Paren(_) | Expr::Field(_)
            );
            if !atomic {
                out.push('(');
            }
            print(&u.expr, out, errors);
            if !atomic {
                out.push(')');
            }
        }
        Expr::Binary(b) => {
            let Some(op) = binop(&b.op) else {
                errors.at(b.op.span(), "this operator has no meaning in a condition (use + - * / %, comparisons, && || !)");
                return;
            };
            operand(&b.left, out, errors);
            out.push(' ');
            out.push_str(op);
            out.push(' ');
            operand(&b.right, out, errors);
        }
        Expr::Assign(a) => errors.at(
            a.eq_token.span(),
            "`=` assigns; a condition compares with `==`",
        ),
        Expr::Call(_) | Expr::MethodCall(_) => errors.at(
            e.span(),
            "function calls cannot appear in a condition; the model has variables, constants, parameters and operators",
        ),
        _ => errors.at(e.span(), "this Rust construct cannot appear in a model condition"),
    }
}

fn operand(e: &Expr, out: &mut String, errors: &mut Ctxt) {
    if matches!(e, Expr::Binary(_)) {
        out.push('(');
        print(e, out, errors);
        out.push(')');
    } else {
        print(e, out, errors);
    }
}

/// The names an expression, assignment or effect reads and writes (its
/// one-identifier paths), each once, in order of appearance: what
/// `system!` checks against its world for items that name no world.
#[derive(Default, Clone)]
pub struct Access {
    /// Names read.
    pub reads: Vec<String>,
    /// Names assigned.
    pub writes: Vec<String>,
}

impl Access {
    fn add(list: &mut Vec<String>, name: String) {
        if !list.contains(&name) {
            list.push(name);
        }
    }

    /// Records what `e` reads and writes.
    pub fn of(&mut self, e: &Expr) {
        match e {
            Expr::Assign(a) => {
                if let Some(t) = single_ident(&a.left) {
                    Access::add(&mut self.writes, t.to_string());
                }
                self.of(&a.right);
            }
            Expr::If(i) => {
                self.of(&i.cond);
                self.block(&i.then_branch);
            }
            Expr::Block(b) => self.block(&b.block),
            Expr::Path(_) => {
                if let Some(i) = single_ident(e) {
                    Access::add(&mut self.reads, i.to_string());
                }
            }
            Expr::Paren(p) => self.of(&p.expr),
            Expr::Group(g) => self.of(&g.expr),
            Expr::Unary(u) => self.of(&u.expr),
            Expr::Binary(b) => {
                self.of(&b.left);
                self.of(&b.right);
            }
            _ => {}
        }
    }

    fn block(&mut self, b: &syn::Block) {
        for s in &b.stmts {
            if let syn::Stmt::Expr(e, _) = s {
                self.of(e);
            }
        }
    }

    /// Adds what `other` reads and writes.
    pub fn merge(&mut self, other: Access) {
        for r in other.reads {
            Access::add(&mut self.reads, r);
        }
        for w in other.writes {
            Access::add(&mut self.writes, w);
        }
    }

    /// Forgets the names in `names` (parameters in scope).
    pub fn without(mut self, names: &[String]) -> Access {
        self.reads.retain(|r| !names.contains(r));
        self.writes.retain(|w| !names.contains(w));
        self
    }
}

/// Replaces each PLP outcome an expression reads (`grasp.failed_slip`) by
/// a boolean of no particular value (for the world's type check, which
/// knows no PLPs), and gives them: the PLP and the outcome, for the check
/// that the PLP has that outcome.
pub fn take_outcomes(e: &mut Expr, found: &mut Vec<(syn::Ident, syn::Ident)>) {
    match e {
        Expr::Field(f) => {
            if let (Some(plp), syn::Member::Named(outcome)) = (single_ident(&f.base), &f.member) {
                found.push((plp.clone(), outcome.clone()));
                let span = outcome.span();
                *e = syn::parse_quote_spanned!(span=> ::plp::__private::any::<bool>());
            }
        }
        Expr::Paren(p) => take_outcomes(&mut p.expr, found),
        Expr::Group(x) => take_outcomes(&mut x.expr, found),
        Expr::Unary(u) => take_outcomes(&mut u.expr, found),
        Expr::Binary(b) => {
            take_outcomes(&mut b.left, found);
            take_outcomes(&mut b.right, found);
        }
        _ => {}
    }
}
