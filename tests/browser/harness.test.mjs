// The harness's own launch rule (harness.mjs, `launch`): a Chromium that dies
// while starting is started again with a new profile, up to LAUNCH_ATTEMPTS
// times, and nothing else is retried. Checked with stand-in executables: a
// script that crashes (SIGSEGV) the first times it runs and then becomes the
// real Chromium, one that always crashes, and one that exits with an error
// code without a signal.

import { test } from "node:test";
import assert from "node:assert/strict";
import { mkdtemp, readFile, rm, writeFile, chmod } from "node:fs/promises";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { CHROMIUM, LAUNCH_ATTEMPTS, diedWhileStarting, launch } from "./harness.mjs";

/** A stand-in for Chromium: a shell script that counts its runs in `dir/runs`. */
async function standIn(dir, body) {
  const path = join(dir, "chromium");
  await writeFile(path, `#!/bin/sh\necho run >> "${join(dir, "runs")}"\nruns=$(wc -l < "${join(dir, "runs")}")\n${body}\n`);
  await chmod(path, 0o755);
  return path;
}

async function runs(dir) {
  return (await readFile(join(dir, "runs"), "utf8").catch(() => "")).split("\n").filter(Boolean).length;
}

async function withDir(f) {
  const dir = await mkdtemp(join(tmpdir(), "epike-harness-"));
  try {
    return await f(dir);
  } finally {
    await rm(dir, { recursive: true, force: true });
  }
}

test("a Chromium that crashes twice while starting is started a third time, and works", async () => {
  await withDir(async (dir) => {
    const exe = await standIn(dir, `if [ "$runs" -le 2 ]; then kill -SEGV $$; fi\nexec "${CHROMIUM}" "$@"`);
    const browser = await launch({ executablePath: exe });
    try {
      const page = await browser.context.newPage();
      await page.setContent("<p id=p>started</p>");
      assert.equal(await page.textContent("#p"), "started");
    } finally {
      await browser.stop();
    }
    assert.equal(await runs(dir), 3, "two crashes, then the real Chromium");
  });
});

test("a Chromium that always crashes while starting fails after LAUNCH_ATTEMPTS, saying how it exited", async () => {
  await withDir(async (dir) => {
    const exe = await standIn(dir, "kill -SEGV $$");
    await assert.rejects(launch({ executablePath: exe }), (e) => {
      assert.ok(diedWhileStarting(e), `the error names the crash: ${e.message.slice(0, 300)}`);
      assert.match(e.message, /signal=SIGSEGV/);
      return true;
    });
    assert.equal(await runs(dir), LAUNCH_ATTEMPTS);
  });
});

test("a Chromium that exits with an error code (no signal) is not started again", async () => {
  await withDir(async (dir) => {
    const exe = await standIn(dir, "echo 'no such flag' >&2; exit 3");
    await assert.rejects(launch({ executablePath: exe }), (e) => {
      assert.equal(diedWhileStarting(e), false, `not a crash: ${e.message.slice(0, 300)}`);
      return true;
    });
    assert.equal(await runs(dir), 1);
  });
});
