#!/usr/bin/env python3
"""Replay an EPike KB query trace on z3, incrementally, and check every answer.

The trace is written by `epike bench --trace FILE`; its format is documented
in docs/cli.md, "The KB query trace". The encoding follows how the paper
("Adaptation and Communication in Human-Robot Teaming to Handle Discrepancies
in Agents' Beliefs about Plans", arXiv 2307.03362) used z3, and mirrors the
project's own reasoner:

* one `z3.Solver` per section (per reasoner), kept for the whole section;
* one boolean per value of every decision variable (one-hot), with
  "exactly one value" as base clauses (at least one; pairwise at most one);
* one boolean per time point ("has been executed");
* every constraint `cN` defined once, on first use, as `Bool(cN) == expr`,
  so `cN` is its activation literal; a knowledge base is the list of its
  constraints' literals, passed as assumptions;
* `¬guard(e)` defined once per time point the same way, for `success`;
* every query answered with `solver.check(assumptions)`, as in the table of
  docs/cli.md: `consistent` ⇔ sat(KB); `entails c` ⇔ unsat(KB ∧ ¬c);
  `sat c` ⇔ sat(KB ∧ c); `executed E` ⇔ unsat(KB ∧ ¬E); `success` ⇔
  sat(KB ∧ ⋀ ¬guard(e) over the time points not executed in KB);
  `sat_with V=D,…` ⇔ sat(KB ∧ V=D ∧ …). On a KB found inconsistent,
  `entails`/`executed` are true and `sat`/`success`/`sat_with` false without
  a check of their own, as in the project.

Answers are memoised per (KB, query) like the project's cache, so the
`consistent` and `executed` sub-queries a later query needs cost no second
check. Every answer is compared with the trace's; a disagreement is reported
and the exit code is 1. Times are `time.process_time()` around the
`solver.check` calls only (the z3 time), and around the whole replay.

Usage: python3 bench/z3_replay.py TRACE [--json] [--solver smt|QF_FD] [--max-report N]
Exit codes: 0 every answer agreed; 1 a disagreement; 2 a malformed trace or bad usage.
Needs Python 3.11 and `pip install z3-solver`. See bench/README.md.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from dataclasses import dataclass, field

try:
    import z3
except ImportError:  # pragma: no cover - depends on the machine
    sys.exit("z3_replay.py: the z3 module is missing: pip install z3-solver")

FORMAT_LINE = "# epike KB query trace, format 1"


class TraceError(Exception):
    """A malformed trace line: the line number and what is wrong."""

    def __init__(self, line_no: int, message: str):
        super().__init__(f"line {line_no}: {message}")


# ---------------------------------------------------------------- expressions

PUNCT = {"!": "!", "¬": "!", "&": "&", "∧": "&", "|": "|", "∨": "|", "(": "(", ")": ")"}


def tokens(text: str) -> list[str]:
    """Split a constraint of the docs/formats.md syntax into tokens."""
    out: list[str] = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if c.isspace():
            i += 1
        elif text.startswith("<->", i):
            out.append("<->")
            i += 3
        elif text.startswith("->", i):
            out.append("->")
            i += 2
        elif c in PUNCT:
            out.append(PUNCT[c])
            i += 1
        elif c.isalpha() or c == "_":
            j = i + 1
            while j < n and (text[j].isalnum() or text[j] in "_="):
                j += 1
            out.append(text[i:j])
            i = j
        else:
            raise ValueError(f"unexpected character {c!r} at {i + 1}")
    return out


class Parser:
    """Recursive descent over the grammar of docs/formats.md:
    iff := implies ("<->" implies)?; implies := or ("->" implies)?;
    or := and ("|" and)*; and := unary ("&" unary)*; unary := "!" unary | atom."""

    def __init__(self, text: str, atom):
        self.toks = tokens(text)
        self.pos = 0
        self.atom = atom

    def peek(self) -> str | None:
        return self.toks[self.pos] if self.pos < len(self.toks) else None

    def take(self, want: str | None = None) -> str:
        t = self.peek()
        if t is None or (want is not None and t != want):
            raise ValueError(f"expected {want or 'more'} at token {self.pos + 1}, found {t!r}")
        self.pos += 1
        return t

    def parse(self):
        e = self.iff()
        if self.peek() is not None:
            raise ValueError(f"unexpected {self.peek()!r} at token {self.pos + 1}")
        return e

    def iff(self):
        a = self.implies()
        if self.peek() == "<->":
            self.take()
            return a == self.implies()
        return a

    def implies(self):
        a = self.disj()
        if self.peek() == "->":
            self.take()
            return z3.Implies(a, self.implies())
        return a

    def disj(self):
        xs = [self.conj()]
        while self.peek() == "|":
            self.take()
            xs.append(self.conj())
        return xs[0] if len(xs) == 1 else z3.Or(xs)

    def conj(self):
        xs = [self.unary()]
        while self.peek() == "&":
            self.take()
            xs.append(self.unary())
        return xs[0] if len(xs) == 1 else z3.And(xs)

    def unary(self):
        t = self.peek()
        if t == "!":
            self.take()
            return z3.Not(self.unary())
        if t == "(":
            self.take()
            e = self.iff()
            self.take(")")
            return e
        if t is None or t in ("&", "|", ")", "->", "<->"):
            raise ValueError(f"expected an atom at token {self.pos + 1}, found {t!r}")
        self.take()
        return self.atom(t)


# ---------------------------------------------------------------- one section


@dataclass
class Stats:
    """What one section (or the total) cost."""

    title: str = ""
    queries: int = 0
    checks: int = 0
    z3_seconds: float = 0.0
    replay_seconds: float = 0.0
    disagreements: int = 0
    by_query: dict = field(default_factory=dict)

    def add(self, o: "Stats") -> None:
        self.queries += o.queries
        self.checks += o.checks
        self.z3_seconds += o.z3_seconds
        self.replay_seconds += o.replay_seconds
        self.disagreements += o.disagreements
        for k, v in o.by_query.items():
            self.by_query[k] = self.by_query.get(k, 0) + v

    def as_json(self) -> dict:
        d = {
            "title": self.title,
            "queries": self.queries,
            "checks": self.checks,
            "z3_seconds": self.z3_seconds,
            "replay_seconds": self.replay_seconds,
            "us_per_query": self.us_per_query(),
            "us_per_check": 1e6 * self.z3_seconds / self.checks if self.checks else 0.0,
            "disagreements": self.disagreements,
            "by_query": self.by_query,
        }
        return d

    def us_per_query(self) -> float:
        return 1e6 * self.z3_seconds / self.queries if self.queries else 0.0


class Section:
    """One reasoner of the trace, replayed on one incremental z3 solver."""

    def __init__(self, title: str, solver_kind: str):
        self.stats = Stats(title=title)
        self.solver = z3.Solver() if solver_kind == "smt" else z3.SolverFor(solver_kind)
        self.values: dict[str, z3.BoolRef] = {}  # "var=value" -> one-hot boolean
        self.times: dict[str, z3.BoolRef] = {}  # time point -> boolean
        self.guards: dict[str, str] = {}  # time point -> guard text
        self.exprs: dict[str, str] = {}  # "cN" -> expression text
        self.defined: dict[str, z3.BoolRef] = {}  # "cN" -> its literal, once defined
        self.not_guard: dict[str, z3.BoolRef] = {}  # time point -> literal of ¬guard
        self.kbs: dict[str, tuple[str, ...]] = {}  # "c0,c1" -> constraint ids
        self.memo: dict[tuple, bool] = {}  # (kb text, query key) -> answer

    # -- the vocabulary and the constraint table

    def add_var(self, name: str, values: list[str]) -> None:
        bs = []
        for v in values:
            b = z3.Bool(f"{name}={v}")
            self.values[f"{name}={v}"] = b
            bs.append(b)
        self.solver.add(z3.Or(bs))
        for i in range(len(bs)):
            for j in range(i + 1, len(bs)):
                self.solver.add(z3.Or(z3.Not(bs[i]), z3.Not(bs[j])))

    def add_time(self, name: str, guard: str) -> None:
        self.times[name] = z3.Bool(name)
        self.guards[name] = guard

    def atom(self, t: str):
        if t == "true":
            return z3.BoolVal(True)
        if t == "false":
            return z3.BoolVal(False)
        if t in self.values:
            return self.values[t]
        if t in self.times:
            return self.times[t]
        raise ValueError(f"unknown atom {t!r}")

    def expr(self, text: str):
        return Parser(text, self.atom).parse()

    def lit(self, cid: str) -> z3.BoolRef:
        """The activation literal of constraint `cid`, defined on first use."""
        lit = self.defined.get(cid)
        if lit is None:
            text = self.exprs.get(cid)
            if text is None:
                raise ValueError(f"constraint {cid} is not in the section's table")
            lit = z3.Bool(cid)
            self.solver.add(lit == self.expr(text))
            self.defined[cid] = lit
        return lit

    def not_guard_lit(self, e: str) -> z3.BoolRef:
        lit = self.not_guard.get(e)
        if lit is None:
            g = z3.Bool(f"guard_{e}")
            self.solver.add(g == self.expr(self.guards[e]))
            lit = z3.Not(g)
            self.not_guard[e] = lit
        return lit

    # -- answering

    def check(self, assumptions: list) -> bool:
        t0 = time.process_time()
        r = self.solver.check(*assumptions)
        self.stats.z3_seconds += time.process_time() - t0
        self.stats.checks += 1
        if r == z3.unknown:
            raise RuntimeError(f"z3 answered unknown: {self.solver.reason_unknown()}")
        return r == z3.sat

    def kb_lits(self, kb: str) -> list:
        ids = self.kbs.get(kb)
        if ids is None:
            ids = () if kb == "-" else tuple(kb.split(","))
            self.kbs[kb] = ids
        return [self.lit(c) for c in ids]

    def consistent(self, kb: str) -> bool:
        key = (kb, "consistent")
        a = self.memo.get(key)
        if a is None:
            a = self.check(self.kb_lits(kb))
            self.memo[key] = a
        return a

    def executed(self, kb: str, e: str) -> bool:
        key = (kb, "executed", e)
        a = self.memo.get(key)
        if a is None:
            if e not in self.times:
                raise ValueError(f"unknown time point {e!r}")
            a = True if not self.consistent(kb) else not self.check(self.kb_lits(kb) + [z3.Not(self.times[e])])
            self.memo[key] = a
        return a

    def answer(self, kb: str, query: list[str]) -> bool:
        """The answer to one query line's query (already split into words)."""
        kind = query[0]
        if kind == "consistent" and len(query) == 1:
            return self.consistent(kb)
        if kind == "executed" and len(query) == 2:
            return self.executed(kb, query[1])
        key = (kb, *query)
        a = self.memo.get(key)
        if a is not None:
            return a
        if kind == "entails" and len(query) == 2:
            a = True if not self.consistent(kb) else not self.check(self.kb_lits(kb) + [z3.Not(self.lit(query[1]))])
        elif kind == "sat" and len(query) == 2:
            a = False if not self.consistent(kb) else self.check(self.kb_lits(kb) + [self.lit(query[1])])
        elif kind == "success" and len(query) == 1:
            if not self.consistent(kb):
                a = False
            else:
                extra = [self.not_guard_lit(e) for e in self.times if not self.executed(kb, e)]
                a = self.check(self.kb_lits(kb) + extra)
        elif kind == "sat_with" and len(query) == 2:
            if not self.consistent(kb):
                a = False
            else:
                extra = []
                if query[1] != "-":
                    for pair in query[1].split(","):
                        if pair not in self.values:
                            raise ValueError(f"unknown assignment {pair!r}")
                        extra.append(self.values[pair])
                a = self.check(self.kb_lits(kb) + extra)
        else:
            raise ValueError(f"unknown query {' '.join(query)!r}")
        self.memo[key] = a
        return a


