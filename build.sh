#!/usr/bin/env bash
# build.sh — build and test pipeline for epike (Epistemic Pike).
#
#   ./build.sh setup         install what is missing (wasm target, rustfmt,
#                            clippy, wasm-bindgen-cli pinned to Cargo.lock,
#                            cargo-fuzz pinned in this file, npm ci in web/,
#                            Debian's chromium)
#   ./build.sh test          setup + fmt, clippy (native and wasm32), the
#                            page's unit tests (Node), native tests, wasm32
#                            release build, wasm32 tests (Node), web
#                            bundle (wasm-opt), npm package checks (Node),
#                            browser tests (headless Chromium; one on a
#                            dist folder), fuzz smoke (each fuzz target for
#                            a few seconds)
#   ./build.sh web           build the page: web/pkg (wasm-bindgen --target
#                            web), web/vendor (Graphviz), web/domains (copy)
#   ./build.sh dist [DIR]    the page as a deployable static folder (default
#                            dist/): web/ without node_modules and package
#                            files, the wasm shrunk by wasm-opt, .gz and .br
#                            copies beside the files (docs/embedding.md)
#   ./build.sh package [DIR] the npm package (default target/npm-package/):
#                            web/pkg, npm/ (README, package.json, types),
#                            the worker wrapper, domains/, the licences
#   ./build.sh browser-test  only the browser tests (after ./build.sh web);
#                            screenshots in target/screenshots/
#   ./build.sh web-unit-test only the page's unit tests (tests/web/, Node)
#   ./build.sh serve [PORT]  web + serve web/ on http://127.0.0.1:PORT/
#   ./build.sh bench [ARGS]  cargo run --release -- bench [ARGS]
#   ./build.sh fuzz [SECONDS [TARGET...]]
#                            build the fuzz targets of fuzz/ and run each (or
#                            the TARGETs named) for SECONDS (default 60) on
#                            fuzz/corpus/<target>, seeded from domains/;
#                            figures per target at the end (fuzz/README.md)
#   ./build.sh help          this text
#
# CI runs `bash .ci/run`, which is `./build.sh test`, on a fresh clone and
# possibly a fresh machine: everything the pipeline needs is installed here.
set -euo pipefail

CALLER_PWD="$(pwd)"  # a relative DIR argument (./build.sh dist DIR) is relative to this
cd "$(dirname "${BASH_SOURCE[0]}")"
ROOT="$(pwd)"
export PATH="${CARGO_HOME:-$HOME/.cargo}/bin:$PATH"

WASM_TARGET=wasm32-unknown-unknown
TARGET_DIR="${CARGO_TARGET_DIR:-$ROOT/target}"
WASM_RELEASE="$TARGET_DIR/$WASM_TARGET/release/epike.wasm"
WEB="$ROOT/web"
WEB_PKG="$WEB/pkg"
CHROMIUM=/usr/bin/chromium
SCREENSHOTS="$TARGET_DIR/screenshots"

# ---------------------------------------------------------------- helpers --

banner() {
    printf '\n\033[1m==== [build.sh] %s ====\033[0m\n' "$*"
}

info() { printf '[build.sh] %s\n' "$*"; }
warn() { printf '[build.sh] WARNING: %s\n' "$*" >&2; }
die()  { printf '[build.sh] ERROR: %s\n' "$*" >&2; exit 1; }

# ------------------------------------------------------------------ setup --

# Version of the `wasm-bindgen` crate this build uses. The CLI must match it
# exactly. Read from Cargo.lock; fall back to the `=X` pin in Cargo.toml when
# no lockfile can be generated (e.g. the crate does not resolve yet).
wasm_bindgen_version() {
    if [[ ! -f Cargo.lock ]]; then
        info "Cargo.lock missing: cargo generate-lockfile" >&2
        cargo generate-lockfile >&2 || warn "cargo generate-lockfile failed"
    fi
    local v=""
    if [[ -f Cargo.lock ]]; then
        v="$(awk '
            /^\[\[package\]\]/ { inpkg = 0 }
            /^name = "wasm-bindgen"$/ { inpkg = 1; next }
            inpkg && /^version = / { gsub(/^version = "|"$/, ""); print; exit }
        ' Cargo.lock)"
    fi
    if [[ -z "$v" ]]; then
        v="$(sed -n 's/^wasm-bindgen *= *"=\([0-9][0-9.]*\)".*/\1/p' Cargo.toml | head -n1)"
        [[ -n "$v" ]] && warn "wasm-bindgen not in Cargo.lock; using the pin in Cargo.toml ($v)" >&2
    fi
    [[ -n "$v" ]] || die "cannot determine the wasm-bindgen version (Cargo.lock / Cargo.toml)"
    printf '%s\n' "$v"
}

installed_cli_version() {  # $1 = binary name; prints its version or nothing
    command -v "$1" >/dev/null 2>&1 || return 0
    "$1" --version 2>/dev/null | awk '{ print $2; exit }'
}

# Another `cargo install wasm-bindgen-cli` may be running on this machine
# (e.g. started by hand in the background): wait for it instead of racing it.
wait_for_other_cli_install() {
    local waited=0
    while pgrep -f 'cargo install wasm-bindgen-cli' >/dev/null 2>&1; do
        if (( waited == 0 )); then
            info "another 'cargo install wasm-bindgen-cli' is running; waiting for it"
        fi
        sleep 5
        waited=$((waited + 5))
        if (( waited >= 1800 )); then
            warn "still running after ${waited}s; going on without it"
            break
        fi
    done
}

setup_rust() {
    if ! command -v rustup >/dev/null 2>&1; then
        die "rustup not found on PATH; install a Rust toolchain first"
    fi
    if ! rustup target list --installed | grep -qx "$WASM_TARGET"; then
        info "rustup target add $WASM_TARGET"
        rustup target add "$WASM_TARGET"
    fi
    local installed comp
    installed="$(rustup component list --installed)"
    for comp in rustfmt clippy; do
        if ! grep -q "^$comp" <<<"$installed"; then
            info "rustup component add $comp"
            rustup component add "$comp"
        fi
    done
}

