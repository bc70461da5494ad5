// The error area: what went wrong, where (file and field), with a caret
// under the place in the text when there is one. Cancels are not errors.

import { $, h } from "../lib/dom.js";

/** Show an error (a WorkerError's data or any Error) in the error area. */
export function showError(title, err) {
  const data = err && err.data ? err.data : { message: err && err.message ? err.message : String(err) };
  if (data.kind === "cancelled" || data.kind === "restarted") return;
  const box = $("errors");
  const item = h(
    "article",
    { class: "error" },
    h("h3", {}, title),
    data.location ? h("p", { class: "location" }, h("span", { class: "k" }, "Where: "), h("code", {}, data.location)) : null,
    h("p", { class: "message" }, data.message || "unknown error"),
    data.caret ? h("pre", { class: "caret" }, data.caret) : null,
    h("button", { type: "button", class: "dismiss", onclick: () => dismiss(item) }, "Dismiss"),
  );
  box.prepend(item);
  while (box.children.length > 5) box.lastElementChild.remove();
  box.hidden = false;
}

function dismiss(item) {
  item.remove();
  if (!$("errors").children.length) $("errors").hidden = true;
}

export function clearErrors() {
  $("errors").replaceChildren();
  $("errors").hidden = true;
}
