// The page: example chooser, belief-model picture with perspectives, formula
// box, error area. It talks only to two workers (worker-client.js): the core
// (epike wasm, worker.js) and the layout (Graphviz, layout-worker.js); no wasm
// runs on this thread. Every text that comes from a file or a person is put
// in the page with textContent or DOM APIs, never as HTML.

import { WorkerClient } from "./worker-client.js";
import { svgFromText, decorate, fitLabels, legendArrow } from "./render/model.js";

/** Largest model file the page sends to the core (the core's own limit, src/files). */
const MAX_MODEL_BYTES = 4 << 20;
/** Longest perspective chain offered ("R thinks H thinks R thinks …"). */
const MAX_CHAIN = 6;
/** How long a call runs before the page offers to cancel it (ms). */
const SHOW_BUSY_AFTER = 400;
const INDEX_URL = "domains/models/index.json";

const $ = (id) => document.getElementById(id);

/** A DOM element with properties and children (strings become text nodes). */
function h(tag, props = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(props)) {
    if (v === undefined || v === null || v === false) continue;
    if (k === "class") e.className = v;
    else if (k === "dataset") Object.assign(e.dataset, v);
    else if (k.startsWith("on")) e.addEventListener(k.slice(2), v);
    else if (k in e && typeof v !== "string") e[k] = v;
    else e.setAttribute(k, v === true ? "" : v);
  }
  for (const c of children.flat()) if (c !== null && c !== undefined && c !== false) e.append(c);
  return e;
}

const core = new WorkerClient("./worker.js", "epike");
const layout = new WorkerClient("./layout-worker.js", "layout");

const page = {
  index: null, // domains/models/index.json
  current: null, // {file, title, text, handle, data}
  perspective: [], // agent names
  view: null, // model_view reply for the current perspective
  svg: null, // the picture's <svg>
  formulaText: "", // last formula evaluated ("" = none)
  evaluation: null, // its evaluate reply, for the current perspective
  seq: 0, // increases with every load: late replies of older loads are dropped
};
// For the browser tests and for people poking at the page from the console.
window.epikePage = { core, layout, page };

// ------------------------------------------------------------ errors --

/** Show an error (a WorkerError's data or any Error) in the error area. */
function showError(title, err) {
  const data = err && err.data ? err.data : { message: err && err.message ? err.message : String(err) };
  if (data.kind === "cancelled") return;
  const box = $("errors");
  const item = h(
    "article",
    { class: "error" },
    h("h3", {}, title),
    data.location ? h("p", { class: "location" }, h("span", { class: "k" }, "Where: "), h("code", {}, data.location)) : null,
    h("p", { class: "message" }, data.message || "unknown error"),
    data.caret ? h("pre", { class: "caret" }, data.caret) : null,
    h("button", { type: "button", class: "dismiss", onclick: () => dismiss(item) }, "Dismiss"),
  );
  box.prepend(item);
  while (box.children.length > 5) box.lastElementChild.remove();
  box.hidden = false;
}

function dismiss(item) {
  item.remove();
  if (!$("errors").children.length) $("errors").hidden = true;
}

function clearErrors() {
  $("errors").replaceChildren();
  $("errors").hidden = true;
}

// ------------------------------------------------------------ status --

let busyTimer = null;

function updateStatus() {
  const busy = core.busy || layout.busy;
  const progress = core.progress || layout.progress;
  const bar = $("progress");
  if (progress && Number.isFinite(progress.total) && progress.total > 0) {
    bar.max = progress.total;
    bar.value = progress.done ?? 0;
  } else {
    bar.removeAttribute("value");
  }
  if (busy && !busyTimer) {
    busyTimer = setTimeout(() => {
      if (core.busy || layout.busy) {
        $("status").textContent = "Working…";
        bar.hidden = false;
        $("cancel").hidden = false;
        document.body.dataset.busy = "true";
      }
    }, SHOW_BUSY_AFTER);
  }
  if (!busy) {
    clearTimeout(busyTimer);
    busyTimer = null;
    bar.hidden = true;
    $("cancel").hidden = true;
    delete document.body.dataset.busy;
    $("status").textContent = readyText();
  }
}

function readyText() {
  if (!core.ready || !layout.ready) return "Starting…";
  const v = core.info && core.info.version ? `epike ${core.info.version}` : "epike";
  const g = layout.info && layout.info.graphviz ? ` · Graphviz ${layout.info.graphviz}` : "";
  return `${v} (WebAssembly)${g} · ready`;
}

