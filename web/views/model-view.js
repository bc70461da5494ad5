// The belief-model view: one open model (a model file, or a state of a run
// copied into a model by the core), its picture from a perspective, the
// worlds with their constraints in the case's words and feasible subplans
// on demand, and the formula box with the formula read in words. Pictures:
// the core's DOT, laid out by Graphviz in the layout worker, sanitized
// (render/model.js), fitted whole into the frame when shown; the
// constraints every world shares are listed once ("In every world", the
// core's `common`) unless the reader unfolds them. World names are the
// core's labels, the internal names on hover.

import { Session } from "../lib/session.js";
import { parts, h, fill, download, safeName, thinks } from "../lib/dom.js";
import { svgFromText, decorate, fitLabels, legendArrow } from "../render/model.js";
import { timing } from "../lib/step-timing.js";

/** Longest perspective chain offered ("R thinks H thinks R thinks …"). */
const MAX_CHAIN = 6;
/** Smallest scale "Fit" uses: below it the picture scrolls instead. */
const MIN_FIT = 0.2;

export class ModelView {
  /**
   * `root`: the element holding the view's markup (its parts marked
   * `data-part`, see index.html); `core`, `layout`: WorkerClients;
   * `showError(title, err)`; `onChange()`: called when the perspective
   * changes (for the URL).
   */
  constructor(root, { core, layout, showError, onChange }) {
    this.root = root;
    this.part = parts(root);
    this.core = core;
    this.layout = layout;
    this.showError = showError;
    this.onChange = onChange || (() => {});
    this.current = null; // {handle, data, source}
    this.perspective = [];
    this.view = null;
    this.svg = null;
    this.zoom = null;
    this.scale = 1;
    this.formulaText = "";
    this.evaluation = null;
    this.formulas = [];
    this.formulasShown = null; // the list renderFormulas drew
    this.legendKey = null; // what the legend drawn was for
    this.unfolded = false; // shared constraints listed in every world (the toggle)
    this.session = new Session(); // late replies of calls for an earlier model are dropped
    this.#wire();
  }

