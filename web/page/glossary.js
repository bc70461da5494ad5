// The glossary on the page: every term of web/lib/glossary.js gets its
// definition as a tooltip where it appears (marked `.term`, with
// `data-term`), in the page's own markup and in what the views draw later
// (a MutationObserver annotates the parts whose children changed, once the
// page has drawn); and a panel lists them all.
// Definitions follow docs/algorithm.md and the paper (arXiv 2307.03362).

import { $, h } from "../lib/dom.js";
import { TERMS, spotMatches, tooltip, filterTerms, termOf } from "../lib/glossary.js";

/** The core's labels of the subroutines (limits().labels.goal), for the decisions' headings. */
let goalLabels = {};
const GOAL_TERMS = { SearchAction: "search-action", ExplainFailure: "explain-failure", AskIfFailure: "ask-if-failure", ExplainSuccess: "explain-success" };

/** Mark `el` as term `t` (unless it is another term's already); writes only what changes. */
function mark(el, t) {
  if (el.dataset.term && el.dataset.term !== t.id && el.classList.contains("term")) return;
  el.classList.add("term");
  if (el.dataset.term !== t.id) el.dataset.term = t.id;
  const tip = tooltip(t);
  if (el.title !== tip) el.title = tip;
}

/** A decision's heading: it names its subroutine. */
const GOAL_SPOT = "#decisions .decision h4";
/** Every spot's selector in one, for finding the candidates of a part of the page in one query. */
const ANY_SPOT = [GOAL_SPOT, ...TERMS.flatMap((t) => t.spots.map((s) => s[0]))].join(", ");
/** The spots that depend on an element's text (a change below it may make it match): the candidates among a part's ancestors. */
const TEXT_SPOT = [GOAL_SPOT, ...TERMS.flatMap((t) => t.spots.filter((s) => s.length > 1).map((s) => s[0]))].join(", ");

/**
 * The elements of `root`'s part of the page that may be spots: below it,
 * and (`root` an element) it, and its ancestors whose text includes what
 * changed below them.
 */
function candidates(root) {
  const found = [...root.querySelectorAll(ANY_SPOT)];
  if (root.nodeType !== 1) return found;
  if (root.matches(ANY_SPOT)) found.push(root);
  for (let el = root.parentElement; el; el = el.parentElement) if (el.matches(TEXT_SPOT)) found.push(el);
  return found;
}

/** Put the definitions on every spot of every term below `root` (an element, or the document), and on it and its ancestors. */
export function annotate(root = document) {
  for (const el of candidates(root)) {
    // A decision's heading names its subroutine (in the core's words): that
    // subroutine's term, before the general spots (which would mark it "Algorithm 1").
    if (el.matches(GOAL_SPOT)) {
      for (const [name, id] of Object.entries(GOAL_TERMS)) {
        const label = goalLabels[name] || name;
        if (el.textContent.includes(label)) mark(el, termOf(id));
      }
    }
    for (const t of TERMS) {
      for (const spot of t.spots) if (el.matches(spot[0]) && spotMatches(spot, el.textContent)) mark(el, t);
    }
  }
}

/** The elements whose children changed since the last annotation. */
const changed = new Set();
let queued = false;
/** Annotate the changed parts once the page has drawn (views redraw often: once per turn of the event loop). */
function later(parts) {
  for (const el of parts) changed.add(el);
  if (queued) return;
  queued = true;
  setTimeout(() => {
    queued = false;
    const roots = [...changed].filter((el) => el.isConnected);
    changed.clear();
    // A part inside another changed part is annotated with it.
    const outer = new Set(roots);
    for (const el of roots) {
      for (let up = el.parentElement; up; up = up.parentElement) {
        if (outer.has(up)) {
          outer.delete(el);
          break;
        }
      }
    }
    for (const el of outer) annotate(el);
  }, 0);
}

function renderList(query) {
  const list = $("glossary-list");
  const terms = filterTerms(query);
  list.replaceChildren(
    ...terms.flatMap((t) => [h("dt", { id: `term-${t.id}`, dataset: { term: t.id } }, t.term), h("dd", {}, t.definition)]),
  );
  if (!terms.length) list.replaceChildren(h("dd", { class: "hint" }, "No term matches."));
}

/** Open the glossary panel (at `id`'s term, if given). */
export function openGlossary(id = null) {
  const dialog = $("glossary-dialog");
  $("glossary-filter").value = "";
  renderList("");
  if (!dialog.open) dialog.showModal();
  const at = id && document.getElementById(`term-${id}`);
  if (at) {
    at.scrollIntoView({ block: "center" });
    at.classList.add("wanted");
  } else $("glossary-filter").focus();
}

/** Install the glossary: the panel, the tooltips now and for what is drawn later. `labels`: the core's limits().labels. */
export function installGlossary(labels) {
  goalLabels = (labels && labels.goal) || {};
  $("glossary-open").addEventListener("click", () => openGlossary());
  $("glossary-filter").addEventListener("input", () => renderList($("glossary-filter").value));
  // Not for what the tree's frame and the model's picture redraw as they pan and zoom (no terms there).
  const drawing = (node) => {
    const el = node.nodeType === 1 ? node : node.parentElement;
    return Boolean(el && el.closest("#tree-frame, #picture"));
  };
  new MutationObserver((records) => {
    const parts = records.filter((r) => r.type === "childList" && !drawing(r.target)).map((r) => r.target);
    if (parts.length) later(parts);
  }).observe(document.body, { childList: true, subtree: true });
  annotate();
}
