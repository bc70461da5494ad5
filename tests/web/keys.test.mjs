// web/lib/keys.js: which key press is a shortcut, and the tab list's arrows.
import { test } from "node:test";
import assert from "node:assert/strict";
import { SHORTCUTS, shortcutFor, typingTarget, nextTab } from "../../web/lib/keys.js";

const el = (tagName, more = {}) => ({ tagName, isContentEditable: false, closest: () => null, ...more });

test("shortcuts fire on the page, not while typing, not with a modifier", () => {
  const body = el("BODY");
  assert.equal(shortcutFor({ key: "n", target: body }), "step");
  assert.equal(shortcutFor({ key: ".", target: body }), "step");
  assert.equal(shortcutFor({ key: "b", target: body }), "back");
  assert.equal(shortcutFor({ key: "e", target: el("BUTTON") }), "to-end");
  assert.equal(shortcutFor({ key: "?", target: body }), "help");
  assert.equal(shortcutFor({ key: "x", target: body }), null);
  for (const tag of ["INPUT", "TEXTAREA", "SELECT", "input"]) assert.equal(shortcutFor({ key: "n", target: el(tag) }), null, tag);
  assert.equal(shortcutFor({ key: "n", target: el("DIV", { isContentEditable: true }) }), null, "the case editor");
  assert.equal(shortcutFor({ key: "n", target: el("G", { closest: (s) => (s.includes("#tree-frame") ? {} : null) }) }), null, "the tree's own keys");
  for (const mod of ["ctrlKey", "altKey", "metaKey"]) assert.equal(shortcutFor({ key: "n", target: body, [mod]: true }), null, mod);
  assert.equal(shortcutFor(null), null);
  assert.equal(typingTarget(null), false);
  // One action per key.
  const keys = SHORTCUTS.flatMap((s) => s.keys);
  assert.equal(new Set(keys).size, keys.length);
});

test("the tab list's keys: arrows wrap, Home and End, others are not the list's", () => {
  assert.equal(nextTab("ArrowRight", 0, 4), 1);
  assert.equal(nextTab("ArrowRight", 3, 4), 0);
  assert.equal(nextTab("ArrowLeft", 0, 4), 3);
  assert.equal(nextTab("Home", 2, 4), 0);
  assert.equal(nextTab("End", 0, 4), 3);
  assert.equal(nextTab("Enter", 0, 4), null);
  assert.equal(nextTab("ArrowRight", 0, 0), null);
});
