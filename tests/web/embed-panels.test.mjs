// web/page/panels.js: an embed's `panels=` read into the page's sections,
// bad names said in words; the full-page link; the height message.
import { test } from "node:test";
import assert from "node:assert/strict";
import { parsePanels, fullPageHref, heightMessage, PANELS, DEFAULT_PANELS } from "../../web/page/panels.js";

test("no panels= gives the default: the stepper and the model", () => {
  assert.deepEqual(parsePanels(null), { shown: ["stepper", "model"], unknown: [], message: null });
  assert.deepEqual(DEFAULT_PANELS, ["stepper", "model"]);
});

test("known names come in the page's order, once, whatever their case and spaces", () => {
  const r = parsePanels(" Model, tree ,stepper,tree");
  assert.deepEqual(r.shown, ["stepper", "tree", "model"]);
  assert.deepEqual(r.unknown, []);
  assert.equal(r.message, null);
  assert.deepEqual(parsePanels(Object.keys(PANELS).reverse().join(",")).shown, Object.keys(PANELS));
});

test("an unknown name is said with the names there are; the known ones still show", () => {
  const r = parsePanels("tree,trees");
  assert.deepEqual(r.shown, ["tree"]);
  assert.deepEqual(r.unknown, ["trees"]);
  assert.equal(r.message, '"trees" is not a panel of the page: the panels are stepper, transcript, tree, compare, model, separated by commas.');
  const two = parsePanels("graph,Graph,chat");
  assert.deepEqual(two.unknown, ["graph", "Graph", "chat"]);
  assert.match(two.message, /^"graph", "Graph", "chat" are not panels of the page: .* Showing the default: stepper, model\.$/);
  assert.deepEqual(two.shown, DEFAULT_PANELS);
});

test("an empty or hostile value gives the default and a message, never a throw", () => {
  for (const v of ["", ",,", " "]) {
    const r = parsePanels(v);
    assert.deepEqual(r.shown, DEFAULT_PANELS, JSON.stringify(v));
    assert.match(r.message, /^panels= names no panel: /);
  }
  const long = parsePanels("x".repeat(5000) + ",__proto__,constructor,toString");
  assert.deepEqual(long.shown, DEFAULT_PANELS);
  assert.deepEqual(long.unknown.slice(1), ["__proto__", "constructor", "toString"]);
  assert.ok(long.message.length < 400, "a long name is cut");
});

test("the full page is the same link without embed and panels", () => {
  assert.equal(fullPageHref("https://example.org/epike/?embed=1&case=b%2Fc&step=3&panels=tree#x"), "https://example.org/epike/?case=b%2Fc&step=3");
  assert.equal(fullPageHref("http://127.0.0.1:8000/?lesson=case1&lstep=2&embed=1"), "http://127.0.0.1:8000/?lesson=case1&lstep=2");
  assert.equal(fullPageHref("http://127.0.0.1:8000/"), "http://127.0.0.1:8000/");
});

test("the height message: {type, height}, a whole number of pixels, never negative", () => {
  assert.deepEqual(heightMessage(812.2), { type: "epike:height", height: 813 });
  assert.deepEqual(heightMessage(-4), { type: "epike:height", height: 0 });
});
