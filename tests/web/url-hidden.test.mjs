// web/lib/url.js: the hidden-information mode (&hidden=1) is read and kept like &embed=1; an embed's &panels= is kept too.
import { test } from "node:test";
import assert from "node:assert/strict";
import { encode, decode } from "../../web/lib/url.js";

const link = { caseId: "breakfast/case1", settings: { team: ["epike", "me"], iterations: 1000, seed: "0", max_steps: 40 }, defaultMaxSteps: 40, position: 2, events: null, target: { of: "agent", agent: "H" }, perspective: ["H"], tab: "run" };

test("a link keeps hidden=1 from the page's query, and decodes it", () => {
  const q = encode(link, "?case=x&hidden=1");
  assert.equal(new URLSearchParams(q).get("hidden"), "1");
  assert.equal(decode(q).hidden, true);
  assert.equal(decode(encode(link, "?case=x")).hidden, false);
  assert.equal(decode("?case=x&hidden=0").hidden, false);
  assert.equal(decode("?hidden=yes").hidden, false);
});

test("a link keeps an embed's panels from the page's query, as they were", () => {
  const q = new URLSearchParams(encode(link, "?case=x&embed=1&panels=model,transcript"));
  assert.equal(q.get("panels"), "model,transcript");
  assert.equal(q.get("embed"), "1");
  assert.equal(new URLSearchParams(encode(link, "?case=x&embed=1")).has("panels"), false);
});
