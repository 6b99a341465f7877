//! The network of probabilistic timed automata (placeholder until the IR lands).