  #wire() {
    this.part("zoom-in").addEventListener("click", () => this.#zoomBy(1.25));
    this.part("zoom-out").addEventListener("click", () => this.#zoomBy(1 / 1.25));
    this.part("zoom-fit").addEventListener("click", () => {
      this.zoom = null;
      this.#applyZoom();
    });
    window.addEventListener("resize", () => {
      if (this.zoom === null) this.#applyZoom();
    });
    this.part("formula-form").addEventListener("submit", (event) => {
      event.preventDefault();
      const text = this.part("formula").value;
      if (text.trim()) this.evaluate(text);
    });
    this.part("download-svg").addEventListener("click", () => this.#exportSvg());
    this.part("download-dot").addEventListener("click", () => {
      if (this.view && this.view.dot) download(`${this.#baseName()}.dot`, "text/vnd.graphviz", this.view.dot);
    });
    this.part("download-model").addEventListener("click", async () => {
      if (!this.current) return;
      try {
        const text = await this.core.call("model_file", [this.current.handle]);
        download(`${this.#baseName()}.json`, "application/json", text);
      } catch (e) {
        this.showError("Cannot export the model", e);
      }
    });
  }

  /** Agents of the shown model: [{name, label, colour}]. */
  get agents() {
    return this.current ? this.current.data.agents : [];
  }

  labelOf(name) {
    const a = this.agents.find((x) => x.name === name);
    return a ? a.label : name;
  }

  /**
   * Show an opened model (the reply of load_model or run_state; this view
   * now owns its handle). `source`: {title, description, baseLabels (the
   * chain the state is already in, for people), name (for files)};
   * `beforeDraw()` runs just before the view is drawn (in the same task).
   * A state asked for without the truth (the core's `without_truth`) names
   * no true world, here and in every view of it the core gives later.
   */
  async show(data, source, { perspective = [], keepFormula = true, beforeDraw = null } = {}) {
    const t = this.session.begin();
    const previous = this.current;
    this.current = { handle: data.handle, data, source };
    if (previous) this.core.call("drop_model", [previous.handle]).catch(() => {});
    this.evaluation = null;
    let view = data.view;
    this.perspective = [];
    if (perspective.length) {
      try {
        view = await timing.call("core", "model_view", this.core.call("model_view", [data.handle, perspective]));
        this.perspective = view.perspective;
      } catch {
        view = data.view;
      }
    }
    if (!t.live()) return false;
    // The picture is laid out first; then the page is drawn in one go (one
    // style, layout and paint for the whole step, not one per reply).
    const picture = await this.#layOut(view, t);
    if (!t.live()) return false;
    if (beforeDraw) beforeDraw();
    timing.dom("model-head", () => {
      if (!keepFormula) {
        this.formulaText = "";
        this.part("formula-result").replaceChildren();
        this.part("formula-caret").hidden = true;
      }
      this.part("model-title").textContent = source.title || "Belief model";
      this.part("model-description").textContent = source.description || "";
      for (const id of ["download-svg", "download-dot", "download-model"]) this.part(id).disabled = false;
      // The list is the same from state to state (setFormulas draws a new one).
      if (this.formulasShown !== this.formulas) this.renderFormulas();
    });
    this.#draw(view, picture);
    if (this.formulaText) await this.evaluate(this.formulaText);
    return true;
  }

  /** Forget the shown model (and drop it). */
  clear() {
    this.session.begin();
    if (this.current) this.core.call("drop_model", [this.current.handle]).catch(() => {});
    this.current = null;
    this.view = null;
    this.svg = null;
    this.part("picture").replaceChildren();
    this.part("worlds").replaceChildren();
    this.part("legend").replaceChildren();
    this.part("perspective-chain").replaceChildren();
    this.part("perspective-buttons").replaceChildren();
    this.part("view-caption").textContent = "";
  }

  /** The shown model's worker died: its handle is gone. */
  forget() {
    this.session.begin();
    this.current = null;
  }

  async setPerspective(chain) {
    if (!this.current) return;
    const t = this.session.begin();
    try {
      const view = await this.core.call("model_view", [this.current.handle, chain]);
      if (!t.live()) return;
      this.perspective = view.perspective;
      this.evaluation = null;
      await this.#showView(view, t);
      if (this.formulaText) await this.evaluate(this.formulaText);
      this.onChange();
    } catch (e) {
      if (t.live()) this.showError("Cannot show this view", e);
    }
  }

  // ---------------------------------------------------------------- picture --

  #chainLabels() {
    const base = (this.current && this.current.source.baseLabels) || [];
    return [...base, ...this.perspective.map((a) => this.labelOf(a))];
  }

  #renderPerspective() {
    const chain = this.perspective;
    const base = (this.current.source.baseLabels || []).slice();
    const items = [
      h(
        "li",
        {},
        h(
          "button",
          { type: "button", class: "crumb", "aria-current": chain.length === 0 ? "true" : null, onclick: () => this.setPerspective([]) },
          base.length ? `${thinks(base)} …` : "Outside",
        ),
      ),
    ];
    chain.forEach((a, i) => {
      const agent = this.agents.find((x) => x.name === a);
      const b = h(
        "button",
        {
          type: "button",
          class: "crumb agent",
          "aria-current": i === chain.length - 1 ? "true" : null,
          onclick: () => this.setPerspective(chain.slice(0, i + 1)),
        },
        `${this.labelOf(a)} believes`,
      );
      if (agent) b.style.borderColor = agent.colour;
      items.push(h("li", {}, b));
    });
    this.part("perspective-chain").replaceChildren(...items);

    const buttons = [];
    if (chain.length < MAX_CHAIN) {
      const all = this.#chainLabels();
      for (const a of this.agents) {
        const b = h(
          "button",
          {
            type: "button",
            class: "agent-view",
            dataset: { agent: a.name },
            onclick: () => this.setPerspective([...chain, a.name]),
            title: `Show what ${all.length ? thinks(all) + " " : ""}${a.label} believes`,
          },
          chain.length || base.length ? `+ what ${a.label} believes` : `${a.label}'s view`,
        );
        b.style.borderColor = a.colour;
        buttons.push(b);
      }
    }
    this.part("perspective-buttons").replaceChildren(...buttons);

    // The worlds by their readable labels (as on the cards), the internal names only on hover there.
    const names = this.view.graph.worlds.map((w) => w.label || w.name);
    const des = this.view.designated.map((w) => names[w]).join("; ");
    const labels = this.#chainLabels();
    let caption;
    if (!labels.length) {
      caption = `Outside view: the designated worlds (bold) are ${des}; a formula holds at the state when it holds at all of them.`;
    } else if (!chain.length) {
      caption = `This state is already seen as ${thinks(labels)} …: bold worlds (${des}) are the ones considered; a formula holds here when it holds at all of them.`;
    } else {
      const last = labels[labels.length - 1];
      const prefix = chain.map((a) => `B[${a}] `).join("");
      caption =
        `What ${thinks(labels.slice(0, -1))}${labels.length > 1 ? " " : ""}${last} believes: bold worlds (${des}) are the most plausible ones for ${last}; ` +
        `faded worlds are ones ${last} rules out. A formula φ holds at all bold worlds exactly when ${prefix}φ holds at the state shown.`;
    }
    this.part("view-caption").textContent = caption;
  }

