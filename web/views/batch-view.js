// A batch of seeds on the "EPike vs Pike" tab: how often each team
// succeeds, fails (and of the failures, how many every agent believed: the
// run record's `all_believe_failure`) and hangs (nobody acts, unfinished),
// as a stacked bar per team drawn as SVG with DOM APIs, every number also
// as text; and the outcome of every seed as a table, a click opening it.
// Team names and every other text go in as text nodes (lib/dom.js).

import { h, s, parts } from "../lib/dom.js";

/** The parts of a bar, in order: what it counts, its colour, its words. */
export const PARTS = [
  { key: "success", fill: "#2f8f4e", words: "success" },
  { key: "failure_believed", fill: "hatch", words: "failure, and every agent believes it failed" },
  { key: "failure_unnoticed", fill: "#c0392b", words: "failure that some agent does not believe" },
  { key: "hang", fill: "#8a929c", words: "hang: nobody acts, the task unfinished" },
];
const FAILURE_RED = "#c0392b";
const PENDING_FILL = "#f1f3f5";

const BAR = 26; // bar height
const FONT = "system-ui, -apple-system, 'Segoe UI', Roboto, 'DejaVu Sans', sans-serif";

let charts = 0; // for ids unique in the document (the hatch pattern)

/** A team's counts from its runs ([{outcome, believed}]). */
export function tally(results) {
  const t = { runs: results.length, success: 0, failure: 0, failure_believed: 0, failure_unnoticed: 0, hang: 0 };
  for (const r of results) {
    if (r.outcome === "success") t.success++;
    else if (r.outcome === "failure") {
      t.failure++;
      if (r.believed) t.failure_believed++;
      else t.failure_unnoticed++;
    } else t.hang++;
  }
  return t;
}

function plural(n, one, many = `${one}s`) {
  return `${n} ${n === 1 ? one : many}`;
}

/** "14 success · 6 failure (2 believed by all) · 0 hang" */
export function summary(t) {
  const believed = t.failure ? ` (${t.failure_believed === t.failure ? "all" : t.failure_believed || "none"} believed by every agent)` : "";
  return `${t.success} success · ${t.failure} failure${believed} · ${t.hang} hang`;
}

/**
 * The chart: `teams` = [{name, kinds, results: [{outcome, believed}]}],
 * `total` the batch's seeds (the bars' full length; runs not done yet are
 * an empty track), `width` in pixels (drawn 1:1, smaller if the page is
 * narrower). Returns an <svg> element.
 */
