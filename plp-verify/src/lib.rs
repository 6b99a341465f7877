//! What a PLP system does: the engines over the PTA network.

#![forbid(unsafe_code)]