core.addEventListener("state", updateStatus);
layout.addEventListener("state", updateStatus);

$("cancel").addEventListener("click", () => {
  if (core.busy) core.cancel();
  if (layout.busy) layout.cancel();
});

// A new core worker has none of the old one's models: open the current one again.
core.addEventListener("restart", async (event) => {
  if (event.detail.reason !== "cancelled") showError("The core restarted", new Error(event.detail.reason));
  if (!page.current) return;
  const { text, file, title } = page.current;
  page.current = null; // its handle died with the old worker
  await loadText(text, file, title, { keepView: true });
});

// ------------------------------------------------------------ chooser --

async function loadIndex() {
  const response = await fetch(INDEX_URL);
  if (!response.ok) throw new Error(`${INDEX_URL}: ${response.status} ${response.statusText} (run ./build.sh web)`);
  const index = await response.json();
  if (!index || !Array.isArray(index.models)) throw new Error(`${INDEX_URL}: no "models" list`);
  page.index = index;
  const list = $("model-list");
  list.replaceChildren(
    ...index.models.map((m) =>
      h(
        "li",
        {},
        h(
          "button",
          { type: "button", class: "model-choice", dataset: { file: m.file }, onclick: () => chooseExample(m) },
          h("span", { class: "title" }, m.title || m.file),
          h("span", { class: "file" }, m.file),
        ),
      ),
    ),
  );
}

function markChosen(file) {
  for (const b of document.querySelectorAll(".model-choice")) {
    if (b.dataset.file === file) b.setAttribute("aria-current", "true");
    else b.removeAttribute("aria-current");
  }
}

async function chooseExample(entry) {
  const url = `domains/models/${encodeURIComponent(entry.file)}`;
  let text;
  try {
    const response = await fetch(url);
    if (!response.ok) throw new Error(`${url}: ${response.status} ${response.statusText}`);
    text = await response.text();
  } catch (e) {
    showError(`Cannot fetch ${entry.file}`, e);
    return;
  }
  if (await loadText(text, entry.file, entry.title)) {
    const u = new URL(location.href);
    u.searchParams.set("model", entry.file);
    history.replaceState(null, "", u);
  }
}

// ------------------------------------------------------------ loading --

/** Load model-file text; true on success. On failure the shown model stays. */
async function loadText(text, file, title, { keepView = false } = {}) {
  if (text.length > MAX_MODEL_BYTES) {
    showError(`Cannot load ${file}`, new Error(`the file has ${text.length} characters; at most ${MAX_MODEL_BYTES} are accepted`));
    return false;
  }
  const seq = ++page.seq;
  let data;
  try {
    data = await core.call("load_model", [text, file]);
  } catch (e) {
    if (seq === page.seq) showError(`Cannot load ${file}`, e);
    return false;
  }
  if (seq !== page.seq) {
    core.call("drop_model", [data.handle]).catch(() => {});
    return false;
  }
  const previous = page.current;
  if (previous) core.call("drop_model", [previous.handle]).catch(() => {});
  page.current = { file, title: title || file, text, handle: data.handle, data };
  if (!keepView) {
    clearErrors();
    page.perspective = [];
    page.formulaText = "";
    page.evaluation = null;
    $("formula-result").replaceChildren();
    $("formula-caret").hidden = true;
  }
  markChosen(file);
  renderHeader();
  renderFormulas();
  let view = data.view;
  if (page.perspective.length) {
    try {
      view = await core.call("model_view", [data.handle, page.perspective]);
    } catch {
      page.perspective = [];
    }
  }
  await showView(view);
  if (page.formulaText) await evaluate(page.formulaText);
  document.body.dataset.model = file;
  return true;
}

function renderHeader() {
  const { data, title, file } = page.current;
  $("model-title").textContent = title;
  $("model-description").textContent = data.description || `${file} has no description.`;
  $("download-svg").disabled = false;
  $("download-dot").disabled = false;
}

// ------------------------------------------------------------ the picture --

function agentsNamed(chain) {
  return chain.map((a) => a).join(" thinks ");
}

