//! Helpers shared by the behaviour tests: a run for people, and its steps.

use epike::agents::RunRecord;

/// The run for people: transcript, then every decision with its root scores.
pub fn show(r: &RunRecord) -> String {
    let mut out = format!("case {} team {:?} seed {}\n", r.case, r.team, r.options.seed);
    for l in &r.transcript {
        out.push_str(&format!("  {l}\n"));
    }
    for d in &r.decisions {
        let root: Vec<String> = d.root.iter().map(|a| format!("{}={:.3}/{}", a.action, a.score, a.visits)).collect();
        out.push_str(&format!(
            "  decision {} {} {:?} -> {:?} [{}]\n",
            d.index,
            d.agent,
            d.subroutine,
            d.action,
            root.join(", ")
        ));
    }
    out
}

/// The steps as (agent, action).
pub fn steps(r: &RunRecord) -> Vec<(&str, &str)> {
    r.steps.iter().map(|s| (s.agent.as_str(), s.action.as_str())).collect()
}
