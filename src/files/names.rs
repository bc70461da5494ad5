//! One name means one thing (`docs/formats.md`, "Fields": Names): the variables,
//! time points, agents and constraints a file declares, each with its JSON
//! path, so that a clash names both places. Checked with hash maps before
//! anything is built, after the count limits: linear in the file.

use crate::error::{echo, Error, Result};
use crate::logic::is_identifier;
use std::collections::HashMap;

/// What the identifiers are, for messages.
const IDENTIFIER: &str = "letters, digits and _, not starting with a digit, at most 64 characters, not a keyword";

/// The names a file declares, with the JSON path of each.
#[derive(Default)]
pub(crate) struct Names {
    /// Variables, time points, agents and constraints: one name each.
    symbols: HashMap<String, (&'static str, String)>,
    /// Values, across variables (a value may belong to several variables).
    values: HashMap<String, String>,
}

impl Names {
    /// Declare `name` as a `kind` (`variable`, `time point`, `agent`,
    /// `constraint`) at JSON path `path`.
    pub fn declare(&mut self, kind: &'static str, name: &str, path: &str) -> Result<()> {
        identifier(kind, name, path)?;
        if kind == "constraint" {
            if let Some(first) = self.values.get(name) {
                return Err(clash(kind, name, "value", first, path));
            }
        }
        match self.symbols.get(name) {
            Some((other, first)) if *other == kind && first == path => {
                Err(Error::invalid(path, format!("{kind} {} is given twice", echo(name))))
            }
            Some((other, first)) if *other == kind => {
                Err(Error::invalid(path, format!("duplicate {kind} {} (first at {first})", echo(name))))
            }
            Some((other, first)) => Err(clash(kind, name, other, first, path)),
            None => {
                self.symbols.insert(name.to_string(), (kind, path.to_string()));
                Ok(())
            }
        }
    }

    /// Declare each of `names` as a `kind` at `section.name` (a JSON object's keys).
    pub fn declare_keys<'a>(
        &mut self,
        kind: &'static str,
        section: &str,
        names: impl IntoIterator<Item = &'a String>,
    ) -> Result<()> {
        for name in names {
            self.declare(kind, name, &format!("{section}.{name}"))?;
        }
        Ok(())
    }

    /// Declare the values of one variable (at `paths`): identifiers, each once.
    pub fn values<'a>(&mut self, values: impl IntoIterator<Item = (&'a str, String)>) -> Result<()> {
        let mut here: HashMap<&str, String> = HashMap::new();
        for (value, path) in values {
            identifier("value", value, &path)?;
            if let Some(first) = here.get(value) {
                let message = if *first == path {
                    format!("value {} is given twice", echo(value))
                } else {
                    format!("value {} is given twice (first at {first})", echo(value))
                };
                return Err(Error::invalid(path, message));
            }
            self.values.entry(value.to_string()).or_insert_with(|| path.clone());
            here.insert(value, path);
        }
        Ok(())
    }
}

/// An error at `path` unless `name` is an identifier.
fn identifier(kind: &str, name: &str, path: &str) -> Result<()> {
    if is_identifier(name) {
        Ok(())
    } else {
        Err(Error::invalid(path, format!("{kind} name {:?} is not an identifier ({IDENTIFIER})", echo(name))))
    }
}

/// `name` declared as a `kind` at `path` is already an `other` at `first`.
fn clash(kind: &str, name: &str, other: &str, first: &str, path: &str) -> Error {
    let name = echo(name);
    Error::invalid(
        path,
        format!("duplicate name {name}: {kind} '{name}' clashes with {other} '{name}' at {first} (one name means one thing)"),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_clash_across_kinds_and_name_both_places() {
        let mut n = Names::default();
        n.declare("constraint", "C0", "constraints.C0").unwrap();
        let e = n.declare("agent", "C0", "agents.C0").unwrap_err();
        assert_eq!(e.location, "agents.C0");
        assert!(e.to_string().contains("agent 'C0' clashes with constraint 'C0' at constraints.C0"), "{e}");
        let e = n.declare("constraint", "C0", "constraints.C0").unwrap_err();
        assert!(e.to_string().contains("constraint C0 is given twice"), "{e}");
        n.declare("agent", "R", "agents[0]").unwrap();
        let e = n.declare("agent", "R", "agents[2]").unwrap_err();
        assert!(e.to_string().contains("duplicate agent R (first at agents[0])"), "{e}");
        n.values([("mug", "variables.c[0]".to_string())]).unwrap();
        let e = n.declare("constraint", "mug", "constraints.mug").unwrap_err();
        assert!(e.to_string().contains("clashes with value 'mug' at variables.c[0]"), "{e}");
        let e = n.values([("a", "x[0]".to_string()), ("a", "x[1]".to_string())]).unwrap_err();
        assert_eq!(e.location, "x[1]");
        let e = n.declare("agent", "Rö", "agents.Rö").unwrap_err();
        assert_eq!(e.location, "agents.Rö");
    }

    #[test]
    fn names_identifier_rule_says_what_is_identifier_accepts() {
        // The message promises "at most 64 characters".
        assert!(IDENTIFIER.contains("at most 64 characters"));
        assert!(is_identifier(&"a".repeat(64)));
        assert!(!is_identifier(&"a".repeat(65)));
    }
}
