//! Interned formulas (hash-consing): every distinct formula of `L_KB` (paper,
//! "Conditional Doxastic Logic on Knowledge Bases") and each of its
//! subformulas get a small [`FormulaId`], so that caches of truth can be keyed
//! by `(model, id)` and a hit costs neither a clone nor a deep hash
//! (`docs/algorithm.md`, "Performance Optimization — the workspace").
//!
//! A node refers to its subformulas by id, so structurally equal formulas get
//! the same id however they were built: from a [`Formula`] by
//! [`FormulaTable::intern`] or node by node with the builders.

use super::formula::Formula;
use super::language::{AgentId, ConstraintId};
use crate::kb::hash::{FastHasher, FastMap};
use std::hash::Hasher;

/// Index of an interned formula in its [`FormulaTable`].
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct FormulaId(u32);

impl FormulaId {
    /// The id of an interned formula from its number.
    pub const fn new(number: u32) -> FormulaId {
        FormulaId(number)
    }

    /// Its number, as an index into the tables that hold an interned formula.
    pub const fn index(self) -> usize {
        self.0 as usize
    }
}

impl std::fmt::Debug for FormulaId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "f{}", self.0)
    }
}

/// The operands of an interned `&` or `|`: a range of the table's argument list.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Operands {
    start: u32,
    len: u32,
}

/// One interned formula; subformulas are ids of the same table.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FormulaNode {
    /// `true`
    True,
    /// `false`
    False,
    /// `in(c)`
    In(ConstraintId),
    /// `entailed(c)`
    Entailed(ConstraintId),
    /// `sat(c)`
    Sat(ConstraintId),
    /// `suc`
    Suc,
    /// `!φ`
    Not(FormulaId),
    /// `φ1 & φ2 & …` (see [`FormulaTable::operands`])
    And(Operands),
    /// `φ1 | φ2 | …` (see [`FormulaTable::operands`])
    Or(Operands),
    /// `φ -> ψ`
    Implies(FormulaId, FormulaId),
    /// `φ <-> ψ`
    Iff(FormulaId, FormulaId),
    /// `B[a] φ` or `B[a | ψ] φ`.
    Believes {
        /// The believing agent.
        agent: AgentId,
        /// The condition `ψ` (`None` means `true`).
        condition: Option<FormulaId>,
        /// The believed formula.
        body: FormulaId,
    },
}

