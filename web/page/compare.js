// EPike vs Pike: two teams on the same case, seed and budget side by side,
// and a batch of both teams over seeds 0 .. n-1 (views/batch-view.js draws
// it), one run after the other in the core worker, with a Cancel.

import { $, h } from "../lib/dom.js";
import { settingsFrom } from "../lib/store.js";
import { Session, isStale } from "../lib/session.js";
import { follow } from "../lib/run-record.js";
import { core, store, session, views, currentCase, config } from "./app.js";
import { showError } from "./errors.js";
import { updateStatus } from "./status.js";
import { setTab } from "./tabs.js";
import { showSettings } from "./settings.js";
import { startRun, advance } from "./run.js";

const app = store.state;
const batches = new Session();

/** One team's whole run (opened, run to the end, closed). */
async function runTeam(c, team, settings, limit) {
  const run = follow(null, await core.call("open_run", [c.text, c.file, c.id, { ...settings, team }, null, limit]));
  try {
    return follow(run, await core.call("run_advance", [run.handle, true, limit]));
  } finally {
    core.call("close_run", [run.handle]).catch(() => {});
  }
}

function teamName(team) {
  const info = currentCase().info;
  return info.agents.map((a, i) => `${a.label}: ${team[i] === "epike" ? "EPike" : "Pike"}`).join(", ");
}

/** The team a compare select names: its kinds, its short name (the option's text) and its long one. */
function chosenTeam(id) {
  const sel = $(id);
  const kinds = sel.value.split(",");
  const option = sel.selectedOptions[0];
  return { kinds, name: option ? option.textContent : teamName(kinds), long: teamName(kinds) };
}

function outcomeBadge(rec) {
  return h("span", { class: `outcome ${rec.outcome}` }, rec.outcome_label);
}

/** Both compare teams on the run's settings, side by side. */
export async function compareTeams() {
  const c = currentCase();
  if (!c) return;
  const settings = config();
  const teams = [$("compare-left").value.split(","), $("compare-right").value.split(",")];
  const t = session.ticket();
  const columns = [];
  try {
    for (const team of teams) {
      const r = await t.reply(runTeam(c, team, settings, app.settings.timeLimit));
      columns.push(
        h(
          "div",
          { class: "column", dataset: { team: team.join(","), outcome: r.record.outcome } },
          h("h4", {}, teamName(team), " ", outcomeBadge(r.record)),
          h("ol", { class: "transcript compact" }, r.record.transcript.map((l) => h("li", {}, l))),
        ),
      );
    }
  } catch (e) {
    if (!isStale(e)) showError("Cannot compare", e);
    return;
  }
  $("compare").replaceChildren(h("p", { class: "hint" }, `Seed ${settings.seed}, ${settings.iterations} iterations per decision.`), h("div", { class: "columns" }, columns));
}

/** Draw the batch shown (the store's): {caseId, n, config, limit, teams, state, seed, team}. */
export function renderBatch(batch) {
  updateStatus();
  views.batch.render(batch, (t, seed) => openSeed(batch, t, seed));
}

export async function runBatch() {
  const c = currentCase();
  if (!c || (app.batch && app.batch.state === "running")) return;
  const batch = {
    caseId: c.id,
    caseName: c.info.name,
    n: views.batch.size(),
    config: config(),
    limit: app.settings.timeLimit,
    teams: [chosenTeam("compare-left"), chosenTeam("compare-right")].map((t) => ({ ...t, results: [] })),
    state: "running",
    seed: 0,
    team: 0,
  };
  store.update({ batch });
  // Stale once another batch (or none) is shown; a new run of the page
  // does not stop the batch (its own session, never begun again).
  const t = batches.ticket(() => app.batch === batch);
  try {
    for (let seed = 0; seed < batch.n && batch.state === "running"; seed++) {
      for (let k = 0; k < batch.teams.length && batch.state === "running"; k++) {
        batch.seed = seed;
        batch.team = k;
        renderBatch(batch);
        const r = await t.reply(runTeam(c, batch.teams[k].kinds, { ...batch.config, seed: String(seed) }, batch.limit));
        if (batch.state !== "running") return;
        batch.teams[k].results.push({ outcome: r.record.outcome, label: r.record.outcome_label, believed: r.record.all_believe_failure });
      }
    }
    batch.state = "done";
  } catch (e) {
    if (isStale(e)) return;
    const stopped = e.kind === "cancelled" || e.kind === "restarted";
    batch.state = stopped ? "cancelled" : "failed";
    if (!stopped) showError("The batch stopped", e);
  }
  if (app.batch === batch) renderBatch(batch);
}

/** Cancel the running batch: the worker is stopped (and the open run replayed). */
export function cancelBatch() {
  const batch = app.batch;
  if (!batch || batch.state !== "running") return;
  batch.state = "cancelled";
  renderBatch(batch);
  if (core.busy) {
    store.update({ cancelNote: `Batch cancelled at seed ${batch.seed + 1} of ${batch.n}.` });
    core.cancel();
  }
}

/** Forget the batch and the comparison (another case was chosen). */
export function forgetCompare() {
  if (app.batch) app.batch.state = "stopped";
  store.update({ batch: null });
  views.batch.clear();
  $("compare").replaceChildren();
  updateStatus();
}

/** Open one run of a batch, with the batch's settings. */
async function openSeed(batch, t, seed) {
  if (currentCase() !== app.cases.get(batch.caseId)) return;
  store.update({ settings: settingsFrom({ ...batch.config, team: batch.teams[t].kinds, seed: String(seed), timeLimit: batch.limit }, app.limits.run) });
  showSettings();
  setTab("run");
  await startRun({});
  await advance(true);
}
