// web/render/model.js sanitizeSvg: the security boundary between Graphviz's
// SVG text and the page. Tried on a small stand-in for the DOM (children,
// attributes, remove) so that it runs in Node with no dependency.
import { test } from "node:test";
import assert from "node:assert/strict";
import { sanitizeSvg } from "../../web/render/model.js";

/** A tiny element: localName, attributes [{name, value}], children, remove(). */
function el(localName, attrs = {}, ...children) {
  const e = {
    localName,
    parent: null,
    children: [],
    attrs: new Map(Object.entries(attrs)),
    get attributes() {
      return [...this.attrs].map(([name, value]) => ({ name, value }));
    },
    removeAttribute(name) {
      this.attrs.delete(name);
    },
    remove() {
      if (this.parent) this.parent.children = this.parent.children.filter((c) => c !== this);
    },
  };
  for (const c of children) {
    c.parent = e;
    e.children.push(c);
  }
  return e;
}

const names = (e) => [e.localName, ...e.children.flatMap(names)];

test("active elements go, at any depth and in any case", () => {
  const svg = el(
    "svg",
    {},
    el("g", { class: "node" }, el("title", {}), el("script", {}), el("ellipse", {}), el("g", {}, el("foreignObject", {}, el("iframe", {})), el("SCRIPT", {}))),
    el("style", {}),
    el("use", { href: "#a" }),
    el("image", {}),
    el("animate", {}),
    el("set", {}),
    el("object", {}),
    el("embed", {}),
    el("text", {}),
  );
  assert.equal(sanitizeSvg(svg), svg);
  assert.deepEqual(names(svg), ["svg", "g", "title", "ellipse", "g", "text"]);
});

test("event handlers and outside links go; fragment links and plain attributes stay", () => {
  const a = el("a", { href: " javascript:alert(1)", "xlink:href": "https://example.org/", onclick: "x()", class: "k" });
  const b = el("a", { href: "#w1", "xlink:href": " #w2", ONMOUSEOVER: "x()", fill: "red" });
  const svg = el("svg", { onload: "x()", width: "10" }, a, b);
  sanitizeSvg(svg);
  assert.deepEqual(svg.attributes.map((x) => x.name), ["width"]);
  assert.deepEqual(a.attributes.map((x) => x.name), ["class"]);
  assert.deepEqual(b.attributes, [{ name: "href", value: "#w1" }, { name: "xlink:href", value: " #w2" }, { name: "fill", value: "red" }]);
});