export function batchChart(teams, total, width = 640) {
  const WIDTH = Math.max(320, Math.min(1000, Math.round(width)));
  const id = `batch-hatch-${++charts}`;
  const scale = (n) => (total > 0 ? (n / total) * WIDTH : 0);
  const rows = [];
  const said = [];
  let y = 0;
  const anyPending = teams.some((t) => t.results.length < total);
  for (const team of teams) {
    const t = tally(team.results);
    said.push(`${team.name}: ${summary(t)}, ${t.runs} of ${total} seeds run`);
    const segments = [];
    const labels = [];
    let x = 0;
    for (const part of PARTS) {
      const n = t[part.key];
      if (!n) continue;
      const w = scale(n);
      segments.push(
        s(
          "rect",
          { class: `part ${part.key}`, x: x.toFixed(2), y: y + 20, width: w.toFixed(2), height: BAR, fill: part.fill === "hatch" ? `url(#${id})` : part.fill, stroke: "#fff", "stroke-width": 1.5 },
          s("title", {}, `${team.name}: ${plural(n, "run")} ${part.words}`),
        ),
      );
      const digits = String(n).length;
      if (w >= 10 + 8 * digits) {
        labels.push(
          s(
            "text",
            { class: `count ${part.key}`, x: (x + w / 2).toFixed(2), y: y + 20 + BAR / 2 + 4.5, "text-anchor": "middle", "font-size": 13, "font-weight": 700, fill: "#fff", stroke: part.fill === "hatch" ? FAILURE_RED : "none", "stroke-width": 3, "paint-order": "stroke" },
            String(n),
          ),
        );
      }
      x += w;
    }
    const done = t.runs >= total;
    rows.push(
      s(
        "g",
        {
          class: "team-bar",
          "data-team": team.kinds ? team.kinds.join(",") : team.name,
          "data-runs": t.runs,
          "data-success": t.success,
          "data-failure": t.failure,
          "data-failure-believed": t.failure_believed,
          "data-hang": t.hang,
        },
        s("text", { class: "team-name", x: 0, y: y + 13, "font-size": 14, "font-weight": 600, fill: "#1d232b" }, team.name),
        s("text", { class: "rate", x: WIDTH, y: y + 13, "text-anchor": "end", "font-size": 13, fill: "#5b6470" }, done ? `${t.success} of ${total} succeed` : `${t.success} of the ${t.runs} run succeed`),
        s("rect", { class: "track", x: 0, y: y + 20, width: WIDTH, height: BAR, fill: PENDING_FILL, stroke: "#d8dce2" }),
        segments,
        labels,
        s("text", { class: "summary", x: 0, y: y + 20 + BAR + 17, "font-size": 13, fill: "#1d232b" }, summary(t), done ? "" : ` (${t.runs} of ${total} run)`),
      ),
    );
    y += 20 + BAR + 17 + 20;
  }
  // The scale: 0, half, all seeds.
  const axis = [0, total / 2, total].map((n, i) =>
    s("text", { x: scale(n).toFixed(2), y, "font-size": 11, fill: "#5b6470", "text-anchor": ["start", "middle", "end"][i] }, i === 2 ? `${n} seeds` : Number.isInteger(n) ? String(n) : n.toFixed(1)),
  );
  y += 16;
  // The legend, in two columns if there is room.
  const columns = WIDTH >= 560 ? 2 : 1;
  const items = PARTS.map((p) => ({ fill: p.fill === "hatch" ? `url(#${id})` : p.fill, words: p.words }));
  if (anyPending) items.push({ fill: PENDING_FILL, words: "not run (yet)", stroke: "#d8dce2" });
  const legend = items.map((it, i) => {
    const lx = (i % columns) * (WIDTH / columns);
    const ly = y + Math.floor(i / columns) * 20;
    return s(
      "g",
      { class: "legend-item" },
      s("rect", { x: lx, y: ly, width: 16, height: 12, fill: it.fill, stroke: it.stroke || "none" }),
      s("text", { x: lx + 22, y: ly + 10.5, "font-size": 12, fill: "#1d232b" }, it.words),
    );
  });
  const height = y + Math.ceil(items.length / columns) * 20;
  const label = said.join("; ");
  return s(
    "svg",
    {
      xmlns: "http://www.w3.org/2000/svg",
      class: "batch-chart",
      viewBox: `-1 -1 ${WIDTH + 2} ${height + 2}`,
      width: WIDTH + 2,
      height: height + 2,
      role: "img",
      "aria-label": label,
      "font-family": FONT,
    },
    s("title", {}, label),
    s(
      "defs",
      {},
      s(
        "pattern",
        { id, patternUnits: "userSpaceOnUse", width: 7, height: 7, patternTransform: "rotate(45)" },
        s("rect", { x: 0, y: 0, width: 7, height: 7, fill: FAILURE_RED }),
        s("rect", { x: 0, y: 0, width: 3, height: 7, fill: "#7a1f17" }),
      ),
    ),
    rows,
    axis,
    legend,
  );
}

const MARK = { success: "✓", failure: "✗", hang: "…" };
/** Seeds per table row: the tables stay narrower than the panel. */
const PER_ROW = 20;

/**
 * The outcome of every seed: one table per 20 seeds, a row per team, a
 * button per run (`open(teamIndex, seed)`); seeds not run yet are empty.
 */
