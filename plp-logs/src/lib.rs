//! `plp-logs`: what a robot *did*.
//!
//! A robot (or the simulator, `plp simulate --log`) writes one [`Event`] per
//! record — a PLP started, a PLP ended with an outcome, a variable changed —
//! in JSON Lines, CSV or MCAP (the format of ROS 2 bags). This crate reads
//! those logs ([`read`]), pairs starts and ends into runs ([`runs`]), learns
//! PLP numbers from the runs with exact intervals and fitted runtime
//! distributions ([`learn`], [`fit`], [`ks`], [`interval`]), writes the
//! learned PLPs back as Rust or XML ([`emit`]), and checks runs against a
//! system as they happen ([`monitor`]).
//!
//! The record format is documented in `docs/guide.md` (Logs) and on [`Event`].

#![forbid(unsafe_code)]

pub mod emit;
pub mod event;
pub mod fit;
pub mod interval;
pub mod ks;
pub mod learn;
pub mod monitor;
pub mod read;
pub mod runs;
pub mod write;

pub use event::{Event, EventKind, LoggedOutcome, Value};
