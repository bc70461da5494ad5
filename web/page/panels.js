// What an embedded page shows (docs/embedding.md, "Embed"): the `panels`
// option of an `?embed=1` link, read into the page's own sections, and the
// link to the same view as a full page. Pure: no DOM, no `location`.
//
//   &panels=model,stepper,transcript,tree,compare   any of them, any order

/** The sections an embed can show, in the page's order: name -> what it is. */
export const PANELS = {
  stepper: "the stepper (Step, Back, Run to end)",
  transcript: "the transcript and the Why of each decision",
  tree: "the search tree of a decision",
  compare: "EPike against Pike on the same case",
  model: "the belief model of the shown state",
};

/** The panels an embed shows when its link names none (the lessons add the transcript). */
export const DEFAULT_PANELS = ["stepper", "model"];

/**
 * Read a `panels` value (null: not given): {shown, unknown, message}.
 * `shown` lists known names in the page's order (the default when none is
 * known); `unknown` the other names as written; `message` says what was
 * wrong in words, or is null.
 */
export function parsePanels(value) {
  if (value == null) return { shown: [...DEFAULT_PANELS], unknown: [], message: null };
  const names = String(value)
    .split(",")
    .map((n) => n.trim())
    .filter((n) => n !== "");
  const known = new Set(names.map((n) => n.toLowerCase()).filter((n) => Object.hasOwn(PANELS, n)));
  const unknown = [...new Set(names.filter((n) => !Object.hasOwn(PANELS, n.toLowerCase())))];
  const shown = Object.keys(PANELS).filter((n) => known.has(n));
  let message = null;
  const choices = `the panels are ${Object.keys(PANELS).join(", ")}, separated by commas`;
  if (unknown.length) {
    const quoted = unknown.map((n) => `"${n.length > 40 ? n.slice(0, 40) + "…" : n}"`).join(", ");
    message = `${quoted} ${unknown.length > 1 ? "are not panels" : "is not a panel"} of the page: ${choices}.`;
  } else if (!shown.length) {
    message = `panels= names no panel: ${choices}.`;
  }
  if (message && !shown.length) message += ` Showing the default: ${DEFAULT_PANELS.join(", ")}.`;
  return { shown: shown.length ? shown : [...DEFAULT_PANELS], unknown, message };
}

/** The same view as a full page: `href` without its `embed` and `panels`. */
export function fullPageHref(href) {
  const u = new URL(href);
  u.searchParams.delete("embed");
  u.searchParams.delete("panels");
  u.hash = "";
  return u.href;
}

/** The height message an embed posts to its host page (docs/embedding.md): {type, height}. */
export function heightMessage(height) {
  return { type: "epike:height", height: Math.max(0, Math.ceil(height)) };
}
