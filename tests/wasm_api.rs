//! Tests of the wasm-bindgen API in `epike::wasm`.
//!
//! Compiled only for wasm32; run with `cargo test --target
//! wasm32-unknown-unknown` (the runner in `.cargo/config.toml`,
//! `wasm-bindgen-test-runner`, runs them headless in Node). There is no
//! `wasm_bindgen_test_configure!(run_in_browser)`, so Node is used.
#![cfg(target_arch = "wasm32")]

use wasm_bindgen_test::*;

#[wasm_bindgen_test]
fn version_is_the_crate_version() {
    let v = epike::wasm::version();
    assert!(!v.is_empty());
    assert_eq!(v, env!("CARGO_PKG_VERSION"));
}
