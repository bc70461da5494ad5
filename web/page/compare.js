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

/** How many further seeds "Run both" tries for one where the two teams end differently. */
export const DIFFERING_SEEDS = 20;

function column(team, r) {
  return h(
    "div",
    { class: "column", dataset: { team: team.join(","), outcome: r.record.outcome } },
    h("h4", {}, teamName(team), " ", outcomeBadge(r.record)),
    h("ol", { class: "transcript compact" }, r.record.transcript.map((l) => h("li", {}, l))),
  );
}

/**
 * Both compare teams on the run's settings, side by side. When both end
 * the same way, the next seeds (up to DIFFERING_SEEDS) are tried for one
 * where they differ, and the page says which (with a button to show it),
 * or that none of them does. Returns the two outcomes, or null.
 */
export async function compareTeams() {
  const c = currentCase();
  if (!c) return null;
  const settings = config();
  const teams = [$("compare-left").value.split(","), $("compare-right").value.split(",")];
  const t = session.ticket();
  const runs = [];
  try {
    for (const team of teams) runs.push(await t.reply(runTeam(c, team, settings, app.settings.timeLimit)));
  } catch (e) {
    if (!isStale(e)) showError("Cannot compare", e);
    return null;
  }
  const outcomes = runs.map((r) => r.record.outcome);
  const note = h("p", { id: "compare-differ", class: "hint compare-differ", "aria-live": "polite" });
  $("compare").replaceChildren(
    h("p", { class: "hint" }, `Seed ${settings.seed}, ${settings.iterations} iterations per decision.`),
    h("div", { class: "columns" }, runs.map((r, i) => column(teams[i], r))),
    note,
  );
  if (outcomes[0] !== outcomes[1]) {
    note.dataset.state = "differ";
    note.textContent = `At this seed the two teams end differently: ${runs[0].record.outcome_label} and ${runs[1].record.outcome_label}.`;
    return outcomes;
  }
  note.dataset.state = "searching";
  note.textContent = `At seed ${settings.seed} both teams end the same way (${runs[0].record.outcome_label}). Looking for a seed where they differ…`;
  await findDifferingSeed(c, teams, settings, t, note);
  return outcomes;
}

/** Try the seeds after the run's for one where the two teams end differently; say which in `note`. */
async function findDifferingSeed(c, teams, settings, t, note) {
  const first = BigInt(settings.seed);
  for (let k = 1n; k <= BigInt(DIFFERING_SEEDS); k++) {
    const seed = (first + k) % (1n << 64n);
    const s = { ...settings, seed: seed.toString() };
    let got;
    try {
      got = [];
      for (const team of teams) got.push((await t.reply(runTeam(c, team, s, app.settings.timeLimit))).record);
    } catch (e) {
      if (!isStale(e) && e.kind !== "cancelled" && e.kind !== "restarted") showError("Cannot compare", e);
      if (note.isConnected) {
        note.dataset.state = "stopped";
        note.textContent = "The search for a seed where the teams differ stopped.";
      }
      return;
    }
    if (got[0].outcome !== got[1].outcome) {
      note.dataset.state = "found";
      note.dataset.seed = s.seed;
      note.replaceChildren(
        `At seed ${settings.seed} both teams end the same way; at seed ${s.seed} they differ (${got[0].outcome_label} and ${got[1].outcome_label}). `,
        h("button", { type: "button", id: "compare-at-seed", onclick: () => compareAtSeed(s.seed) }, `Run both at seed ${s.seed}`),
      );
      return;
    }
  }
  note.dataset.state = "none";
  note.textContent = `Both teams end the same way on seeds ${settings.seed} to ${(first + BigInt(DIFFERING_SEEDS)).toString()} with this budget: run both over many seeds below for the rates.`;
}

/** Make `seed` the run's seed (a new run) and compare both teams there. */
async function compareAtSeed(seed) {
  store.update({ settings: { ...app.settings, seed } });
  showSettings();
  await startRun({});
  setTab("compare");
  await compareTeams();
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
