// The case chooser: a pointer to the lessons for a first visit, the
// registry's families and cases (each with its description and expected
// behaviour), a family's cases under the subheadings the registry gives
// them (`group` in domains/index.json, passed on by the core's case index),
// the random task generator's form (family "random"), and the model files
// of domains/models/.

import { $, h } from "../lib/dom.js";
import { defaultSettings } from "../lib/store.js";
import { core, store, fetchText, CASE_INDEX, MODEL_INDEX } from "./app.js";
import { chooseCase, openModelFile, openRandom } from "./open.js";

/** Fetch the case index, every case (checked by the core) and the model index; draw the chooser. */
export async function loadIndex() {
  const app = store.state;
  const text = await fetchText(CASE_INDEX);
  const index = await core.call("case_index", [text, CASE_INDEX]);
  const families = index.families;
  const loaded = await Promise.all(
    index.cases.map(async (c) => {
      const entry = { ...c, text: null, info: null, error: null, registered: true };
      try {
        entry.text = await fetchText(`domains/${c.file.split("/").map(encodeURIComponent).join("/")}`);
        entry.info = await core.call("case_info", [entry.text, c.file, c.id]);
      } catch (e) {
        entry.error = e;
      }
      return entry;
    }),
  );
  for (const e of loaded) app.cases.set(e.id, e);
  // The core's limits, defaults and labels (the page copies none of them).
  let limits = null;
  try {
    limits = await core.call("limits", []);
  } catch {
    /* no generator form, names instead of labels */
  }
  const randomLimits = limits ? limits.random : null;
  let models = [];
  try {
    const index = JSON.parse(await fetchText(MODEL_INDEX));
    models = Array.isArray(index.models) ? index.models : [];
  } catch {
    /* no model files */
  }
  // The settings start at the core's defaults (a link may change them).
  const settings = limits ? { ...defaultSettings(limits.run), team: app.settings.team, timeLimit: app.settings.timeLimit } : app.settings;
  store.update({ families, limits, randomLimits, models, settings });
  renderChooser();
}

export function renderChooser() {
  const app = store.state;
  const sections = app.families.map((f) => {
    const cases = [...app.cases.values()].filter((c) => c.family === f.id && c.registered);
    const shared = sharedParagraphs(cases);
    const random = f.id === "random" && app.randomLimits ? randomForm() : null;
    return h(
      "section",
      { class: "family", dataset: { family: f.id } },
      h("h3", {}, f.name),
      h("p", { class: "family-description" }, f.description),
      random,
      ...(cases.length
        ? groupsOf(cases).map(({ name, cases: list }) =>
            h(
              "div",
              { class: "case-group", dataset: { group: name || "" } },
              name ? h("h4", { class: "case-group-title" }, name) : null,
              h("ul", { class: "case-list" }, list.map((c) => h("li", {}, caseCard(c, shared)))),
            ),
          )
        : [random ? null : h("p", { class: "hint" }, "No cases in this family yet.")]),
    );
  });
  sections.unshift(
    h(
      "p",
      { class: "new-here", id: "new-here" },
      "New here? ",
      h("button", { type: "button", class: "primary", id: "new-here-lessons", onclick: () => $("lessons-open").click() }, "Start with the lessons"),
      " — each walks through one case, one step at a time.",
    ),
  );
  if (app.models.length) {
    sections.push(
      h(
        "section",
        { class: "family", dataset: { family: "models" } },
        h("h3", {}, "Belief models (pictures only)"),
        h("p", { class: "family-description" }, "Model files of docs/formats.md: one state to look at and ask about, no team to run."),
        h(
          "ul",
          { class: "case-list models" },
          app.models.map((m) =>
            h(
              "li",
              {},
              h(
                "button",
                { type: "button", class: "case-choice model-choice", dataset: { file: m.file }, onclick: () => openModelFile(m) },
                h("span", { class: "title" }, m.title || m.file),
                h("span", { class: "file" }, m.file),
              ),
            ),
          ),
        ),
      ),
    );
  }
  $("families").replaceChildren(...sections);
}

/**
 * A family's cases by the registry's groups (`group`; the core checks that
 * a group's cases are listed together, so the registry's order is kept);
 * cases without a group form a group without a name.
 */
