// The search-tree explorer: the tree of one decision (the core's run_tree
// data), laid out with d3-hierarchy's tidy tree and drawn as SVG with the
// paper's node shapes (root decision: bold circle, split: diamond,
// predict: square, decision: circle) and edges (thick: subjective, thin:
// objective, thick with a thin white core: both — one split node that is
// the acting agent's view and the parent's, as they are the same state).
// Only the unfolded part is drawn, most visited children
// first, so trees of thousands of nodes stay readable: clicking a node
// shows its state and unfolds its children; clicking it again folds them.

import { tree as d3tree, hierarchy } from "../vendor/d3-hierarchy.mjs";
import { Session } from "../lib/session.js";
import { parts, h, s, download, score } from "../lib/dom.js";

const ROW = 40; // vertical distance between sibling nodes (px)
const COL = 250; // horizontal distance between depths (px)
const LABEL_CHARS = 34;
/** Most nodes the core is asked for (breadth-first, most visited first). */
export const TREE_NODES = 4000;

const KIND_NAMES = {
  root_decision: "root decision",
  split: "split",
  predict: "predict",
  decision: "decision",
};

// A label's font, with a halo of the background's colour under its glyphs:
// the edges leaving a node pass under its label (a thick or both edge would
// cross the text out otherwise).
function halo(selected) {
  return {
    "font-family": "Helvetica, Arial, sans-serif",
    stroke: selected ? "#fff5cc" : "#fff",
    "stroke-width": 3,
    "stroke-linejoin": "round",
    "paint-order": "stroke",
  };
}

function short(text, n = LABEL_CHARS) {
  return text.length > n ? text.slice(0, n - 1) + "…" : text;
}

/** The shape of a node kind, centred at 0,0. */
function shape(kind, colour, selected) {
  const stroke = selected ? "#000" : colour;
  const common = { stroke, fill: "#fff", class: "shape" };
  switch (kind) {
    case "root_decision":
      return s("circle", { ...common, r: 11, "stroke-width": selected ? 5 : 4 });
    case "split":
      return s("polygon", { ...common, points: "0,-10 10,0 0,10 -10,0", "stroke-width": selected ? 3 : 1.6 });
    case "predict":
      return s("rect", { ...common, x: -8, y: -8, width: 16, height: 16, "stroke-width": selected ? 3 : 1.6 });
    default:
      return s("circle", { ...common, r: 8, "stroke-width": selected ? 3 : 1.6 });
  }
}

export class TreeView {
  /**
   * `root`: the element holding the view's markup (parts marked
   * `data-part`, see index.html); `onSelect(node)`: a node was clicked
   * (its state should be shown); `onChange()`: the view changed (for the URL).
   */
  constructor(root, { core, showError, onSelect, onChange }) {
    this.root = root;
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
    this.session = new Session(); // late replies of calls for an earlier model are dropped
    this.part("tree-expand").addEventListener("click", () => this.expandMore());
    this.part("tree-collapse").addEventListener("click", () => {
      this.#initialExpansion();
      this.render();
    });
    this.part("tree-svg").addEventListener("click", () => this.#exportSvg());
    this.part("tree-dot").addEventListener("click", () => this.#exportDot());
    this.#renderLegend();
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
      this.part("tree").replaceChildren(h("p", { class: "hint" }, e.message));
      this.part("tree-caption").textContent = "";
      this.part("tree-why").replaceChildren();
      this.part("tree-node").replaceChildren();
      if (e.kind !== "invalid" && e.kind !== "limit" && e.kind !== "cancelled") this.showError("Cannot show the tree", e);
      return false;
    }
    if (!t.live()) return false;
    this.run = run;
    this.data = data;
    this.byId = new Map(data.nodes.map((n) => [n.id, n]));
    this.selected = null;
    this.#initialExpansion();
    if (select !== null && this.byId.has(select)) this.#reveal(select);
    this.selected = select !== null && this.byId.has(select) ? select : null;
    this.render();
    this.#renderCaption();
    this.#renderWhy();
    this.#renderNode();
    return true;
  }

  clear() {
    this.session.begin();
    this.data = null;
    this.selected = null;
    this.part("tree").replaceChildren(h("p", { class: "hint" }, "Open a decision's search tree from the transcript (“Open its search tree”)."));
    this.part("tree-caption").textContent = "";
    this.part("tree-why").replaceChildren();
    this.part("tree-node").replaceChildren();
  }

  /** The root, its actions, and the most visited path below each, three levels deep. */
  #initialExpansion() {
    this.expanded = new Set();
    if (!this.data || !this.data.nodes.length) return;
    const root = this.data.nodes[0];
    this.expanded.add(root.id);
    for (const c of root.children) {
      let at = this.byId.get(c);
      for (let depth = 0; at && depth < 3; depth++) {
        this.expanded.add(at.id);
        at = this.byId.get(at.children[0]);
      }
    }
  }