  #renderLegend() {
    // The same agents and the same kind of view: the legend drawn is still right.
    const trueWorld = this.view.true_world !== null && this.view.true_world !== undefined;
    // The core's line, present when a "nothing happened" world is shown.
    const nothing = this.view.nothing_happened_legend || null;
    const key = JSON.stringify([this.agents, trueWorld, nothing]);
    if (key === this.legendKey && this.part("legend").childElementCount) return;
    this.legendKey = key;
    const arrows = h("div", { class: "arrows" });
    for (const a of this.agents) {
      const swatch = h("span", { class: "swatch", dataset: { agent: a.name } }, a.name);
      swatch.style.backgroundColor = a.colour;
      swatch.title = a.label;
      arrows.append(
        swatch,
        legendArrow(a.colour, false),
        h("span", {}, `points to the world ${a.label} finds strictly more plausible`),
        legendArrow(a.colour, true),
        h("span", {}, `${a.label} finds both worlds equally plausible`),
      );
    }
    this.part("legend").replaceChildren(
      arrows,
      h(
        "ul",
        {},
        h("li", {}, "No arrow of an agent between two worlds: that agent tells them apart. Self-loops and arrows implied by transitivity are not drawn."),
        h("li", {}, h("span", { class: "box bold" }), h("span", {}, "a designated world of this view"), h("span", { class: "box differs" }), h("span", {}, "* a constraint that is not in every world")),
        trueWorld ? h("li", {}, "The true world (what is really the case) is named in its box.") : null,
        nothing
          ? h("li", { class: "legend-nothing-happened" }, h("span", { class: "box nothing-happened" }), h("span", {}, nothing))
          : null,
        h("li", {}, h("span", { class: "box match" }), " the formula holds there ", h("span", { class: "box no-match" }), " it does not ", h("span", { class: "box ruled-out" }), " ruled out in this view"),
      ),
    );
  }

  #renderWorlds() {
    const v = this.view;
    const designated = new Set(v.designated);
    const considered = this.perspective.length ? new Set(v.considered) : null;
    const common = v.common || [];
    const fold = common.length > 0 && !this.unfolded;
    const cards = v.graph.worlds.map((w) => {
      const words = (v.words && v.words[w.index]) || w.constraints.map((c) => c.label || c.text);
      const items = [];
      let hidden = 0;
      let shared = 0;
      w.constraints.forEach((c, j) => {
        if (c.kind === "encoding" && !c.differs) {
          hidden++;
          return;
        }
        if (fold && !c.differs) {
          shared++;
          return;
        }
        items.push(
          h(
            "li",
            { class: c.differs ? "differs" : null, title: c.text },
            c.name ? h("code", {}, c.name) : null,
            c.name ? ": " : null,
            words[j] || c.text,
            c.differs ? h("span", { class: "mark", title: "not in every world" }, " *") : null,
          ),
        );
      });
      if (!items.length && !shared) items.push(h("li", { class: "hint" }, "no constraints"));
      if (shared) items.push(h("li", { class: "hint shared-count" }, `+ ${shared} constraint${shared === 1 ? "" : "s"} of every world`));
      if (hidden) items.push(h("li", { class: "hint" }, `+ ${hidden} plan constraint${hidden === 1 ? "" : "s"}`));
      const tags = [];
      if (v.true_world === w.index) tags.push(h("span", { class: "tag true-world" }, "the true world"));
      if (designated.has(w.index)) tags.push(h("span", { class: "tag designated" }, "designated"));
      if (considered && !considered.has(w.index)) tags.push(h("span", { class: "tag ruled-out" }, "ruled out"));
      if (!w.consistent) tags.push(h("span", { class: "tag inconsistent" }, "inconsistent"));
      const plans = h("div", { class: "subplans" });
      const button = h(
        "button",
        { type: "button", class: "subplans-button", dataset: { world: String(w.index) }, onclick: () => this.#subplans(w.index, plans, button) },
        "Feasible subplans",
      );
      return h(
        "article",
        { class: w.nothing_happened ? "world nothing-happened" : "world", dataset: { world: String(w.index), name: w.name } },
        h("h4", { title: w.name }, w.label || w.name, " ", tags),
        w.nothing_happened ? h("p", { class: "nothing-happened-line" }, w.nothing_happened) : null,
        h("ul", { class: "kb" }, items),
        button,
        plans,
      );
    });
    const toggle = common.length
      ? h(
          "button",
          { type: "button", class: "unfold-common", "aria-pressed": this.unfolded ? "true" : "false", onclick: () => this.#toggleCommon() },
          this.unfolded ? "List them once" : "Show them in every world",
        )
      : null;
    const shared = common.length
      ? h(
          "article",
          { class: "common-constraints", dataset: { common: String(common.length) } },
          h("h4", {}, `In every world (${common.length} constraint${common.length === 1 ? "" : "s"}) `, toggle),
          fold ? h("ul", { class: "kb" }, common.map((c) => h("li", {}, c))) : h("p", { class: "hint" }, "Listed in each world below."),
        )
      : null;
    this.part("worlds").replaceChildren(...(shared ? [shared] : []), ...cards);
  }

  /** Fold or unfold the constraints every world shares (the cards and the picture). */
  async #toggleCommon() {
    this.unfolded = !this.unfolded;
    if (this.view) await this.#showView(this.view, this.session.ticket());
  }

  async #subplans(world, box, button) {
    if (!this.current) return;
    if (box.childElementCount) {
      box.replaceChildren();
      button.textContent = "Feasible subplans";
      return;
    }
    try {
      const r = await this.core.call("world_subplans", [this.current.handle, world]);
      const head = h("tr", {}, r.variables.map((v) => h("th", {}, v)));
      const rows = r.plans.map((p) => h("tr", {}, p.map((x) => h("td", {}, x))));
      fill(
        box,
        h(
          "p",
          { class: "hint" },
          r.count === 0
            ? "No complete choice is feasible here: the plan cannot succeed in this world."
            : `${r.count} complete choice${r.count === 1 ? "" : "s"} of the decision variables ${r.count === 1 ? "is" : "are"} feasible here${r.plans.length < r.count ? ` (the first ${r.plans.length} shown)` : ""}:`,
        ),
        r.count ? h("table", { class: "plans" }, h("thead", {}, head), h("tbody", {}, rows)) : null,
      );
      button.textContent = "Hide subplans";
    } catch (e) {
      this.showError("Cannot list the subplans", e);
    }
  }

  async #showView(view, t) {
    const picture = await this.#layOut(view, t);
    if (t.live()) this.#draw(view, picture);
  }

  /**
   * The view's picture, laid out by Graphviz and parsed (not yet in the
   * page): {svg} or {none: reason} (no picture, or it failed: the error
   * is shown, the cards are drawn all the same).
   */
  async #layOut(view, t) {
    if (view.no_picture) return { none: view.no_picture };
    try {
      const dot = this.unfolded && view.picture_dot_unfolded ? view.picture_dot_unfolded : view.picture_dot;
      const text = await timing.call("layout", "render_svg", this.layout.call("render_svg", [dot]));
      if (!t.live()) return { none: null };
      const svg = timing.dom("picture-parse", () => svgFromText(text));
      svg.setAttribute("role", "img");
      svg.setAttribute("aria-label", `Belief model with worlds ${view.graph.worlds.map((w) => w.label || w.name).join(", ")}`);
      this.#naturalSize(svg);
      return { svg };
    } catch (e) {
      if (t.live()) this.showError("Cannot draw the model", e);
      return { none: null, failed: true };
    }
  }

  /** Draw `view` with its laid-out `picture` (#layOut): the cards, the legend, the picture fitted. */
  #draw(view, picture) {
    this.view = view;
    timing.dom("model-cards", () => {
      this.#renderPerspective();
      this.#renderLegend();
      this.#renderWorlds();
    });
    this.part("download-svg").disabled = this.part("download-dot").disabled = Boolean(view.no_picture);
    if (!picture.svg) {
      if (picture.failed) return;
      this.svg = null;
      if (picture.none) this.part("picture").replaceChildren(h("p", { class: "hint no-picture" }, picture.none));
      return;
    }
    const svg = picture.svg;
    this.svg = svg;
    timing.dom("picture", () => {
      this.part("picture").replaceChildren(svg);
      // One layout for the labels' and the frame's measures, then the writes.
      const room = this.#fitRoom();
      fitLabels(svg);
      this.#applyZoom(room);
      this.#applyDecorations();
    });
  }

  #naturalSize(svg) {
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

  /**
   * The room the picture may fill: as wide as the frame, as tall as 70% of
   * the window at most; and whether the frame is scrolled (read here, with
   * the other measures, so that sizing the picture needs no second layout).
   */
  #fitRoom() {
    const frame = this.part("picture");
    return {
      width: frame.clientWidth - 16,
      height: Math.max(120, Math.round(window.innerHeight * 0.7) - 16),
      scrolled: frame.scrollLeft !== 0 || frame.scrollTop !== 0,
    };
  }

  /** Size the picture: the zoom chosen, or (none) the whole picture in `room` (#fitRoom, measured now if not given). */
  #applyZoom(room = null) {
    const svg = this.svg;
    if (!svg) return;
    const { width, height } = this.#naturalSize(svg);
    let scale = this.zoom;
    if (scale === null || scale === undefined) {
      const r = room || this.#fitRoom();
      scale = Math.max(MIN_FIT, Math.min(1, r.width / width, r.height / height));
    }
    svg.style.width = `${(width * scale).toFixed(1)}px`;
    svg.style.height = `${(height * scale).toFixed(1)}px`;
    // Back to the top left; a frame measured as not scrolled is left alone
    // (scrolling it would lay the page out a second time in this step).
    if (!room || room.scrolled) this.part("picture").scrollTo(0, 0);
    this.part("zoom-level").textContent = `${Math.round(scale * 100)}%${this.zoom === null ? " (fit)" : ""}`;
    this.scale = scale;
  }

  #zoomBy(factor) {
    this.zoom = Math.min(4, Math.max(0.25, (this.scale || 1) * factor));
    this.#applyZoom();
  }

  #applyDecorations() {
    if (!this.svg || !this.view) return;
    const ev = this.evaluation;
    decorate(this.svg, {
      designated: this.view.designated,
      considered: this.perspective.length ? this.view.considered : null,
      matching: ev ? ev.matching : null,
      names: this.view.graph.worlds.map((w) => w.name),
      trueWorld: this.view.true_world,
    });
    const match = ev ? new Set(ev.matching) : null;
    for (const card of this.part("worlds").querySelectorAll(".world")) {
      const w = Number(card.dataset.world);
      card.classList.toggle("match", match !== null && match.has(w));
      card.classList.toggle("no-match", match !== null && !match.has(w));
    }
    this.part("picture").dataset.worlds = String(this.view.graph.worlds.length);
  }

  // ---------------------------------------------------------------- formulas --

  /** The formulas offered under the box: [{text, description, note}] (clicking evaluates). */
  setFormulas(list, title = "Formulas") {
    this.formulas = list || [];
    this.part("file-formulas-title").textContent = title;
    this.renderFormulas();
  }

  renderFormulas() {
    this.formulasShown = this.formulas;
    const list = this.part("file-formulas");
    this.part("file-formulas-box").hidden = this.formulas.length === 0;
    list.replaceChildren(
      ...this.formulas.map((f) => {
        const choose = () => {
          this.part("formula").value = f.text;
          this.evaluate(f.text);
        };
        return h(
          "li",
          {},
          h("button", { type: "button", class: "formula-choice", title: "Evaluate this formula on the shown state", onclick: choose }, h("code", {}, f.text)),
          f.note ? h("p", { class: "meta" }, f.note) : null,
          f.description ? h("p", { class: "description" }, f.description) : null,
        );
      }),
    );
  }

  async evaluate(text) {
    if (!this.current) return;
    const t = this.session.ticket();
    const result = this.part("formula-result");
    const caret = this.part("formula-caret");
    let r;
    try {
      r = await this.core.call("evaluate", [this.current.handle, text, this.perspective]);
    } catch (e) {
      if (!t.live()) return;
      this.formulaText = "";
      this.evaluation = null;
      this.#applyDecorations();
      if (e.kind === "cancelled" || e.kind === "restarted") return;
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
    if (!t.live()) return;
    caret.hidden = true;
    this.formulaText = text;
    this.evaluation = r;
    const labels = this.#chainLabels();
    const names = r.worlds.map((w) => w.name);
    const where = r.designated.map((w) => names[w]).join(", ");
    const reading = labels.length ? `${r.reading} — what ${thinks(labels.slice(0, -1))}${labels.length > 1 ? " " : ""}${labels[labels.length - 1]} believes` : r.display;
    result.replaceChildren(
      h(
        "p",
        { class: `verdict ${r.holds ? "true" : "false"}` },
        r.holds ? "true" : "false",
        h("span", { class: "where" }, labels.length ? ` at ${where}, the bold worlds of this view` : ` at the state (designated: ${where})`),
      ),
      h("p", { class: "sentence" }, "In words: ", h("span", { class: "said" }, labels.length ? r.reading_sentence : r.sentence)),
      h("p", { class: "reading" }, "Read as: ", h("code", {}, reading)),
      h(
        "ul",
        { class: "per-world" },
        r.worlds.map((w) => h("li", { class: w.holds ? "true" : "false", dataset: { world: String(w.index) } }, `${w.name}: ${w.holds ? "true" : "false"}`)),
      ),
    );
    result.dataset.state = r.holds ? "true" : "false";
    this.#applyDecorations();
  }

  // ---------------------------------------------------------------- export --

  #baseName() {
    const src = this.current ? this.current.source.name || this.current.source.title || "model" : "model";
    const p = this.perspective.length ? "-" + this.perspective.join("-") : "";
    return safeName(String(src).replace(/\.json$/i, "") + p);
  }

  async #exportSvg() {
    if (!this.view || !this.view.dot) return;
    try {
      const text = await this.layout.call("render_svg", [this.view.dot]);
      download(`${this.#baseName()}.svg`, "image/svg+xml", text);
    } catch (e) {
      this.showError("Cannot export the picture", e);
    }
  }
}