function renderPerspective() {
  const chain = page.perspective;
  const agents = page.current.data.agents;
  const colourOf = new Map(agents.map((a) => [a.name, a.colour]));
  const items = [
    h(
      "li",
      {},
      h(
        "button",
        { type: "button", class: "crumb", "aria-current": chain.length === 0 ? "true" : null, onclick: () => setPerspective([]) },
        "Outside",
      ),
    ),
  ];
  chain.forEach((a, i) => {
    const b = h(
      "button",
      { type: "button", class: "crumb agent", "aria-current": i === chain.length - 1 ? "true" : null, onclick: () => setPerspective(chain.slice(0, i + 1)) },
      `${a} believes`,
    );
    b.style.borderColor = colourOf.get(a) || "";
    items.push(h("li", {}, b));
  });
  $("perspective-chain").replaceChildren(...items);

  const buttons = [];
  if (chain.length < MAX_CHAIN) {
    for (const a of agents) {
      const b = h(
        "button",
        { type: "button", class: "agent-view", dataset: { agent: a.name }, onclick: () => setPerspective([...chain, a.name]), title: `Show what ${chain.length ? agentsNamed(chain) + " thinks " : ""}${a.name} believes` },
        chain.length ? `+ ${a.name} believes` : `${a.name}'s view`,
      );
      b.style.borderColor = a.colour;
      buttons.push(b);
    }
  }
  $("perspective-buttons").replaceChildren(...buttons);

  const names = page.view.graph.worlds.map((w) => w.name);
  const des = page.view.designated.map((w) => names[w]).join(", ");
  const last = chain[chain.length - 1];
  let caption;
  if (!chain.length) {
    caption = `Outside view: the designated worlds (bold) are ${des}; a formula holds at the state when it holds at all of them.`;
  } else {
    const prefix = chain.map((a) => `B[${a}] `).join("");
    caption =
      `What ${agentsNamed(chain)} believes: bold worlds (${des}) are the most plausible ones for ${last}; ` +
      `faded worlds are ones ${last} rules out. A formula φ holds at all bold worlds exactly when ${prefix}φ holds at the state.`;
  }
  $("view-caption").textContent = caption;
}

function renderLegend() {
  const { agents } = page.current.data;
  const arrows = h("div", { class: "arrows" });
  for (const a of agents) {
    const swatch = h("span", { class: "swatch", dataset: { agent: a.name } }, a.name);
    swatch.style.backgroundColor = a.colour;
    arrows.append(
      swatch,
      legendArrow(a.colour, false),
      h("span", {}, `points to the world ${a.name} finds strictly more plausible`),
      legendArrow(a.colour, true),
      h("span", {}, `${a.name} finds both worlds equally plausible`),
    );
  }
  $("legend").replaceChildren(
    arrows,
    h(
      "ul",
      {},
      h("li", {}, "No arrow of an agent between two worlds: that agent tells them apart. Self-loops (every world is as plausible as itself) and arrows implied by transitivity are not drawn."),
      h("li", {}, h("span", { class: "box bold" }), " a designated world of this view; ", h("code", {}, "*"), " a constraint that is not in every world's knowledge base"),
      h("li", {}, h("span", { class: "box match" }), " the formula holds there ", h("span", { class: "box no-match" }), " it does not ", h("span", { class: "box ruled-out" }), " ruled out in this view"),
    ),
  );
}

function renderConstraints() {
  // Names and sentences of the constraints, for people (the picture shows the formulas).
  const seen = new Map();
  for (const w of page.view.graph.worlds) {
    for (const c of w.constraints) {
      if (c.name && !seen.has(c.name)) seen.set(c.name, c);
    }
  }
  const frame = document.querySelector(".picture-frame");
  let list = $("constraint-list");
  if (!list) {
    list = h("dl", { id: "constraint-list", class: "constraints" });
    frame.after(list);
  }
  list.replaceChildren(
    ...[...seen.values()].flatMap((c) => [
      h("dt", {}, h("code", {}, c.name), c.differs ? " *" : ""),
      h("dd", {}, c.label || c.text, c.label ? h("code", { class: "text" }, c.text) : null),
    ]),
  );
  list.hidden = seen.size === 0;
}

async function showView(view) {
  const seq = page.seq;
  page.view = view;
  renderPerspective();
  renderLegend();
  renderConstraints();
  let svg;
  try {
    const text = await layout.call("render_svg", [view.picture_dot]);
    if (seq !== page.seq || page.view !== view) return;
    svg = svgFromText(text);
  } catch (e) {
    if (seq === page.seq) showError("Cannot draw the model", e);
    return;
  }
  svg.setAttribute("role", "img");
  svg.setAttribute("aria-label", `Belief model with worlds ${view.graph.worlds.map((w) => w.name).join(", ")}`);
  page.svg = svg;
  $("picture").replaceChildren(svg);
  fitLabels(svg);
  applyZoom();
  applyDecorations();
}

