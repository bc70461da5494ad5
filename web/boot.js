// The start-up message: what the page is doing until its core runs, and,
// when it cannot start, why and how to fix it (docs/embedding.md, "When
// the page does not start"). A classic script, loaded before the page's
// modules: it runs where they do not (a page opened from a file, an iframe
// sandboxed without allow-same-origin, a browser without module workers),
// so it is written for old browsers too (no modules, no arrow functions).
// It only reads the page's text and the browser's features and writes
// text with DOM APIs (the page's CSP allows no inline script or style).
//
// What it tells apart, at once: opened from file://, an opaque origin (a
// sandbox without allow-same-origin), no WebAssembly, no Workers or no
// module workers. Later: a script that does not load (main.js or what it
// imports), a core that reports it cannot start (main.js sends
// `epike:boot` events on `document`, see below), and a core that has not
// started after START_TIMEOUT_MS. Then it asks the server for the files
// the page needs and names those that are missing (HTTP 404).
//
// main.js reports on `document` with CustomEvent("epike:boot", {detail}):
//   {state: "running"}                 main.js (and so the page's modules) runs
//   {state: "part", part: "core"|"layout"}  that worker answered
//   {state: "ready"}                   the core started: the message goes
//   {state: "failed", message}         it cannot start (the worker's error)
// The page's <html> gets data-boot="starting" | "running" | "ready" | "failed",
// and data-boot-reason (e.g. "file", "sandbox", "missing") when it failed.

