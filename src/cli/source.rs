//! What a CASE or MODEL argument names: a file, standard input (`-`), a
//! case id of the registry (`breakfast/case1`, looked up in
//! `domains/index.json` under the current directory, or `--index PATH`), or
//! a random task id (`random/v8-d3-o14-c8-diff3-s0`, parsed by
//! `RandomTask::from_id` and generated on the spot; no registry needed).
//! Whether a file holds a case or a model is told by its fields: a case file
//! has `ego` (and `family`, `checks`, …), a model file has neither.

use super::args::Args;
use super::{read_stdin, Env, Failure};
use epike::cases::{load_case, Case, CaseIndex, RandomTask};
use epike::error::{Error, ErrorKind};
use epike::files::{load_model, read_text, LoadedModel};
use serde::de::IgnoredAny;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// The registry read when `--index` is not given.
pub const DEFAULT_INDEX: &str = "domains/index.json";

/// How a random task id begins (`RandomTask::id`).
pub const RANDOM_PREFIX: &str = "random/";

/// A loaded argument: a case or a model file.
pub enum Loaded {
    /// A model file, with the name to show for it.
    Model(Box<LoadedModel>, String),
    /// A case, with the file it came from.
    Case(Box<Case>, String),
}

/// The text of an argument with its file name and, for registry cases, the id.
struct Source {
    text: String,
    file: String,
    id: Option<String>,
}

/// The registry path of the command line (`--index PATH` or the default).
pub fn index_path(a: &Args) -> PathBuf {
    PathBuf::from(a.value("--index").unwrap_or(DEFAULT_INDEX))
}

/// What a text holds, told by its top-level fields.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    /// A JSON object with a field only case files have.
    Case,
    /// A JSON object without one.
    Model,
    /// Not a JSON object (or not JSON at all): either loader reports why,
    /// the syntax first, so nothing is guessed.
    Unknown,
}

/// The kind of a text: only its top-level keys are kept, the values are skipped.
fn kind_of(text: &str) -> Kind {
    match serde_json::from_str::<HashMap<String, IgnoredAny>>(text) {
        Ok(m) if ["ego", "family", "beliefs", "checks"].iter().any(|k| m.contains_key(*k)) => Kind::Case,
        Ok(_) => Kind::Model,
        Err(_) => Kind::Unknown,
    }
}

/// Edit distance between two short strings (for "did you mean").
fn distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut prev = row[0];
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let here = row[j + 1];
            row[j + 1] = (prev + usize::from(ca != cb)).min(row[j] + 1).min(here + 1);
            prev = here;
        }
    }
    row[b.len()]
}

/// The registry ids closest to `wanted`, best first (at most 5).
fn close_ids<'a>(wanted: &str, ids: &[&'a str]) -> Vec<&'a str> {
    let wanted = wanted.trim_end_matches(".json");
    let score = |id: &str| {
        let tail = id.rsplit('/').next().unwrap_or(id);
        distance(wanted, id).min(distance(wanted, tail))
    };
    let limit = (wanted.chars().count() / 3).max(2);
    let mut near: Vec<(usize, &str)> = ids
        .iter()
        .map(|&id| (if id.contains(wanted) && !wanted.is_empty() { 0 } else { score(id) }, id))
        .filter(|&(d, _)| d <= limit)
        .collect();
    near.sort();
    near.into_iter().take(5).map(|(_, id)| id).collect()
}

fn io_error(location: &str, message: String) -> Failure {
    Failure::Input(Error { location: location.to_string(), kind: ErrorKind::Io(message) })
}

/// Read the registry, with a clear message when it is not there.
pub fn read_index(index: &Path, wanted: Option<&str>) -> Result<CaseIndex, Failure> {
    if !index.is_file() {
        let what = match wanted {
            Some(w) => {
                format!("{w:?} is not a file, and there is no case registry at {} to look it up in", index.display())
            }
            None => format!("there is no case registry at {}", index.display()),
        };
        return Err(io_error(
            &index.display().to_string(),
            format!("{what} (run from the project directory, or give --index PATH)"),
        ));
    }
    Ok(CaseIndex::read(index)?)
}

/// The registry id of a case file, if the registry lists it.
fn id_of_file(path: &Path, index: &Path) -> Option<String> {
    let reg = CaseIndex::read(index).ok()?;
    let want = std::fs::canonicalize(path).ok()?;
    reg.cases
        .iter()
        .find(|c| std::fs::canonicalize(CaseIndex::path_of(index, c)).ok().as_deref() == Some(want.as_path()))
        .map(|c| c.id.clone())
}

