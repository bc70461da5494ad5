//! WebAssembly bindings for the browser page and for Node.
//!
//! This is the only module that names `wasm-bindgen`; it is compiled only for
//! `target_arch = "wasm32"`. Everything here is a thin wrapper: the logic
//! lives in the rest of the crate and is tested natively.
//!
//! Build the page bundle with `./build.sh web` (runs
//! `wasm-bindgen --target web --out-dir web/pkg ...`); test these bindings
//! with `cargo test --target wasm32-unknown-unknown` (runs in Node).

use wasm_bindgen::prelude::*;

/// Runs once when the module is instantiated: routes Rust panics to
/// `console.error` with their message instead of a bare `unreachable`.
#[wasm_bindgen(start)]
fn start() {
    console_error_panic_hook::set_once();
}

/// The crate version (`CARGO_PKG_VERSION`), e.g. `"0.1.0"`.
#[wasm_bindgen]
pub fn version() -> String {
    env!("CARGO_PKG_VERSION").to_string()
}
