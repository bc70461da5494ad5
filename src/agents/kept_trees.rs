//! Which search trees a run keeps: none (the command line's `run`), one
//! decision's (`epike tree --step K`) or every one (the page, which shows
//! any of them) — one switch in [`super::RunOptions`] (`docs/cli.md`,
//! "tree"; `docs/formats.md`, run records). Keeping a tree changes no
//! decision: the record is the same whatever is kept.

use serde::{Serialize, Serializer};

/// The search trees a run keeps. In a run record (`options.keep_tree`) it
/// is written as the decision's index for [`KeptTrees::Decision`] and
/// `null` otherwise, so the record's bytes do not depend on whether a page
/// kept every tree.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum KeptTrees {
    /// None.
    #[default]
    None,
    /// The tree of the decision with this index (0-based, counting every decision asked for).
    Decision(usize),
    /// Every decision's, while they fit (a run lets them go when they fill its storage).
    All,
}

impl KeptTrees {
    /// Is the tree of decision `index` kept?
    pub fn keeps(self, index: usize) -> bool {
        match self {
            KeptTrees::None => false,
            KeptTrees::Decision(k) => k == index,
            KeptTrees::All => true,
        }
    }

    /// The decision whose tree is kept, for a record: `Some` only for [`KeptTrees::Decision`].
    pub fn decision(self) -> Option<usize> {
        match self {
            KeptTrees::Decision(k) => Some(k),
            KeptTrees::None | KeptTrees::All => None,
        }
    }
}

impl Serialize for KeptTrees {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        self.decision().serialize(serializer)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kept_trees_keep_what_they_say_and_a_record_shows_only_a_decision() {
        assert!(!KeptTrees::None.keeps(0));
        assert!(KeptTrees::Decision(2).keeps(2) && !KeptTrees::Decision(2).keeps(1));
        assert!(KeptTrees::All.keeps(0) && KeptTrees::All.keeps(99));
        let json = |k: KeptTrees| serde_json::to_string(&k).unwrap();
        assert_eq!((json(KeptTrees::None), json(KeptTrees::All)), ("null".into(), "null".into()));
        assert_eq!(json(KeptTrees::Decision(7)), "7");
    }
}