export function seedTables(teams, total, open) {
  const tables = [];
  for (let from = 0; from < total; from += PER_ROW) {
    const seeds = Array.from({ length: Math.min(PER_ROW, total - from) }, (_, i) => from + i);
    tables.push(
      h(
        "table",
        { class: "seed-table" },
        h("thead", {}, h("tr", {}, h("th", {}, "seed"), seeds.map((sd) => h("th", {}, String(sd))))),
        h(
          "tbody",
          {},
          teams.map((team, t) =>
            h(
              "tr",
              { dataset: { team: team.kinds.join(",") } },
              h("th", { title: team.long || team.name }, team.name),
              seeds.map((sd) => {
                const r = team.results[sd];
                if (!r) return h("td", { class: "pending", title: `seed ${sd}: not run` }, "");
                const extra = r.outcome === "failure" && r.believed ? ", every agent believes it failed" : "";
                return h(
                  "td",
                  { class: `${r.outcome}${r.outcome === "failure" && r.believed ? " believed" : ""}`, dataset: { seed: String(sd), outcome: r.outcome } },
                  h(
                    "button",
                    { type: "button", class: "seed-link", title: `seed ${sd}: ${r.label || r.outcome}${extra} — open this run`, onclick: () => open(t, sd) },
                    MARK[r.outcome] || r.outcome,
                  ),
                );
              }),
            ),
          ),
        ),
      ),
    );
  }
  return h("div", { class: "seed-tables" }, tables);
}

/**
 * The batch's controls and result, drawn into `root` (its parts marked
 * `data-part`: size, start, cancel, bar, progress, result). `batch`:
 * {caseName, n, config: {iterations, max_steps}, limit, teams, state, seed,
 * team}; `open(team, seed)` opens one seed's run.
 */
export class BatchView {
  constructor(root) {
    this.root = root;
    this.part = parts(root);
  }

  /** The batch size chosen (seeds 0 .. n-1). */
  size() {
    const n = Number(this.part("size").value);
    return Number.isInteger(n) && n >= 1 && n <= 1000 ? n : 20;
  }

  /** The start button says which seeds it runs. */
  label() {
    const n = this.size();
    this.part("start").textContent = `Seeds 0–${n - 1}`;
    this.part("start").title = `Run both teams with seeds 0 to ${n - 1}`;
  }

  render(batch, open) {
    const running = batch.state === "running";
    this.part("start").disabled = running;
    this.part("size").disabled = running;
    this.part("cancel").hidden = !running;
    const bar = this.part("bar");
    bar.hidden = !running;
    bar.max = batch.n * batch.teams.length;
    bar.value = batch.teams.reduce((k, t) => k + t.results.length, 0);
    const finished = Math.min(...batch.teams.map((t) => t.results.length));
    const progress = this.part("progress");
    progress.dataset.state = batch.state;
    progress.textContent = {
      running: `Seed ${batch.seed + 1} of ${batch.n}: ${batch.teams[batch.team].name} running…`,
      done: `Done: ${batch.n} seeds for each team.`,
      cancelled: `Cancelled at seed ${batch.seed + 1} of ${batch.n}: ${finished} seed${finished === 1 ? "" : "s"} finished for both teams.`,
      failed: `Stopped at seed ${batch.seed + 1} of ${batch.n} by an error.`,
    }[batch.state];
    const c = batch.config;
    // The chart's width: the result area's, less the frame (640 while the tab is hidden).
    const w = this.part("result").clientWidth;
    this.part("result").replaceChildren(
      h("h4", { class: "batch-title", title: batch.caseName }, `Seeds 0–${batch.n - 1}, ${c.iterations} iterations per decision, step cap ${c.max_steps}${batch.limit ? `, at most ${batch.limit} ms per search` : ""}`),
      h("div", { class: "batch-chart-frame" }, batchChart(batch.teams, batch.n, w > 0 ? w - 30 : 640)),
      h("p", { class: "hint" }, "✓ success, ✗ failure (on stripes: every agent believes it failed), … hang (nobody acts). Click one to open that run."),
      seedTables(batch.teams, batch.n, open),
    );
  }

  clear() {
    this.part("start").disabled = false;
    this.part("size").disabled = false;
    this.part("cancel").hidden = true;
    this.part("bar").hidden = true;
    this.part("progress").textContent = "";
    this.part("result").replaceChildren();
  }
}
