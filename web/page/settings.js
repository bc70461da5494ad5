// The run settings' inputs (team, budget, seed, step cap, time limit) and
// the compare selects. The settings live in the store: the inputs show
// them (`showSettings`) and write them back on every edit (`readSettings`).

import { $, h } from "../lib/dom.js";
import { settingsFrom, sameRun } from "../lib/store.js";
import { store, currentCase } from "./app.js";
import { startRun } from "./run.js";

const app = store.state;
const INPUTS = { iterations: "iterations", seed: "seed", max_steps: "max-steps", patience: "patience", timeLimit: "time-limit" };

/** The inputs → the store (each part checked; a bad one counts as its default). */
export function readSettings() {
  const info = currentCase() ? currentCase().info : null;
  const team = info ? info.agents.map((a) => ($(`team-${a.name}`) ? $(`team-${a.name}`).value : "epike")) : app.settings.team;
  const raw = { team };
  for (const [k, id] of Object.entries(INPUTS)) raw[k] = $(id).value;
  store.update({ settings: settingsFrom(raw, app.limits.run) });
}

/** The store → the inputs. */
export function showSettings() {
  const s = app.settings;
  for (const [k, id] of Object.entries(INPUTS)) $(id).value = String(s[k]);
  const info = currentCase() ? currentCase().info : null;
  if (info) info.agents.forEach((a, i) => ($(`team-${a.name}`).value = s.team[i] || "epike"));
}

/** An input changed: a new run, unless the settings still say what the open run is. */
export function settingsChanged() {
  readSettings();
  if (!sameRun(app.settings, app.run)) startRun({});
}

/** The team controls: one select per agent; and the compare tab's team choices. */
export function renderTeam() {
  const info = currentCase().info;
  const selects = info.agents.map((a) => {
    const sel = h(
      "select",
      { id: `team-${a.name}`, dataset: { agent: a.name }, "aria-label": `${a.label} is played by`, onchange: () => settingsChanged() },
      h("option", { value: "epike" }, "EPike"),
      h("option", { value: "pike" }, "Pike"),
      h("option", { value: "me" }, "me (you play)"),
    );
    const swatch = h("span", { class: "swatch" }, a.name);
    swatch.style.backgroundColor = a.colour;
    return h("label", { class: "member" }, swatch, ` ${a.label}${a.name === info.ego ? " (asked first)" : ""}: `, sel);
  });
  $("team").replaceChildren(...selects);
  // Compare choices: every mix of EPike and Pike (up to 3 agents), or all-EPike and all-Pike.
  const n = info.agents.length;
  const teams = [];
  if (n <= 3) {
    for (let m = 0; m < 1 << n; m++) teams.push(info.agents.map((_, i) => (m & (1 << i) ? "pike" : "epike")));
  } else {
    teams.push(allOf(n, "epike"), allOf(n, "pike"));
  }
  const name = (t) =>
    t.every((k) => k === "epike") ? "EPike team" : t.every((k) => k === "pike") ? "Pike team" : info.agents.map((a, i) => `${a.label} ${t[i] === "epike" ? "EPike" : "Pike"}`).join(", ");
  for (const [id, def] of [["compare-left", 0], ["compare-right", teams.length - 1]]) {
    const sel = $(id);
    sel.replaceChildren(...teams.map((t) => h("option", { value: t.join(",") }, name(t))));
    sel.value = teams[def].join(",");
  }
}

export function allOf(n, kind) {
  return Array.from({ length: n }, () => kind);
}