/// A node as it is looked up: like [`FormulaNode`] but with the operands of
/// `&` and `|` as a slice.
#[derive(Clone, Copy)]
enum Key<'a> {
    Leaf(FormulaNode),
    And(&'a [FormulaId]),
    Or(&'a [FormulaId]),
}

/// Each distinct formula once, with its id.
#[derive(Clone, Debug, Default)]
pub struct FormulaTable {
    nodes: Vec<FormulaNode>,
    /// Next node with the same hash (`u32::MAX`: none).
    next: Vec<u32>,
    args: Vec<FormulaId>,
    index: FastMap<u64, u32>,
    /// Operand stack while interning `&` and `|`.
    scratch: Vec<FormulaId>,
}

fn hash_key(key: Key<'_>) -> u64 {
    let mut h = FastHasher::default();
    let pair = |h: &mut FastHasher, tag: u64, a: u32, b: u32| {
        h.write_u64(tag);
        h.write_u32(a);
        h.write_u32(b);
    };
    match key {
        Key::Leaf(n) => match n {
            FormulaNode::True => pair(&mut h, 0, 0, 0),
            FormulaNode::False => pair(&mut h, 1, 0, 0),
            FormulaNode::In(c) => pair(&mut h, 2, c.index() as u32, 0),
            FormulaNode::Entailed(c) => pair(&mut h, 3, c.index() as u32, 0),
            FormulaNode::Sat(c) => pair(&mut h, 4, c.index() as u32, 0),
            FormulaNode::Suc => pair(&mut h, 5, 0, 0),
            FormulaNode::Not(g) => pair(&mut h, 6, g.0, 0),
            FormulaNode::Implies(a, b) => pair(&mut h, 7, a.0, b.0),
            FormulaNode::Iff(a, b) => pair(&mut h, 8, a.0, b.0),
            FormulaNode::Believes { agent, condition, body } => {
                pair(&mut h, 9, agent.index() as u32, body.0);
                h.write_u32(condition.map_or(u32::MAX, |c| c.0));
            }
            // Operand lists are hashed through Key::And / Key::Or.
            FormulaNode::And(_) | FormulaNode::Or(_) => unreachable!("operand lists are keyed by their slice"),
        },
        Key::And(xs) | Key::Or(xs) => {
            h.write_u64(if matches!(key, Key::And(_)) { 10 } else { 11 });
            h.write_u32(xs.len() as u32);
            for x in xs {
                h.write_u32(x.0);
            }
        }
    }
    h.finish()
}

impl FormulaTable {
    /// An empty table.
    pub fn new() -> Self {
        Self::default()
    }

    /// Number of distinct formulas interned.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// True when nothing is interned yet.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// The node of `id`.
    pub fn node(&self, id: FormulaId) -> FormulaNode {
        self.nodes[id.0 as usize]
    }

    /// The operands of an interned `&` or `|`.
    pub fn operands(&self, ops: Operands) -> &[FormulaId] {
        &self.args[ops.start as usize..(ops.start + ops.len) as usize]
    }

    fn matches(&self, id: u32, key: Key<'_>) -> bool {
        match (self.nodes[id as usize], key) {
            (FormulaNode::And(ops), Key::And(xs)) | (FormulaNode::Or(ops), Key::Or(xs)) => self.operands(ops) == xs,
            (FormulaNode::And(_) | FormulaNode::Or(_), _) => false,
            (n, Key::Leaf(m)) => n == m,
            _ => false,
        }
    }

    fn lookup_or_insert(&mut self, key: Key<'_>) -> FormulaId {
        let h = hash_key(key);
        let head = self.index.get(&h).copied();
        let mut at = head.unwrap_or(u32::MAX);
        while at != u32::MAX {
            if self.matches(at, key) {
                return FormulaId(at);
            }
            at = self.next[at as usize];
        }
        let id = self.nodes.len() as u32;
        let node = match key {
            Key::Leaf(n) => n,
            Key::And(xs) | Key::Or(xs) => {
                let ops = Operands { start: self.args.len() as u32, len: xs.len() as u32 };
                self.args.extend_from_slice(xs);
                if matches!(key, Key::And(_)) {
                    FormulaNode::And(ops)
                } else {
                    FormulaNode::Or(ops)
                }
            }
        };
        self.nodes.push(node);
        self.next.push(head.unwrap_or(u32::MAX));
        self.index.insert(h, id);
        FormulaId(id)
    }

    /// `in(c)`
    pub fn in_kb(&mut self, c: ConstraintId) -> FormulaId {
        self.lookup_or_insert(Key::Leaf(FormulaNode::In(c)))
    }

    /// `entailed(c)`
    pub fn entailed(&mut self, c: ConstraintId) -> FormulaId {
        self.lookup_or_insert(Key::Leaf(FormulaNode::Entailed(c)))
    }

    /// `sat(c)`
    pub fn sat(&mut self, c: ConstraintId) -> FormulaId {
        self.lookup_or_insert(Key::Leaf(FormulaNode::Sat(c)))
    }

    /// `!φ`
    pub fn not(&mut self, f: FormulaId) -> FormulaId {
        self.lookup_or_insert(Key::Leaf(FormulaNode::Not(f)))
    }

    /// `B[a] φ`
    pub fn believes(&mut self, agent: AgentId, body: FormulaId) -> FormulaId {
        self.lookup_or_insert(Key::Leaf(FormulaNode::Believes { agent, condition: None, body }))
    }

    /// `φ1 & φ2 & …` with exactly these operands (as `Formula::And`).
    pub fn and(&mut self, parts: &[FormulaId]) -> FormulaId {
        self.lookup_or_insert(Key::And(parts))
    }

    /// `φ1 | φ2 | …` with exactly these operands (as `Formula::Or`).
    pub fn or(&mut self, parts: &[FormulaId]) -> FormulaId {
        self.lookup_or_insert(Key::Or(parts))
    }

    /// Conjunction of the parts as [`Formula::all`] builds it: `true` when
    /// empty, the part itself when there is one.
    pub fn all(&mut self, parts: &[FormulaId]) -> FormulaId {
        match parts {
            [] => self.lookup_or_insert(Key::Leaf(FormulaNode::True)),
            [one] => *one,
            _ => self.and(parts),
        }
    }

    /// The id of `f` (interning it and its subformulas if they are new).
    pub fn intern(&mut self, f: &Formula) -> FormulaId {
        let leaf = match f {
            Formula::True => FormulaNode::True,
            Formula::False => FormulaNode::False,
            Formula::In(c) => FormulaNode::In(*c),
            Formula::Entailed(c) => FormulaNode::Entailed(*c),
            Formula::Sat(c) => FormulaNode::Sat(*c),
            Formula::Suc => FormulaNode::Suc,
            Formula::Not(g) => FormulaNode::Not(self.intern(g)),
            Formula::Implies(a, b) => FormulaNode::Implies(self.intern(a), self.intern(b)),
            Formula::Iff(a, b) => FormulaNode::Iff(self.intern(a), self.intern(b)),
            Formula::Believes { agent, condition, body } => {
                let condition = condition.as_ref().map(|c| self.intern(c));
                FormulaNode::Believes { agent: *agent, condition, body: self.intern(body) }
            }
            Formula::And(gs) | Formula::Or(gs) => {
                let base = self.scratch.len();
                for g in gs {
                    let id = self.intern(g);
                    self.scratch.push(id);
                }
                let xs = std::mem::take(&mut self.scratch);
                let key = if matches!(f, Formula::And(_)) { Key::And(&xs[base..]) } else { Key::Or(&xs[base..]) };
                let id = self.lookup_or_insert(key);
                self.scratch = xs;
                self.scratch.truncate(base);
                return id;
            }
        };
        self.lookup_or_insert(Key::Leaf(leaf))
    }

    /// The formula of `id`, rebuilt.
    pub fn formula(&self, id: FormulaId) -> Formula {
        let boxed = |g: FormulaId| Box::new(self.formula(g));
        match self.node(id) {
            FormulaNode::True => Formula::True,
            FormulaNode::False => Formula::False,
            FormulaNode::In(c) => Formula::In(c),
            FormulaNode::Entailed(c) => Formula::Entailed(c),
            FormulaNode::Sat(c) => Formula::Sat(c),
            FormulaNode::Suc => Formula::Suc,
            FormulaNode::Not(g) => Formula::Not(boxed(g)),
            FormulaNode::And(ops) => Formula::And(self.operands(ops).iter().map(|&g| self.formula(g)).collect()),
            FormulaNode::Or(ops) => Formula::Or(self.operands(ops).iter().map(|&g| self.formula(g)).collect()),
            FormulaNode::Implies(a, b) => Formula::Implies(boxed(a), boxed(b)),
            FormulaNode::Iff(a, b) => Formula::Iff(boxed(a), boxed(b)),
            FormulaNode::Believes { agent, condition, body } => {
                Formula::Believes { agent, condition: condition.map(boxed), body: boxed(body) }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(i: u32) -> ConstraintId {
        ConstraintId::new(i)
    }

    #[test]
    fn equal_formulas_built_apart_get_one_id_and_different_ones_do_not() {
        let mut t = FormulaTable::new();
        let a = AgentId::new(0);
        let f1 = Formula::And(vec![Formula::Sat(c(1)).believed_by(a), Formula::In(c(2)).not()]);
        let f2 = Formula::And(vec![Formula::Sat(c(1)).believed_by(a), Formula::In(c(2)).not()]);
        let id1 = t.intern(&f1);
        let n = t.len();
        assert_eq!(t.intern(&f2), id1);
        assert_eq!(t.len(), n, "no new node for an equal formula");
        // Node by node.
        let sat = t.sat(c(1));
        let b = t.believes(a, sat);
        let i = t.in_kb(c(2));
        let ni = t.not(i);
        assert_eq!(t.and(&[b, ni]), id1);
        assert_eq!(t.formula(id1), f1);
        // Order, connective, arity and agents matter.
        let swapped = Formula::And(vec![Formula::In(c(2)).not(), Formula::Sat(c(1)).believed_by(a)]);
        let or = Formula::Or(vec![Formula::Sat(c(1)).believed_by(a), Formula::In(c(2)).not()]);
        let other_agent = Formula::And(vec![Formula::Sat(c(1)).believed_by(AgentId::new(1)), Formula::In(c(2)).not()]);
        let single = Formula::And(vec![Formula::Sat(c(1)).believed_by(a)]);
        let ids = [id1, t.intern(&swapped), t.intern(&or), t.intern(&other_agent), t.intern(&single), b];
        for (x, &p) in ids.iter().enumerate() {
            for &q in &ids[x + 1..] {
                assert_ne!(p, q);
            }
        }
        assert_eq!(t.all(&[]), t.intern(&Formula::True));
        assert_eq!(t.all(&[b]), b);
        let conditional =
            Formula::Believes { agent: a, condition: Some(Box::new(Formula::Suc)), body: Box::new(Formula::Suc) };
        let id = t.intern(&conditional);
        assert_ne!(id, t.intern(&Formula::Suc.believed_by(a)));
        assert_eq!(t.formula(id), conditional);
    }

    #[test]
    fn nested_operand_lists_round_trip() {
        let mut t = FormulaTable::new();
        let f = Formula::Or(vec![
            Formula::And(vec![Formula::In(c(0)), Formula::Or(vec![Formula::Suc, Formula::False]), Formula::True]),
            Formula::And(vec![]),
            Formula::Implies(
                Box::new(Formula::Entailed(c(3))),
                Box::new(Formula::Iff(Box::new(Formula::Suc), Box::new(Formula::In(c(0))))),
            ),
        ]);
        let id = t.intern(&f);
        assert_eq!(t.formula(id), f);
        assert_eq!(t.intern(&f.clone()), id);
        assert_ne!(t.intern(&Formula::And(vec![])), t.intern(&Formula::True));
    }
}