// ------------------------------------------------------------ zoom --

/** Smallest scale "Fit" uses: below it the picture scrolls instead. */
const MIN_FIT = 0.75;

/** The picture's natural size in CSS pixels (Graphviz writes points). */
function naturalSize(svg) {
  if (!svg.dataset.naturalWidth) {
    const pt = (v) => (v && v.endsWith("pt") ? parseFloat(v) * (4 / 3) : parseFloat(v));
    const vb = svg.viewBox && svg.viewBox.baseVal;
    svg.dataset.naturalWidth = String(pt(svg.getAttribute("width")) || (vb ? vb.width * (4 / 3) : 400));
    svg.dataset.naturalHeight = String(pt(svg.getAttribute("height")) || (vb ? vb.height * (4 / 3) : 300));
    svg.removeAttribute("width");
    svg.removeAttribute("height");
  }
  return { width: Number(svg.dataset.naturalWidth), height: Number(svg.dataset.naturalHeight) };
}

function applyZoom() {
  const svg = page.svg;
  if (!svg) return;
  const { width, height } = naturalSize(svg);
  let scale = page.zoom;
  if (scale === null || scale === undefined) {
    const room = $("picture").clientWidth - 16;
    scale = Math.max(MIN_FIT, Math.min(1, room / width));
  }
  svg.style.width = `${(width * scale).toFixed(1)}px`;
  svg.style.height = `${(height * scale).toFixed(1)}px`;
  $("zoom-level").textContent = `${Math.round(scale * 100)}%${page.zoom === null ? " (fit)" : ""}`;
  page.scale = scale;
}

function zoomBy(factor) {
  const base = page.scale || 1;
  page.zoom = Math.min(4, Math.max(0.25, base * factor));
  applyZoom();
}

page.zoom = null;
$("zoom-in").addEventListener("click", () => zoomBy(1.25));
$("zoom-out").addEventListener("click", () => zoomBy(1 / 1.25));
$("zoom-fit").addEventListener("click", () => {
  page.zoom = null;
  applyZoom();
});
window.addEventListener("resize", () => {
  if (page.zoom === null) applyZoom();
});

function applyDecorations() {
  if (!page.svg || !page.view) return;
  const ev = page.evaluation;
  decorate(page.svg, {
    designated: page.view.designated,
    considered: page.perspective.length ? page.view.considered : null,
    matching: ev ? ev.matching : null,
    names: page.view.graph.worlds.map((w) => w.name),
  });
  $("picture").dataset.worlds = String(page.view.graph.worlds.length);
}

async function setPerspective(chain) {
  if (!page.current) return;
  const seq = page.seq;
  try {
    const view = await core.call("model_view", [page.current.handle, chain]);
    if (seq !== page.seq) return;
    page.perspective = view.perspective;
    page.evaluation = null;
    await showView(view);
    if (page.formulaText) await evaluate(page.formulaText);
  } catch (e) {
    showError("Cannot show this view", e);
  }
}

// ------------------------------------------------------------ formulas --

function renderFormulas() {
  const list = $("file-formulas");
  const formulas = page.current.data.formulas;
  if (!formulas.length) {
    list.replaceChildren(h("li", { class: "hint" }, "This file lists no formulas."));
    return;
  }
  list.replaceChildren(
    ...formulas.map((f) => {
      const asExpected = f.expect === null || f.expect === undefined ? null : f.expect === f.holds;
      const choose = () => {
        $("formula").value = f.text;
        evaluate(f.text);
      };
      return h(
        "li",
        {},
        h("button", { type: "button", class: "formula-choice", title: "Evaluate this formula", onclick: choose }, h("code", {}, f.text)),
        h(
          "p",
          { class: "meta" },
          h("span", { class: `verdict ${f.holds ? "true" : "false"}` }, f.holds ? "true" : "false"),
          " at the state",
          asExpected === null
            ? null
            : h("span", { class: `expect ${asExpected ? "ok" : "bad"}` }, asExpected ? " · as the file expects" : ` · the file expects ${f.expect}`),
        ),
        f.description ? h("p", { class: "description" }, f.description) : null,
      );
    }),
  );
}

