//! Procedural macros of `plp` (re-exported by the facade).

#![forbid(unsafe_code)]
