// Keyboard shortcuts (web/lib/keys.js says which key means what and when
// a key is the person typing): step, back, run to the end, back to the
// start, the lesson's next and previous step, the glossary, the tour, and
// "?" for the list. A shortcut acts like its button: nothing happens when
// the button is disabled or hidden (e.g. while a search runs).

import { $, h } from "../lib/dom.js";
import { SHORTCUTS, shortcutFor } from "../lib/keys.js";

/** The buttons the shortcuts press. */
const BUTTONS = { step: "step", back: "back", "to-end": "to-end", "to-start": "to-start", "lesson-next": "lesson-next", "lesson-back": "lesson-back" };

function usable(button) {
  return button && !button.disabled && button.getClientRects().length > 0;
}

/** Show the list of shortcuts. */
export function openKeys() {
  const dialog = $("keys-dialog");
  if (!dialog.open) dialog.showModal();
}

/** Install the shortcuts; `actions` gives the other actions: {glossary, tour}. */
export function installShortcuts(actions) {
  $("keys-list").replaceChildren(
    h("thead", {}, h("tr", {}, h("th", {}, "Key"), h("th", {}, "Does"))),
    h("tbody", {}, SHORTCUTS.map((s) => h("tr", {}, h("td", {}, s.keys.map((k, i) => [i ? " or " : "", h("kbd", {}, k)])), h("td", {}, s.what)))),
  );
  $("keys-open").addEventListener("click", () => openKeys());
  document.addEventListener("keydown", (event) => {
    const action = shortcutFor(event);
    if (!action) return;
    // In an open dialog only "?" and Escape (the dialog's own) count.
    if (document.querySelector("dialog[open]") && action !== "help") return;
    if (action === "help") {
      event.preventDefault();
      openKeys();
      return;
    }
    if (action === "glossary" || action === "tour") {
      event.preventDefault();
      actions[action]();
      return;
    }
    const button = $(BUTTONS[action]);
    if (!usable(button)) return;
    event.preventDefault();
    button.click();
  });
}
