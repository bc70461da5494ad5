// The page's copy of a run's record. Every reply of the core on a run
// carries `change` (src/agents/run_view.rs, RunChange): for steps,
// decisions, transcript lines and events, the index from which the copy is
// replaced and the items from there (a run that went back sends a shorter
// list), and the outcome. The page keeps the rest; `follow` merges.
// Pure: no DOM, no worker; unit-tested in tests/web/.

const LISTS = ["steps", "decisions", "transcript", "events"];

/**
 * The run data `reply` with `record` ({steps, decisions, transcript,
 * outcome, outcome_label, step_cap_hit, all_believe_failure,
 * all_believe_success}) and `events` rebuilt from `previous` (the same
 * run's data before, or null) and the reply's change.
 */
export function follow(previous, reply) {
  const change = reply.change;
  if (!change) throw new Error("a run reply without its change");
  const same = previous && previous.handle === reply.handle && previous.record;
  const old = same ? { ...previous.record, events: previous.events } : { steps: [], decisions: [], transcript: [], events: [] };
  const lists = {};
  for (const key of LISTS) {
    const from = change[`${key}_from`];
    if (!Number.isInteger(from) || from > old[key].length) throw new Error(`the run's ${key} change starts at ${from}, past the ${old[key].length} kept`);
    lists[key] = old[key].slice(0, from).concat(change[key]);
  }
  const { events, ...kept } = lists;
  const record = {
    ...kept,
    outcome: change.outcome,
    outcome_label: change.outcome_label,
    step_cap_hit: change.step_cap_hit,
    all_believe_failure: change.all_believe_failure,
    all_believe_success: change.all_believe_success,
  };
  const { change: _, ...rest } = reply;
  return { ...rest, record, events };
}
