//! The UPPAAL bridge: writes a PTA network ([`plp_core::ir::Network`]) as an
//! UPPAAL XML model with its queries, and checks UPPAAL files structurally.
//!
//! - [`write_network`] streams the document to any [`std::io::Write`];
//!   [`write_file`] writes a file atomically (for build scripts). Options
//!   ([`WriteOptions`]): a readable layout for UPPAAL's editor, comments naming
//!   the model element behind each automaton and location, and **shared
//!   templates** — automata identical up to the globals they use become one
//!   parameterised `<template>` instantiated once per automaton.
//! - [`check_document`] / [`check_file`] check any UPPAAL file for what
//!   libutap silently loses or rejects: element order, ids, refs, label kinds,
//!   one-line queries, and the UPPAAL-SMC rules (broadcast channels, rates).
//!
//! ```
//! use plp_core::ir::*;
//! use plp_uppaal::{QueryText, WriteOptions, check_document, write_network};
//!
//! let mut net = Network::new();
//! let t = net.add_clock("t");
//! let p = net.add_automaton("P", Origin::Plp { name: "P".into() });
//! net.set_clock_owner(t, p);
//! let a = net.automaton_mut(p).expect("just added");
//! let w = a.add_location(Location::normal("work").with_invariant(Expr::clock(t).le(Expr::int(5))));
//! let d = a.add_location(Location::normal("done").with_origin(LocationOrigin::role("done")));
//! a.set_initial(w);
//! a.add_edge(Edge::new(w, d).with_guard(Expr::clock(t).ge(Expr::int(2))));
//!
//! let mut xml = Vec::new();
//! write_network(&net, &[QueryText::new("Pr[<=10](<> P.done)")], &WriteOptions::default(), &mut xml)?;
//! let xml = String::from_utf8(xml)?;
//! assert!(xml.contains("<label kind=\"guard\" x=\"104\" y=\"-21\">t &gt;= 2</label>"));
//! assert!(check_document(&xml).is_empty());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

#![forbid(unsafe_code)]

mod check;
mod layout;
mod share;
mod write;
mod xml;

pub use check::{
    CheckOptions, SmcRules, check_document, check_document_with, check_file, check_reader,
};
pub use write::{DOCTYPE, QueryText, WriteError, WriteOptions, write_file, write_network};