(function () {
  "use strict";

  /** After this long without a started core, say what is known (ms). */
  var START_TIMEOUT_MS = 20000;
  /** How long a question about a file may take (ms). */
  var PROBE_MS = 5000;
  /** Files the page cannot start without, relative to the page (build output first). */
  var NEEDED = [
    "pkg/epike.js",
    "pkg/epike_bg.wasm",
    "vendor/viz.js",
    "vendor/d3-hierarchy.mjs",
    "vendor/d3-zoom.mjs",
    "vendor/codemirror-view.mjs",
    "vendor/codemirror-state.mjs",
    "domains/index.json",
    "main.js",
    "worker.js",
    "layout-worker.js",
    "worker-client.js",
    "protocol.js",
  ];
  var FLAGS = "allow-scripts allow-same-origin allow-popups allow-popups-to-escape-sandbox";

  var root = document.documentElement;
  var known = { running: false, core: false, layout: false, error: null };
  var settled = false; // ready, or a failure shown
  var timer = null;

  root.setAttribute("data-boot", "starting");

  function byId(id) {
    return document.getElementById(id);
  }

  /** When the body is there (the script runs in the head). */
  function whenBody(f) {
    if (document.readyState === "loading") document.addEventListener("DOMContentLoaded", f);
    else f();
  }

  /** A paragraph of text in which `code` parts (between backticks) are set as code. */
  function paragraph(text, cls) {
    var p = document.createElement("p");
    if (cls) p.className = cls;
    var parts = String(text).split("`");
    for (var i = 0; i < parts.length; i++) {
      if (!parts[i]) continue;
      if (i % 2) {
        var c = document.createElement("code");
        c.textContent = parts[i];
        p.appendChild(c);
      } else {
        p.appendChild(document.createTextNode(parts[i]));
      }
    }
    return p;
  }

  /**
   * Show a report {reason, title, text, fix}: the message box says what
   * happened and how to fix it. `final`: a failure (kept; later reports of
   * the same start-up are ignored) or a note (the timeout: replaced when the
   * core starts after all).
   */
  function show(report, final) {
    if (settled) return;
    if (final) {
      settled = true;
      clearTimeout(timer);
      root.setAttribute("data-boot", "failed");
      root.setAttribute("data-boot-reason", report.reason);
    }
    whenBody(function () {
      var box = byId("boot");
      if (!box) return;
      box.hidden = false;
      box.setAttribute("data-reason", report.reason);
      box.className = "boot panel " + (final ? "boot-failed" : "boot-slow");
      byId("boot-title").textContent = report.title;
      var body = byId("boot-body");
      while (body.firstChild) body.removeChild(body.firstChild);
      body.appendChild(paragraph(report.text));
      if (report.fix) body.appendChild(paragraph(report.fix, "boot-fix"));
      var status = byId("status");
      if (status && final) status.textContent = "Cannot start";
    });
  }

  /** This page's address without its embed options (page/panels.js does the same for the page's link). */
  function fullPage() {
    try {
      var u = new URL(location.href);
      u.searchParams.delete("embed");
      u.searchParams.delete("panels");
      return u.href;
    } catch (e) {
      return location.href;
    }
  }

  /** The failure of this environment, known before anything loads, or null. */
  function environment() {
    if (location.protocol === "file:") {
      return {
        reason: "file",
        title: "Opened from a file: the page needs a web server",
        text: "This page was opened from disk (" + location.protocol + "//). Browsers do not run a page's JavaScript modules and Web Workers from files, and the page's core is both.",
        fix: "Serve its folder and open the address the server prints: in the repository, run `./build.sh serve` (then open http://127.0.0.1:8000/); in a folder made by `./build.sh dist`, run `python3 -m http.server 8000` there, or use any static file server.",
      };
    }
    if (window.origin === "null") {
      return {
        reason: "sandbox",
        title: "Sandboxed without allow-same-origin: the page cannot start here",
        text: "This page runs in an iframe whose sandbox gives it no origin of its own (its sandbox attribute lacks `allow-same-origin`), so the browser refuses its modules, its Web Workers and its storage.",
        fix: "In the page that embeds it, give the iframe `sandbox=\"" + FLAGS + "\"`: `allow-scripts` and `allow-same-origin` to start, `allow-popups` (and `-to-escape-sandbox`) for its \"Open the full page\" link. Or open it on its own: " + fullPage(),
      };
    }
    if (typeof WebAssembly !== "object" || typeof WebAssembly.instantiate !== "function") {
      return {
        reason: "no-wasm",
        title: "This browser has no WebAssembly",
        text: "The page's core is Rust compiled to WebAssembly, which this browser does not offer (too old, or turned off, e.g. by a security setting that disables the JavaScript JIT).",
        fix: "Open the page in a current Firefox, Chrome, Edge or Safari, or allow WebAssembly (JIT) for this site.",
      };
    }
    if (typeof Worker !== "function" || !moduleWorkers()) {
      return {
        reason: "no-module-workers",
        title: "This browser cannot start module workers",
        text: "The page runs its core in a Web Worker that is a JavaScript module, which this browser does not offer.",
        fix: "Open the page in Firefox 114 or later, Chrome or Edge 80 or later, or Safari 15 or later.",
      };
    }
    return null;
  }

  /**
   * Does `new Worker` know `type: "module"`? A browser that does reads the
   * option (the getter) before it parses the URL, which then fails, so no
   * worker is made and nothing is fetched.
   */
  function moduleWorkers() {
    var reads = false;
    try {
      new Worker("http://[", {
        get type() {
          reads = true;
          return "module";
        },
      });
    } catch (e) {
      /* the URL is invalid on purpose */
    }
    return reads;
  }

  /**
   * Ask the server for each needed file: calls back with those that are not
   * there (404, 410). A file that does not answer in PROBE_MS is not named.
   */
  function missingFiles(done) {
    if (typeof fetch !== "function" || typeof Promise !== "function") return done([]);
    var asks = NEEDED.map(function (file) {
      var ask = fetch(new URL(file, location.href).href, { method: "HEAD", cache: "no-store" }).then(
        function (r) {
          return r.status === 404 || r.status === 410 ? file + " (HTTP " + r.status + ")" : null;
        },
        function () {
          return null;
        },
      );
      var late = new Promise(function (resolve) {
        setTimeout(function () {
          resolve(null);
        }, PROBE_MS);
      });
      return Promise.race([ask, late]);
    });
    Promise.all(asks).then(function (all) {
      done(
        all.filter(function (f) {
          return f;
        }),
      );
    });
  }

  /** The report for files the server does not have. */
  function missingReport(missing) {
    return {
      reason: "missing",
      title: "A file of the page is missing",
      text: "The server has no " + missing.join(", ") + ": the page cannot start without " + (missing.length > 1 ? "them" : "it") + ".",
      fix: "The page's build output is incomplete. In the repository, `./build.sh web` builds `pkg/`, `vendor/` and `domains/` into `web/`; to publish, copy the whole folder that `./build.sh dist` makes.",
    };
  }

  /** A failure after loading began: names missing files when there are, else `other`. */
  function failLater(other) {
    if (settled) return;
    missingFiles(function (missing) {
      show(missing.length ? missingReport(missing) : other, true);
    });
  }

  function scriptFailed(src) {
    failLater({
      reason: "script",
      title: "The page's scripts did not load",
      text: "The browser could not load " + src + " or a module it imports.",
      fix: "The browser's console (F12) names the file and the reason. Serve the page's folder as it is, with JavaScript files sent as `text/javascript`.",
    });
  }

  function coreFailed(message) {
    failLater({
      reason: "core",
      title: "The page's core could not start",
      text: "The core (WebAssembly, in a Web Worker) reported: " + (message || "an unknown error") + ".",
      fix: "Reload the page. If it fails again, the browser's console (F12) says more; the page needs the files `./build.sh web` (or `./build.sh dist`) makes.",
    });
  }

  function timedOut() {
    if (settled) return;
    var facts = !known.running
      ? "The page's script (main.js) has not run yet: its modules are still loading, or one of them failed (the browser's console names it)."
      : "The page's script runs; " +
        (known.core ? "the core answered" : "the core (pkg/epike_bg.wasm in worker.js) has not answered") +
        " and " +
        (known.layout ? "the layout worker answered" : "the layout worker (Graphviz, vendor/viz.js) has not answered") +
        ".";
    if (known.error) facts += " The first error on the page: " + known.error;
    missingFiles(function (missing) {
      if (missing.length) return show(missingReport(missing), true);
      show(
        {
          reason: "slow",
          title: "Still starting after " + Math.round(START_TIMEOUT_MS / 1000) + " seconds",
          text: facts,
          fix: "On a slow machine or connection it may yet start: this message then goes. If it stays, reload; the browser's console (F12) says what went wrong.",
        },
        false,
      );
    });
  }

  // Runtime errors before the core starts (e.g. a Worker refused) and
  // scripts that fail to load (the capture phase sees element errors).
  window.addEventListener(
    "error",
    function (event) {
      var t = event.target;
      if (t && t.tagName === "SCRIPT") scriptFailed(t.getAttribute("src") || "a script");
      else if (event.message && !known.error) known.error = event.message;
    },
    true,
  );

  document.addEventListener("epike:boot", function (event) {
    var d = event.detail || {};
    if (d.state === "running") {
      known.running = true;
      if (!settled) root.setAttribute("data-boot", "running");
    } else if (d.state === "part") {
      known[d.part] = true;
    } else if (d.state === "ready") {
      if (settled) return;
      settled = true;
      clearTimeout(timer);
      root.setAttribute("data-boot", "ready");
      whenBody(function () {
        var box = byId("boot");
        if (box) box.hidden = true;
      });
    } else if (d.state === "failed") {
      coreFailed(d.message);
    }
  });

  var blocked = environment();
  if (blocked) show(blocked, true);
  else timer = setTimeout(timedOut, START_TIMEOUT_MS);
})();
