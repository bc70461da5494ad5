// The page's keyboard shortcuts, as data, and which one a key press means.
// A shortcut never fires while the person types (an input, a select, a
// text area, the case editor or any editable element), with Ctrl, Alt or
// Meta held, or inside the search tree's frame, which has keys of its own
// (arrows, + and −, F, C, Enter). web/page/shortcuts.js listens and acts.
// Pure: no DOM access beyond the event's target; unit-tested in tests/web/.

/** The shortcuts: {keys (KeyboardEvent.key values), action, what (for people)}. */
export const SHORTCUTS = [
  { keys: ["n", "."], action: "step", what: "Step: one step forward" },
  { keys: ["b", ","], action: "back", what: "Back: one step back" },
  { keys: ["e"], action: "to-end", what: "Run to the end (or to your turn)" },
  { keys: ["s"], action: "to-start", what: "Back to the start" },
  { keys: ["]"], action: "lesson-next", what: "Lesson: next step" },
  { keys: ["["], action: "lesson-back", what: "Lesson: previous step" },
  { keys: ["g"], action: "glossary", what: "Open the glossary" },
  { keys: ["t"], action: "tour", what: "Start the tour of the page" },
  { keys: ["?"], action: "help", what: "Show these shortcuts" },
];

const TYPING = new Set(["INPUT", "TEXTAREA", "SELECT"]);

/** Is the key press aimed at something a person types in (or at the tree's own keys)? */
export function typingTarget(target) {
  if (!target) return false;
  if (TYPING.has(String(target.tagName || "").toUpperCase())) return true;
  if (target.isContentEditable) return true;
  if (typeof target.closest === "function" && target.closest(".cm-editor, [contenteditable], #tree-frame")) return true;
  return false;
}

/** The action a keydown means ({key, ctrlKey, altKey, metaKey, target, repeat}), or null. */
export function shortcutFor(event) {
  if (!event || event.ctrlKey || event.altKey || event.metaKey) return null;
  if (typingTarget(event.target)) return null;
  const hit = SHORTCUTS.find((s) => s.keys.includes(event.key));
  return hit ? hit.action : null;
}

/** The next tab for an arrow key in a tab list (WAI-ARIA tabs): index into `count` tabs, or null for other keys. */
export function nextTab(key, current, count) {
  if (count <= 0) return null;
  if (key === "ArrowRight") return (current + 1) % count;
  if (key === "ArrowLeft") return (current - 1 + count) % count;
  if (key === "Home") return 0;
  if (key === "End") return count - 1;
  return null;
}
