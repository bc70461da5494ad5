// Search and filter the search tree's nodes (the core's run_tree data,
// docs/formats.md "Search trees") by action and by agent: a case-insensitive
// match of the words in the action's name (`action`) or its sentence
// (`words`), and the acting agent (`agent`). Pure: no DOM.

/** The words of a query: lower case, split on spaces; empty words dropped. */
export function queryWords(text) {
  return String(text || "")
    .toLowerCase()
    .split(/\s+/)
    .filter(Boolean);
}

/**
 * Does node `n` match: every word of `words` occurs in its action or its
 * sentence, and its agent is `agent` (any agent when `agent` is empty)?
 * With no words and no agent nothing matches (no search).
 */
export function matches(n, words, agent, text = textOf(n)) {
  if (!words.length && !agent) return false;
  if (agent && n.agent !== agent) return false;
  return words.every((w) => text.includes(w));
}

/** What a node's search looks in: its action and sentence, in lower case. */
export function textOf(n) {
  return `${n.action || ""} ${n.words || ""}`.toLowerCase();
}

/** The searched text of every node of `nodes` (made once per tree, so a search only compares). */
export function searchIndex(nodes) {
  return nodes.map(textOf);
}

/**
 * The ids of the nodes of `nodes` (in their order: breadth first, most
 * visited first) that match; `index`: searchIndex(nodes), if made already.
 */
export function search(nodes, { text = "", agent = "" } = {}, index = null) {
  const words = queryWords(text);
  const out = [];
  if (!words.length && !agent) return out;
  for (let i = 0; i < nodes.length; i++) if (matches(nodes[i], words, agent, index ? index[i] : textOf(nodes[i]))) out.push(nodes[i].id);
  return out;
}

/** The position in `hits` after `current` (wrapping), or 0; `step` -1 goes back. */
export function nextHit(hits, current, step = 1) {
  if (!hits.length) return -1;
  const at = hits.indexOf(current);
  if (at < 0) return step > 0 ? 0 : hits.length - 1;
  return (at + step + hits.length) % hits.length;
}
