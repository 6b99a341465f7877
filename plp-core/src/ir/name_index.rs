//! The network's index of global names.
//!
//! A large network declares hundreds of thousands of globals. The index
//! keeps no copy of their names: its entries are [`GlobalName`]s, hashed and
//! compared through the names stored in the declaration tables, so a global
//! costs one 8-byte entry here instead of a second `String`. As before, the
//! first item of a name wins when a name is declared twice (validation
//! reports the duplicate).
//!
//! Many items are indexed at once by [`NameIndex::insert_batch`]: their
//! names are hashed in parallel and entered in the order of the table's
//! buckets, which walks the table once instead of jumping about it.

use hashbrown::HashTable;
use rayon::prelude::*;

use super::{Automaton, ChannelDecl, ClockDecl, ConstDecl, GlobalName, VarDecl};
use crate::hash::{bucket_order, hash_str as hash};

/// The declaration tables the index points into.
#[derive(Clone, Copy)]
pub(super) struct Tables<'a> {
    pub vars: &'a [VarDecl],
    pub consts: &'a [ConstDecl],
    pub clocks: &'a [ClockDecl],
    pub channels: &'a [ChannelDecl],
    pub automata: &'a [Automaton],
}

/// A view of the tables (a free function, so that callers can borrow the
/// tables and the index separately).
pub(super) fn tables<'a>(
    vars: &'a [VarDecl],
    consts: &'a [ConstDecl],
    clocks: &'a [ClockDecl],
    channels: &'a [ChannelDecl],
    automata: &'a [Automaton],
) -> Tables<'a> {
    Tables {
        vars,
        consts,
        clocks,
        channels,
        automata,
    }
}

impl Tables<'_> {
    /// The name of an item; empty for an id the tables do not hold (the
    /// index only holds ids of items already in the tables).
    fn name_of(&self, g: GlobalName) -> &str {
        let name = match g {
            GlobalName::Var(v) => self.vars.get(v.index()).map(VarDecl::name),
            GlobalName::Const(c) => self.consts.get(c.index()).map(ConstDecl::name),
            GlobalName::Clock(c) => self.clocks.get(c.index()).map(ClockDecl::name),
            GlobalName::Channel(c) => self.channels.get(c.index()).map(ChannelDecl::name),
            GlobalName::Automaton(a) => self.automata.get(a.index()).map(Automaton::name),
        };
        name.unwrap_or("")
    }
}

/// Global name → item.
#[derive(Debug, Clone, Default)]
pub(super) struct NameIndex {
    table: HashTable<GlobalName>,
}

impl NameIndex {
    /// The item named `name`.
    pub fn get(&self, tables: Tables<'_>, name: &str) -> Option<GlobalName> {
        self.table
            .find(hash(name), |&g| tables.name_of(g) == name)
            .copied()
    }

    /// Indexes `g`, which must already be in `tables`, unless its name is
    /// taken.
    pub fn insert(&mut self, tables: Tables<'_>, g: GlobalName) {
        let name = tables.name_of(g);
        let h = hash(name);
        if self.table.find(h, |&e| tables.name_of(e) == name).is_none() {
            self.table.insert_unique(h, g, |&e| hash(tables.name_of(e)));
        }
    }

    /// Indexes the items of `batch`, which must already be in `tables`, as
    /// [`NameIndex::insert`] would one after the other: an item whose name
    /// is taken (also by an earlier item of the batch) is left out.
    pub fn insert_batch(&mut self, tables: Tables<'_>, batch: &[GlobalName]) {
        self.reserve(tables, batch.len());
        if batch.len() < 512 {
            for &g in batch {
                self.insert(tables, g);
            }
            return;
        }
        // Items of one name are next to each other, in batch order.
        let order = bucket_order(
            batch.par_iter().map(|&g| hash(tables.name_of(g))),
            self.table.capacity(),
        );
        // The item's own name is read only when an entry's control bits
        // match (rarely): the items come in bucket order, not table order,
        // and reading every name would be two cache misses per item.
        for (h, k) in order {
            let g = batch[k];
            if let hashbrown::hash_table::Entry::Vacant(v) = self.table.entry(
                h,
                |&e| tables.name_of(e) == tables.name_of(g),
                |&e| hash(tables.name_of(e)),
            ) {
                v.insert(g);
            }
        }
    }

    /// How many distinct names the index holds.
    pub fn len(&self) -> usize {
        self.table.len()
    }

    /// Makes room for `n` more names.
    pub fn reserve(&mut self, tables: Tables<'_>, n: usize) {
        self.table.reserve(n, |&e| hash(tables.name_of(e)));
    }
}

#[cfg(test)]
mod tests {
    use crate::ir::{GlobalName, Network, Origin};

    #[test]
    fn names_resolve_through_growth_and_the_first_declaration_wins() {
        let mut net = Network::new();
        let vars: Vec<_> = (0..5000)
            .map(|i| net.add_bool(format!("v{i}"), false))
            .collect();
        let again = net.add_bool("v17", true);
        let chan = net.add_channel("v17_go");
        let aut = net.add_automaton("v17", Origin::Other("test".into()));
        assert_eq!(net.lookup("v17"), Some(GlobalName::Var(vars[17])));
        assert_ne!(net.lookup("v17"), Some(GlobalName::Var(again)));
        assert_eq!(net.lookup("v17_go"), Some(GlobalName::Channel(chan)));
        assert_eq!(net.lookup("v4999"), Some(GlobalName::Var(vars[4999])));
        assert_eq!(net.lookup("v5000"), None);
        assert_eq!(net.lookup(""), None);
        assert!(net.automaton(aut).is_some());
        // The index is rebuilt on deserialisation, with the same answers.
        let back: Network = serde_json::from_str(&serde_json::to_string(&net).expect("serialise"))
            .expect("deserialise");
        assert_eq!(back, net);
        for name in ["v0", "v17", "v17_go", "v4999"] {
            assert_eq!(back.lookup(name), net.lookup(name), "{name}");
        }
    }

    #[test]
    fn a_batch_is_indexed_as_one_by_one_and_the_first_name_wins() {
        use crate::ir::{ChannelDecl, ClockDecl, VarDecl, VarKind};
        let decl = |n: String| VarDecl::new(n, VarKind::Bool { init: false });
        let mut one = Network::new();
        let mut batch = Network::new();
        for net in [&mut one, &mut batch] {
            net.add_bool("v3", true);
        }
        // Duplicates inside the batch and with the network, across tables.
        let names: Vec<String> = (0..3000)
            .map(|i| format!("v{}", if i % 1000 == 999 { 5 } else { i }))
            .collect();
        for n in &names {
            one.add_var(decl(n.clone()));
        }
        one.add_clock("v7");
        one.add_clock("t");
        one.add_channel("v9");
        one.add_channel("c");
        batch.extend_globals(
            names.iter().cloned().map(decl).collect(),
            vec![ClockDecl::new("v7"), ClockDecl::new("t")],
            vec![ChannelDecl::new("v9", None), ChannelDecl::new("c", None)],
        );
        assert_eq!(one, batch);
        assert_eq!(one.distinct_names(), batch.distinct_names());
        for n in names
            .iter()
            .map(String::as_str)
            .chain(["v3", "v5", "v7", "t", "v9", "c", "x"])
        {
            assert_eq!(one.lookup(n), batch.lookup(n), "{n}");
        }
        assert_eq!(
            batch.lookup("v3"),
            Some(GlobalName::Var(crate::ir::VarId(0)))
        );
        assert_eq!(
            batch.lookup("v5"),
            Some(GlobalName::Var(crate::ir::VarId(6)))
        );
    }
}
