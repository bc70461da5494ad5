// How a search-tree node and edge look, in SVG (the interactive layer and
// the export) and on a canvas (the overview of thousands of nodes): the
// paper's shapes (Fig. 2 of "Adaptation and Communication in Human-Robot
// Teaming to Handle Discrepancies in Agents' Beliefs about Plans",
// arXiv 2307.03362): root decision a bold circle, split a diamond, predict
// a square, decision a circle; edges thick for the acting agent's own
// (subjective) view, thin for the view from above (objective), and thick
// with a thin white core for both (one split node that is both views, as
// they are the same state).

import { s, score } from "../lib/dom.js";
import { COL, BOX } from "./tree-layout.js";

const LABEL_CHARS = 34;

/**
 * A node kind as people read it: its label in `labels` (wire name -> label,
 * the core's `limits().labels.node_kind`), or the wire name when there is none.
 */
export function kindLabel(kind, labels) {
  return labels?.[kind] ?? kind;
}

/** An edge's stroke by the view of its child: {width, colour, core} (core: the white line of "both"). */
export function edgeStyle(view) {
  const thick = view === "subjective" || view === "both";
  return {
    width: thick ? 4 : view === "objective" ? 1 : view === "root" ? 2 : 1.2,
    colour: thick ? "#333" : "#888",
    core: view === "both",
  };
}

/** A node's first label line. */
export function titleOf(n, labelOf) {
  if (n.kind === "root_decision" || n.kind === "decision") return `${labelOf(n.agent)} decides`;
  if (n.kind === "predict") return "what happens next";
  return n.words || n.action || "";
}

/** A node's second label line: score, visits, terminal, belief revision. */
export function subOf(n) {
  return `${score(n.score)} · ${n.visits} visit${n.visits === 1 ? "" : "s"}${n.terminal ? " · terminal" : ""}${n.revision ? " · belief revision" : ""}`;
}

/** `text` cut to `n` characters with an ellipsis. */
export function short(text, n = LABEL_CHARS) {
  return text.length > n ? text.slice(0, n - 1) + "…" : text;
}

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

