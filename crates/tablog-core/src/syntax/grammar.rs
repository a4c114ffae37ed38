//! The lalrpop-generated parser (from `grammar/tablog.lalrpop`, built into `OUT_DIR`).
#![allow(clippy::all, unused_parens, dead_code, unused_imports)]
include!(concat!(env!("OUT_DIR"), "/tablog.rs"));
