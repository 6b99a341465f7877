//! The UPPAAL bridge: writes a PTA network as an UPPAAL XML model.

#![forbid(unsafe_code)]
