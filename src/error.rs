//! Errors that name where the bad input is: a character position in a formula,
//! a JSON path in a file, or the file itself. The line and column of such a
//! place in the file's text: `Error::position_in` (in `files::position`).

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

/// A text longer than this many characters is echoed in part, around the position.
const CARET_WIDTH: usize = 100;
/// Characters echoed on each side of the position when the text is cut.
const CARET_CONTEXT: usize = 40;

impl ParseError {
    /// The source line with a caret under the position, for terminals and the
    /// page; a text longer than 100 characters is cut to 40 characters either
    /// side of the position, with `…` where it was cut.
    pub fn caret(&self) -> String {
        let chars: Vec<char> =
            self.source.chars().map(|c| if c.is_whitespace() || c.is_control() { ' ' } else { c }).collect();
        let position = self.position.min(chars.len());
        let (start, end) = if chars.len() <= CARET_WIDTH {
            (0, chars.len())
        } else {
            (position.saturating_sub(CARET_CONTEXT), (position + CARET_CONTEXT).min(chars.len()))
        };
        let mut line = String::new();
        if start > 0 {
            line.push('…');
        }
        line.extend(&chars[start..end]);
        if end < chars.len() {
            line.push('…');
        }
        let indent = position - start + usize::from(start > 0);
        format!("{line}\n{}^", " ".repeat(indent))
    }
}

/// Most characters of a name or text echoed in a message: a longer one is cut, with `…`.
pub(crate) const ECHO_CHARS: usize = 40;

/// `text` cut to [`ECHO_CHARS`] characters (with `…`), for echoing user input in messages.
pub(crate) fn echo(text: &str) -> String {
    match text.char_indices().nth(ECHO_CHARS) {
        None => text.to_string(),
        Some((cut, _)) => format!("{}…", &text[..cut]),
    }
}

/// Edit distance between two strings (insertions, deletions, substitutions).
fn distance(a: &[char], b: &[char]) -> usize {
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.iter().enumerate() {
        let mut prev = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let here = row[j + 1];
            row[j + 1] = (prev + usize::from(ca != cb)).min(row[j] + 1).min(here + 1);
            prev = here;
        }
    }
    row[b.len()]
}

/// Longest name compared with the known ones for "did you mean".
const CLOSE_NAME_CHARS: usize = 64;

/// The known names closest to `wanted` (at most 3, closest first, then in
/// the order given; duplicates once), for "did you mean". Only names within
/// about a third of `wanted`'s length in edit distance count; a long
/// `wanted` gets none, so the cost stays linear in the number of names.
pub(crate) fn close_names<'a>(wanted: &str, known: impl IntoIterator<Item = &'a str>) -> Vec<&'a str> {
    let w: Vec<char> = wanted.chars().collect();
    if w.is_empty() || w.len() > CLOSE_NAME_CHARS {
        return Vec::new();
    }
    let limit = (w.len() / 3).max(1);
    let mut near: Vec<(usize, usize, &str)> = Vec::new();
    for (i, name) in known.into_iter().enumerate() {
        let n: Vec<char> = name.chars().take(CLOSE_NAME_CHARS + 1).collect();
        if n.len().abs_diff(w.len()) > limit || name == wanted {
            continue;
        }
        let d = distance(&w, &n);
        if d <= limit && !near.iter().any(|&(_, _, m)| m == name) {
            near.push((d, i, name));
            near.sort();
            near.truncate(3);
        }
    }
    near.into_iter().map(|(_, _, name)| name).collect()
}

/// Longest location and message an error displays; longer ones are cut in the middle.
const DISPLAY_CHARS: usize = 1000;

/// `text` with its middle left out when it is longer than `max` characters.
fn cut_middle(text: &str, max: usize) -> std::borrow::Cow<'_, str> {
    let n = text.chars().count();
    if n <= max {
        return text.into();
    }
    let head: String = text.chars().take(max / 2).collect();
    let tail: String = text.chars().skip(n - max / 2).collect();
    format!("{head} … ({} characters left out) … {tail}", n - 2 * (max / 2)).into()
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
        // A hostile input never makes an error echo more than a few kilobytes.
        if !self.location.is_empty() {
            write!(f, "{}: ", cut_middle(&self.location, DISPLAY_CHARS / 4))?;
        }
        let cut = |m: &str| cut_middle(m, DISPLAY_CHARS).into_owned();
        match &self.kind {
            ErrorKind::Parse(p) => write!(f, "parse error at character {}: {}", p.position + 1, cut(&p.message)),
            ErrorKind::Invalid(m) => write!(f, "{}", cut(m)),
            ErrorKind::Limit(m) => write!(f, "limit exceeded: {}", cut(m)),
            ErrorKind::NotApplicable(m) => write!(f, "action not applicable: {}", cut(m)),
            ErrorKind::Io(m) => write!(f, "{}", cut(m)),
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

#[cfg(test)]
mod tests {
    use super::*;

    fn caret(source: &str, position: usize) -> String {
        ParseError { source: source.to_string(), position, message: String::new() }.caret()
    }

    #[test]
    fn error_caret_shows_short_texts_whole_and_long_ones_around_the_position() {
        assert_eq!(caret("a &\tb", 4), "a & b\n    ^");
        let long: String = (0..300).map(|i| char::from(b'a' + (i % 26) as u8)).collect();
        let c = caret(&long, 150);
        let (line, mark) = c.split_once('\n').unwrap();
        assert_eq!(line.chars().count(), 2 * CARET_CONTEXT + 2);
        assert!(line.starts_with('…') && line.ends_with('…'));
        assert_eq!(line.chars().nth(mark.len() - 1), long.chars().nth(150));
        assert!(caret(&long, 3).starts_with(&long[..43]));
        assert!(caret(&long, 300).ends_with(&format!("{}^", " ".repeat(CARET_CONTEXT + 1))));
    }

    #[test]
    fn error_echo_and_display_are_bounded() {
        assert_eq!(echo("short"), "short");
        assert_eq!(echo(&"x".repeat(100)), format!("{}…", "x".repeat(ECHO_CHARS)));
        let e = Error::invalid("y".repeat(10_000), "z".repeat(100_000));
        assert!(e.to_string().len() < 2 * DISPLAY_CHARS, "{}", e.to_string().len());
        assert!(e.to_string().contains("characters left out"));
    }

    #[test]
    fn error_close_names_are_near_in_edit_distance() {
        assert_eq!(close_names("C9", ["C1", "C2", "mug", "C1"]), ["C1", "C2"]);
        assert_eq!(close_names("muug", ["mug", "glass"]), ["mug"]);
        assert!(close_names("zebra", ["C1", "mug"]).is_empty());
        assert!(close_names(&"q".repeat(1000), ["q"]).is_empty());
        assert_eq!(distance(&['k', 'i', 't'], &['s', 'i', 't', 's']), 2);
    }
}
