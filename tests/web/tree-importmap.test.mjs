// web/index.html's import map: its hash is the one the Content Security
// Policy allows (else the page loads no module), and it names a vendored
// file for every d3 module the vendored modules import by name.

import { test } from "node:test";
import assert from "node:assert/strict";
import { readFileSync, readdirSync } from "node:fs";
import { createHash } from "node:crypto";
import { join } from "node:path";
import { fileURLToPath } from "node:url";

const WEB = fileURLToPath(new URL("../../web/", import.meta.url));
const html = readFileSync(join(WEB, "index.html"), "utf8");

test("the import map's sha256 is allowed by the page's script-src", () => {
  const m = /<script type="importmap">([\s\S]*?)<\/script>/.exec(html);
  assert.ok(m, "index.html has an import map");
  const hash = createHash("sha256").update(m[1], "utf8").digest("base64");
  const csp = /http-equiv="Content-Security-Policy"\s+content="([^"]*)"/.exec(html)[1];
  const scriptSrc = csp.split(";").find((d) => d.trim().startsWith("script-src"));
  assert.ok(scriptSrc.includes(`'sha256-${hash}'`), `script-src lacks 'sha256-${hash}'`);
});

test("every bare d3 import of the d3 modules in node_modules is in the import map", () => {
  const map = JSON.parse(/<script type="importmap">([\s\S]*?)<\/script>/.exec(html)[1]).imports;
  const nm = join(WEB, "node_modules");
  const names = readdirSync(nm).filter((d) => d.startsWith("d3-"));
  assert.ok(names.includes("d3-zoom") && names.includes("d3-hierarchy"), "npm ci in web/ first");
  for (const name of names) {
    assert.equal(map[name], `./vendor/${name}.mjs`, name);
    const src = readFileSync(join(nm, name, "dist", `${name}.mjs`), "utf8");
    for (const [, dep] of src.matchAll(/from ['"]([^'"./][^'"]*)['"]/g)) assert.ok(map[dep], `${name} imports ${dep}`);
  }
});
