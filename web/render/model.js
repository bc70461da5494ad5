// Drawing the belief model: the core's DOT (src/view/dot.rs) laid out by
// Graphviz in the layout worker arrives as SVG text; here it becomes DOM
// nodes (never innerHTML), is stripped of anything active, and is decorated
// with the view's designated, ruled-out and matching worlds.

const SVG_NS = "http://www.w3.org/2000/svg";

/** Elements that could run code or embed other documents. */
const FORBIDDEN = new Set(["script", "foreignobject", "iframe", "object", "embed", "use", "image", "style", "animate", "set"]);

/** Remove active content: forbidden elements, event handlers, non-fragment links. */
export function sanitizeSvg(root) {
  const walker = [root];
  while (walker.length) {
    const el = walker.pop();
    for (const child of [...el.children]) {
      if (FORBIDDEN.has(child.localName.toLowerCase())) child.remove();
      else walker.push(child);
    }
    for (const attr of [...el.attributes]) {
      const name = attr.name.toLowerCase();
      const value = attr.value.trim().toLowerCase();
      if (name.startsWith("on")) el.removeAttribute(attr.name);
      else if ((name === "href" || name.endsWith(":href")) && !value.startsWith("#")) el.removeAttribute(attr.name);
    }
  }
  return root;
}

/** SVG text from Graphviz as a sanitized <svg> element of this document. */
export function svgFromText(text) {
  const doc = new DOMParser().parseFromString(text, "image/svg+xml");
  const root = doc.documentElement;
  if (!root || root.namespaceURI !== SVG_NS || root.localName !== "svg" || doc.querySelector("parsererror")) {
    const detail = doc.querySelector("parsererror");
    throw new Error("the picture is not valid SVG" + (detail ? `: ${detail.textContent.trim().split("\n")[0]}` : ""));
  }
  return sanitizeSvg(document.importNode(root, true));
}

/** The Graphviz node groups of the picture by world index (node ids are `w<index>`). */
export function worldNodes(svg) {
  const out = new Map();
  for (const g of svg.querySelectorAll("g.node")) {
    const title = g.querySelector("title");
    const m = title && /^w(\d+)$/.exec(title.textContent.trim());
    if (m) out.set(Number(m[1]), g);
  }
  return out;
}

/**
 * Mark worlds: `designated` (the view's designated worlds), `considered`
 * (the others are faded), `matching` (null when no formula is shown),
 * `trueWorld` (null when the model is not the real situation's).
 */
export function decorate(svg, { designated = [], considered = null, matching = null, names = [], trueWorld = null }) {
  const nodes = worldNodes(svg);
  const des = new Set(designated);
  const con = considered ? new Set(considered) : null;
  const match = matching ? new Set(matching) : null;
  for (const [w, g] of nodes) {
    g.classList.toggle("designated", des.has(w));
    g.classList.toggle("ruled-out", con !== null && !con.has(w));
    g.classList.toggle("match", match !== null && match.has(w));
    g.classList.toggle("no-match", match !== null && !match.has(w));
    g.classList.toggle("true-world", trueWorld === w);
    g.dataset.world = String(w);
    if (names[w] !== undefined) g.dataset.name = names[w];
  }
  return nodes.size;
}

/**
 * Graphviz sizes boxes with its own font metrics (Arial's for Helvetica);
 * where the browser's font is wider (e.g. only DejaVu Sans installed), a
 * label would spill out of its box. Squeeze such lines to fit. The picture
 * must be in the document (it measures text).
 */
export function fitLabels(svg) {
  // Every measure first (one layout of the page), then every write: a write
  // between two measures would lay the page out again for the next one.
  const squeeze = [];
  for (const g of svg.querySelectorAll("g.node")) {
    const shape = g.querySelector("polygon, ellipse, path");
    if (!shape) continue;
    const box = shape.getBBox();
    const left = box.x + 4;
    const right = box.x + box.width - 4;
    for (const t of g.querySelectorAll("text")) {
      const x = Number(t.getAttribute("x"));
      const anchor = t.getAttribute("text-anchor") || "start";
      const room =
        anchor === "middle" ? 2 * Math.min(x - left, right - x) : anchor === "end" ? x - left : right - x;
      if (!(room > 0)) continue;
      if (t.getComputedTextLength() > room) squeeze.push([t, room]);
    }
  }
  for (const [t, room] of squeeze) {
    t.setAttribute("textLength", room.toFixed(2));
    t.setAttribute("lengthAdjust", "spacingAndGlyphs");
  }
  return squeeze.length;
}

/** A small inline SVG arrow for the legend: `double` for a double-headed one. */
export function legendArrow(colour, double) {
  const svg = document.createElementNS(SVG_NS, "svg");
  svg.setAttribute("width", "46");
  svg.setAttribute("height", "12");
  svg.setAttribute("viewBox", "0 0 46 12");
  svg.setAttribute("aria-hidden", "true");
  const line = document.createElementNS(SVG_NS, "line");
  for (const [k, v] of [["x1", double ? 8 : 2], ["y1", 6], ["x2", 38], ["y2", 6], ["stroke", colour], ["stroke-width", 1.6]]) {
    line.setAttribute(k, String(v));
  }
  svg.append(line);
  const head = (points) => {
    const p = document.createElementNS(SVG_NS, "polygon");
    p.setAttribute("points", points);
    p.setAttribute("fill", colour);
    svg.append(p);
  };
  head("36,2 44,6 36,10");
  if (double) head("10,2 2,6 10,10");
  return svg;
}
