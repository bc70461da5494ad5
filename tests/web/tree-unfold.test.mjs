// Unfolding and searching the search tree (web/views/tree-unfold.js,
// web/views/tree-search.js) on a small hand-made tree.

import { test } from "node:test";
import assert from "node:assert/strict";
import { pathTo, reveal, initialExpansion, mostVisitedPath, expansionByVisits, expansionAll, expandOneLevel } from "../../web/views/tree-unfold.js";
import { search, searchIndex, matches, queryWords, nextHit } from "../../web/views/tree-search.js";

//        0 (R decides, 100)
//      /            \
//   1 explain (60)   2 wait (40)
//   |   \              |
//   3 (50) 4 (10)      5 H: ask (40)
//   |                  |
//   6 (50)             7 (3)
const N = (id, parent, children, visits, extra = {}) => ({ id, parent, children, visits, ...extra });
const nodes = [
  N(0, null, [1, 2], 100, { kind: "root_decision", agent: "R" }),
  N(1, 0, [3, 4], 60, { kind: "split", agent: "R", action: "explain-mug", words: "Robot explains the mug" }),
  N(2, 0, [5], 40, { kind: "split", agent: "R", action: "noop", words: "Robot waits" }),
  N(3, 1, [6], 50, { kind: "predict" }),
  N(4, 1, [], 10, { kind: "predict" }),
  N(5, 2, [7], 40, { kind: "split", agent: "H", action: "ask-mug", words: "Human asks about the mug" }),
  N(6, 3, [], 50, { kind: "decision", agent: "H" }),
  N(7, 5, [], 3, { kind: "predict" }),
];
const byId = new Map(nodes.map((n) => [n.id, n]));
const sorted = (s) => [...s].sort((a, b) => a - b);

test("pathTo gives the root-first path (the breadcrumbs); reveal unfolds exactly the ancestors", () => {
  assert.deepEqual(pathTo(byId, 6).map((n) => n.id), [0, 1, 3, 6]);
  assert.deepEqual(pathTo(byId, 0).map((n) => n.id), [0]);
  assert.deepEqual(pathTo(byId, 99), []);
  assert.deepEqual(sorted(reveal(new Set(), byId, 7)), [0, 2, 5]);
});

test("the first view unfolds the root and three levels of each action's most visited path", () => {
  assert.deepEqual(sorted(initialExpansion(nodes, byId)), [0, 1, 2, 3, 5, 6, 7]);
  assert.equal(initialExpansion([], byId).size, 0);
});

test("the most visited path follows the child with the most visits", () => {
  assert.deepEqual(mostVisitedPath(byId, 0).map((n) => n.id), [0, 1, 3, 6]);
  assert.deepEqual(mostVisitedPath(byId, 2).map((n) => n.id), [2, 5, 7]);
});

test("unfolding by visits keeps the nodes with enough visits whose ancestors have them", () => {
  assert.deepEqual(sorted(expansionByVisits(nodes, byId, 40)), [0, 1, 2, 3, 5]);
  assert.deepEqual(sorted(expansionByVisits(nodes, byId, 55)), [0, 1]);
  assert.deepEqual(sorted(expansionByVisits(nodes, byId, 1000)), []);
  assert.deepEqual(sorted(expansionAll(nodes)), [0, 1, 2, 3, 5]);
});

test("one level more unfolds each drawn leaf with children, and nothing below", () => {
  assert.deepEqual(sorted(expandOneLevel(nodes, byId, new Set([0]))), [0, 1, 2]);
  assert.deepEqual(sorted(expandOneLevel(nodes, byId, new Set([0, 1, 2]))), [0, 1, 2, 3, 5]);
});

test("search matches every word in the action or its sentence, and the agent", () => {
  assert.deepEqual(queryWords("  Mug  EXPLAIN "), ["mug", "explain"]);
  assert.deepEqual(search(nodes, { text: "mug" }), [1, 5]);
  assert.deepEqual(search(nodes, { text: "explains mug" }), [1]);
  assert.deepEqual(search(nodes, { text: "mug", agent: "H" }), [5]);
  assert.deepEqual(search(nodes, { agent: "H" }), [5, 6]);
  assert.deepEqual(search(nodes, { text: "coffee" }), []);
  assert.deepEqual(search(nodes, {}), [], "no search, no match");
  assert.equal(matches(nodes[2], ["noop"], ""), true);
  assert.deepEqual(search(nodes, { text: "MUG" }, searchIndex(nodes)), [1, 5], "the same with the index");
});

test("next and previous hits wrap around", () => {
  assert.equal(nextHit([4, 8, 9], null), 0);
  assert.equal(nextHit([4, 8, 9], 9), 0);
  assert.equal(nextHit([4, 8, 9], 4, -1), 2);
  assert.equal(nextHit([4, 8, 9], null, -1), 2);
  assert.equal(nextHit([], 3), -1);
});
