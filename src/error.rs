//! Errors that name where the bad input is: a character position in a formula,
//! a JSON path in a file, or the file itself.

use std::fmt;

/// A parse error inside a formula or constraint, with the character position.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ParseError {
    /// The text that was parsed.
    pub source: String,
    /// Character (not byte) offset of the problem, 0-based.
    pub position: usize,
    /// What was wrong, for people.
    pub message: String,
}

impl ParseError {
    /// The source line with a caret under the position, for terminals and the page.
    pub fn caret(&self) -> String {
        let line: String = self.source.chars().map(|c| if c == '\n' { ' ' } else { c }).collect();
        format!("{}\n{}^", line, " ".repeat(self.position))
    }
}

impl fmt::Display for ParseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "at character {}: {}", self.position + 1, self.message)
    }
}

impl std::error::Error for ParseError {}

/// Any error of the library: where it happened (file, JSON path) and what.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Error {
    /// Where: e.g. `model.json: worlds[1].kb[0]`; empty when unknown.
    pub location: String,
    /// What went wrong.
    pub kind: ErrorKind,
}

/// The kinds of error the library reports.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ErrorKind {
    /// A formula or constraint does not parse.
    Parse(ParseError),
    /// A file or value is malformed or refers to something unknown.
    Invalid(String),
    /// A documented limit was exceeded.
    Limit(String),
    /// An action has no designated event applicable at a designated world.
    NotApplicable(String),
    /// Reading a file failed.
    Io(String),
}

impl Error {
    /// An `Invalid` error at a location.
    pub fn invalid(location: impl Into<String>, message: impl Into<String>) -> Self {
        Error { location: location.into(), kind: ErrorKind::Invalid(message.into()) }
    }
    /// A `Limit` error at a location.
    pub fn limit(location: impl Into<String>, message: impl Into<String>) -> Self {
        Error { location: location.into(), kind: ErrorKind::Limit(message.into()) }
    }
    /// A parse error at a location (e.g. the JSON path of the formula).
    pub fn parse(location: impl Into<String>, e: ParseError) -> Self {
        Error { location: location.into(), kind: ErrorKind::Parse(e) }
    }
    /// Prefix the location with an outer one (a file name, a JSON path).
    pub fn within(mut self, outer: &str) -> Self {
        self.location = if self.location.is_empty() {
            outer.to_string()
        } else if self.location.starts_with('[') || outer.is_empty() {
            format!("{outer}{}", self.location)
        } else {
            format!("{outer}.{}", self.location)
        };
        self
    }
    /// A message with location and, for parse errors, the caret line.
    pub fn report(&self) -> String {
        match &self.kind {
            ErrorKind::Parse(p) => format!("{self}\n{}", p.caret()),
            _ => self.to_string(),
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if !self.location.is_empty() {
            write!(f, "{}: ", self.location)?;
        }
        match &self.kind {
            ErrorKind::Parse(p) => write!(f, "parse error {p}"),
            ErrorKind::Invalid(m) => write!(f, "{m}"),
            ErrorKind::Limit(m) => write!(f, "limit exceeded: {m}"),
            ErrorKind::NotApplicable(m) => write!(f, "action not applicable: {m}"),
            ErrorKind::Io(m) => write!(f, "{m}"),
        }
    }
}

impl std::error::Error for Error {}

impl From<ParseError> for Error {
    fn from(e: ParseError) -> Self {
        Error { location: String::new(), kind: ErrorKind::Parse(e) }
    }
}

/// Result with the library's error.
pub type Result<T> = std::result::Result<T, Error>;