export function groupsOf(cases) {
  const out = [];
  for (const c of cases) {
    const name = c.group || null;
    let g = out.find((x) => x.name === name);
    if (!g) out.push((g = { name, cases: [] }));
    g.cases.push(c);
  }
  return out;
}

/** The random task generator's parameters, as a form. */
function randomForm() {
  const L = store.state.randomLimits;
  const d = L.defaults;
  const field = (name, label, value, lo, hi, title) =>
    h("label", { title }, `${label} `, h("input", { type: "number", id: `random-${name}`, min: lo, max: hi, value: String(value), required: true }));
  const form = h(
    "form",
    { class: "random-form", id: "random-form" },
    field("variables", "steps V", d.variables, L.variables[0], L.variables[1], "decision variables, one per step"),
    field("domain", "options per step", d.domain, L.domain[0], L.domain[1], "values per variable"),
    field("orderings", "orderings O", d.orderings, 0, 1000, "ordering constraints between time points of consecutive steps"),
    field("constraints", "constraints C", d.constraints, L.constraints[0], L.constraints[1], "constraints over pairs of steps"),
    field("diff", "differ on (Diff)", d.diff, L.diff[0], L.diff[1], "how many constraints the agents disagree on"),
    h(
      "label",
      { title: "who knows the truth about each constraint the agents differ on" },
      "knower ",
      h("select", { id: "random-knower" }, ...L.knowers.map((k) => h("option", { value: k }, k))),
    ),
    h("label", {}, "seed ", h("input", { type: "text", id: "random-seed", value: String(d.seed), size: 6, inputmode: "numeric" })),
    h("button", { type: "submit", class: "primary" }, "Generate and open"),
  );
  form.addEventListener("submit", (event) => {
    event.preventDefault();
    const v = (k) => Number($(`random-${k}`).value);
    openRandom({ variables: v("variables"), domain: v("domain"), orderings: v("orderings"), constraints: v("constraints"), diff: v("diff"), knower: $("random-knower").value, seed: $("random-seed").value.trim() || "0" }, {});
  });
  return form;
}

/** The description paragraphs that more than one case of a family starts with or repeats (a card shows what sets its case apart). */
export function sharedParagraphs(cases) {
  const count = new Map();
  for (const c of cases) for (const p of new Set(c.info ? c.info.description : [])) count.set(p, (count.get(p) || 0) + 1);
  return new Set([...count].filter(([, n]) => n > 1).map(([p]) => p));
}

function caseCard(c, shared = new Set()) {
  const info = c.info;
  if (!info) {
    return h(
      "div",
      { class: "case-card" },
      h("button", { type: "button", class: "case-choice", dataset: { case: c.id }, disabled: true }, h("span", { class: "title" }, c.id), h("span", { class: "paragraph error-text" }, `Cannot load: ${c.error ? c.error.message : "?"}`)),
    );
  }
  // The first paragraph of its own (the family's shared setting is in "More about this case").
  const own = info.description.findIndex((p) => !shared.has(p));
  const at = own < 0 ? 0 : own;
  const first = info.description[at];
  const rest = info.description.filter((_, i) => i !== at);
  return h(
    "div",
    { class: "case-card" },
    h(
      "button",
      { type: "button", class: "case-choice", dataset: { case: c.id }, onclick: () => chooseCase(c.id, {}) },
      h("span", { class: "title" }, info.name),
      first ? h("span", { class: "paragraph" }, first) : null,
      info.expected_behaviour ? h("span", { class: "expected" }, h("strong", {}, "Expected: "), info.expected_behaviour) : null,
      h("span", { class: "file" }, c.id),
    ),
    rest.length ? h("details", { class: "more" }, h("summary", {}, "More about this case"), rest.map((p) => h("p", {}, p))) : null,
  );
}

/** Mark the chosen case or model file in the chooser. */
export function markChosen() {
  const app = store.state;
  for (const b of document.querySelectorAll(".case-choice")) {
    const on = app.mode === "case" ? b.dataset.case === app.caseId : app.modelEntry && b.dataset.file === app.modelEntry.file;
    if (on) b.setAttribute("aria-current", "true");
    else b.removeAttribute("aria-current");
  }
}