async function evaluate(text) {
  if (!page.current) return;
  const seq = page.seq;
  const result = $("formula-result");
  const caret = $("formula-caret");
  let r;
  try {
    r = await core.call("evaluate", [page.current.handle, text, page.perspective]);
  } catch (e) {
    if (seq !== page.seq) return;
    page.formulaText = "";
    page.evaluation = null;
    applyDecorations();
    if (e.kind === "cancelled") return;
    const d = e.data;
    result.replaceChildren(
      h("p", { class: "verdict error" }, d.kind === "parse" ? "The formula does not parse" : "Cannot evaluate"),
      h("p", { class: "message" }, d.message),
    );
    result.dataset.state = "error";
    if (d.caret) {
      caret.textContent = d.caret;
      caret.hidden = false;
    } else {
      caret.hidden = true;
    }
    return;
  }
  if (seq !== page.seq) return;
  caret.hidden = true;
  page.formulaText = text;
  page.evaluation = r;
  const chain = r.perspective;
  const names = r.worlds.map((w) => w.name);
  const where = r.designated.map((w) => names[w]).join(", ");
  const reading = chain.length ? `${r.reading} — what ${agentsNamed(chain)} believes` : r.display;
  result.replaceChildren(
    h(
      "p",
      { class: `verdict ${r.holds ? "true" : "false"}` },
      r.holds ? "true" : "false",
      h("span", { class: "where" }, chain.length ? ` at ${where}, the bold worlds of this view` : ` at the state (designated: ${where})`),
    ),
    h("p", { class: "reading" }, "Read as: ", h("code", {}, reading)),
    h(
      "ul",
      { class: "per-world" },
      r.worlds.map((w) => h("li", { class: w.holds ? "true" : "false", dataset: { world: String(w.index) } }, `${w.name}: ${w.holds ? "true" : "false"}`)),
    ),
  );
  result.dataset.state = r.holds ? "true" : "false";
  applyDecorations();
}

$("formula-form").addEventListener("submit", (event) => {
  event.preventDefault();
  const text = $("formula").value;
  if (!text.trim()) return;
  evaluate(text);
});

// ------------------------------------------------------------ own files --

$("file-input").addEventListener("change", async (event) => {
  const file = event.target.files && event.target.files[0];
  if (!file) return;
  if (file.size > MAX_MODEL_BYTES) {
    showError(`Cannot load ${file.name}`, new Error(`the file has ${file.size} bytes; at most ${MAX_MODEL_BYTES} are accepted`));
    event.target.value = "";
    return;
  }
  const text = await file.text();
  $("model-text").value = text;
  await loadText(text, file.name, file.name);
  event.target.value = "";
});

$("load-text").addEventListener("click", () => loadText($("model-text").value, "pasted.json", "Your model"));

$("edit-current").addEventListener("click", () => {
  if (page.current) $("model-text").value = page.current.text;
});

// ------------------------------------------------------------ export --

function download(name, type, text) {
  const url = URL.createObjectURL(new Blob([text], { type }));
  const a = h("a", { href: url, download: name });
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 1000);
}

function baseName() {
  const f = page.current ? page.current.file.replace(/\.json$/i, "") : "model";
  const p = page.perspective.length ? "-" + page.perspective.join("-") : "";
  return (f + p).replace(/[^A-Za-z0-9_.-]+/g, "_");
}

// The exported SVG is the core's whole picture (with its legend), as Graphviz draws it.
$("download-svg").addEventListener("click", async () => {
  if (!page.view) return;
  try {
    const text = await layout.call("render_svg", [page.view.dot]);
    download(`${baseName()}.svg`, "image/svg+xml", text);
  } catch (e) {
    showError("Cannot export the picture", e);
  }
});
$("download-dot").addEventListener("click", () => {
  if (page.view) download(`${baseName()}.dot`, "text/vnd.graphviz", page.view.dot);
});

// ------------------------------------------------------------ start --

async function main() {
  try {
    await Promise.all([core.whenReady, layout.whenReady]);
  } catch (e) {
    $("status").textContent = "Failed to start";
    showError("The page cannot start (was ./build.sh web run?)", e);
    return;
  }
  updateStatus();
  try {
    await loadIndex();
  } catch (e) {
    showError("Cannot list the examples", e);
    return;
  }
  const wanted = new URL(location.href).searchParams.get("model");
  const entry = page.index.models.find((m) => m.file === wanted) || page.index.models[0];
  if (entry) await chooseExample(entry);
  document.body.dataset.ready = "true";
}

main();