fn read_source(arg: &str, env: &mut Env<'_>, index: &Path) -> Result<Source, Failure> {
    if arg == "-" {
        return Ok(Source { text: read_stdin(env.stdin)?, file: "<stdin>".into(), id: None });
    }
    let path = Path::new(arg);
    if path.is_file() || arg.ends_with(".json") || path.is_dir() {
        let text = read_text(path)?;
        return Ok(Source { text, file: arg.to_string(), id: id_of_file(path, index) });
    }
    // A random task id: generated, not looked up.
    if arg.starts_with(RANDOM_PREFIX) {
        let task = RandomTask::from_id(arg)?;
        let text = task.generate().map_err(|e| Error { location: format!("{arg}: {}", e.location), kind: e.kind })?;
        return Ok(Source { text, file: arg.to_string(), id: Some(task.id()) });
    }
    // A registry id.
    let reg = read_index(index, Some(arg))?;
    match reg.find(arg) {
        Some(entry) => {
            let file = CaseIndex::path_of(index, entry);
            Ok(Source { text: read_text(&file)?, file: file.display().to_string(), id: Some(entry.id.clone()) })
        }
        None => {
            let ids: Vec<&str> = reg.cases.iter().map(|c| c.id.as_str()).collect();
            let near = close_ids(arg, &ids);
            let hint = if near.is_empty() {
                format!("the ids are: {}", ids.join(", "))
            } else {
                format!("did you mean {}?", near.join(", "))
            };
            Err(io_error(arg, format!("no such file, and no case with this id in {}; {hint}", index.display())))
        }
    }
}

fn case_from(src: Source) -> Result<Case, Failure> {
    let id = src.id.clone().unwrap_or_else(|| {
        Path::new(&src.file).file_stem().map(|s| s.to_string_lossy().to_string()).unwrap_or_else(|| "case".into())
    });
    Ok(load_case(&src.text, &src.file, &id)?)
}

/// Load a case or a model file, told apart by its fields.
pub fn load_any(arg: &str, env: &mut Env<'_>, index: &Path) -> Result<Loaded, Failure> {
    let src = read_source(arg, env, index)?;
    if src.id.is_some() || kind_of(&src.text) != Kind::Model {
        let file = src.file.clone();
        Ok(Loaded::Case(Box::new(case_from(src)?), file))
    } else {
        let name = if arg == "-" { "<stdin>".to_string() } else { src.file.clone() };
        Ok(Loaded::Model(Box::new(load_model(&src.text, &src.file)?), name))
    }
}

/// Load a case (a case file, `-` or a registry id); a model file is refused clearly.
pub fn load_case_arg(arg: &str, env: &mut Env<'_>, index: &Path) -> Result<(Case, String), Failure> {
    let src = read_source(arg, env, index)?;
    refuse_model(&src)?;
    let file = src.file.clone();
    Ok((case_from(src)?, file))
}

/// A clear error when a source holds a model file rather than a case.
fn refuse_model(src: &Source) -> Result<(), Failure> {
    if src.id.is_none() && kind_of(&src.text) == Kind::Model {
        return Err(Failure::Input(Error::invalid(
            src.file.clone(),
            "this is not a case file (a case has \"ego\", \"time_points\", \"beliefs\" or \"model\", …: \
             domains/README.md); model files work with `epike show` and `epike eval`",
        )));
    }
    Ok(())
}

/// A case's file read once, to be loaded many times (each load has fresh caches).
pub struct CaseSource {
    text: String,
    /// The file it came from.
    pub file: String,
    /// Its id: the registry's, or the file stem.
    pub id: String,
}

impl CaseSource {
    /// Read a case argument (a file or a registry id), checking that it loads.
    pub fn read(arg: &str, env: &mut Env<'_>, index: &Path) -> Result<CaseSource, Failure> {
        let src = read_source(arg, env, index)?;
        refuse_model(&src)?;
        let (text, file) = (src.text.clone(), src.file.clone());
        let case = case_from(src)?;
        Ok(CaseSource { text, file, id: case.id })
    }

    /// Load the case afresh.
    pub fn load(&self) -> Result<Case, Failure> {
        Ok(load_case(&self.text, &self.file, &self.id)?)
    }
}

/// The ids of every case of a family in the registry, in its order.
pub fn family_ids(index: &Path, family: &str) -> Result<Vec<String>, Failure> {
    Ok(read_index(index, None)?.cases.iter().filter(|c| c.family == family).map(|c| c.id.clone()).collect())
}

/// The ids of every case in the registry, in its order.
pub fn registry_ids(index: &Path) -> Result<Vec<String>, Failure> {
    Ok(read_index(index, None)?.cases.iter().map(|c| c.id.clone()).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn close_ids_suggest_by_distance_and_substring() {
        let ids = ["breakfast/case1", "breakfast/case2", "breakfast/case3", "breakfast/common_knowledge"];
        assert_eq!(close_ids("breakfast/cas1", &ids), ["breakfast/case1", "breakfast/case2", "breakfast/case3"]);
        assert_eq!(close_ids("case2", &ids)[0], "breakfast/case2");
        assert_eq!(close_ids("common", &ids), ["breakfast/common_knowledge"]);
        assert!(close_ids("zzzzzzzzzzzz", &ids).is_empty());
        assert_eq!(distance("kitten", "sitting"), 3);
    }

    #[test]
    fn case_text_is_told_from_model_text() {
        assert_eq!(kind_of(r#"{"ego": "R"}"#), Kind::Case);
        assert_eq!(kind_of(r#"{"agents": ["R"], "worlds": []}"#), Kind::Model);
        assert_eq!(kind_of("not json"), Kind::Unknown);
        assert_eq!(kind_of(r#"{"ego": "R", "checks": [],}"#), Kind::Unknown);
        // Deep nesting is skipped without recursion; the loader then refuses it.
        assert_eq!(kind_of(&format!("{{\"ego\": {}{}}}", "[".repeat(100_000), "]".repeat(100_000))), Kind::Case);
    }
}
