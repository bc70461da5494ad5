// Embed mode (`?embed=1`; docs/embedding.md, "Embed"): only the panels the
// link names (page/panels.js), an "Open the full page" link that follows
// the view, and the page's height posted to the host page on every change
// (`{type: "epike:height", height}`, which web/embed-host.js reads to size
// the iframe).

import { $ } from "../lib/dom.js";
import { parsePanels, fullPageHref, heightMessage, PANELS } from "./panels.js";
import { showError } from "./errors.js";
import { setTab } from "./tabs.js";
import { store } from "./app.js";

/** The tabs of the left panel that are panels of an embed. */
const LEFT = { transcript: "run", tree: "tree", compare: "compare" };

let panels = null; // the `panels` value of the link, kept in the URL
let shown = [];
let lastHeight = -1;
let message = null; // what was wrong with `panels`, said once the case is open

/** Start embed mode, from the link the page was opened with (before the case opens). */
export function installEmbed() {
  const body = document.body;
  body.classList.add("embed");
  panels = new URLSearchParams(location.search).get("panels");
  const read = parsePanels(panels);
  shown = read.shown;
  if (panels !== null) {
    body.classList.add("embed-panels");
    for (const name of Object.keys(PANELS)) body.classList.toggle(`embed-hide-${name}`, !shown.includes(name));
    body.classList.toggle("embed-left", shown.some((n) => n in LEFT));
    body.classList.toggle("embed-no-left", !shown.some((n) => n in LEFT));
  }
  message = read.message;
  const link = $("full-page");
  link.hidden = false;
  link.href = fullPageHref(location.href);
  if (window.parent !== window && typeof ResizeObserver === "function") {
    new ResizeObserver(() => postHeight()).observe(body);
    postHeight();
  }
}

/** After the case opened: a tab the embed shows (the link's, else the first). */
export function embedReady() {
  const tabs = shown.filter((n) => n in LEFT).map((n) => LEFT[n]);
  if (panels !== null && tabs.length && !tabs.includes(store.state.tab)) setTab(tabs[0]);
  // After the case opened: opening one clears the error area.
  if (message) showError("The link's panels", { data: { message, location: `panels=${panels}`, kind: "invalid" } });
  $("full-page").href = fullPageHref(location.href);
  postHeight();
}

/** The URL `u` the page is about to show (its `panels` kept by lib/url.js): follow it in the full-page link. */
export function embedUrlChanged(u) {
  $("full-page").href = fullPageHref(u.href);
}

/** Post the page's height to the host page when it changed. */
function postHeight() {
  if (window.parent === window) return;
  const h = heightMessage(document.body.getBoundingClientRect().height);
  if (h.height === lastHeight) return;
  lastHeight = h.height;
  // The height of a public page is no secret: any host may read it.
  window.parent.postMessage(h, "*");
}
