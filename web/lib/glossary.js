// The page's glossary: every term the page shows, defined in the project's
// own words (consistent with docs/algorithm.md and the paper, Zhang &
// Williams, ICAPS 2023, arXiv 2307.03362: "Background", "Search Tree",
// "Online Execution Problem"), and where each term appears (`spots`:
// CSS selectors, with an optional pattern the element's text must match).
// web/page/glossary.js puts the definitions on those elements as tooltips
// and lists them all in a panel. Pure data and pure functions: no DOM.

/**
 * The terms, in the panel's order: {id, term, definition, spots}. A spot
 * is [selector] or [selector, pattern]; `[data-term=ID]` marks the page's
 * own labels.
 */
export const TERMS = [
  {
    id: "epike",
    term: "EPike",
    definition:
      "Epistemic Pike, the paper's agent: it keeps a model of what every agent believes, including what the others believe about each other, and chooses by searching the future; it may act, wait, explain, ask or announce an intent.",
    spots: [["#team option[value=epike]"], ["#compare h4", /EPike/]],
  },
  {
    id: "pike",
    term: "Pike",
    definition:
      "The earlier agent EPike extends: it assumes that what it believes, everybody believes (common knowledge), so it only acts or waits and never explains or asks.",
    spots: [["#team option[value=pike]"]],
  },
  {
    id: "team",
    term: "team",
    definition: "Who plays each agent of the case: EPike, Pike, or you. Every agent decides for itself from its own beliefs.",
    spots: [["[data-term=team]"]],
  },
  {
    id: "iterations",
    term: "search budget (iterations)",
    definition: "How many times each search descends its tree before it decides. More iterations: a bigger tree and steadier scores.",
    spots: [["[data-term=iterations]"]],
  },
  {
    id: "seed",
    term: "seed",
    definition: "The number the searches' random choices start from: the same case, team, budget and seed give the same run, here and in the command line.",
    spots: [["[data-term=seed]"]],
  },
  {
    id: "step-cap",
    term: "step cap",
    definition: "The most steps a run may take; a run stopped by it ends in a hang unless the task already succeeded or failed.",
    spots: [["[data-term=step-cap]"]],
  },
  {
    id: "patience",
    term: "patience",
    definition:
      "Beyond the paper: when nobody acts, ask everyone again, and let an agent that has waited this many times in a row take its best other action. 0: the paper's agents.",
    spots: [["[data-term=patience]"]],
  },
  {
    id: "world",
    term: "world",
    definition: "One way the task could be: a knowledge base of plan constraints. An agent who cannot tell two worlds apart keeps both.",
    spots: [["#worlds .world h4"], ["#worlds .world .name"]],
  },
  {
    id: "true-world",
    term: "the real situation (true world)",
    definition: "What is actually the case. The agents do not see it; each has only its own beliefs about it.",
    spots: [[".state-choice[data-of=truth]"], [".tag.true-world"]],
  },
  {
    id: "designated",
    term: "designated world",
    definition:
      "The worlds a state is about: for the real situation the true world, for a view the worlds the viewing agent finds most plausible. A formula holds at a state when it holds at all its designated worlds.",
    spots: [[".tag.designated"], ["#legend li span", /designated/]],
  },
  {
    id: "plausibility",
    term: "plausibility",
    definition:
      "How an agent ranks the worlds it cannot rule out: it believes what holds in its most plausible ones. An arrow points to the world the agent finds more plausible; a line joins worlds it finds equally plausible.",
    spots: [["#legend .arrows span", /plausible/]],
  },
  {
    id: "belief",
    term: "belief",
    definition: "An agent believes φ when φ holds in all the worlds it finds most plausible (B[a] φ). Beliefs can be nested: the robot believes that the human believes …",
    spots: [[".state-choice[data-of=agent]"]],
  },
  {
    id: "perspective",
    term: "perspective",
    definition: "Whose eyes the picture uses: “Robot thinks Human thinks” shows what the robot believes the human believes.",
    spots: [["#perspective-chain"], [".perspective > .label"]],
  },
  {
    id: "plan-constraint",
    term: "plan constraint",
    definition:
      "A constraint in a world's knowledge base: a task constraint (e.g. C1: the mug goes with the coffee), or one that encodes the plan itself (a time point's guard, an ordering, a step executed). “+ 4 plan constraints” counts the plan's own constraints that are the same in every world: the picture does not list them.",
    spots: [["#worlds li.hint", /plan constraint/]],
  },
  {
    id: "intent",
    term: "intent",
    definition:
      "An announcement of a choice (“Let's go with coffee for the drink”): once announced, it binds the whole team. Useful when an explanation would not be believed. Its search score is multiplied by 0.85.",
    spots: [["#decisions code", /^intent /], [".option-group .label", /announce|intent/i]],
  },
  {
    id: "explanation",
    term: "explanation",
    definition:
      "Telling the others a constraint (or that it does not hold) so that they may adopt it, e.g. “The mug has to go with the coffee”. It helps only when the listener trusts the speaker. Its score is multiplied by 0.9.",
    spots: [["#decisions code", /^explain /], [".option-group .label", /tell|explain/i]],
  },
  {
    id: "question",
    term: "question",
    definition: "Asking another agent whether a constraint or choice holds; the answer (yes, no, I don't know) is heard by everyone. Its score is multiplied by 0.9.",
    spots: [["#decisions code", /^ask /], [".option-group .label", /ask/i]],
  },
  {
    id: "execute",
    term: "execution",
    definition: "Doing a step of the plan (a time point), e.g. picking up the mug. It fixes the choice its guard names, for everyone who sees it.",
    spots: [["#decisions code", /^execute /]],
  },
  {
    id: "wait",
    term: "wait (noop)",
    definition: "Doing nothing this time. When every agent waits, the run ends: success, failure, or a hang.",
    spots: [["#decisions code", /^noop$/]],
  },
  {
    id: "score",
    term: "score",
    definition:
      "What the search expects of an action, from 0 to 1: 1 if the task surely succeeds, 0 if it surely fails, times 0.9 for an explanation or question and 0.85 for an intent. The agent takes the action with the best score.",
    spots: [["th", /^score$/], [".tree-node", /score/]],
  },
  {
    id: "visits",
    term: "visits",
    definition: "How many of the search's iterations went through a node or action. The search visits the promising actions most.",
    spots: [["th", /^visits$/]],
  },
  {
    id: "search-tree",
    term: "search tree",
    definition:
      "What an agent imagined while deciding (Monte-Carlo tree search): its possible actions at the root, and below them what the others might believe and do next.",
    spots: [[".tab[data-tab=tree]"], [".open-tree"]],
  },
  {
    id: "split",
    term: "split node",
    definition: "In the search tree: the state after an action, which may hold several situations at once (one per designated world). Drawn as a diamond.",
    spots: [["#tree-legend .item", /^split/]],
  },
  {
    id: "predict",
    term: "predict node",
    definition: "In the search tree: one of the situations a split holds, where the search predicts who acts next. Drawn as a square.",
    spots: [["#tree-legend .item", /^predict/]],
  },
  {
    id: "decision",
    term: "decision node",
    definition: "In the search tree: one agent choosing an action at a predicted situation. The root is the deciding agent's own choice.",
    spots: [["#tree-legend .item", /^(root|decision)/]],
  },
  {
    id: "subjective",
    term: "subjective edge",
    definition: "An action applied to the acting agent's own view of the situation: what the actor expects to happen. Drawn thick.",
    spots: [["#tree-legend .item", /^subjective/]],
  },
  {
    id: "objective",
    term: "objective edge",
    definition: "An action applied to the situation as it is in that predicted world, seen from above: what would really happen. Drawn thin.",
    spots: [["#tree-legend .item", /^objective/]],
  },
  {
    id: "algorithm1",
    term: "Algorithm 1",
    definition:
      "What an EPike agent does when asked: update its beliefs with the action it saw, then run one of four subroutines — ExplainFailure, AskIfFailure, ExplainSuccess or SearchAction — each a search with its own goal.",
    spots: [["#decisions h4", /SearchAction|ExplainFailure|AskIfFailure|ExplainSuccess/]],
  },
  {
    id: "search-action",
    term: "SearchAction",
    definition: "The subroutine of Algorithm 1 for an ongoing task: search for the action (act, wait, explain, ask, announce) that best leads to success.",
    spots: [],
  },
  {
    id: "explain-failure",
    term: "ExplainFailure",
    definition: "The subroutine for an agent that believes the task has failed while some other agent does not: search for what to say so that everyone believes the failure.",
    spots: [],
  },
  {
    id: "ask-if-failure",
    term: "AskIfFailure",
    definition: "The subroutine for an agent that cannot rule out that the task has failed: ask until it knows whether it has.",
    spots: [],
  },
  {
    id: "explain-success",
    term: "ExplainSuccess",
    definition: "The subroutine for an agent that believes the task has succeeded while some other agent does not: tell them, so that everyone believes the success.",
    spots: [],
  },
  {
    id: "outcome",
    term: "outcome",
    definition:
      "How a run ended: success (the plan's constraints all hold), failure (they contradict each other), or hang (nobody acts and the task is neither done nor failed). “Everybody knows” says whether every agent believes it.",
    spots: [["#outcome"]],
  },
];

/** The term of an id, or null. */
export function termOf(id) {
  return TERMS.find((t) => t.id === id) || null;
}

/** Does `text` (an element's text) match the spot's pattern (none: any text)? */
export function spotMatches(spot, text) {
  const pattern = spot[1];
  return !pattern || pattern.test(String(text ?? "").trim());
}

/** The tooltip of a term: "term: definition". */
export function tooltip(t) {
  return `${t.term}: ${t.definition}`;
}

/** The terms whose term or definition contains `query` (case-insensitive; empty: all). */
export function filterTerms(query, terms = TERMS) {
  const q = String(query ?? "").trim().toLowerCase();
  if (!q) return terms;
  return terms.filter((t) => t.term.toLowerCase().includes(q) || t.definition.toLowerCase().includes(q));
}
