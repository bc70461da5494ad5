// web/lib/dom.js parts(): a view finds its parts inside its own root, by
// data-part, so two copies of a view's markup do not meet.
import { test } from "node:test";
import assert from "node:assert/strict";
import { parts, safeName } from "../../web/lib/dom.js";

/** A root whose querySelector answers `[data-part="name"]` from a table. */
const rootWith = (table) => ({
  querySelector(sel) {
    const m = /^\[data-part="([^"]+)"\]$/.exec(sel);
    assert.ok(m, `a part is looked up by data-part, not ${sel}`);
    return table[m[1]] ?? null;
  },
});

test("each view's parts come from its own root; a missing part is named", () => {
  const a = { id: "a-picture" };
  const b = { id: "b-picture" };
  assert.equal(parts(rootWith({ picture: a }))("picture"), a);
  assert.equal(parts(rootWith({ picture: b }))("picture"), b);
  assert.throws(() => parts(rootWith({}))("worlds"), /lacks its part "worlds"/);
});

test("file names from ids are safe", () => {
  assert.equal(safeName("breakfast/case1"), "breakfast_case1");
  assert.equal(safeName("../../etc/passwd"), ".._.._etc_passwd");
  assert.equal(safeName("<script>"), "script");
  assert.equal(safeName("///"), "epike");
});
