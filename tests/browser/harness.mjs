// Shared by the browser tests: serve web/ on a free loopback port with
// Python's http.server (what people use, see ./build.sh serve) and drive
// Debian's Chromium headless through playwright-core with a fresh profile.
// Everything started here is stopped by `stop()`, and by the process exit
// handler if a test crashes.

import { spawn } from "node:child_process";
import { mkdtemp, mkdir, rm } from "node:fs/promises";
import { existsSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import { dirname, join, resolve } from "node:path";
import { fileURLToPath } from "node:url";
import { createRequire } from "node:module";

export const ROOT = resolve(dirname(fileURLToPath(import.meta.url)), "../..");
export const WEB = join(ROOT, "web");
export const SCREENSHOTS = process.env.EPIKE_SCREENSHOTS || join(ROOT, "target", "screenshots");
export const CHROMIUM = process.env.EPIKE_CHROMIUM || "/usr/bin/chromium";

// playwright-core is a dev dependency of web/package.json.
const require = createRequire(join(WEB, "package.json"));

/** Chromium's flags for a headless run on a server (playwright adds --headless and the profile). */
export const CHROMIUM_ARGS = [
  "--no-sandbox",
  "--disable-gpu",
  "--disable-quic",
  "--no-first-run",
  "--disable-background-networking",
  "--disable-component-update",
  "--disable-sync",
  "--disable-dev-shm-usage",
];

const cleanups = new Set();
process.on("exit", () => {
  for (const f of cleanups) {
    try {
      f();
    } catch {
      /* exiting anyway */
    }
  }
});

/** What must exist before the page can be served (built by ./build.sh web). */
export function missingBuild() {
  const need = ["pkg/epike.js", "pkg/epike_bg.wasm", "vendor/viz.js", "vendor/d3-hierarchy.mjs", "vendor/d3-zoom.mjs", "vendor/codemirror-view.mjs", "domains/index.json", "domains/models/index.json", "node_modules/playwright-core"];
  return need.filter((p) => !existsSync(join(WEB, p)));
}

/** Serve `dir` on 127.0.0.1 at a free port: {url, stop(), log()}. */
export async function serve(dir = WEB) {
  const child = spawn("python3", ["-u", "-m", "http.server", "0", "--bind", "127.0.0.1", "--directory", dir], {
    stdio: ["ignore", "pipe", "pipe"],
  });
  let log = "";
  child.stderr.on("data", (d) => (log += d));
  const kill = () => {
    if (child.exitCode === null && child.signalCode === null) child.kill("SIGTERM");
  };
  cleanups.add(kill);
  const url = await new Promise((resolveUrl, reject) => {
    let out = "";
    const timer = setTimeout(() => reject(new Error(`http.server did not start: ${out}${log}`)), 15000);
    child.stdout.on("data", (d) => {
      out += d;
      const m = /port (\d+)/.exec(out);
      if (m) {
        clearTimeout(timer);
        resolveUrl(`http://127.0.0.1:${m[1]}/`);
      }
    });
    child.on("exit", (code) => {
      clearTimeout(timer);
      reject(new Error(`http.server exited (${code}): ${out}${log}`));
    });
  });
  return {
    url,
    log: () => log,
    stop: async () => {
      cleanups.delete(kill);
      if (child.exitCode !== null || child.signalCode !== null) return;
      const exited = new Promise((r) => child.once("exit", r));
      child.kill("SIGTERM");
      await exited;
    },
  };
}

/** How many times `launch()` starts Chromium when it dies while starting. */
export const LAUNCH_ATTEMPTS = 3;

/**
 * Whether a launch failed because the browser process died before playwright
 * could talk to it, killed by a signal (playwright's call log then says
 * "<process did exit: exitCode=null, signal=SIGSEGV>").
 * That is the machine's Chromium crashing at start-up, before any page of
 * ours is loaded; any other launch error is not retried.
 */
export function diedWhileStarting(error) {
  return startupCrash(error) !== null;
}

/** How a Chromium that died while starting exited, as playwright's call log says it; null for any other error. */
function startupCrash(error) {
  const m = /<process did exit: exitCode=[^,]*, signal=SIG[A-Z]+>/.exec(String(error && error.message));
  return m && m[0];
}

/**
 * Chromium (`executablePath`, CHROMIUM unless given) with a fresh profile:
 * {context, stop()}. A Chromium that dies while starting (seen once in CI: a
 * SIGSEGV before the first page) is started again with a new profile, up to
 * LAUNCH_ATTEMPTS times in all, and each retry is written to stderr with how
 * it exited; the last failure is thrown.
 */
export async function launch({ executablePath = CHROMIUM } = {}) {
  const { chromium } = require("playwright-core");
  for (let attempt = 1; ; attempt++) {
    const profile = await mkdtemp(join(tmpdir(), "epike-chromium-"));
    let context;
    try {
      context = await chromium.launchPersistentContext(profile, {
        executablePath,
        headless: true,
        args: CHROMIUM_ARGS,
        viewport: { width: 1400, height: 900 },
        acceptDownloads: true,
      });
    } catch (error) {
      await rm(profile, { recursive: true, force: true });
      const exit = startupCrash(error);
      if (attempt >= LAUNCH_ATTEMPTS || exit === null) throw error;
      process.stderr.write(`[harness] ${executablePath} died while starting (${exit}); attempt ${attempt + 1} of ${LAUNCH_ATTEMPTS} with a new profile\n`);
      continue;
    }
    const removeNow = () => rmSync(profile, { recursive: true, force: true });
    cleanups.add(removeNow);
    return {
      context,
      stop: async () => {
        cleanups.delete(removeNow);
        await context.close().catch(() => {});
        await rm(profile, { recursive: true, force: true });
      },
    };
  }
}

/** Save a full-page screenshot as target/screenshots/<name>.png; returns the path. */
export async function screenshot(page, name) {
  await mkdir(SCREENSHOTS, { recursive: true });
  const path = join(SCREENSHOTS, `${name}.png`);
  await page.screenshot({ path, fullPage: true });
  return path;
}

/**
 * Replace the whole text of a code editor (`selector` is its editable
 * element) as a person does: select all with the editor's own shortcut,
 * then the keyboard's text input. Not playwright's `fill()`: that selects
 * the editable element's DOM contents itself, and Chromium's editing then
 * writes a `style` attribute on a line while merging the selected blocks,
 * which the page's Content Security Policy blocks (a console error, in
 * about one run in three).
 */
export async function replaceText(page, selector, text) {
  await page.click(selector);
  await page.keyboard.press("Control+a");
  await page.keyboard.insertText(text);
}
