// Small DOM helpers. Text from files and people goes in with textContent /
// text nodes only: `h()` turns strings into text nodes, never into markup.

export const $ = (id) => document.getElementById(id);

/**
 * A view's parts: `part(name)` is the element marked `data-part="name"`
 * inside `root` (so a view works on any copy of its markup, not on
 * global ids). A missing part is an error that names it.
 */
export function parts(root) {
  return (name) => {
    const el = root.querySelector(`[data-part="${name}"]`);
    if (!el) throw new Error(`the view's markup lacks its part "${name}"`);
    return el;
  };
}

/** Replace the children of `el` (strings become text nodes; null, undefined and false are left out). */
export function fill(el, ...children) {
  el.replaceChildren(...children.flat(Infinity).filter((c) => c !== null && c !== undefined && c !== false));
}

/** A DOM element with properties and children (strings become text nodes). */
export function h(tag, props = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(props)) {
    if (v === undefined || v === null || v === false) continue;
    if (k === "class") e.className = v;
    else if (k === "dataset") Object.assign(e.dataset, v);
    else if (k === "style" && typeof v === "object") Object.assign(e.style, v);
    else if (k.startsWith("on")) e.addEventListener(k.slice(2), v);
    else if (k in e && typeof v !== "string") e[k] = v;
    else e.setAttribute(k, v === true ? "" : v);
  }
  for (const c of children.flat(Infinity)) if (c !== null && c !== undefined && c !== false) e.append(c);
  return e;
}

const SVG_NS = "http://www.w3.org/2000/svg";

/** An SVG element with attributes and children. */
export function s(tag, attrs = {}, ...children) {
  const e = document.createElementNS(SVG_NS, tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (v === undefined || v === null || v === false) continue;
    if (k.startsWith("on")) e.addEventListener(k.slice(2), v);
    else e.setAttribute(k, String(v));
  }
  for (const c of children.flat(Infinity)) if (c !== null && c !== undefined && c !== false) e.append(c);
  return e;
}

/** Offer `text` as a file download. */
export function download(name, type, text) {
  const url = URL.createObjectURL(new Blob([text], { type }));
  const a = h("a", { href: url, download: name });
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 1000);
}

/** A file-name-safe version of `name`. */
export function safeName(name) {
  return String(name).replace(/[^A-Za-z0-9_.-]+/g, "_").replace(/^_+|_+$/g, "") || "epike";
}

/** "Robot thinks Human thinks" from labels. */
export function thinks(labels) {
  return labels.map((l) => `${l} thinks`).join(" ");
}

/** A number for people: 0.912, 1, 0. */
export function score(x) {
  if (typeof x !== "number" || !Number.isFinite(x)) return String(x);
  return x === Math.round(x) ? String(x) : x.toFixed(3);
}
