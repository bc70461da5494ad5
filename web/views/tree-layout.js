// The search tree's layout: the unfolded part of the core's run_tree data
// (docs/formats.md, "Search trees"; the paper's Fig. 2 and Section 4's
// split, predict and decision nodes) placed with d3-hierarchy's tidy tree,
// depth from left to right, as flat typed arrays, with an index for asking
// which nodes and edges lie in a rectangle (the viewport) in
// O(log n + visible) time. Pure: no DOM, so it is unit-tested in Node;
// d3-hierarchy comes from the caller (the page's vendored copy, or the npm
// package in the tests).

/** Vertical distance between sibling nodes (layout px). */
export const ROW = 40;
/** Horizontal distance between depths (layout px). */
export const COL = 250;
/** A node's box around its centre: the shape at the left, its two label lines to the right. */
export const BOX = { left: -16, right: COL - 36, top: -17, bottom: 17 };

/**
 * The unfolded part of the tree laid out, breadth first: node `i` is
 * `nodes[i]` (a run_tree node) at (`x[i]`, `y[i]`) (x grows with depth),
 * `parent[i]` its parent's index (-1 for the root), its children the
 * indices `first[i]` to `first[i] + kidCount[i] - 1`; `columns[d]` is the
 * index range of depth `d` (by growing y: breadth first is left to right
 * in a tidy tree); `bounds` is the box around every node's box.
 */
export class Layout {
  constructor(nodes, x, y, parent, depth) {
    const n = nodes.length;
    this.nodes = nodes;
    this.x = x;
    this.y = y;
    this.parent = parent;
    this.depth = depth;
    this.count = n;
    let maxId = 0;
    for (let i = 0; i < n; i++) maxId = Math.max(maxId, nodes[i].id);
    this.at = new Int32Array(n ? maxId + 1 : 0).fill(-1);
    this.first = new Int32Array(n).fill(-1);
    this.kidCount = new Int32Array(n);
    this.columns = [];
    let x0 = Infinity;
    let y0 = Infinity;
    let x1 = -Infinity;
    let y1 = -Infinity;
    for (let i = 0; i < n; i++) {
      this.at[nodes[i].id] = i;
      const p = parent[i];
      if (p >= 0) {
        if (this.first[p] < 0) this.first[p] = i;
        this.kidCount[p]++;
      }
      const d = depth[i];
      if (d === this.columns.length) this.columns.push({ start: i, end: i + 1 });
      else this.columns[d].end = i + 1;
      if (x[i] < x0) x0 = x[i];
      if (x[i] > x1) x1 = x[i];
      if (y[i] < y0) y0 = y[i];
      if (y[i] > y1) y1 = y[i];
    }
    this.bounds = n ? { x0: x0 + BOX.left, y0: y0 + BOX.top, x1: x1 + BOX.right, y1: y1 + BOX.bottom } : { x0: 0, y0: 0, x1: 0, y1: 0 };
  }

  /** The index of node `id`, or -1 when it is not laid out. */
  indexOf(id) {
    return id >= 0 && id < this.at.length ? this.at[id] : -1;
  }

  /** The indices of the nodes whose box meets the rectangle [x0,x1]×[y0,y1], by depth then y. */
  nodesIn(x0, y0, x1, y1) {
    const out = [];
    const [d0, d1] = this.#depthRange(x0 - BOX.right, x1 - BOX.left);
    for (let d = d0; d <= d1; d++) {
      const { end } = this.columns[d];
      for (let k = this.#lowerBound(d, y0 - BOX.bottom); k < end && this.y[k] <= y1 - BOX.top; k++) out.push(k);
    }
    return out;
  }

  /**
   * The indices of the children whose edge (from the parent's centre to
   * the child's) has a bounding box meeting the rectangle. An edge that
   * crosses the rectangle with both ends outside it belongs to a parent on
   * one side whose children lie on both sides: the tidy tree keeps siblings
   * together in their column, so that parent is the parent of the first
   * node past either edge of the rectangle in the child's column.
   */
  edgesIn(x0, y0, x1, y1) {
    const out = [];
    const [d0, d1] = this.#depthRange(x0, x1 + COL);
    for (let d = Math.max(1, d0); d <= d1; d++) {
      const { start, end } = this.columns[d];
      const lo = this.#lowerBound(d, y0);
      let hi = lo;
      while (hi < end && this.y[hi] <= y1) hi++;
      // The parents of the children in the band, and of the first child past each side of it.
      const p0 = this.parent[lo > start ? lo - 1 : lo];
      const p1 = this.parent[hi < end ? hi : hi - 1];
      for (let p = p0; p <= p1; p++) {
        const px = this.x[p];
        const py = this.y[p];
        if (px > x1) continue;
        for (let c = this.first[p], e = c + this.kidCount[p]; c < e; c++) {
          const cy = this.y[c];
          if (Math.max(py, cy) < y0 || Math.min(py, cy) > y1 || this.x[c] < x0) continue;
          out.push(c);
        }
      }
    }
    return out;
  }

  /** The first index of column `d` whose y is not below `v`. */
  #lowerBound(d, v) {
    let { start: lo, end: hi } = this.columns[d];
    while (lo < hi) {
      const mid = (lo + hi) >> 1;
      if (this.y[mid] < v) lo = mid + 1;
      else hi = mid;
    }
    return lo;
  }

  /** The depths whose column x lies in [lo, hi], clamped to the tree. */
  #depthRange(lo, hi) {
    const n = this.columns.length;
    return [Math.max(0, Math.ceil(lo / COL)), Math.min(n - 1, Math.floor(hi / COL))];
  }
}

/**
 * Lay out the part of the tree rooted at `root` that `expanded` (a set of
 * node ids) unfolds: the children of an unfolded node are drawn in the
 * core's order (most visited first), those of a folded node are not.
 * `byId` maps an id to its node; a child id it lacks (not sent) is left out.
 * `d3`: d3-hierarchy's `hierarchy` and `tree`.
 */
export function layoutTree(root, byId, expanded, { hierarchy, tree: d3tree }) {
  if (!root) return new Layout([], new Float64Array(0), new Float64Array(0), new Int32Array(0), new Int32Array(0));
  const h = hierarchy(root, (n) => (expanded.has(n.id) ? n.children.map((c) => byId.get(c)).filter(Boolean) : null));
  d3tree()
    .nodeSize([ROW, COL])
    .separation((a, b) => (a.parent === b.parent ? 1 : 1.25))(h);
  const all = h.descendants(); // breadth first: a parent before its children
  const n = all.length;
  const x = new Float64Array(n);
  const y = new Float64Array(n);
  const parent = new Int32Array(n);
  const depth = new Int32Array(n);
  const nodes = new Array(n);
  for (let i = 0; i < n; i++) {
    const d = all[i];
    d.index = i;
    nodes[i] = d.data;
    x[i] = d.y;
    y[i] = d.x;
    depth[i] = d.depth;
    parent[i] = d.parent ? d.parent.index : -1;
  }
  return new Layout(nodes, x, y, parent, depth);
}