# ---------------------------------------------------------------- the replay


def replay(path: str, solver_kind: str, max_report: int, out=sys.stderr) -> tuple[list[Stats], Stats, list[dict]]:
    sections: list[Stats] = []
    total = Stats(title="total")
    disagreements: list[dict] = []
    sec: Section | None = None
    sec_start = 0.0
    line_no = 1
    with open(path, encoding="utf-8") as f:
        first = f.readline().rstrip("\n")
        if not first.startswith(FORMAT_LINE):
            raise TraceError(1, f"not an epike KB query trace, format 1 (expected {FORMAT_LINE!r})")
        for line_no, raw in enumerate(f, start=2):
            line = raw.rstrip("\n")
            if not line or line.startswith("#"):
                continue
            word, _, rest = line.partition(" ")
            try:
                if word == "query":
                    if sec is None:
                        raise ValueError("a query outside a section")
                    parts = rest.split(" ")
                    if len(parts) < 3 or not parts[0].startswith("kb=") or not parts[-1].startswith("answer="):
                        raise ValueError("expected: query kb=IDS QUERY answer=true|false")
                    expected = parts[-1][len("answer="):]
                    if expected not in ("true", "false"):
                        raise ValueError(f"answer must be true or false, not {expected!r}")
                    kb, query = parts[0][3:], parts[1:-1]
                    got = sec.answer(kb, query)
                    sec.stats.queries += 1
                    sec.stats.by_query[query[0]] = sec.stats.by_query.get(query[0], 0) + 1
                    if got != (expected == "true"):
                        sec.stats.disagreements += 1
                        d = {"line": line_no, "section": sec.stats.title, "query": line, "z3": got}
                        disagreements.append(d)
                        if len(disagreements) <= max_report:
                            print(f"DISAGREE line {line_no}: {line} (z3 says {str(got).lower()})", file=out)
                elif word == "section":
                    if sec is not None:
                        raise ValueError("a section before the previous one ended")
                    title = rest.partition(" ")[2]
                    sec = Section(title, solver_kind)
                    sec_start = time.process_time()
                elif word == "var":
                    names = rest.split(" ")
                    if sec is None or len(names) < 2:
                        raise ValueError("expected: var NAME VALUE… inside a section")
                    sec.add_var(names[0], names[1:])
                elif word == "time":
                    name, _, guard = rest.partition(" ")
                    if sec is None or not guard:
                        raise ValueError("expected: time NAME GUARD inside a section")
                    sec.add_time(name, guard)
                elif word == "constraint":
                    cid, kind, name_expr = (rest.split(" ", 2) + ["", ""])[:3]
                    name, _, expr = name_expr.partition(" ")
                    if sec is None or not cid.startswith("c") or not expr:
                        raise ValueError("expected: constraint cID KIND NAME EXPR inside a section")
                    sec.exprs[cid] = expr
                elif word == "end":
                    if sec is None:
                        raise ValueError("end outside a section")
                    n = int(rest.split(" ")[0])
                    if n != sec.stats.queries:
                        raise ValueError(f"the section says {n} queries but has {sec.stats.queries}")
                    sec.stats.replay_seconds = time.process_time() - sec_start
                    sections.append(sec.stats)
                    total.add(sec.stats)
                    sec = None
                else:
                    raise ValueError(f"unknown record {word!r}")
            except TraceError:
                raise
            except (ValueError, IndexError, KeyError, z3.Z3Exception) as e:
                raise TraceError(line_no, str(e)) from None
    if sec is not None:
        raise TraceError(line_no, "the last section has no end line")
    return sections, total, disagreements


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(description="Replay an epike KB query trace on z3 and check every answer.")
    ap.add_argument("trace", help="the file written by `epike bench --trace FILE`")
    ap.add_argument("--json", action="store_true", help="print the report as one JSON object")
    ap.add_argument(
        "--solver",
        default="smt",
        help="smt (z3.Solver(), the default) or a logic for z3.SolverFor, e.g. QF_FD (z3's SAT core)",
    )
    ap.add_argument("--max-report", type=int, default=20, help="disagreements printed at most (default 20)")
    a = ap.parse_args(argv)
    try:
        sections, total, disagreements = replay(a.trace, a.solver, a.max_report)
    except OSError as e:
        print(f"z3_replay.py: {a.trace}: {e.strerror}", file=sys.stderr)
        return 2
    except TraceError as e:
        print(f"z3_replay.py: {a.trace}: {e}", file=sys.stderr)
        return 2
    if a.json:
        doc = {
            "trace": a.trace,
            "z3_version": z3.get_version_string(),
            "solver": a.solver,
            "sections": [s.as_json() for s in sections],
            "total": total.as_json(),
            "agree": not disagreements,
            "disagreements": disagreements[: a.max_report],
        }
        print(json.dumps(doc, indent=2))
    else:
        print(f"z3 {z3.get_version_string()} ({a.solver}) replaying {a.trace}")
        print(f"{'section':<52} {'queries':>9} {'checks':>9} {'z3 s':>9} {'µs/query':>9} {'disagree':>8}")
        for s in sections:
            print(
                f"{s.title[:52]:<52} {s.queries:>9} {s.checks:>9} {s.z3_seconds:>9.3f} "
                f"{s.us_per_query():>9.1f} {s.disagreements:>8}"
            )
        print(
            f"{'total (' + str(len(sections)) + ' sections)':<52} {total.queries:>9} {total.checks:>9} "
            f"{total.z3_seconds:>9.3f} {total.us_per_query():>9.1f} {total.disagreements:>8}"
        )
        print(f"replay time (parsing, encoding and checks): {total.replay_seconds:.3f} s")
        print("answers: " + ("all agree with the trace" if not disagreements else f"{len(disagreements)} DISAGREE"))
    return 1 if disagreements else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
