//! What a PLP system does: the engines over the PTA network.

#![forbid(unsafe_code)]

pub mod estimate;
mod model;
pub mod rng;
pub mod special;
pub mod sprt;
pub mod predicate;
pub mod sim;