# apt-get install, running `apt-get update` first only when the package is
# unknown to apt's lists, and once more if the install fails (stale lists).
apt_install() {
    [[ "$(id -u)" == 0 ]] && command -v apt-get >/dev/null 2>&1 || return 1
    export DEBIAN_FRONTEND=noninteractive
    local pkg
    for pkg in "$@"; do
        if ! apt-cache show "$pkg" >/dev/null 2>&1; then
            info "apt-get update (apt does not know $pkg)"
            apt-get update -qq
            break
        fi
    done
    apt-get install -y -qq --no-install-recommends "$@" && return 0
    info "apt-get install failed; apt-get update and retry"
    apt-get update -qq && apt-get install -y -qq --no-install-recommends "$@"
}

setup_node() {
    # wasm-bindgen-test-runner runs the wasm32 tests in Node; npm installs
    # the page's packages (web/package-lock.json).
    if ! command -v node >/dev/null 2>&1; then
        info "node not found: apt-get install nodejs"
        apt_install nodejs || die "node not found (needed by wasm-bindgen-test-runner); install Node.js"
    fi
    if ! command -v npm >/dev/null 2>&1; then
        info "npm not found: apt-get install npm"
        apt_install npm || die "npm not found (needed for web/package-lock.json); install npm"
    fi
}

# web/node_modules from web/package-lock.json with `npm ci`, when it is
# missing or was installed from another lockfile (a stamp records which).
setup_web_packages() {
    local stamp="$WEB/node_modules/.epike-lock.sha256" want
    want="$(cat "$WEB/package.json" "$WEB/package-lock.json" | sha256sum | cut -d' ' -f1)"
    if [[ -f "$stamp" && "$(cat "$stamp")" == "$want" ]]; then
        return 0
    fi
    info "npm ci in web/ (node_modules missing or stale)"
    local t0=$SECONDS
    (cd "$WEB" && npm ci --no-audit --no-fund) || die "npm ci failed in web/"
    printf '%s\n' "$want" >"$stamp"
    info "npm ci done in $((SECONDS - t0))s"
}

# Debian's Chromium for the browser tests (playwright-core drives it; it
# never downloads a browser of its own).
setup_chromium() {
    [[ -x "$CHROMIUM" ]] && return 0
    info "$CHROMIUM not found: apt-get install chromium"
    local t0=$SECONDS
    apt_install chromium || die "cannot install chromium (need root and apt-get); the browser tests need $CHROMIUM"
    [[ -x "$CHROMIUM" ]] || die "chromium installed but $CHROMIUM is missing"
    info "chromium installed in $((SECONDS - t0))s"
}

setup_wasm_bindgen_cli() {
    local want have have_runner
    want="$(wasm_bindgen_version)"
    have="$(installed_cli_version wasm-bindgen)"
    have_runner="$(installed_cli_version wasm-bindgen-test-runner)"
    if [[ "$have" == "$want" && "$have_runner" == "$want" ]]; then
        return 0
    fi
    wait_for_other_cli_install
    have="$(installed_cli_version wasm-bindgen)"
    have_runner="$(installed_cli_version wasm-bindgen-test-runner)"
    if [[ "$have" == "$want" && "$have_runner" == "$want" ]]; then
        return 0
    fi
    info "wasm-bindgen-cli: have '${have:-none}', need '$want' (this compiles for a few minutes)"
    if ! cargo install wasm-bindgen-cli --version "$want" --locked; then
        # The registry may lack a version pinned by the CLI's own lockfile
        # (seen: webpki-roots 1.0.11). Resolve its dependencies afresh; the
        # CLI itself stays at exactly $want.
        warn "'cargo install --locked' failed; retrying without --locked"
        cargo install wasm-bindgen-cli --version "$want"
    fi
    have="$(installed_cli_version wasm-bindgen)"
    [[ "$have" == "$want" ]] || die "wasm-bindgen is '$have' after install, expected '$want'"
}

# cargo-fuzz, the `cargo fuzz` subcommand that builds and runs the targets in
# fuzz/ (libFuzzer itself comes with the libfuzzer-sys crate, compiled from
# source with the machine's C++ compiler). Pinned like wasm-bindgen-cli.
CARGO_FUZZ_VERSION=0.13.2

setup_cargo_fuzz() {
    local have
    have="$(installed_cli_version cargo-fuzz)"
    [[ "$have" == "$CARGO_FUZZ_VERSION" ]] && return 0
    info "cargo-fuzz: have '${have:-none}', need '$CARGO_FUZZ_VERSION' (this compiles for a few minutes)"
    if ! cargo install cargo-fuzz --version "$CARGO_FUZZ_VERSION" --locked; then
        warn "'cargo install --locked' failed; retrying without --locked"
        cargo install cargo-fuzz --version "$CARGO_FUZZ_VERSION"
    fi
    have="$(installed_cli_version cargo-fuzz)"
    [[ "$have" == "$CARGO_FUZZ_VERSION" ]] || die "cargo-fuzz is '$have' after install, expected '$CARGO_FUZZ_VERSION'"
}

# What the fuzz steps need besides cargo-fuzz: a C++ compiler for libFuzzer,
# python3 for the seed corpus (fuzz/seed_corpus.py).
setup_fuzz_tools() {
    if ! command -v c++ >/dev/null 2>&1; then
        info "c++ not found: apt-get install g++"
        apt_install g++ || die "no C++ compiler (libfuzzer-sys builds libFuzzer with it); install g++"
    fi
    if ! command -v python3 >/dev/null 2>&1; then
        info "python3 not found: apt-get install python3"
        apt_install python3 || die "python3 not found (fuzz/seed_corpus.py); install python3"
    fi
    setup_cargo_fuzz
}