/** The SVG shape of a node kind, centred at 0,0. */
export function shape(kind, colour, selected) {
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

/** The edge's curve from (x1,y1) to (x2,y2) as SVG path data. */
export function edgePath(x1, y1, x2, y2) {
  const mid = (x1 + x2) / 2;
  return `M${x1},${y1}C${mid},${y1} ${mid},${y2} ${x2},${y2}`;
}

/** The SVG elements of the edge into child `c` of the layout (one, or two for "both"). */
export function edgeElements(layout, c) {
  const p = layout.parent[c];
  const n = layout.nodes[c];
  const st = edgeStyle(n.view);
  const d = edgePath(layout.x[p], layout.y[p], layout.x[c], layout.y[c]);
  const out = [s("path", { d, stroke: st.colour, "stroke-width": st.width, class: `edge ${n.view || "inner"}`, "data-to": n.id })];
  if (st.core) out.push(s("path", { d, stroke: "#fff", "stroke-width": 1, class: "edge-core" }));
  return out;
}

/**
 * The SVG group of node `i` of the layout, placed at its layout position.
 * `o`: {selected, match, current (the search's current hit), expanded (a
 * set of ids), colourOf(agent), labelOf(agent), kindLabels (wire name ->
 * label of node kinds, the core's), focusable}.
 */
export function nodeElement(layout, i, o) {
  const n = layout.nodes[i];
  const selected = o.selected === n.id;
  const colour = n.kind === "predict" ? "#666" : o.colourOf(n.agent);
  const hidden = n.children.length && !o.expanded.has(n.id) ? n.children.length : 0;
  const more = n.child_count > n.children.length ? n.child_count - n.children.length : 0;
  const title = titleOf(n, o.labelOf);
  const sub = subOf(n);
  const kind = kindLabel(n.kind, o.kindLabels);
  const cls = `node ${n.kind}${selected ? " selected" : ""}${o.match ? " match" : ""}${o.current ? " current" : ""}`;
  return s(
    "g",
    {
      class: cls,
      transform: `translate(${layout.x[i].toFixed(1)},${layout.y[i].toFixed(1)})`,
      tabindex: o.focusable ? 0 : null,
      role: o.focusable ? "button" : null,
      "data-id": n.id,
      "data-kind": n.kind,
      "aria-label": `${kind} node ${n.id}: ${title}; score ${score(n.score)}, ${n.visits} visits${o.match ? "; matches the search" : ""}`,
    },
    s("title", {}, `${kind} #${n.id}${n.chain_words ? " — " + n.chain_words + " …" : ""}\n${title}\n${sub}`),
    // Catches the pointer over the whole node (shape and labels).
    s("rect", { class: "hit", x: BOX.left, y: BOX.top, width: BOX.right - BOX.left, height: BOX.bottom - BOX.top, fill: "transparent" }),
    selected ? s("rect", { x: -16, y: -17, width: COL - 20, height: 34, rx: 5, fill: "#fff5cc", stroke: "#e0b400" }) : null,
    o.match ? s("circle", { class: "match-ring", r: 15, fill: "none", stroke: o.current ? "#d9480f" : "#f59f00", "stroke-width": o.current ? 4 : 3 }) : null,
    shape(n.kind, colour, selected),
    s("text", { x: 16, y: -3, "font-size": 12, fill: "#1d232b", ...halo(selected) }, short(title)),
    s(
      "text",
      { x: 16, y: 11, "font-size": 10.5, fill: n.revision ? "#a12a2a" : "#5b6470", ...halo(selected) },
      sub + (hidden ? `  ▸ ${hidden} more` : more ? `  (${more} more not shown)` : ""),
    ),
  );
}

/** Trace the outline of a node kind's shape at (x, y) on a canvas path (size scaled by `r`). */
export function traceShape(ctx, kind, x, y, r = 1) {
  switch (kind) {
    case "root_decision":
      ctx.moveTo(x + 11 * r, y);
      ctx.arc(x, y, 11 * r, 0, 2 * Math.PI);
      break;
    case "split":
      ctx.moveTo(x, y - 10 * r);
      ctx.lineTo(x + 10 * r, y);
      ctx.lineTo(x, y + 10 * r);
      ctx.lineTo(x - 10 * r, y);
      ctx.closePath();
      break;
    case "predict":
      ctx.rect(x - 8 * r, y - 8 * r, 16 * r, 16 * r);
      break;
    default:
      ctx.moveTo(x + 8 * r, y);
      ctx.arc(x, y, 8 * r, 0, 2 * Math.PI);
  }
}

/**
 * Draw edges (child indices `edges`) and nodes (indices `nodes`, by depth
 * then y, as Layout.nodesIn gives them) of the layout on a canvas context
 * whose transform maps layout to screen by `t` ({k, y}: scale and vertical
 * offset). Strokes of one style go in one path, and of the nodes (and
 * edges) that would land on the same screen pixel row of a column only the
 * first is drawn, so tens of thousands of nodes draw in milliseconds; when
 * nodes are a few pixels across they are drawn as dots. `o` as for
 * nodeElement plus `hits` (a set of matching ids).
 */
export function drawCanvas(ctx, layout, edges, nodes, t, o) {
  const { x, y, parent, depth } = layout;
  const k = t.k;
  const px = 1 / k; // one screen pixel in layout units
  const row = (v) => Math.round(v * k + t.y);
  // Edges: skip one whose two ends are on the rows of the last one drawn in its column.
  const byStyle = new Map();
  let lastChild = NaN;
  let lastParent = NaN;
  let lastDepth = -1;
  for (const c of edges) {
    const rc = row(y[c]);
    const rp = row(y[parent[c]]);
    if (depth[c] === lastDepth && rc === lastChild && rp === lastParent) continue;
    lastDepth = depth[c];
    lastChild = rc;
    lastParent = rp;
    const view = layout.nodes[c].view || "inner";
    if (!byStyle.has(view)) byStyle.set(view, []);
    byStyle.get(view).push(c);
  }
  for (const [view, list] of byStyle) {
    const st = edgeStyle(view);
    const lines = st.core ? [[st.width, st.colour], [1, "#fff"]] : [[st.width, st.colour]];
    for (const [w, colour] of lines) {
      ctx.beginPath();
      for (const c of list) {
        const p = parent[c];
        const mid = (x[p] + x[c]) / 2;
        ctx.moveTo(x[p], y[p]);
        ctx.bezierCurveTo(mid, y[p], mid, y[c], x[c], y[c]);
      }
      ctx.lineWidth = Math.max(w, 0.6 * px);
      ctx.strokeStyle = colour;
      ctx.stroke();
    }
  }
  // Nodes by kind and colour, one per pixel row of a column.
  const dots = 10 * k < 3;
  const groups = new Map();
  let lastRow = NaN;
  lastDepth = -1;
  for (const i of nodes) {
    const r = row(y[i]);
    if (depth[i] === lastDepth && r === lastRow) continue;
    lastDepth = depth[i];
    lastRow = r;
    const n = layout.nodes[i];
    const colour = n.kind === "predict" ? "#666" : o.colourOf(n.agent);
    const key = `${dots ? "dot" : n.kind}|${colour}`;
    if (!groups.has(key)) groups.set(key, { kind: n.kind, colour, list: [] });
    groups.get(key).list.push(i);
  }
  for (const g of groups.values()) {
    if (dots) {
      ctx.fillStyle = g.colour;
      const d = 3 * px;
      for (const i of g.list) ctx.fillRect(x[i] - d / 2, y[i] - d / 2, d, d);
      continue;
    }
    ctx.beginPath();
    for (const i of g.list) traceShape(ctx, g.kind, x[i], y[i]);
    ctx.fillStyle = "#fff";
    ctx.fill();
    ctx.lineWidth = g.kind === "root_decision" ? 4 : 1.6;
    ctx.strokeStyle = g.colour;
    ctx.stroke();
  }
  // Matches and the selection on top, as rings that stay visible when small.
  const ring = (i, colour, width) => {
    ctx.beginPath();
    ctx.arc(x[i], y[i], Math.max(15, 4 * px), 0, 2 * Math.PI);
    ctx.lineWidth = Math.max(width, 1.5 * px);
    ctx.strokeStyle = colour;
    ctx.stroke();
  };
  if (o.hits.size || o.selected !== null) {
    for (const i of nodes) {
      const id = layout.nodes[i].id;
      if (o.hits.has(id)) ring(i, id === o.current ? "#d9480f" : "#f59f00", 3);
      if (id === o.selected) ring(i, "#000", 3);
    }
  }
  // Labels once they are big enough to read.
  if (k >= 0.55) {
    ctx.font = "12px Helvetica, Arial, sans-serif";
    ctx.fillStyle = "#1d232b";
    ctx.textBaseline = "alphabetic";
    for (const i of nodes) ctx.fillText(short(titleOf(layout.nodes[i], o.labelOf)), x[i] + 16, y[i] - 3);
  }
}
