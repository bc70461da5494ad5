// The left panel's tabs: transcript, search tree, EPike vs Pike, editor.

import { store } from "./app.js";
import { fillTreeSelect } from "./run-panel.js";
import { renderBatch } from "./compare.js";

export function setTab(tab) {
  store.update({ tab });
  document.getElementById("work").dataset.tab = tab;
  for (const t of document.querySelectorAll(".tab")) t.setAttribute("aria-selected", String(t.dataset.tab === tab));
  for (const p of document.querySelectorAll(".tab-panel")) p.hidden = p.dataset.panel !== tab;
  if (tab === "tree") fillTreeSelect();
  // The chart takes the width of the tab it is drawn in.
  if (tab === "compare" && store.state.batch) renderBatch(store.state.batch);
}