cmd_setup() {
    banner "setup"
    local t0=$SECONDS
    setup_rust
    setup_node
    setup_wasm_bindgen_cli
    setup_web_packages
    # `web` and `serve` need neither a browser nor the fuzz tools: only setup
    # and test install them.
    if [[ "${1:-}" != "--for-web" ]]; then
        setup_chromium
        setup_fuzz_tools
    fi
    info "toolchain: $(rustc --version); $(wasm-bindgen --version); node $(node --version); npm $(npm --version)"
    if command -v cargo-fuzz >/dev/null 2>&1; then info "fuzzer: $(cargo fuzz --version)"; fi
    if [[ -x "$CHROMIUM" ]]; then info "browser: $("$CHROMIUM" --version 2>/dev/null)"; fi
    info "setup done in $((SECONDS - t0))s"
}

# ---------------------------------------------------------------- web --

# Builds the page into web/ (served as is by any static file server):
#   web/pkg      the wasm bundle (wasm-bindgen --target web), loaded by worker.js
#   web/vendor   Graphviz, d3 (hierarchy, zoom) and CodeMirror for the browser, from web/node_modules
#   web/domains  a copy of domains/ (the examples the page fetches), rebuilt
#                every time so it never drifts from the source
# All three are build output (.gitignore). With --wasm-opt (`./build.sh
# test` and `dist`), web/pkg/epike_bg.wasm is then shrunk by wasm-opt (see
# wasm_opt); `./build.sh web` skips that pass, which costs about 35 CPU
# seconds, to keep the edit-and-reload loop short.
web_build() {
    local t0=$SECONDS t opt=0
    [[ "${1:-}" == --wasm-opt ]] && opt=1
    cargo build --lib --target "$WASM_TARGET" --release || return
    [[ -f "$WASM_RELEASE" ]] || die "missing $WASM_RELEASE"
    info "cargo build (wasm32 release): $((SECONDS - t0))s"
    t=$SECONDS
    wasm-bindgen --target web --out-dir "$WEB_PKG" "$WASM_RELEASE" || return
    info "wasm-bindgen: $((SECONDS - t))s"
    if (( opt )); then
        wasm_opt "$WEB_PKG/epike_bg.wasm" || return
    fi
    t=$SECONDS
    web_vendor || return
    web_domains || return
    info "vendor + domains copy: $((SECONDS - t))s"
    local wasm="$WEB_PKG/epike_bg.wasm"
    info "web bundle: $(stat -c %s "$wasm") bytes ($(gzip -9c "$wasm" | wc -c) gzipped) web/pkg/epike_bg.wasm; web built in $((SECONDS - t0))s"
}

# wasm-opt from npm `binaryen` (pinned in web/package.json; Debian's older
# binaryen produces modules that fail to load). -O2, the level meant for
# speed: -Oz saves only 2% more (docs/embedding.md, "Sizes"), and -O2 gives
# the same run records at the speed of the unoptimised core. The feature flags are those rustc enables by
# default on wasm32-unknown-unknown; wasm-opt refuses a module that uses a
# feature not listed, so a new default fails here, loudly. wasm-opt also
# drops the name section (function names in a trap's stack trace; a Rust
# panic's message still reaches the console through the panic hook).
WASM_OPT="$WEB/node_modules/.bin/wasm-opt"
WASM_OPT_ARGS=(-O2 --enable-bulk-memory --enable-nontrapping-float-to-int --enable-sign-ext
    --enable-mutable-globals --enable-reference-types --enable-multivalue)
WASM_OPT_CACHE="$TARGET_DIR/wasm-opt"

# Optimise the wasm file $1 in place. The result is kept in target/wasm-opt/
# under the hash of the input, the options and wasm-opt's version, so the
# same input (e.g. `./build.sh dist` after `./build.sh test`) costs a copy.
wasm_opt() {
    local wasm="$1" key cached before t0=$SECONDS
    [[ -x "$WASM_OPT" ]] || die "missing $WASM_OPT: run ./build.sh setup (npm ci in web/ installs binaryen)"
    key="$( { cat "$wasm"; printf '%s\n' "${WASM_OPT_ARGS[@]}"; "$WASM_OPT" --version; } | sha256sum | cut -d' ' -f1)"
    cached="$WASM_OPT_CACHE/$key.wasm"
    before="$(stat -c %s "$wasm")"
    if [[ -f "$cached" ]]; then
        cp "$cached" "$wasm"
        info "wasm-opt: unchanged input, cached result (${cached#"$ROOT/"})"
    else
        mkdir -p "$WASM_OPT_CACHE"
        "$WASM_OPT" "${WASM_OPT_ARGS[@]}" "$wasm" -o "$cached.tmp" || { rm -f "$cached.tmp"; return 1; }
        mv "$cached.tmp" "$cached"
        cp "$cached" "$wasm"
        info "wasm-opt ${WASM_OPT_ARGS[0]}: $((SECONDS - t0))s"
    fi
    info "wasm-opt: $before -> $(stat -c %s "$wasm") bytes ($(gzip -9c "$wasm" | wc -c) gzipped)"
}

# The layout libraries' browser builds (ES modules): Graphviz (its wasm
# inside) for the belief models; d3-hierarchy's tidy tree and d3-zoom's
# pan and zoom for search trees, with the d3 modules d3-zoom imports. Those
# import each other by bare name ('d3-selection'), which a browser cannot
# resolve without an import map (an inline script, which the page's policy
# refuses): the copies import the files next to them instead.
D3_MODULES=(d3-color d3-dispatch d3-drag d3-ease d3-hierarchy d3-interpolate d3-selection d3-timer d3-transition d3-zoom)

# The case editor's CodeMirror 6 (its packages, the @lezer parser and the
# small libraries they import), as PACKAGE:ENTRY (the ES module the package
# exports). Each becomes web/vendor/NAME.mjs, NAME the package name without
# `@` and with `/` as `-` (`@codemirror/state` -> codemirror-state.mjs), and
# its bare imports point at those files.
CM_MODULES=(
    @codemirror/state:dist/index.js @codemirror/view:dist/index.js
    @codemirror/language:dist/index.js @codemirror/lang-json:dist/index.js
    @codemirror/lint:dist/index.js @codemirror/commands:dist/index.js
    @codemirror/streamparser:dist/index.js
    @lezer/common:dist/index.js @lezer/highlight:dist/index.js
    @lezer/lr:dist/index.js @lezer/json:dist/index.js
    @marijn/find-cluster-break:src/index.js
    style-mod:src/style-mod.js w3c-keyname:index.js crelt:index.js
)

