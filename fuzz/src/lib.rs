//! Shared parts of epike's fuzz targets (`fuzz/README.md`): the fixed models
//! and languages the targets start from, and the structure-aware case
//! generator. Only the public API of the `epike` library is used.

pub mod case_gen;
pub mod fixtures;
