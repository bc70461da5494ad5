// Which part of the search tree is unfolded (drawn): the first view, the
// most visited path, every node with enough visits, the ancestors of a node
// (to reveal it) and the path from the root (the breadcrumbs). Works on the
// core's run_tree nodes (docs/formats.md, "Search trees": `id`, `parent`,
// `children` most visited first, `visits`). Pure: no DOM.

/** The nodes from the root down to `id` (empty when `id` is unknown). */
export function pathTo(byId, id) {
  const path = [];
  let at = byId.get(id);
  while (at) {
    path.push(at);
    at = at.parent === null || at.parent === undefined ? null : byId.get(at.parent);
  }
  return path.reverse();
}

/** Unfold the ancestors of `id` in `expanded` (so `id` is drawn); returns `expanded`. */
export function reveal(expanded, byId, id) {
  const path = pathTo(byId, id);
  for (let i = 0; i + 1 < path.length; i++) expanded.add(path[i].id);
  return expanded;
}

/** The first view: the root, its actions, and the most visited path below each, three levels deep. */
export function initialExpansion(nodes, byId) {
  const expanded = new Set();
  if (!nodes.length) return expanded;
  const root = nodes[0];
  expanded.add(root.id);
  for (const c of root.children) {
    let at = byId.get(c);
    for (let depth = 0; at && depth < 3; depth++) {
      expanded.add(at.id);
      at = byId.get(at.children[0]);
    }
  }
  return expanded;
}

/**
 * The most visited path from `id` down: each step takes the child with the
 * most visits (the core lists children most visited first). Ends at a node
 * without children that were sent.
 */
export function mostVisitedPath(byId, id) {
  const path = [];
  let at = byId.get(id);
  while (at) {
    path.push(at);
    let best = null;
    for (const c of at.children) {
      const n = byId.get(c);
      if (n && (!best || n.visits > best.visits)) best = n;
    }
    at = best;
  }
  return path;
}

/**
 * Unfold exactly the nodes with at least `min` visits whose ancestors all
 * have them too (the tree of the nodes with ≥ `min` visits, each shown with
 * all its children).
 */
export function expansionByVisits(nodes, byId, min) {
  const expanded = new Set();
  if (!nodes.length || nodes[0].visits < min) return expanded;
  const stack = [nodes[0]];
  while (stack.length) {
    const n = stack.pop();
    if (n.visits < min || !n.children.length) continue;
    expanded.add(n.id);
    for (const c of n.children) {
      const k = byId.get(c);
      if (k) stack.push(k);
    }
  }
  return expanded;
}

/** Every node with children, unfolded. */
export function expansionAll(nodes) {
  return new Set(nodes.filter((n) => n.children.length).map((n) => n.id));
}

/** The unfolded nodes' leaves with children unfold one level (each drawn leaf's children appear). */
export function expandOneLevel(nodes, byId, expanded) {
  if (!nodes.length) return expanded;
  const next = new Set(expanded);
  const stack = [nodes[0]];
  while (stack.length) {
    const n = stack.pop();
    if (!expanded.has(n.id)) {
      if (n.children.some((c) => byId.has(c))) next.add(n.id);
      continue;
    }
    for (const c of n.children) {
      const k = byId.get(c);
      if (k) stack.push(k);
    }
  }
  return next;
}
