// The left panel's tabs: transcript, search tree, EPike vs Pike, editor,
// as a WAI-ARIA tab list: one tab in the Tab order (the selected one),
// ArrowLeft / ArrowRight / Home / End move to another tab and select it
// (tabs not shown are skipped: hidden while a model file is open, or left
// out of an embed by its `panels` option, which hides them by style).

import { store } from "./app.js";
import { fillTreeSelect } from "./run-panel.js";
import { renderBatch } from "./compare.js";
import { nextTab } from "../lib/keys.js";

export function setTab(tab) {
  store.update({ tab });
  document.getElementById("work").dataset.tab = tab;
  for (const t of document.querySelectorAll(".tab")) {
    const on = t.dataset.tab === tab;
    t.setAttribute("aria-selected", String(on));
    t.tabIndex = on ? 0 : -1;
  }
  for (const p of document.querySelectorAll(".tab-panel")) p.hidden = p.dataset.panel !== tab;
  if (tab === "tree") fillTreeSelect();
  // The chart takes the width of the tab it is drawn in.
  if (tab === "compare" && store.state.batch) renderBatch(store.state.batch);
}

/** Arrow keys on the tab list (installed once by main.js); a click selects as before. */
export function installTabKeys(list) {
  list.addEventListener("keydown", (event) => {
    const tabs = [...list.querySelectorAll(".tab")].filter((t) => !t.hidden && t.getClientRects().length > 0);
    const at = tabs.indexOf(document.activeElement);
    if (at < 0) return;
    const to = nextTab(event.key, at, tabs.length);
    if (to === null) return;
    event.preventDefault();
    setTab(tabs[to].dataset.tab);
    tabs[to].focus();
  });
}
