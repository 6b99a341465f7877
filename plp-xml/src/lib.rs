//! Readers for the original PLP tool's XML formats.

#![forbid(unsafe_code)]
