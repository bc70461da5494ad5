// The search-tree explorer: the tree of one decision (the core's run_tree
// data, docs/formats.md "Search trees"), laid out with d3-hierarchy's tidy
// tree (tree-layout.js) and drawn only where it is visible: the nodes in
// the viewport as SVG groups (focusable, clickable, with labels) when they
// are few, else the whole visible part on a canvas (tree-draw.js), with an
// overview (tree-minimap.js). d3-zoom pans and zooms; fit, focus on a node,
// breadcrumbs of the path from the root, search by action or agent
// (tree-search.js) and unfolding by visits (tree-unfold.js) keep trees of
// 10^4–10^5 nodes usable. Shapes and edges are the paper's (Fig. 2):
// root decision a bold circle, split a diamond, predict a square,
// decision a circle; thick subjective, thin objective edges.

import { zoom as d3zoom, zoomIdentity } from "../vendor/d3-zoom.mjs";
import { select } from "../vendor/d3-selection.mjs";
import { hierarchy, tree } from "../vendor/d3-hierarchy.mjs";
import { Session } from "../lib/session.js";
import { parts, h, s, download, score } from "../lib/dom.js";
import { layoutTree, COL, BOX } from "./tree-layout.js";
import { kindLabel, shape, nodeElement, edgeElements, drawCanvas, titleOf, short } from "./tree-draw.js";
import { pathTo, reveal, initialExpansion, mostVisitedPath, expansionByVisits, expansionAll, expandOneLevel } from "./tree-unfold.js";
import { search, searchIndex, nextHit } from "./tree-search.js";
import { Minimap } from "./tree-minimap.js";

/** Most nodes the core is asked for (breadth-first, most visited first); the core's own cap (MAX_TREE_VIEW_NODES). */
export const TREE_NODES = 20000;
/** At most this many nodes in view are drawn as SVG groups; more go on the canvas. */
export const DOM_BUDGET = 400;
/** Below this scale labels cannot be read: the canvas draws the view. */
export const SVG_MIN_SCALE = 0.3;
/** The SVG export builds this many nodes at a time. */
const EXPORT_SLICE = 500;
/** The zoom's range (screen px per layout px). */
const MAX_SCALE = 4;
/** The scale a focused node is shown at (at least). */
const FOCUS_SCALE = 1;

export class TreeView {
  /**
   * `root`: the element holding the view's markup (parts marked
   * `data-part`, see index.html); `onSelect(node)`: a node was clicked
   * (its state should be shown); `onChange()`: the view changed (for the URL).
   */
  constructor(root, { core, showError, onSelect, onChange, labels }) {
    this.root = root;
    // The core's labels (`limits().labels`), read when a tree is shown.
    this.labels = labels || (() => null);
    this.part = parts(root);
    this.core = core;
    this.showError = showError;
    this.onSelect = onSelect;
    this.onChange = onChange || (() => {});
    this.data = null;
    this.byId = new Map();
    this.expanded = new Set();
    this.selected = null;
    this.agents = [];
    this.run = null;
    this.layout = null;
    this.hits = [];
    this.hitSet = new Set();
    this.hit = null; // the current search hit's id
    this.mode = "svg";
    this.drawn = { nodes: [], edges: [] };
    /** Milliseconds of the last layout, overview and draw (for the benchmark). */
    this.timing = { layout: 0, overview: 0, draw: 0 };
    this.transform = zoomIdentity;
    this.size = null; // the frame's size, read once per resize
    this.guessed = false; // the view was made while the frame was hidden
    this.raf = 0; // a redraw asked for the next frame
    this.searchIndex = [];
    this.marked = -1; // the version whose hits the overview marks
    this.version = 0; // bumped when what a node looks like changes (layout, selection, search)
    this.groups = { version: -1, nodes: new Map(), edges: new Map() }; // the SVG elements drawn, by layout index
    this.session = new Session(); // late replies of calls for an earlier model are dropped
    this.frame = this.part("tree-frame");
    this.canvas = this.part("tree-canvas");
    this.layer = this.part("tree");
    this.minimap = new Minimap(this.part("tree-minimap"), (x, y) => this.centreOn(x, y, this.transform.k));
    this.#wireZoom();
    this.#wireControls();
    this.#renderLegend();
    if (typeof ResizeObserver === "function") new ResizeObserver(() => this.#resized()).observe(this.frame);
  }

  colourOf(name) {
    const a = this.agents.find((x) => x.name === name);
    return a ? a.colour : "#555";
  }

  labelOf(name) {
    const a = this.agents.find((x) => x.name === name);
    return a ? a.label : name || "";
  }

  /** Show the tree of `decision` of the run `run` ({handle, ...}); `select`: a node id. */
  async open(run, decision, { agents, minVisits = 1, select = null } = {}) {
    const t = this.session.begin();
    this.agents = agents || [];
    let data;
    try {
      data = await this.core.call("run_tree", [run.handle, decision, TREE_NODES, minVisits]);
    } catch (e) {
      if (!t.live()) return false;
      this.data = null;
      this.#empty(e.message);
      if (e.kind !== "invalid" && e.kind !== "limit" && e.kind !== "cancelled") this.showError("Cannot show the tree", e);
      return false;
    }
    if (!t.live()) return false;
    this.run = run;
    this.data = data;
    this.byId = new Map(data.nodes.map((n) => [n.id, n]));
    this.searchIndex = searchIndex(data.nodes);
    this.selected = select !== null && this.byId.has(select) ? select : null;
    this.expanded = initialExpansion(data.nodes, this.byId);
    if (this.selected !== null) reveal(this.expanded, this.byId, this.selected);
    this.#fillAgents();
    this.#runSearch();
    this.#relayout();
    this.#home();
    this.#renderCaption();
    this.#renderWhy();
    this.#renderNode();
    this.#renderCrumbs();
    return true;
  }

  clear() {
    this.session.begin();
    this.data = null;
    this.selected = null;
    this.#empty("Open a decision's search tree from the transcript (“Open its search tree”).");
  }

  #empty(message) {
    this.layout = null;
    this.layer.replaceChildren(h("p", { class: "hint" }, message));
    this.layer.dataset.drawn = "0";
    this.#clearCanvas();
    this.minimap.clear();
    this.part("tree-caption").textContent = "";
    this.part("tree-why").replaceChildren();
    this.part("tree-node").replaceChildren();
    this.part("tree-crumbs").replaceChildren();
    this.part("tree-status").textContent = "";
    this.part("tree-hits").textContent = "";
  }

