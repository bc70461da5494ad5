// The tour's steps as data: the part of the page each points at (a CSS
// selector), its title and its text. web/page/tour.js shows them (and
// makes the page show each part first); the browser test walks them.
// Pure data: no DOM.

/** The tour's steps: {target (CSS selector of the part), title, text}. */
export const TOUR = [
  {
    target: "#chooser",
    title: "1. Choose a case",
    text: "Each card is a small task for a team: a robot and a person who do not believe the same things. The card says what the case is about and what EPike is expected to do.",
  },
  {
    target: "#runbar",
    title: "2. The team, and 3. Play it",
    text: "Here Breakfast, Case 1 is open (the tour opens it when no case is). Choose who plays each agent (EPike, Pike, or you), the search budget and the seed. Then Step through the run, or Run to end. The same seed gives the same run.",
  },
  {
    target: "#panel-run",
    title: "The transcript and Why",
    text: "The transcript lists who did what, with the beliefs that changed. Why shows, for the shown step, each decision: the actions the agent's search scored, their scores and visits, and the one it took.",
  },
  {
    target: "#model-view",
    title: "The belief model",
    text: "The worlds the agents cannot tell apart, with each agent's plausibility arrows. Choose whose beliefs to show, and follow an agent's view (“Robot thinks Human thinks”).",
  },
  {
    target: "#tab-tree",
    title: "The search tree",
    text: "What an agent imagined before it decided: its actions at the root, and below them what the others might believe and do. Open a decision's tree from Why, or here.",
  },
  {
    target: "#course-bar",
    title: "Lessons, glossary, keys",
    text: "Lessons walk through the paper's cases one step at a time. The glossary says what every word means (dotted words have a tooltip). “?” lists the keyboard shortcuts. Tour starts this tour again.",
  },
];
