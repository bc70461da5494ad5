//! The `epike` command-line tool.
fn main() {}