  // ------------------------------------------------------------ unfolding --

  /** Every drawn leaf that has children unfolds them (one level deeper). */
  expandMore() {
    if (!this.data) return;
    this.expanded = expandOneLevel(this.data.nodes, this.byId, this.expanded);
    this.#relayout();
    this.#draw();
  }

  /** Back to the first view's unfolding. */
  collapse() {
    if (!this.data) return;
    this.expanded = initialExpansion(this.data.nodes, this.byId);
    if (this.selected !== null) reveal(this.expanded, this.byId, this.selected);
    this.#relayout();
    this.#home();
  }

  /** Unfold the tree of the nodes with at least `min` visits (and what leads to the selection). */
  unfoldByVisits(min) {
    if (!this.data) return;
    this.expanded = expansionByVisits(this.data.nodes, this.byId, min);
    if (this.data.nodes.length) this.expanded.add(this.data.nodes[0].id);
    if (this.selected !== null) reveal(this.expanded, this.byId, this.selected);
    this.#relayout();
    this.fit();
  }

  /** Unfold every node that was sent. */
  unfoldAll() {
    if (!this.data) return;
    this.expanded = expansionAll(this.data.nodes);
    this.#relayout();
    this.fit();
  }

  /** Unfold the most visited path below the selected node (or the root), select and focus its end. */
  mostVisited() {
    if (!this.data || !this.data.nodes.length) return null;
    const from = this.selected !== null ? this.selected : this.data.nodes[0].id;
    const path = mostVisitedPath(this.byId, from);
    for (const n of path.slice(0, -1)) this.expanded.add(n.id);
    this.#relayout();
    const end = path[path.length - 1];
    this.#choose(end.id, { focus: true });
    return end.id;
  }

  // ----------------------------------------------------------- navigation --

  /** Select a node by id (e.g. from a link): unfold to it, show it, and centre it. */
  select(id) {
    if (!this.byId.has(id)) return false;
    this.#choose(id, { focus: true });
    return true;
  }

  /** Centre node `id` (unfolding to it) at a readable scale. */
  focus(id = this.selected) {
    if (id === null || !this.byId.has(id)) return false;
    const before = this.expanded.size;
    reveal(this.expanded, this.byId, id);
    if (this.expanded.size !== before) this.#relayout();
    const i = this.layout.indexOf(id);
    this.centreOn(this.layout.x[i], this.layout.y[i], Math.max(this.transform.k, FOCUS_SCALE));
    return true;
  }

