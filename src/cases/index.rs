//! The case registry `domains/index.json`: the single list of cases that
//! tests, the CLI and the page all read (format: `domains/README.md`).

use crate::error::{Error, Result};
use crate::files::json::{at_file, from_json, read_text};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// A family of cases in the registry.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(deny_unknown_fields)]
pub struct FamilyEntry {
    /// Identifier, e.g. `breakfast`.
    pub id: String,
    /// Name for people.
    pub name: String,
    /// What the family is about, for people.
    pub description: String,
}

/// One case in the registry.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(deny_unknown_fields)]
pub struct CaseEntry {
    /// Identifier, e.g. `breakfast/case1`.
    pub id: String,
    /// Family id.
    pub family: String,
    /// The file, relative to the registry.
    pub file: String,
    /// The subheading the chooser lists it under within its family ("The
    /// paper's cases"); a family's cases of one group are listed one after
    /// the other. Absent: listed without one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub group: Option<String>,
}

/// Longest group name of a case entry, in characters (a subheading, not a description).
pub const MAX_GROUP_CHARS: usize = 60;

/// `domains/index.json`.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(deny_unknown_fields)]
pub struct CaseIndex {
    /// The families, in display order.
    pub families: Vec<FamilyEntry>,
    /// The cases, in display order.
    pub cases: Vec<CaseEntry>,
}

impl CaseIndex {
    /// Parse a registry; every case names a known family and ids are unique.
    pub fn parse(text: &str, file: &str) -> Result<Self> {
        let index: CaseIndex = from_json(text, file)?;
        for (i, c) in index.cases.iter().enumerate() {
            let at = format!("cases[{i}]");
            if !index.families.iter().any(|f| f.id == c.family) {
                return Err(at_file(
                    Error::invalid(format!("{at}.family"), format!("unknown family {:?}", c.family)),
                    file,
                ));
            }
            if index.cases[..i].iter().any(|d| d.id == c.id) {
                return Err(at_file(
                    Error::invalid(format!("{at}.id"), format!("case {} is listed twice", c.id)),
                    file,
                ));
            }
            // A family's cases of one group are listed together: the chooser shows them in the registry's order.
            let earlier = index.cases[..i].iter().filter(|d| d.family == c.family);
            if let Some(last) = earlier.clone().next_back() {
                if last.group != c.group && earlier.clone().any(|d| d.group == c.group) {
                    return Err(at_file(
                        Error::invalid(
                            format!("{at}.group"),
                            format!(
                                "the cases of group {:?} in family {} are not listed together (list a group's cases one after the other)",
                                c.group.as_deref().unwrap_or("(none)"),
                                c.family
                            ),
                        ),
                        file,
                    ));
                }
            }
            if let Some(g) = &c.group {
                let n = g.trim().chars().count();
                if n == 0 || n > MAX_GROUP_CHARS || g.trim() != g {
                    return Err(at_file(
                        Error::invalid(
                            format!("{at}.group"),
                            format!("a group is a subheading of 1 to {MAX_GROUP_CHARS} characters, without spaces around it"),
                        ),
                        file,
                    ));
                }
            }
            if c.file.contains("..") || c.file.starts_with('/') {
                return Err(at_file(
                    Error::invalid(format!("{at}.file"), "a case file is a path inside domains/"),
                    file,
                ));
            }
        }
        Ok(index)
    }

    /// Read the registry file.
    pub fn read(path: &Path) -> Result<Self> {
        Self::parse(&read_text(path)?, &path.display().to_string())
    }

    /// The case with this id.
    pub fn find(&self, id: &str) -> Option<&CaseEntry> {
        self.cases.iter().find(|c| c.id == id)
    }

    /// The path of a case's file, given the registry's own path.
    pub fn path_of(index_path: &Path, entry: &CaseEntry) -> PathBuf {
        index_path.parent().unwrap_or(Path::new(".")).join(&entry.file)
    }
}
