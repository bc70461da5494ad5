// The page's link: what the URL says, as plain data, and back. Pure: no
// DOM, no `location`; main.js derives the URL from the store with
// `encode` and reads the link it was opened with through `decode`.
//
//   ?model=FILE                            a model file of domains/models/
//   ?case=ID&team=K,K&it=N&seed=S[&cap=N]&step=N
//        [&events=JSON]                    a person's moves (replayed)
//        [&show=agent:A | &show=node&decision=N&node=N]
//        [&view=A.B]                       the perspective chain
//        [&tab=TAB]                        the left panel's tab
//        [&lesson=ID[&lstep=K]]            a lesson (web/lessons/lessons.json) at its step K
//   ?lesson=ID[&lstep=K]                   the same: the lesson names its case and settings
//   &embed=1 (kept as it is)               just the model and the stepper (and the lesson)
//   &panels=a,b (kept as it is)            which parts an embed shows (web/page/panels.js)
//   &hidden=1 (kept as it is)              play without seeing the truth: only what the
//                                          person's character believes (web/page/hidden.js)

/** A seed as the core takes it: up to 20 decimal digits. */
export const SEED = /^\d{1,20}$/;
/** A lesson's id (as web/lib/lessons.js reads them). */
export const LESSON_ID = /^[a-z0-9_]{1,40}$/;
/** Does the id name a random task (family `random`)? Its parameters are the core's to read (`random_task_of_id`). */
export function isRandomId(id) {
  return String(id ?? "").startsWith("random/");
}

/**
 * The query string (with its "?", or "" for none) of a link. `link`:
 * {model} or {caseId, settings: {team, iterations, seed, max_steps},
 * defaultMaxSteps (the core's; left out of the link), position, events
 * (null: none), target, perspective, tab, lesson ({id, step} or null)}; anything else
 * (or a missing case) gives a link without a case. `previous` is the
 * current query string: its `embed`, `panels` and `hidden` are kept.
 */
export function encode(link, previous = "") {
  const before = new URLSearchParams(previous);
  const q = new URLSearchParams();
  if (before.has("embed")) q.set("embed", before.get("embed"));
  if (before.has("panels")) q.set("panels", before.get("panels"));
  if (before.has("hidden")) q.set("hidden", before.get("hidden"));
  if (link && link.model) {
    q.set("model", link.model);
  } else if (link && link.caseId && link.settings) {
    const s = link.settings;
    q.set("case", link.caseId);
    q.set("team", s.team.join(","));
    q.set("it", String(s.iterations));
    q.set("seed", s.seed);
    if (s.max_steps !== link.defaultMaxSteps) q.set("cap", String(s.max_steps));
    q.set("step", String(link.position ?? 0));
    if (link.events) q.set("events", JSON.stringify(link.events));
    const t = link.target || { of: "truth" };
    if (t.of === "agent") q.set("show", `agent:${t.agent}`);
    if (t.of === "node") {
      q.set("show", "node");
      q.set("decision", String(t.decision));
      q.set("node", String(t.node));
    }
    if (link.perspective && link.perspective.length) q.set("view", link.perspective.join("."));
    if (link.tab && link.tab !== "run") q.set("tab", link.tab);
  }
  if (link && !link.model && link.lesson && LESSON_ID.test(link.lesson.id)) {
    q.set("lesson", link.lesson.id);
    if (link.lesson.step) q.set("lstep", String(link.lesson.step));
  }
  const text = q.toString();
  return text ? `?${text}` : "";
}

/**
 * What a query string asks for: {embed, hidden (play without seeing the truth), model, caseId, random (true if the
 * id is a random task's: the core reads its parameters), team, iterations,
 * seed, maxSteps, events, position, decision, target, perspective, tab,
 * lesson ({id, step} or null), problems}. Malformed parts are left out (null); `problems` lists the
 * ones worth telling the person ({title, detail}). Never throws.
 */
export function decode(search) {
  const p = new URLSearchParams(typeof search === "string" ? search : "");
  const num = (k) => (p.has(k) && /^\d+$/.test(p.get(k)) ? Number(p.get(k)) : null);
  const problems = [];
  const show = p.get("show") || "truth";
  let target = { of: "truth" };
  if (show.startsWith("agent:")) target = { of: "agent", agent: show.slice(6) };
  if (show === "node" && num("decision") !== null && num("node") !== null) target = { of: "node", decision: num("decision"), node: num("node") };
  let events = null;
  if (p.has("events")) {
    try {
      events = JSON.parse(p.get("events"));
    } catch {
      problems.push({ title: "The link's events are not JSON", detail: p.get("events").slice(0, 80) });
    }
  }
  let lesson = null;
  if (p.has("lesson")) {
    const id = p.get("lesson");
    if (LESSON_ID.test(id)) lesson = { id, step: num("lstep") ?? 0 };
    else problems.push({ title: "The link names a lesson that cannot exist", detail: id.slice(0, 80) });
  }
  const view = p.get("view");
  const caseId = p.get("case") || null;
  return {
    embed: p.get("embed") === "1",
    hidden: p.get("hidden") === "1",
    model: p.get("model") || null,
    caseId,
    random: isRandomId(caseId),
    team: (p.get("team") || "").split(",").filter(Boolean),
    iterations: num("it"),
    seed: p.has("seed") && SEED.test(p.get("seed")) ? p.get("seed") : null,
    maxSteps: num("cap"),
    events,
    position: num("step"),
    decision: target.of === "node" ? target.decision : null,
    target,
    perspective: view ? view.split(".").filter(Boolean) : null,
    tab: p.get("tab") || null,
    lesson,
    problems,
  };
}