  /** The whole unfolded tree in the frame (not larger than 1:1). */
  fit() {
    if (!this.layout) return;
    const { w, h } = this.#size();
    const b = this.layout.bounds;
    const pad = 12;
    const k = Math.min(1, (w - 2 * pad) / Math.max(1, b.x1 - b.x0), (h - 2 * pad) / Math.max(1, b.y1 - b.y0));
    this.#setTransform(zoomIdentity.translate((w - k * (b.x0 + b.x1)) / 2, (h - k * (b.y0 + b.y1)) / 2).scale(k));
  }

  /** Zoom by `factor` around the frame's centre. */
  zoomBy(factor) {
    if (!this.layout) return;
    const { w, h } = this.#size();
    this.zoom.scaleBy(select(this.frame), factor, [w / 2, h / 2]);
  }

  /** Move the view by (dx, dy) screen pixels. */
  panBy(dx, dy) {
    if (!this.layout) return;
    this.#setTransform(this.transform.translate(dx / this.transform.k, dy / this.transform.k));
  }

  /** Centre layout point (x, y) in the frame at scale `k`. */
  centreOn(x, y, k) {
    if (!this.layout) return;
    const { w, h } = this.#size();
    const kk = Math.min(MAX_SCALE, Math.max(this.#minScale(), k));
    this.#setTransform(zoomIdentity.translate(w / 2 - kk * x, h / 2 - kk * y).scale(kk));
  }

  /** Where node `id` is on the screen, relative to the frame ({x, y}), or null when not laid out. */
  screenOf(id) {
    const i = this.layout ? this.layout.indexOf(id) : -1;
    if (i < 0) return null;
    return { x: this.transform.applyX(this.layout.x[i]), y: this.transform.applyY(this.layout.y[i]) };
  }

  /** The viewport in layout coordinates: [x0, y0, x1, y1]. */
  viewport() {
    const { w, h } = this.#size();
    const t = this.transform;
    return [t.invertX(0), t.invertY(0), t.invertX(w), t.invertY(h)];
  }

  // --------------------------------------------------------------- search --

  /** Search nodes by action words and agent, highlight the hits, and return their ids (nextMatch goes to them). */
  find(text, agent = "") {
    this.part("tree-search").value = text;
    this.part("tree-agent").value = agent;
    this.#runSearch();
    this.#draw();
    return this.hits.slice();
  }

  /** Go to the next (step 1) or previous (step -1) search hit: unfold to it, select and centre it. */
  nextMatch(step = 1) {
    if (!this.hits.length) return null;
    this.hit = this.hits[nextHit(this.hits, this.hit, step)];
    this.#choose(this.hit, { focus: true });
    return this.hit;
  }

  /** Unfold the paths to every search hit. */
  unfoldMatches() {
    if (!this.hits.length) return;
    for (const id of this.hits) reveal(this.expanded, this.byId, id);
    this.#relayout();
    this.fit();
  }

  #runSearch() {
    const text = this.part("tree-search").value;
    const agent = this.part("tree-agent").value;
    this.hits = this.data ? search(this.data.nodes, { text, agent }, this.searchIndex) : [];
    this.hitSet = new Set(this.hits);
    if (!this.hitSet.has(this.hit)) this.hit = null;
    this.version++;
    this.#renderHits();
  }

  #renderHits() {
    const el = this.part("tree-hits");
    if (!this.hits.length) {
      const active = this.part("tree-search").value.trim() || this.part("tree-agent").value;
      el.textContent = active ? "no match" : "";
      return;
    }
    const at = this.hits.indexOf(this.hit);
    el.textContent = `${at >= 0 ? `${at + 1} of ` : ""}${this.hits.length} match${this.hits.length === 1 ? "" : "es"}`;
  }