# web/vendor/NAME.mjs for a package name (see CM_MODULES).
vendor_name() {
    local n="${1#@}"
    printf '%s.mjs' "${n//\//-}"
}

# The vendored ES modules, for the check after vendoring and browser_tests.
vendored_modules() {
    local m
    for m in "${D3_MODULES[@]}"; do printf '%s.mjs\n' "$m"; done
    for m in "${CM_MODULES[@]}"; do vendor_name "${m%%:*}"; printf '\n'; done
}

web_vendor() {
    local src="$WEB/node_modules/@viz-js/viz" m pkg entry
    [[ -f "$src/dist/viz.js" ]] || die "missing $src/dist/viz.js: run ./build.sh setup (npm ci in web/)"
    mkdir -p "$WEB/vendor"
    cp "$src/dist/viz.js" "$WEB/vendor/viz.js"
    cp "$src/package.json" "$WEB/vendor/viz.package.json"
    for m in "${D3_MODULES[@]}"; do
        src="$WEB/node_modules/$m"
        [[ -f "$src/dist/$m.mjs" ]] || die "missing $src/dist/$m.mjs: run ./build.sh setup (npm ci in web/)"
        sed -E "s#(from|import) '(d3-[a-z]+)'#\\1 './\\2.mjs'#g" "$src/dist/$m.mjs" > "$WEB/vendor/$m.mjs"
        cp "$src/package.json" "$WEB/vendor/$m.package.json"
    done
    # Only import and export lines are rewritten (a comment may say `from "x"`):
    # `from '@scope/name'` -> `from './scope-name.mjs'`, `from 'name'` -> `from './name.mjs'`.
    for m in "${CM_MODULES[@]}"; do
        pkg="${m%%:*}" entry="${m#*:}"
        src="$WEB/node_modules/$pkg"
        [[ -f "$src/$entry" ]] || die "missing $src/$entry: run ./build.sh setup (npm ci in web/)"
        sed -E -e "/^(import|export)[ {*]/ s#(from|import) (['\"])@([a-z0-9-]+)/([a-z0-9-]+)(['\"])#\\1 \\2./\\3-\\4.mjs\\5#g" \
               -e "/^(import|export)[ {*]/ s#(from|import) (['\"])([a-z][a-z0-9-]*)(['\"])#\\1 \\2./\\3.mjs\\4#g" \
            "$src/$entry" > "$WEB/vendor/$(vendor_name "$pkg")"
        cp "$src/package.json" "$WEB/vendor/$(vendor_name "$pkg" | sed 's#\.mjs$##').package.json"
    done
    # style-mod puts CodeMirror's styles in a <style> element when the root is
    # a document, which the page's policy (style-src 'self') refuses; a
    # constructed stylesheet (document.adoptedStyleSheets, filled with
    # insertRule) is not inline markup and is allowed. The copy takes that
    # path for documents too (it already does for shadow roots).
    local sm="$WEB/vendor/style-mod.mjs"
    sed -i -E 's#if \(!root\.head && root\.adoptedStyleSheets && win\.CSSStyleSheet\)#if (root.adoptedStyleSheets \&\& win.CSSStyleSheet) /* epike: adopted sheets for documents too (CSP) */#' "$sm"
    grep -q "epike: adopted sheets for documents too" "$sm" || die "web/vendor/style-mod.mjs: the adoptedStyleSheets patch no longer applies (style-mod changed); the page's CSP would block CodeMirror's <style>"
    # Every import of every vendored module: no bare name left, and each
    # relative one names a vendored file.
    local bare dep
    while read -r m; do
        bare="$(grep -E "^(import|export)[ {*]" "$WEB/vendor/$m" | grep -Eo "(from|import) ['\"][^'\"./][^'\"]*['\"]" | head -n1)"
        [[ -z "$bare" ]] || die "web/vendor/$m still imports by a bare name: $bare"
        while read -r dep; do
            [[ -f "$WEB/vendor/$dep" ]] || die "web/vendor/$m imports ./$dep, which is not vendored: add its package to D3_MODULES or CM_MODULES"
        done < <(grep -E "^(import|export)[ {*]" "$WEB/vendor/$m" | grep -Eo "(from|import) ['\"]\./[^'\"]+['\"]" | sed -E "s#^(from|import) ['\"]\./##; s#['\"]\$##" | sort -u)
    done < <(vendored_modules)
}

web_domains() {
    [[ -d "$ROOT/domains" ]] || die "missing domains/"
    rm -rf "$WEB/domains"
    cp -R "$ROOT/domains" "$WEB/domains"
}

# The browser tests (tests/browser/*.test.mjs, node's test runner): serve
# web/ on loopback, drive Debian's Chromium with playwright-core, save
# screenshots to target/screenshots/.
browser_tests() {
    local f missing=() vendored
    mapfile -t vendored < <(vendored_modules)
    for f in pkg/epike.js pkg/epike_bg.wasm vendor/viz.js "${vendored[@]/#/vendor/}" domains/index.json domains/models/index.json; do
        [[ -e "$WEB/$f" ]] || missing+=("web/$f")
    done
    (( ${#missing[@]} == 0 )) || die "not built: ${missing[*]}; run ./build.sh web first"
    [[ -d "$WEB/node_modules/playwright-core" ]] || die "web/node_modules lacks playwright-core: run ./build.sh setup"
    [[ -x "$CHROMIUM" ]] || die "$CHROMIUM missing: run ./build.sh setup"
    mkdir -p "$SCREENSHOTS"
    # tests/browser/dist.test.mjs serves a dist folder under a sub-path, and
    # the npm package's page examples: both assembled here from web/ as it
    # is, so that they test the page just built.
    local dist="$TARGET_DIR/dist-under-test" package="$TARGET_DIR/npm-package-under-test"
    dist_build "$dist" || return
    package_build "$package" || return
    EPIKE_DIST="$dist" EPIKE_PACKAGE="$package" EPIKE_SCREENSHOTS="$SCREENSHOTS" node --test --test-reporter=spec "$ROOT/tests/browser/"
    info "screenshots: $(find "$SCREENSHOTS" -name '*.png' | wc -l) in ${SCREENSHOTS#"$ROOT/"}/"
}

# The page's pure modules (web/lib, the worker protocol, sanitizeSvg, the
# batch tallies) under node's test runner: tests/web/*.test.mjs, no browser
# and no build needed.
web_unit_tests() {
    node --test --test-reporter=spec "$ROOT/tests/web/"
}

cmd_web() {
    cmd_setup --for-web
    banner "web: web/pkg (wasm-bindgen --target web), web/vendor, web/domains"
    web_build
}

cmd_browser_test() {
    banner "browser tests (headless Chromium)"
    local t0=$SECONDS
    browser_tests
    info "browser tests done in $((SECONDS - t0))s"
}

cmd_serve() {
    local port="${1:-8000}"
    [[ "$port" =~ ^[0-9]+$ ]] || die "serve: PORT must be a number, got '$port'"
    cmd_web
    banner "serve"
    info "serving web/ at http://127.0.0.1:$port/  (Ctrl-C to stop)"
    exec python3 -m http.server "$port" --bind 127.0.0.1 --directory "$ROOT/web"
}

# ------------------------------------------------------------------- dist --

# The deployable static folder (docs/embedding.md, "Deploy"): what the page
# needs from web/ after `web_build`, nothing else, plus precompressed copies.
DIST_DEFAULT="$ROOT/dist"
# A file in every folder dist_build writes: it replaces only such folders.
DIST_MARK=".epike-dist"
# What of web/ stays out: the npm files and node_modules (development only),
# web/README.md (notes for the page's developers), the TypeScript
# declarations of web/pkg (no use to a browser).
DIST_EXCLUDE=(node_modules package.json package-lock.json README.md pkg/epike.d.ts pkg/epike_bg.wasm.d.ts)
# What the page cannot start without; checked after the copy.
DIST_REQUIRED=(index.html main.js style.css worker.js pkg/epike.js pkg/epike_bg.wasm vendor/viz.js domains/index.json domains/models/index.json)
# Files that get a .gz and a .br copy beside them: these extensions, at least
# DIST_COMPRESS_MIN bytes (smaller ones gain nothing after the headers).
DIST_COMPRESS_EXT=(html js mjs css json wasm svg txt)
DIST_COMPRESS_MIN=1024

# Brotli (quality 11) of every file named on stdin, to FILE.br, with Node's
# built-in zlib: no tool to install and no network.
BROTLI_JS='
const fs = require("fs"), zlib = require("zlib");
const files = fs.readFileSync(0, "utf8").split("\n").filter(Boolean);
for (const f of files) {
  const data = fs.readFileSync(f);
  const mode = f.endsWith(".wasm") ? zlib.constants.BROTLI_MODE_GENERIC : zlib.constants.BROTLI_MODE_TEXT;
  fs.writeFileSync(f + ".br", zlib.brotliCompressSync(data, { params: {
    [zlib.constants.BROTLI_PARAM_QUALITY]: 11,
    [zlib.constants.BROTLI_PARAM_MODE]: mode,
    [zlib.constants.BROTLI_PARAM_SIZE_HINT]: data.length } }));
}'

# Absolute path of a DIR argument given relative to where build.sh was run.
abs_path() {
    if [[ "$1" == /* ]]; then printf '%s\n' "$1"; else printf '%s\n' "$CALLER_PWD/$1"; fi
}

# Copy the built page from web/ into the folder $1 (default dist/), replacing
# an earlier dist folder there; refuse any other non-empty folder. Needs
# web_build first (checked: DIST_REQUIRED).
dist_build() {
    local dir t0=$SECONDS f ext rel
    dir="$(abs_path "${1:-$DIST_DEFAULT}")"
    dir="${dir%/}"
    [[ -n "$dir" ]] || die "dist: refusing to write to /"
    case "$ROOT/" in "$dir"/*) die "dist: $dir contains the repository; choose a folder of its own" ;; esac
    case "$dir/" in "$WEB"/*|"$ROOT/src/"*|"$ROOT/domains/"*|"$ROOT/docs/"*|"$ROOT/tests/"*) die "dist: $dir is inside a source folder; choose another" ;; esac
    if [[ -e "$dir" && ! -f "$dir/$DIST_MARK" ]] && [[ ! -d "$dir" || -n "$(ls -A "$dir")" ]]; then
        die "dist: $dir exists and was not written by ./build.sh dist (no $DIST_MARK); remove it or choose another folder"
    fi
    for f in "${DIST_REQUIRED[@]}"; do
        [[ -e "$WEB/$f" ]] || die "dist: web/$f missing: build the page first (./build.sh dist does)"
    done
    local tmp="$dir.tmp.$$"
    rm -rf "$tmp"
    mkdir -p "$(dirname "$dir")"
    cp -R "$WEB" "$tmp"
    for f in "${DIST_EXCLUDE[@]}"; do rm -rf "${tmp:?}/$f"; done
    # Dot files (editor and tool leftovers) are no part of the page.
    find "$tmp" -mindepth 1 -name '.*' -exec rm -rf {} +
    [[ ! -e "$tmp/node_modules" ]] || die "dist: node_modules still in $tmp"
    git -C "$ROOT" rev-parse HEAD 2>/dev/null >"$tmp/$DIST_MARK" || printf 'unknown commit\n' >"$tmp/$DIST_MARK"
    local -a squeeze=()
    while IFS= read -r -d '' f; do
        ext="${f##*.}"
        [[ " ${DIST_COMPRESS_EXT[*]} " == *" $ext "* ]] || continue
        (( $(stat -c %s "$f") >= DIST_COMPRESS_MIN )) || continue
        squeeze+=("$f")
    done < <(find "$tmp" -type f -print0 | sort -z)
    for f in "${squeeze[@]}"; do gzip -9 -n -k "$f"; done
    printf '%s\n' "${squeeze[@]}" | node -e "$BROTLI_JS" || die "dist: brotli (node zlib) failed"
    rm -rf "$dir"
    mv "$tmp" "$dir"
    # Figures: the page's own files, their bytes, and what a server sends
    # when every client takes gzip (a .gz where there is one).
    local files=0 bytes=0 gz=0 size
    while IFS= read -r -d '' f; do
        rel="${f#"$dir"/}"
        [[ "$rel" == "$DIST_MARK" || "$rel" == *.gz || "$rel" == *.br ]] && continue
        size="$(stat -c %s "$f")"
        files=$((files + 1))
        bytes=$((bytes + size))
        if [[ -f "$f.gz" ]]; then gz=$((gz + $(stat -c %s "$f.gz"))); else gz=$((gz + size)); fi
    done < <(find "$dir" -type f -print0)
    info "dist: ${dir#"$ROOT/"}/: $files files, $bytes bytes ($gz sent gzipped), plus ${#squeeze[@]} .gz and ${#squeeze[@]} .br copies; $(du -sb "$dir" | cut -f1) bytes in all; built in $((SECONDS - t0))s"
}

cmd_dist() {
    local t0=$SECONDS
    cmd_setup --for-web
    banner "dist: web/ built with wasm-opt, copied to ${1:-dist/}"
    web_build --wasm-opt
    dist_build "$@"
    info "./build.sh dist done in $((SECONDS - t0))s"
}

# ---------------------------------------------------------------- package --

# The npm package (npm/README.md; docs/embedding.md, "Use the package"):
# web/pkg as built (wasm-opt'd by `./build.sh package`), npm/'s README,
# package.json (its version, and its repository once Cargo.toml has one,
# from Cargo.toml) and written types, the page's
# worker wrapper (copied unchanged from web/), the case files, the licences.
PACKAGE_DEFAULT="$TARGET_DIR/npm-package"
PACKAGE_WEB_FILES=(worker.js worker-client.js protocol.js)
PACKAGE_PKG_FILES=(epike.js epike_bg.wasm epike.d.ts epike_bg.wasm.d.ts)

crate_version() {
    sed -n 's/^version *= *"\([^"]*\)".*/\1/p' "$ROOT/Cargo.toml" | head -n1
}

package_build() {
    local dir f version
    dir="$(abs_path "${1:-$PACKAGE_DEFAULT}")"
    dir="${dir%/}"
    case "$ROOT/" in "$dir"/*) die "package: $dir contains the repository; choose a folder of its own" ;; esac
    if [[ -e "$dir" && ! -f "$dir/$DIST_MARK" ]] && [[ ! -d "$dir" || -n "$(ls -A "$dir")" ]]; then
        die "package: $dir exists and was not written by ./build.sh package (no $DIST_MARK); remove it or choose another folder"
    fi
    for f in "${PACKAGE_PKG_FILES[@]}"; do
        [[ -f "$WEB_PKG/$f" ]] || die "package: web/pkg/$f missing: build first (./build.sh package does)"
    done
    version="$(crate_version)"
    [[ -n "$version" ]] || die "package: no version in Cargo.toml"
    rm -rf "$dir"
    mkdir -p "$dir/pkg"
    for f in "${PACKAGE_PKG_FILES[@]}"; do cp "$WEB_PKG/$f" "$dir/pkg/$f"; done
    for f in "${PACKAGE_WEB_FILES[@]}"; do cp "$WEB/$f" "$dir/$f"; done
    cp -R "$ROOT/domains" "$dir/domains"
    cp "$ROOT/npm/README.md" "$ROOT/npm/types.d.ts" "$ROOT/LICENSE-MIT" "$ROOT/LICENSE-APACHE" "$dir/"
    # The version, and the repository when Cargo.toml names one, from Cargo.toml.
    local repository
    repository="$(sed -n 's/^repository *= *"\([^"]*\)".*/\1/p' "$ROOT/Cargo.toml" | head -n1)"
    node -e '
        const fs = require("fs");
        const [src, out, version, repository] = process.argv.slice(1);
        const m = JSON.parse(fs.readFileSync(src, "utf8"));
        m.version = version;
        if (repository) m.repository = { type: "git", url: repository };
        fs.writeFileSync(out, JSON.stringify(m, null, 2) + "\n");
    ' "$ROOT/npm/package.json" "$dir/package.json" "$version" "$repository" \
        || die "package: cannot write $dir/package.json from npm/package.json"
    git -C "$ROOT" rev-parse HEAD 2>/dev/null >"$dir/$DIST_MARK" || printf 'unknown commit\n' >"$dir/$DIST_MARK"
    info "package: ${dir#"$ROOT/"}/ (epike $version): $(find "$dir" -type f ! -name "$DIST_MARK" | wc -l) files, $(du -sb --exclude="$DIST_MARK" "$dir" | cut -f1) bytes; \`npm pack\` there makes the tarball"
}

# The package's checks (tests/web/npm-package.mjs: contents, the README's
# Node example, real replies against types.d.ts) on a package assembled from
# web/ as it is. Not under tests/web/*.test.mjs: it needs the build.
package_tests() {
    local dir="$TARGET_DIR/npm-package-under-test"
    package_build "$dir" || return
    EPIKE_PACKAGE="$dir" node --test --test-reporter=spec "$ROOT/tests/web/npm-package.mjs"
}

cmd_package() {
    cmd_setup --for-web
    banner "package: the npm package in ${1:-target/npm-package/}"
    web_build --wasm-opt
    package_build "$@"
}

# ------------------------------------------------------------------- fuzz --

# The fuzz targets of fuzz/ (cargo-fuzz and libFuzzer; fuzz/README.md), in
# the order they run.
FUZZ_DIR="$ROOT/fuzz"
FUZZ_TARGETS=(formula_roundtrip case_json case_structured model_json action_update)
FUZZ_TARGET_DIR="$TARGET_DIR/fuzz"
FUZZ_LOGS="$TARGET_DIR/fuzz-logs"
# Seconds per target in the fuzz smoke step of `./build.sh test`.
FUZZ_SMOKE_SECONDS=4
# Extra `cargo fuzz build/run` options: none for `./build.sh fuzz` (optimised,
# with debug assertions); the smoke step builds with --dev, unoptimised, which
# takes about half the compile time and is fast enough for a few seconds.
FUZZ_BUILD_ARGS=()

# The sanitizer of the fuzz builds: FUZZ_SANITIZER, default none. Only the
# stable toolchain is on the machine. With `--sanitizer none`, cargo fuzz
# passes only stable rustc flags (SanitizerCoverage through -Cpasses and
# -Cllvm-args, --cfg fuzzing, -Cdebug-assertions): no nightly needed.
# AddressSanitizer (`-Zsanitizer=address`) works on stable 1.95 too with
# RUSTC_BOOTSTRAP=1, set below for any sanitizer but none: the stable std for
# x86_64-unknown-linux-gnu ships the runtime (librustc-stable_rt.asan.a);
# checked here. None is the default because epike is safe Rust, where an
# out-of-bounds index or an overflow already panics under the fuzz build's
# debug assertions, and ASan made the targets 5 to 8 times slower (seed
# corpora, 15 s each: formula_roundtrip 3.4k vs 22.5k exec/s, action_update
# before its JSON pre-check 0.35k vs 1.7k). ASan still checks the SAT
# solver's unsafe code: run
# `FUZZ_SANITIZER=address ./build.sh fuzz` now and then.
FUZZ_SANITIZER="${FUZZ_SANITIZER:-none}"

# cargo fuzz SUBCOMMAND [ARGS...] with fuzz/, the target dir and the sanitizer above.
cargo_fuzz() {
    local sub="$1"
    shift
    local -a env=()
    [[ "$FUZZ_SANITIZER" == none ]] || env=(RUSTC_BOOTSTRAP=1)
    env "${env[@]}" cargo fuzz "$sub" --fuzz-dir "$FUZZ_DIR" --target-dir "$FUZZ_TARGET_DIR" \
        --sanitizer "$FUZZ_SANITIZER" "${FUZZ_BUILD_ARGS[@]}" "$@"
}

fuzz_build() {
    local t0=$SECONDS
    cargo_fuzz build || return
    info "fuzz targets built (sanitizer: $FUZZ_SANITIZER${FUZZ_BUILD_ARGS[*]:+, ${FUZZ_BUILD_ARGS[*]}}) in $((SECONDS - t0))s"
}

# The seed corpus of every target under $1/<target>, from domains/.
fuzz_seed() {
    python3 "$FUZZ_DIR/seed_corpus.py" "$ROOT/domains" "$1"
}

# Run the targets $3... for $1 seconds each on the corpus $2/<target>, one
# after the other; then a table of the figures. Returns 1 if any target
# failed (its input is under fuzz/artifacts/<target>/, its output in the log).
fuzz_run_all() {
    local secs="$1" corpus="$2" t log rc t0 failed=0 execs rate cov status
    shift 2
    local -a rows=()
    mkdir -p "$FUZZ_LOGS"
    for t in "$@"; do
        log="$FUZZ_LOGS/$t.log"
        info "fuzz $t for ${secs}s (corpus ${corpus#"$ROOT/"}/$t, log ${log#"$ROOT/"})"
        t0=$SECONDS
        set +e
        cargo_fuzz run "$t" "$corpus/$t" -- -max_total_time="$secs" -timeout=30 -print_final_stats=1 >"$log" 2>&1
        rc=$?
        set -e
        execs="$(awk '/^stat::number_of_executed_units:/ { print $2 }' "$log")"
        rate="$(awk '/^stat::average_exec_per_sec:/ { print $2 }' "$log")"
        cov="$(sed -n 's/^#[0-9]*[[:space:]]*DONE[[:space:]]*cov: \([0-9]*\).*/\1/p' "$log" | tail -n1)"
        if (( rc == 0 )); then
            status=ok
        else
            status="FAILED (exit $rc)"
            failed=1
            tail -n 60 "$log"
            grep -E '^(SUMMARY|artifact_prefix|Test unit written to)' "$log" || true
        fi
        rows+=("$(printf '%-18s %10s %6ss %9s %6s %7s  %s' "$t" "${execs:-?}" "$((SECONDS - t0))" \
            "${rate:-?}" "${cov:-?}" "$(find "$corpus/$t" -type f | wc -l)" "$status")")
    done
    info "$(printf '%-18s %10s %7s %9s %6s %7s  %s' target execs time 'exec/s' cov corpus status)"
    for t in "${rows[@]}"; do info "$t"; done
    return "$failed"
}

# The smoke step of `./build.sh test`: build the targets and run each for a
# few seconds on a fresh seed corpus, so that they keep building and running.
fuzz_smoke() {
    cargo fmt --check --manifest-path "$FUZZ_DIR/Cargo.toml" || return
    FUZZ_BUILD_ARGS=(--dev)
    fuzz_build || return
    local corpus="$TARGET_DIR/fuzz-smoke"
    rm -rf "$corpus"
    fuzz_seed "$corpus" || return
    fuzz_run_all "$FUZZ_SMOKE_SECONDS" "$corpus" "${FUZZ_TARGETS[@]}"
}

cmd_fuzz() {
    local secs="${1:-60}" t
    [[ "$secs" =~ ^[1-9][0-9]*$ ]] || die "fuzz: SECONDS must be a whole number of seconds, got '$secs'"
    [[ $# -gt 0 ]] && shift
    local -a targets=("$@")
    (( ${#targets[@]} > 0 )) || targets=("${FUZZ_TARGETS[@]}")
    for t in "${targets[@]}"; do
        [[ " ${FUZZ_TARGETS[*]} " == *" $t "* ]] || die "fuzz: unknown target '$t' (targets: ${FUZZ_TARGETS[*]})"
    done
    banner "setup (fuzz tools)"
    setup_fuzz_tools
    banner "fuzz: build (sanitizer: $FUZZ_SANITIZER)"
    fuzz_build
    banner "fuzz: seed corpus from domains/ into fuzz/corpus/"
    fuzz_seed "$FUZZ_DIR/corpus"
    banner "fuzz: ${#targets[@]} target(s), ${secs}s each"
    fuzz_run_all "$secs" "$FUZZ_DIR/corpus" "${targets[@]}"
}

# ------------------------------------------------------------------- test --

# `wasm-pack test --node` runs `cargo test --target wasm32-unknown-unknown`:
# the wasm32 tests of the step "test (wasm32, Node)" and the doc tests,
# cross-compiled, which wasm-bindgen-test-runner reports "ok" whatever they
# assert. It runs the same tests as that step, then, exactly when every doc
# test is ignored on wasm32 (```ignore-wasm32; they run natively). Checked by
# listing them, which compiles none (docs/embedding.md, "wasm-pack").
wasm_doctests_ignored() {
    local all ignored n_all n_ignored
    all="$(cargo test --target "$WASM_TARGET" --doc -- --list)" || return
    ignored="$(cargo test --target "$WASM_TARGET" --doc -- --list --ignored)" || return
    n_all="$(grep -c ': test$' <<<"$all" || true)"
    n_ignored="$(grep -c ': test$' <<<"$ignored" || true)"
    info "doc tests: $n_all, of which ignored on wasm32: $n_ignored"
    if (( n_all != n_ignored )); then
        comm -23 <(grep ': test$' <<<"$all" | sort) <(grep ': test$' <<<"$ignored" | sort) >&2
        die "$((n_all - n_ignored)) doc test(s) above would run under wasm32 (wasm-pack test --node), where a failing one is reported ok: open their code block with \`\`\`ignore-wasm32 (they still run natively)"
    fi
}

# Each step: "name|command". Run in order; the first failure stops the run.
TEST_STEPS=(
    "fmt|cargo fmt --check"
    "clippy (native)|cargo clippy --all-targets --features slow-tests -- -D warnings"
    "clippy (wasm32)|cargo clippy --target $WASM_TARGET --lib -- -D warnings"
    "web unit tests (Node)|web_unit_tests"
    "test (native, quick and slow tiers)|cargo test --features slow-tests"
    "build (wasm32 release)|cargo build --lib --target $WASM_TARGET --release"
    # --tests: lib, bin and integration-test targets, no doc tests. Doc tests
    # cross-compiled to wasm32 are reported "ok" even when they fail (checked
    # with wasm-bindgen-test-runner 0.2.130); they run natively above.
    "test (wasm32, Node)|cargo test --target $WASM_TARGET --tests"
    "doc tests ignored on wasm32|wasm_doctests_ignored"
    "web bundle (wasm-opt)|web_build --wasm-opt"
    "npm package|package_tests"
    "browser tests|browser_tests"
    "fuzz (smoke)|fuzz_smoke"
)

cmd_test() {
    local t_all=$SECONDS
    cmd_setup

    TEST_LOG="$(mktemp -t epike-build.XXXXXX)"
    trap 'rm -f "$TEST_LOG"' EXIT
    local log="$TEST_LOG"

    local n=0 total=${#TEST_STEPS[@]} step name cmd t0 rc
    local -a done_steps=()
    for step in "${TEST_STEPS[@]}"; do
        name="${step%%|*}"
        cmd="${step#*|}"
        n=$((n + 1))
        banner "step $n/$total: $name  ($cmd)"
        t0=$SECONDS
        # Not `cmd | tee || rc=$?`: inside a `||` list bash ignores set -e,
        # so a failing command in the middle of a function would go unnoticed.
        set +e
        # shellcheck disable=SC2086  # word splitting of $cmd is intended
        ( set -e; $cmd ) 2>&1 | tee -a "$log"
        rc=${PIPESTATUS[0]}
        set -e
        if (( rc != 0 )); then
            printf '\n[build.sh] FAILED at step %d/%d: %s (exit %d) after %ds\n' \
                "$n" "$total" "$name" "$rc" "$((SECONDS - t_all))"
            local IFS=','
            printf '[build.sh] passed before it: %s\n' "${done_steps[*]:-none}"
            exit "$rc"
        fi
        done_steps+=("$name ($((SECONDS - t0))s)")
    done

    # Sum libtest / wasm-bindgen-test-runner result lines over all test runs,
    # and the summary of node's test runner (browser tests: "ℹ pass N").
    local passed failed ignored
    read -r passed failed ignored < <(awk '
        /^test result: / {
            for (i = 1; i <= NF; i++) {
                if ($(i+1) ~ /^passed/)  p += $i
                if ($(i+1) ~ /^failed/)  f += $i
                if ($(i+1) ~ /^ignored/) g += $i
            }
        }
        /^ℹ pass [0-9]+$/    { p += $3 }
        /^ℹ fail [0-9]+$/    { f += $3 }
        /^ℹ skipped [0-9]+$/ { g += $3 }
        END { printf "%d %d %d\n", p, f, g }
    ' "$log")

    banner "summary"
    local s
    for s in "${done_steps[@]}"; do info "ok  $s"; done
    info "all $total steps passed in $((SECONDS - t_all))s"
    printf 'tests: %d passed, %d failed, %d skipped\n' "$passed" "$failed" "$ignored"
}

# ------------------------------------------------------------------ bench --

cmd_bench() {
    banner "bench: cargo run --release -- bench $*"
    cargo run --release -- bench "$@"
}

# ------------------------------------------------------------------- main --

usage() {
    sed -n '2,/this text$/p' "$0" | sed 's/^# \{0,1\}//'
}

main() {
    local cmd="${1:-help}"
    [[ $# -gt 0 ]] && shift
    case "$cmd" in
        setup) cmd_setup ;;
        test)  cmd_test ;;
        web)   cmd_web ;;
        dist)  cmd_dist "$@" ;;
        package) cmd_package "$@" ;;
        browser-test) cmd_browser_test ;;
        web-unit-test) banner "web unit tests (Node)"; web_unit_tests ;;
        serve) cmd_serve "$@" ;;
        bench) cmd_bench "$@" ;;
        fuzz)  cmd_fuzz "$@" ;;
        help|-h|--help) usage ;;
        *) usage >&2; die "unknown command '$cmd'" ;;
    esac
}

main "$@"
