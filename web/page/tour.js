// The tour: a few steps that point at the page's parts (the chooser, the
// run bar, the transcript and Why, the belief model, the search tree, the
// course buttons), one card at a time beside the part it names. Not modal:
// the page stays usable. Keyboard: the card takes the focus, Escape ends
// the tour, its buttons are ordinary buttons. Once ended or finished it is
// remembered (localStorage) and the welcome note no longer shows; the
// "Tour" button starts it again.

import { $ } from "../lib/dom.js";
import { store } from "./app.js";
import { chooseCase } from "./open.js";
import { setTab } from "./tabs.js";
import { closeLesson } from "./lessons.js";
import { TOUR } from "../lib/tour-steps.js";

export { TOUR };

/** The localStorage key that remembers the tour (and the welcome note) was seen. */
export const SEEN_KEY = "epike-course-seen";
/** The case the tour opens when none is open. */
export const TOUR_CASE = "breakfast/case1";

/** What the page must show before a step (by the step's target). */
const BEFORE = {
  "#chooser": () => {
    $("chooser").open = true;
  },
  "#runbar": async () => {
    if (!store.state.run) await chooseCase(TOUR_CASE, {});
    $("chooser").open = false;
  },
  "#panel-run": () => setTab("run"),
};

let at = -1;
let lastTarget = null;

function seen() {
  try {
    localStorage.setItem(SEEN_KEY, "1");
  } catch {
    /* storage refused: the tour just shows again next time */
  }
}

/** Has this browser seen the tour (or dismissed the welcome note)? */
export function tourSeen() {
  try {
    return localStorage.getItem(SEEN_KEY) === "1";
  } catch {
    return false;
  }
}

function place(card, target) {
  card.classList.remove("docked");
  const narrow = window.innerWidth < 700;
  if (narrow || !target) {
    card.classList.add("docked");
    card.style.removeProperty("top");
    card.style.removeProperty("left");
    return;
  }
  const r = target.getBoundingClientRect();
  const c = card.getBoundingClientRect();
  const margin = 12;
  const W = window.innerWidth;
  const H = window.innerHeight;
  const clamp = (v, lo, hi) => Math.max(lo, Math.min(v, hi));
  let top;
  let left;
  if (r.bottom + margin + c.height <= H - margin) {
    top = r.bottom + margin; // below
    left = r.left;
  } else if (r.top - margin - c.height >= margin) {
    top = r.top - margin - c.height; // above
    left = r.left;
  } else if (r.left - margin - c.width >= margin) {
    left = r.left - margin - c.width; // to its left
    top = r.top;
  } else if (r.right + margin + c.width <= W - margin) {
    left = r.right + margin; // to its right
    top = r.top;
  } else {
    top = H - c.height - margin; // over it, at the bottom
    left = r.left;
  }
  card.style.top = `${clamp(top, margin, H - c.height - margin)}px`;
  card.style.left = `${clamp(left, margin, W - c.width - margin)}px`;
}

async function show(k) {
  const card = $("tour");
  at = k;
  const step = TOUR[k];
  if (lastTarget) lastTarget.classList.remove("tour-target");
  card.hidden = false;
  card.dataset.step = String(k);
  $("tour-count").textContent = `Tour ${k + 1} of ${TOUR.length}`;
  $("tour-title").textContent = step.title;
  $("tour-text").textContent = step.text;
  $("tour-back").disabled = k === 0;
  $("tour-next").textContent = k === TOUR.length - 1 ? "Done" : "Next ▶";
  $("tour-next").disabled = true;
  try {
    if (BEFORE[step.target]) await BEFORE[step.target]();
  } finally {
    $("tour-next").disabled = false;
  }
  if (at !== k) return;
  const target = document.querySelector(step.target);
  if (target) {
    target.classList.add("tour-target");
    // Its top in view (below the header where the header stays, course.css's scroll margin).
    target.scrollIntoView({ block: target.getBoundingClientRect().height > window.innerHeight / 2 ? "start" : "nearest" });
  }
  lastTarget = target;
  place(card, target);
  $("tour-next").focus();
}

/** Start the tour from its first step. */
export function startTour() {
  $("welcome").hidden = true;
  // One guide at a time.
  if (document.body.classList.contains("lesson-mode")) closeLesson();
  show(0);
}

/** End the tour (remembered). */
export function endTour() {
  if (lastTarget) lastTarget.classList.remove("tour-target");
  lastTarget = null;
  at = -1;
  $("tour").hidden = true;
  seen();
}

/** The welcome note was dismissed: remembered like the tour. */
export function dismissWelcome() {
  $("welcome").hidden = true;
  seen();
}

/** Install the tour's buttons and keys. */
export function installTour() {
  $("tour-start").addEventListener("click", () => startTour());
  $("tour-next").addEventListener("click", () => (at === TOUR.length - 1 ? endTour() : show(at + 1)));
  $("tour-back").addEventListener("click", () => at > 0 && show(at - 1));
  $("tour-close").addEventListener("click", () => endTour());
  document.addEventListener("keydown", (event) => {
    if (event.key === "Escape" && at >= 0 && !document.querySelector("dialog[open]")) {
      event.preventDefault();
      endTour();
    }
  });
  window.addEventListener("resize", () => {
    if (at >= 0) place($("tour"), lastTarget);
  });
}