  #fillAgents() {
    const sel = this.part("tree-agent");
    const names = [...new Set(this.data.nodes.map((n) => n.agent).filter(Boolean))];
    const keep = sel.value;
    sel.replaceChildren(h("option", { value: "" }, "any agent"), ...names.map((a) => h("option", { value: a }, this.labelOf(a))));
    sel.value = names.includes(keep) ? keep : "";
  }

  // -------------------------------------------------------------- drawing --

  #relayout() {
    this.version++;
    const t0 = performance.now();
    this.layout = layoutTree(this.data && this.data.nodes[0], this.byId, this.expanded, { hierarchy, tree });
    const t1 = performance.now();
    this.timing.layout = t1 - t0;
    this.zoom.scaleExtent([this.#minScale(), MAX_SCALE]);
    this.minimap.setLayout(this.layout, (n) => (n.kind === "predict" ? "#666" : this.colourOf(n.agent)));
    this.timing.overview = performance.now() - t1;
    this.#renderCaption();
  }

  /** The smallest scale: a little below the one that fits the whole tree. */
  #minScale() {
    if (!this.layout) return 0.01;
    const { w, h } = this.#size();
    const b = this.layout.bounds;
    const fit = Math.min((w - 24) / Math.max(1, b.x1 - b.x0), (h - 24) / Math.max(1, b.y1 - b.y0));
    return Math.max(1e-4, Math.min(0.5, fit / 2));
  }

  /**
   * The first view: the whole tree if it is readable so, else the root at
   * the left and its first three levels across the frame (not below 45%).
   */
  #home() {
    if (!this.layout || !this.layout.count) return this.#draw();
    if (this.selected !== null) return this.focus(this.selected);
    const { w, h } = this.#size();
    const b = this.layout.bounds;
    const fits = Math.min((w - 24) / (b.x1 - b.x0), (h - 24) / (b.y1 - b.y0));
    if (fits >= 0.6) return this.fit();
    const k = Math.max(0.45, Math.min(1, (w - 24) / (3 * COL + BOX.right - BOX.left)));
    this.#setTransform(zoomIdentity.translate(12 - k * b.x0, h / 2 - k * this.layout.y[0]).scale(k));
  }

  /** The frame's size, read once per resize (reading it after a redraw would force a page layout). */
  #size() {
    if (!this.size || !this.size.w) this.size = { w: this.frame.clientWidth, h: this.frame.clientHeight };
    if (!this.size.w) this.guessed = true; // hidden: a view made now is redone when the frame shows
    return { w: this.size.w || 600, h: this.size.h || 400 };
  }

  #resized() {
    this.size = null;
    if (!this.frame.clientWidth) return; // the tab is hidden
    const guessed = this.guessed;
    this.guessed = false;
    if (this.layout) {
      this.zoom.scaleExtent([this.#minScale(), MAX_SCALE]);
      this.minimap.setLayout(this.layout, (n) => (n.kind === "predict" ? "#666" : this.colourOf(n.agent)));
      if (guessed) return this.#home();
    }
    this.#draw();
  }

  #setTransform(t) {
    this.zoom.transform(select(this.frame), t); // fires the zoom event, which draws
  }

  #wireZoom() {
    this.zoom = d3zoom()
      .scaleExtent([0.01, MAX_SCALE])
      .on("zoom", (e) => {
        this.transform = e.transform;
        if (e.sourceEvent) this.#schedule();
        else this.#draw();
      });
    select(this.frame).call(this.zoom).on("dblclick.zoom", null);
  }

  #schedule() {
    if (this.raf) return;
    this.raf = requestAnimationFrame(() => {
      this.raf = 0;
      this.#draw();
    });
  }

  #clearCanvas() {
    const ctx = this.canvas.getContext("2d");
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.clearRect(0, 0, this.canvas.width, this.canvas.height);
  }

  /** Draw what is in the viewport: SVG groups when few, else the canvas. */
  #draw() {
    if (this.raf) {
      cancelAnimationFrame(this.raf);
      this.raf = 0;
    }
    if (!this.layout) return;
    if (!this.layout.count) {
      this.layer.replaceChildren(h("p", { class: "hint" }, "This tree is empty."));
      this.layer.dataset.drawn = "0";
      return;
    }
    const t0 = performance.now();
    const { w, h: height } = this.#size();
    const dpr = globalThis.devicePixelRatio || 1;
    if (this.canvas.width !== Math.round(w * dpr) || this.canvas.height !== Math.round(height * dpr)) {
      this.canvas.width = Math.round(w * dpr);
      this.canvas.height = Math.round(height * dpr);
      this.canvas.style.width = `${w}px`;
      this.canvas.style.height = `${height}px`;
    }
    const t = this.transform;
    const [x0, y0, x1, y1] = this.viewport();
    const nodes = this.layout.nodesIn(x0, y0, x1, y1);
    const edges = this.layout.edgesIn(x0, y0, x1, y1);
    this.drawn = { nodes, edges };
    const opts = this.#drawOptions();
    this.#clearCanvas();
    const svgMode = nodes.length <= DOM_BUDGET && t.k >= SVG_MIN_SCALE;
    const layers = this.#svgLayers(w, height, !svgMode);
    if (svgMode) {
      this.mode = "svg";
      layers.view.setAttribute("transform", `translate(${t.x},${t.y}) scale(${t.k})`);
      // Keep the groups still in view, add the new ones, drop the rest.
      const sync = (cache, wanted, parent, make) => {
        const keep = new Set(wanted);
        for (const [i, els] of cache) {
          if (keep.has(i)) continue;
          for (const el of els) el.remove();
          cache.delete(i);
        }
        for (const i of wanted) {
          if (cache.has(i)) continue;
          const els = make(i);
          parent.append(...els);
          cache.set(i, els);
        }
      };
      sync(this.groups.edges, edges, layers.edges, (c) => edgeElements(this.layout, c));
      sync(this.groups.nodes, nodes, layers.nodes, (i) => [this.#nodeElement(i, opts, true)]);
    } else {
      this.mode = "canvas";
      const ctx = this.canvas.getContext("2d");
      ctx.setTransform(dpr * t.k, 0, 0, dpr * t.k, dpr * t.x, dpr * t.y);
      drawCanvas(ctx, this.layout, edges, nodes, t, opts);
    }
    this.#refocus();
    this.layer.dataset.drawn = String(nodes.length);
    this.layer.dataset.mode = this.mode;
    if (this.marked !== this.version) {
      // The hits that are unfolded, marked on the overview (made again only when they change).
      this.marked = this.version;
      const marks = [];
      for (const id of this.hits) {
        const i = this.layout.indexOf(id);
        if (i >= 0) marks.push(i);
      }
      this.minimap.setMarks(marks, this.hit === null ? -1 : this.layout.indexOf(this.hit));
    }
    this.minimap.draw(x0, y0, x1, y1);
    this.timing.draw = performance.now() - t0;
    this.#renderStatus();
  }

  /**
   * The SVG layer (an svg with a viewport group holding the edges and the
   * nodes), made anew when what nodes look like changed or `empty`; the
   * keyboard focus stays on the node it was on.
   */
  #svgLayers(w, height, empty) {
    let svg = this.layer.firstElementChild;
    const stale = this.groups.version !== this.version || empty || !svg || svg.tagName !== "svg";
    if (!stale) {
      if (svg.getAttribute("width") !== String(w) || svg.getAttribute("height") !== String(height)) {
        svg.setAttribute("width", w);
        svg.setAttribute("height", height);
      }
      return this.groups.layers;
    }
    const focused = this.layer.contains(document.activeElement) ? document.activeElement.dataset.id : undefined;
    const edges = s("g", { class: "edges", fill: "none" });
    const nodes = s("g", { class: "nodes" });
    const view = s("g", {}, edges, nodes);
    svg = s("svg", { xmlns: "http://www.w3.org/2000/svg", width: w, height, class: "tree-svg", role: "group", "aria-label": "Search tree nodes in view" }, view);
    this.layer.replaceChildren(svg);
    this.groups = { version: this.version, nodes: new Map(), edges: new Map(), layers: { svg, view, edges, nodes }, focused };
    return this.groups.layers;
  }

  /** Give the keyboard focus back to the node that had it before the layer was made anew. */
  #refocus() {
    const id = this.groups.focused;
    if (id === undefined) return;
    this.groups.focused = undefined;
    const again = this.layer.querySelector(`g.node[data-id="${id}"]`);
    if (again) again.focus({ preventScroll: true });
  }

  #drawOptions() {
    return {
      selected: this.selected,
      hits: this.hitSet,
      current: this.hit,
      expanded: this.expanded,
      colourOf: (a) => this.colourOf(a),
      labelOf: (a) => this.labelOf(a),
      kindLabels: this.labels()?.node_kind,
    };
  }

  #nodeElement(i, opts, focusable, layout = this.layout) {
    const id = layout.nodes[i].id;
    return nodeElement(layout, i, { ...opts, match: opts.hits.has(id), current: opts.current === id, focusable });
  }

  #renderStatus() {
    const d = this.data;
    if (!d) return;
    const k = this.transform.k;
    this.part("tree-zoom-level").textContent = `${Math.round(100 * k)}%`;
    this.part("tree-status").textContent =
      `${this.layout.count} of ${d.nodes.length} loaded nodes unfolded; ${this.drawn.nodes.length} in view` +
      `${this.mode === "canvas" ? " (overview: zoom in or click a node to work with it)" : ""}.`;
  }

  // ----------------------------------------------------------- selection --

  /** Make `id` the selected node: unfold to it, redraw, show its state; `focus`: centre it. */
  #choose(id, { focus = false, toggle = false } = {}) {
    const n = this.byId.get(id);
    if (!n) return;
    let changed = false;
    if (toggle && this.selected === id && this.expanded.has(id)) {
      this.expanded.delete(id);
      changed = true;
    } else if (toggle && n.children.length && !this.expanded.has(id)) {
      this.expanded.add(id);
      changed = true;
    }
    const before = this.expanded.size;
    reveal(this.expanded, this.byId, id);
    if (this.expanded.size !== before || this.layout.indexOf(id) < 0) changed = true;
    this.selected = id;
    if (this.hitSet.has(id)) this.hit = id;
    this.version++;
    this.#renderHits();
    if (changed) this.#relayout();
    if (focus) this.focus(id);
    else this.#draw();
    this.#renderNode();
    this.#renderCrumbs();
    this.onSelect(n);
    this.onChange();
  }

  /** A click on the frame: a node's group (SVG), or the nearest node (canvas). */
  #clicked(e) {
    if (!this.layout) return;
    const g = e.target.closest && e.target.closest("g.node");
    if (g && this.layer.contains(g)) {
      this.#choose(Number(g.dataset.id), { toggle: true });
      return;
    }
    if (this.mode !== "canvas") return;
    const r = this.frame.getBoundingClientRect();
    const t = this.transform;
    const lx = t.invertX(e.clientX - r.left);
    const ly = t.invertY(e.clientY - r.top);
    const reach = Math.max(14, 6 / t.k);
    let best = -1;
    let bestD = Infinity;
    for (const i of this.layout.nodesIn(lx - reach, ly - reach, lx + reach, ly + reach)) {
      const d = Math.hypot(this.layout.x[i] - lx, this.layout.y[i] - ly);
      if (d < bestD && d <= reach) {
        bestD = d;
        best = i;
      }
    }
    if (best >= 0) this.#choose(this.layout.nodes[best].id, { focus: true });
  }

  /** Keys on a focused node: Enter/Space select (and fold/unfold), arrows move along the tree. */
  #nodeKey(e, id) {
    const i = this.layout.indexOf(id);
    if (i < 0) return false;
    let to = null;
    if (e.key === "Enter" || e.key === " ") {
      this.#choose(id, { toggle: true });
      return true;
    }
    if (e.key === "ArrowLeft" && this.layout.parent[i] >= 0) to = this.layout.nodes[this.layout.parent[i]].id;
    else if (e.key === "ArrowRight") {
      const n = this.layout.nodes[i];
      const first = n.children.find((c) => this.byId.has(c));
      if (first !== undefined) to = first;
    } else if (e.key === "ArrowUp" || e.key === "ArrowDown") {
      const { start, end } = this.layout.columns[this.layout.depth[i]];
      const at = i + (e.key === "ArrowUp" ? -1 : 1);
      if (at >= start && at < end) to = this.layout.nodes[at].id;
    } else return false;
    if (to !== null) {
      this.#choose(to, { focus: true });
      const g = this.layer.querySelector(`g.node[data-id="${to}"]`);
      if (g) g.focus({ preventScroll: true });
    }
    return true;
  }

  #frameKey(e) {
    const node = e.target.closest && e.target.closest("g.node");
    if (node && this.#nodeKey(e, Number(node.dataset.id))) {
      e.preventDefault();
      return;
    }
    if (e.target !== this.frame) return;
    const pan = 60;
    const keys = {
      // Into the tree: the selected node (or the root), centred, its group focused.
      Enter: () => {
        const id = this.selected !== null ? this.selected : this.data && this.data.nodes.length ? this.data.nodes[0].id : null;
        if (id === null || !this.focus(id)) return;
        const g = this.layer.querySelector(`g.node[data-id="${id}"]`);
        if (g) g.focus({ preventScroll: true });
      },
      "+": () => this.zoomBy(1.25),
      "=": () => this.zoomBy(1.25),
      "-": () => this.zoomBy(0.8),
      f: () => this.fit(),
      c: () => this.focus(),
      ArrowLeft: () => this.panBy(pan, 0),
      ArrowRight: () => this.panBy(-pan, 0),
      ArrowUp: () => this.panBy(0, pan),
      ArrowDown: () => this.panBy(0, -pan),
    };
    if (keys[e.key]) {
      e.preventDefault();
      keys[e.key]();
    }
  }

  #wireControls() {
    const on = (name, f) => this.part(name).addEventListener("click", f);
    on("tree-expand", () => this.expandMore());
    on("tree-collapse", () => this.collapse());
    on("tree-path", () => this.mostVisited());
    on("tree-unfold", () => this.unfoldByVisits(Math.max(1, Number(this.part("tree-unfold-visits").value) || 1)));
    on("tree-all", () => this.unfoldAll());
    on("tree-svg", () => this.#exportSvg());
    on("tree-dot", () => this.#exportDot());
    on("tree-zoom-in", () => this.zoomBy(1.25));
    on("tree-zoom-out", () => this.zoomBy(0.8));
    on("tree-fit", () => this.fit());
    on("tree-focus", () => this.focus());
    on("tree-prev", () => this.nextMatch(-1));
    on("tree-unfold-hits", () => this.unfoldMatches());
    this.part("tree-search-form").addEventListener("submit", (e) => {
      e.preventDefault();
      this.nextMatch(1);
    });
    const searchNow = () => {
      this.#runSearch();
      this.#draw();
    };
    this.part("tree-search").addEventListener("input", searchNow);
    this.part("tree-agent").addEventListener("change", searchNow);
    this.frame.addEventListener("click", (e) => this.#clicked(e));
    this.frame.addEventListener("keydown", (e) => this.#frameKey(e));
  }

  // --------------------------------------------------------------- panels --

  #renderCrumbs() {
    const ol = this.part("tree-crumbs");
    if (this.selected === null) {
      ol.replaceChildren(h("li", { class: "hint" }, "Select a node to see its path from the root."));
      return;
    }
    const path = pathTo(this.byId, this.selected);
    ol.replaceChildren(
      ...path.map((n, i) =>
        h(
          "li",
          {},
          h(
            "button",
            {
              type: "button",
              class: `crumb ${n.kind}`,
              dataset: { id: String(n.id) },
              "aria-current": i === path.length - 1 ? "true" : null,
              title: `${kindLabel(n.kind, this.labels()?.node_kind)} #${n.id}`,
              onclick: () => this.#choose(n.id, { focus: true }),
            },
            short(titleOf(n, (a) => this.labelOf(a)), 28),
          ),
        ),
      ),
    );
  }

  #renderLegend() {
    const item = (kind, text) =>
      h("span", { class: "item" }, s("svg", { width: 26, height: 24, viewBox: "-13 -12 26 24", "aria-hidden": "true" }, shape(kind, "#333", false)), text);
    const line = (w, colour) => s("line", { x1: 0, y1: 5, x2: 30, y2: 5, stroke: colour, "stroke-width": w });
    const edge = (w, text, both = false) =>
      h(
        "span",
        { class: "item" },
        s("svg", { width: 30, height: 10, "aria-hidden": "true" }, line(w, w > 2 ? "#333" : "#888"), both ? line(1, "#fff") : null),
        text,
      );
    this.part("tree-legend").replaceChildren(
      item("root_decision", "root: the agent's decision"),
      item("split", "split: after an action"),
      item("predict", "predict: one possible situation"),
      item("decision", "decision: an agent's choice"),
      edge(4, "subjective: the acting agent's own view"),
      edge(1, "objective: the view from above"),
      edge(4, "both: the acting agent's view is the view from above", true),
    );
  }

  #renderCaption() {
    const d = this.data;
    if (!d) return;
    const r = d.record;
    const loaded = d.nodes.length;
    const unfolded = this.layout ? this.layout.count : 0;
    this.part("tree-caption").textContent =
      `Decision #${d.decision}: ${r.agent} searched ${r.iterations} iterations` +
      `${r.subroutine ? ` (${r.subroutine})` : ""} and chose ${r.action ? `“${r.action}”` : "to wait"}. ` +
      `The tree has ${d.total_nodes} nodes${loaded < d.total_nodes ? `; the ${loaded} most visited are loaded` : ""}, ${unfolded} of them unfolded. ` +
      "Drag to pan, wheel to zoom; click a node to see its state in the belief model, click it again to fold it.";
  }

  #renderWhy() {
    const d = this.data;
    const rec = d.record;
    const root = d.nodes[0];
    const words = new Map();
    for (const c of root ? root.children : []) {
      const n = this.byId.get(c);
      if (n && n.action) words.set(n.action, n.words || n.action);
    }
    const max = Math.max(1, ...rec.root.map((r) => r.visits));
    const rows = rec.root.map((r) =>
      h(
        "tr",
        { class: r.action === rec.action ? "chosen" : null },
        h("td", {}, r.action === rec.action ? "▶ " : "", words.get(r.action) || r.action, h("code", { class: "machine" }, r.action)),
        h("td", { class: "num" }, score(r.score)),
        h("td", { class: "num" }, String(r.visits)),
        h("td", { class: "bar" }, h("span", { style: { width: `${((100 * r.visits) / max).toFixed(1)}%` } })),
      ),
    );
    this.part("tree-why").replaceChildren(
      rows.length
        ? h(
            "table",
            { class: "why-table" },
            h("thead", {}, h("tr", {}, h("th", {}, "action"), h("th", {}, "score"), h("th", {}, "visits"), h("th", {}, ""))),
            h("tbody", {}, rows),
          )
        : h("p", { class: "hint" }, "No actions at the root."),
      h("p", { class: "hint" }, rec.action ? `Chosen: the best score (ties broken by the seed); noop means waiting.` : "Nothing was worth more than waiting."),
    );
  }

  #renderNode() {
    const box = this.part("tree-node");
    const n = this.selected !== null ? this.byId.get(this.selected) : null;
    if (!n) {
      box.replaceChildren(h("p", { class: "hint" }, "No node selected: click one to see its state on the right."));
      return;
    }
    box.replaceChildren(
      h(
        "p",
        {},
        h("strong", {}, `${kindLabel(n.kind, this.labels()?.node_kind)} node #${n.id}`),
        n.words ? ` — ${n.words}` : n.agent ? ` — ${this.labelOf(n.agent)}` : "",
      ),
      h("p", { class: "chain-words" }, "Seen as: ", h("strong", {}, n.chain_words ? `${n.chain_words} …` : "the root's view")),
      h(
        "p",
        { class: "hint" },
        `score ${score(n.score)}, ${n.visits} visits, ${n.depth} action${n.depth === 1 ? "" : "s"} from the root` +
          `${n.view === "both" ? ", subjective and objective edge from its parent (the same state)" : n.view ? `, ${n.view} edge from its parent` : ""}${n.terminal ? ", terminal" : ""}${n.revision ? ", implicit belief revision (scored 0)" : ""}.`,
      ),
    );
  }

  // -------------------------------------------------------------- exports --

  async #exportDot() {
    if (!this.data || !this.run) return;
    try {
      const dot = await this.core.call("run_tree_dot", [this.run.handle, this.data.decision, 300, 1]);
      download(`tree-decision-${this.data.decision}.dot`, "text/vnd.graphviz", dot);
    } catch (e) {
      this.showError("Cannot export the tree", e);
    }
  }

  /**
   * The unfolded tree (every unfolded node, not only those in view) as a
   * standalone SVG document. Made in slices of EXPORT_SLICE nodes with a
   * pause between them, so a tree of 10^4 nodes (seconds of work) does not
   * freeze the page; each slice is a group of its own.
   */
  async svgDocument() {
    if (!this.layout) return null;
    const layout = this.layout;
    const b = layout.bounds;
    const pad = 12;
    const width = Math.ceil(b.x1 - b.x0 + 2 * pad);
    const height = Math.ceil(b.y1 - b.y0 + 2 * pad);
    const opts = this.#drawOptions();
    const xml = new XMLSerializer();
    const pause = () => new Promise((r) => setTimeout(r, 0));
    const slices = async (make) => {
      const out = [];
      for (let start = 0; start < layout.count; start += EXPORT_SLICE) {
        const g = s("g", {});
        for (let i = start; i < Math.min(layout.count, start + EXPORT_SLICE); i++) make(g, i);
        out.push(xml.serializeToString(g));
        await pause();
      }
      return out.join("\n");
    };
    const edges = await slices((g, i) => {
      if (layout.parent[i] >= 0) g.append(...edgeElements(layout, i));
    });
    const nodes = await slices((g, i) => g.append(this.#nodeElement(i, opts, false, layout)));
    const shell = xml.serializeToString(
      s(
        "svg",
        { xmlns: "http://www.w3.org/2000/svg", width, height, viewBox: `0 0 ${width} ${height}`, class: "tree-svg" },
        s("rect", { x: 0, y: 0, width, height, fill: "#fff" }),
        s("g", { transform: `translate(${pad - b.x0},${pad - b.y0})` }, s("g", { class: "edges", fill: "none" }, "EDGES"), s("g", { class: "nodes" }, "NODES")),
      ),
    );
    return shell.replace("EDGES", () => edges).replace("NODES", () => nodes);
  }

  async #exportSvg() {
    const button = this.part("tree-svg");
    button.disabled = true;
    try {
      const text = await this.svgDocument();
      if (text) download(`tree-decision-${this.data ? this.data.decision : 0}.svg`, "image/svg+xml", text);
    } finally {
      button.disabled = false;
    }
  }
}

