// The search tree's layout and its viewport index (web/views/tree-layout.js):
// every node and edge that meets a rectangle is found, and nothing else,
// checked against a brute-force scan on seeded random trees.

import { test } from "node:test";
import assert from "node:assert/strict";
import { layoutTree as layout, BOX, COL, ROW } from "../../web/views/tree-layout.js";
// The npm package the page's copy in web/vendor is made from (no build needed).
import { hierarchy, tree } from "../../web/node_modules/d3-hierarchy/dist/d3-hierarchy.mjs";

const layoutTree = (root, byId, expanded) => layout(root, byId, expanded, { hierarchy, tree });

/** A deterministic generator (mulberry32). */
function rng(seed) {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

/** A random tree of `n` nodes shaped like run_tree's (ids 0..n-1, breadth first). */
function randomTree(n, seed) {
  const r = rng(seed);
  const nodes = [{ id: 0, parent: null, children: [], visits: n, kind: "root_decision", view: "root" }];
  for (let i = 1; i < n; i++) {
    const p = Math.floor(r() * Math.min(i, 1 + i / 3));
    nodes.push({ id: i, parent: p, children: [], visits: 1 + Math.floor(r() * 50), kind: ["split", "predict", "decision"][i % 3], view: ["subjective", "objective", "both"][i % 3] });
    nodes[p].children.push(i);
  }
  return { nodes, byId: new Map(nodes.map((x) => [x.id, x])) };
}

test("the tidy tree puts depth on x, keeps siblings apart by ROW, and indexes every node", () => {
  const { nodes, byId } = randomTree(300, 1);
  const all = new Set(nodes.filter((x) => x.children.length).map((x) => x.id));
  const L = layoutTree(nodes[0], byId, all);
  assert.equal(L.count, 300);
  for (let i = 0; i < L.count; i++) {
    assert.equal(L.x[i], L.depth[i] * COL);
    assert.equal(L.indexOf(L.nodes[i].id), i);
    if (i > 0) assert.equal(L.nodes[L.parent[i]].id, L.nodes[i].parent);
    const kids = [];
    for (let c = L.first[i]; c >= 0 && c < L.first[i] + L.kidCount[i]; c++) kids.push(L.nodes[c].id);
    assert.deepEqual(kids, L.nodes[i].children, "children in the core's order");
  }
  assert.equal(L.indexOf(1e6), -1);
  L.columns.forEach(({ start, end }, d) => {
    for (let k = start; k < end; k++) assert.equal(L.depth[k], d);
    for (let k = start + 1; k < end; k++) assert.ok(L.y[k] - L.y[k - 1] >= ROW - 1e-9, "a column is sorted by y, ROW apart");
  });
});

test("only unfolded nodes' children are laid out; unknown child ids are left out", () => {
  const { nodes, byId } = randomTree(50, 2);
  const L = layoutTree(nodes[0], byId, new Set([0]));
  assert.deepEqual(L.nodes.map((x) => x.id).sort((a, b) => a - b), [0, ...nodes[0].children].sort((a, b) => a - b));
  const partial = new Map(byId);
  partial.delete(nodes[0].children[0]);
  assert.equal(layoutTree(nodes[0], partial, new Set([0])).count, nodes[0].children.length);
  assert.equal(layoutTree(null, byId, new Set()).count, 0);
});

test("nodesIn and edgesIn find exactly what meets the rectangle (brute force, random rectangles)", () => {
  for (const seed of [3, 4, 5]) {
    const { nodes, byId } = randomTree(2000, seed);
    const all = new Set(nodes.filter((x) => x.children.length).map((x) => x.id));
    const L = layoutTree(nodes[0], byId, all);
    const r = rng(seed * 7);
    const b = L.bounds;
    for (let q = 0; q < 60; q++) {
      const w = r() * 1500;
      const hgt = r() * 3000 * (q % 3 === 0 ? 0.02 : 1); // some very thin bands: edges crossing with both ends outside
      const x0 = b.x0 + r() * (b.x1 - b.x0);
      const y0 = b.y0 + r() * (b.y1 - b.y0);
      const [x1, y1] = [x0 + w, y0 + hgt];
      const want = [];
      const wantEdges = [];
      for (let i = 0; i < L.count; i++) {
        if (L.x[i] + BOX.right >= x0 && L.x[i] + BOX.left <= x1 && L.y[i] + BOX.bottom >= y0 && L.y[i] + BOX.top <= y1) want.push(i);
        const p = L.parent[i];
        if (p >= 0 && Math.max(L.y[p], L.y[i]) >= y0 && Math.min(L.y[p], L.y[i]) <= y1 && L.x[i] >= x0 && L.x[p] <= x1) wantEdges.push(i);
      }
      const sort = (a) => [...a].sort((m, n) => m - n);
      assert.deepEqual(sort(L.nodesIn(x0, y0, x1, y1)), want, `nodes, seed ${seed}, query ${q}`);
      assert.deepEqual(sort(L.edgesIn(x0, y0, x1, y1)), wantEdges, `edges, seed ${seed}, query ${q}`);
    }
  }
});