  /** Unfold the ancestors of a node. */
  #reveal(id) {
    let at = this.byId.get(id);
    while (at && at.parent !== null && at.parent !== undefined) {
      this.expanded.add(at.parent);
      at = this.byId.get(at.parent);
    }
  }

  /** Every drawn leaf that has children unfolds its most visited child. */
  expandMore() {
    if (!this.data) return;
    const leaves = [...this.#visible()].filter((n) => !this.expanded.has(n.id) && n.children.length);
    for (const n of leaves) this.expanded.add(n.id);
    this.render();
  }

  *#visible() {
    if (!this.data || !this.data.nodes.length) return;
    const stack = [this.data.nodes[0]];
    while (stack.length) {
      const n = stack.pop();
      yield n;
      if (this.expanded.has(n.id)) for (const c of n.children) if (this.byId.has(c)) stack.push(this.byId.get(c));
    }
  }

  #click(id) {
    const n = this.byId.get(id);
    if (!n) return;
    if (this.selected === id && this.expanded.has(id)) this.expanded.delete(id);
    else if (n.children.length) this.expanded.add(id);
    this.selected = id;
    this.render();
    this.#renderNode();
    this.onSelect(n);
    this.onChange();
  }

  /** Select a node by id (e.g. from a link). */
  select(id) {
    if (!this.byId.has(id)) return false;
    this.#reveal(id);
    this.#click(id);
    return true;
  }

  render() {
    const box = this.part("tree");
    if (!this.data || !this.data.nodes.length) {
      box.replaceChildren(h("p", { class: "hint" }, "This tree is empty."));
      return;
    }
    const root = hierarchy(this.data.nodes[0], (n) =>
      this.expanded.has(n.id) ? n.children.map((c) => this.byId.get(c)).filter(Boolean) : null,
    );
    d3tree().nodeSize([ROW, COL]).separation((a, b) => (a.parent === b.parent ? 1 : 1.25))(root);
    let minX = Infinity;
    let maxX = -Infinity;
    let maxY = 0;
    root.each((d) => {
      minX = Math.min(minX, d.x);
      maxX = Math.max(maxX, d.x);
      maxY = Math.max(maxY, d.y);
    });
    const pad = 24;
    const width = maxY + COL + pad * 2;
    const height = maxX - minX + ROW + pad * 2;
    const dx = pad + 14;
    const dy = pad - minX + ROW / 2;
    const edges = s("g", { class: "edges", fill: "none" });
    const nodes = s("g", { class: "nodes" });
    for (const link of root.links()) {
      const { source: a, target: b } = link;
      const view = b.data.view;
      const thick = view === "subjective" || view === "both";
      const width = thick ? 4 : view === "objective" ? 1 : view === "root" ? 2 : 1.2;
      const x1 = a.y + dx;
      const y1 = a.x + dy;
      const x2 = b.y + dx;
      const y2 = b.x + dy;
      const mid = (x1 + x2) / 2;
      const d = `M${x1},${y1}C${mid},${y1} ${mid},${y2} ${x2},${y2}`;
      edges.append(
        s("path", {
          d,
          stroke: thick ? "#333" : "#888",
          "stroke-width": width,
          class: `edge ${view || "inner"}`,
          "data-to": b.data.id,
        }),
      );
      // Both views in one edge: the thick line with a thin white core.
      if (view === "both") edges.append(s("path", { d, stroke: "#fff", "stroke-width": 1, class: "edge-core" }));
    }
    root.each((d) => {
      const n = d.data;
      const selected = this.selected === n.id;
      const colour = n.kind === "predict" ? "#666" : this.colourOf(n.agent);
      const hidden = n.children.length && !this.expanded.has(n.id) ? n.children.length : 0;
      const more = n.child_count > n.children.length ? n.child_count - n.children.length : 0;
      let title;
      if (n.kind === "root_decision") title = `${this.labelOf(n.agent)} decides`;
      else if (n.kind === "decision") title = `${this.labelOf(n.agent)} decides`;
      else if (n.kind === "predict") title = "what happens next";
      else title = n.words || n.action || "";
      const sub = `${score(n.score)} · ${n.visits} visit${n.visits === 1 ? "" : "s"}${n.terminal ? " · terminal" : ""}${n.revision ? " · belief revision" : ""}`;
      const g = s(
        "g",
        {
          class: `node ${n.kind}${selected ? " selected" : ""}`,
          transform: `translate(${(d.y + dx).toFixed(1)},${(d.x + dy).toFixed(1)})`,
          tabindex: 0,
          role: "button",
          "data-id": n.id,
          "data-kind": n.kind,
          "aria-label": `${KIND_NAMES[n.kind]} node ${n.id}: ${title}; score ${score(n.score)}, ${n.visits} visits`,
          onclick: () => this.#click(n.id),
          onkeydown: (e) => {
            if (e.key === "Enter" || e.key === " ") {
              e.preventDefault();
              this.#click(n.id);
            }
          },
        },
        s("title", {}, `${KIND_NAMES[n.kind]} #${n.id}${n.chain_words ? " — " + n.chain_words + " …" : ""}\n${title}\n${sub}`),
        selected ? s("rect", { x: -16, y: -17, width: COL - 20, height: 34, rx: 5, fill: "#fff5cc", stroke: "#e0b400" }) : null,
        shape(n.kind, colour, selected),
        s("text", { x: 16, y: -3, "font-size": 12, fill: "#1d232b", ...halo(selected) }, short(title)),
        s(
          "text",
          { x: 16, y: 11, "font-size": 10.5, fill: n.revision ? "#a12a2a" : "#5b6470", ...halo(selected) },
          sub + (hidden ? `  ▸ ${hidden} more` : more ? `  (${more} more not shown)` : ""),
        ),
      );
      nodes.append(g);
    });
    const svg = s(
      "svg",
      { xmlns: "http://www.w3.org/2000/svg", width, height, viewBox: `0 0 ${width} ${height}`, class: "tree-svg" },
      s("rect", { x: 0, y: 0, width, height, fill: "#fff" }),
      edges,
      nodes,
    );
    box.replaceChildren(svg);
    box.dataset.drawn = String(root.descendants().length);
    const sel = this.selected !== null ? svg.querySelector(`g.node[data-id="${this.selected}"]`) : null;
    if (sel && typeof sel.scrollIntoView === "function") sel.scrollIntoView({ block: "nearest", inline: "nearest" });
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
    const r = d.record;
    const shown = d.nodes.length;
    this.part("tree-caption").textContent =
      `Decision #${d.decision}: ${r.agent} searched ${r.iterations} iterations` +
      `${r.subroutine ? ` (${r.subroutine})` : ""} and chose ${r.action ? `“${r.action}”` : "to wait"}. ` +
      `The tree has ${d.total_nodes} nodes${shown < d.total_nodes ? `; the ${shown} most visited are here` : ""}. ` +
      "Click a node to see its state in the belief model; click it again to fold it.";
  }

  #renderWhy() {
    const d = this.data;
    const rec = d.record;
    const root = d.nodes[0];
    const words = new Map();
    for (const c of root.children) {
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
        h("strong", {}, `${KIND_NAMES[n.kind]} node #${n.id}`),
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

  async #exportDot() {
    if (!this.data || !this.run) return;
    try {
      const dot = await this.core.call("run_tree_dot", [this.run.handle, this.data.decision, 300, 1]);
      download(`tree-decision-${this.data.decision}.dot`, "text/vnd.graphviz", dot);
    } catch (e) {
      this.showError("Cannot export the tree", e);
    }
  }

  #exportSvg() {
    const svg = this.part("tree").querySelector("svg");
    if (!svg) return;
    const copy = svg.cloneNode(true);
    download(`tree-decision-${this.data ? this.data.decision : 0}.svg`, "image/svg+xml", new XMLSerializer().serializeToString(copy));
  }
}
