// The search tree's overview: the whole unfolded tree, a dot per node
// (drawn once per layout into a cached bitmap), and the viewport as a
// rectangle on top; a click or drag on it moves the view there.

/** The overview on `canvas`; `onPan(x, y)`: centre the view on layout point (x, y). */
export class Minimap {
  constructor(canvas, onPan) {
    this.canvas = canvas;
    this.onPan = onPan;
    this.layout = null;
    this.cache = null;
    this.map = { kx: 1, ky: 1, x: 0, y: 0 };
    this.marks = [];
    const go = (e) => {
      if (!this.layout) return;
      const r = canvas.getBoundingClientRect();
      const { kx, ky, x, y } = this.map;
      this.onPan((e.clientX - r.left - x) / kx, (e.clientY - r.top - y) / ky);
    };
    canvas.addEventListener("pointerdown", (e) => {
      canvas.setPointerCapture(e.pointerId);
      go(e);
      const move = (m) => go(m);
      const up = () => {
        canvas.removeEventListener("pointermove", move);
        canvas.removeEventListener("pointerup", up);
      };
      canvas.addEventListener("pointermove", move);
      canvas.addEventListener("pointerup", up);
    });
  }

  /**
   * A new layout: redraw the cached overview. The tree is stretched to the
   * overview's box (x and y scaled apart: search trees are far taller than
   * wide); of the lines and dots that land on a pixel already drawn only
   * the first is drawn. `colourOf(node)`: a dot's colour.
   */
  setLayout(layout, colourOf) {
    this.layout = layout;
    const w = this.canvas.clientWidth || 110;
    const h = this.canvas.clientHeight || 300;
    const dpr = globalThis.devicePixelRatio || 1;
    this.canvas.width = Math.round(w * dpr);
    this.canvas.height = Math.round(h * dpr);
    const b = layout.bounds;
    const pad = 4;
    const kx = (w - 2 * pad) / Math.max(1, b.x1 - b.x0);
    const ky = (h - 2 * pad) / Math.max(1, b.y1 - b.y0);
    this.map = { kx, ky, x: pad - b.x0 * kx, y: pad - b.y0 * ky };
    const off = document.createElement("canvas");
    off.width = this.canvas.width;
    off.height = this.canvas.height;
    const ctx = off.getContext("2d");
    ctx.scale(dpr, dpr);
    ctx.fillStyle = "#fff";
    ctx.fillRect(0, 0, w, h);
    const { x, y, parent } = layout;
    const W = Math.ceil(w) + 1;
    const X = (i) => Math.round(this.map.x + x[i] * kx);
    const Y = (i) => Math.round(this.map.y + y[i] * ky);
    const seen = new Uint8Array(W * (Math.ceil(h) + 1));
    const firsts = [];
    ctx.beginPath();
    for (let i = 0; i < layout.count; i++) {
      const X1 = X(i);
      const Y1 = Y(i);
      const at = Y1 * W + X1;
      if (seen[at]) continue;
      seen[at] = 1;
      firsts.push(i);
      const p = parent[i];
      if (p < 0) continue;
      ctx.moveTo(X(p), Y(p));
      ctx.lineTo(X1, Y1);
    }
    ctx.lineWidth = 0.5;
    ctx.strokeStyle = "#c3c9d1";
    ctx.stroke();
    const byColour = new Map();
    for (const i of firsts) {
      const c = colourOf(layout.nodes[i]);
      if (!byColour.has(c)) byColour.set(c, []);
      byColour.get(c).push(i);
    }
    for (const [colour, list] of byColour) {
      ctx.fillStyle = colour;
      for (const i of list) ctx.fillRect(X(i) - 1, Y(i) - 1, 2, 2);
    }
    this.cache = off;
  }

  /** Mark these layout indices (the search's hits) on the overview; `current`: the one to stand out. */
  setMarks(indices, current = -1) {
    this.marks = indices;
    this.current = current;
  }

  /** Draw the overview, the marks, and the viewport [x0,x1]×[y0,y1] (layout coordinates). */
  draw(x0, y0, x1, y1) {
    const ctx = this.canvas.getContext("2d");
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.clearRect(0, 0, this.canvas.width, this.canvas.height);
    if (!this.cache) return;
    ctx.drawImage(this.cache, 0, 0);
    const dpr = globalThis.devicePixelRatio || 1;
    ctx.scale(dpr, dpr);
    const { kx, ky, x, y } = this.map;
    if (this.marks.length) {
      const L = this.layout;
      ctx.fillStyle = "#f59f00";
      for (const i of this.marks) ctx.fillRect(x + L.x[i] * kx - 2, y + L.y[i] * ky - 1, 4, 2);
      if (this.current >= 0) {
        ctx.fillStyle = "#d9480f";
        ctx.fillRect(x + L.x[this.current] * kx - 3, y + L.y[this.current] * ky - 2, 6, 4);
      }
    }
    const rx = x + x0 * kx;
    const ry = y + y0 * ky;
    const rw = Math.max(3, (x1 - x0) * kx);
    const rh = Math.max(3, (y1 - y0) * ky);
    ctx.fillStyle = "rgba(43, 108, 176, 0.12)";
    ctx.fillRect(rx, ry, rw, rh);
    ctx.lineWidth = 1.5;
    ctx.strokeStyle = "#2b6cb0";
    ctx.strokeRect(rx, ry, rw, rh);
  }

  /** Nothing to show. */
  clear() {
    this.layout = null;
    this.cache = null;
    this.marks = [];
    this.draw(0, 0, 0, 0);
  }
}
