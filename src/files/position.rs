//! Where in a file's text an error is, as a line and column: errors name a
//! file and a JSON path (`case.json: agents[1].kb[0]`, `docs/formats.md`),
//! serde_json's messages say "at line L column C", and a formula's parse
//! error has a character position inside its string. [`Error::position_in`]
//! turns these into a [`TextPosition`], and [`Error::span_in`] and
//! [`TextSpan::of_path`] into the [`TextSpan`] an editor marks (the page's
//! case editor marks errors and failed checks; `docs/formats.md`, "Errors").

use crate::error::{Error, ErrorKind};
use serde::Serialize;

/// A place in a text: line and column from 1 (the column counts characters,
/// not bytes), and the byte offset from 0.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TextPosition {
    /// Line, from 1.
    pub line: usize,
    /// Column in characters, from 1.
    pub column: usize,
    /// Byte offset in the text, from 0.
    pub offset: usize,
}

impl TextPosition {
    /// The position of byte `offset` of `text` (moved back to a character boundary, at most the end).
    pub fn at_offset(text: &str, offset: usize) -> TextPosition {
        let mut offset = offset.min(text.len());
        while !text.is_char_boundary(offset) {
            offset -= 1;
        }
        let before = &text[..offset];
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        TextPosition {
            line: before.bytes().filter(|&b| b == b'\n').count() + 1,
            column: before[line_start..].chars().count() + 1,
            offset,
        }
    }

    /// The position of line `line`, byte column `column` (both from 1, as serde_json counts), clamped to the text.
    pub fn at_line_byte_column(text: &str, line: usize, column: usize) -> TextPosition {
        let mut start = 0;
        for _ in 1..line {
            match text[start..].find('\n') {
                Some(i) => start += i + 1,
                None => return TextPosition::at_offset(text, text.len()),
            }
        }
        let end = text[start..].find('\n').map_or(text.len(), |i| start + i);
        TextPosition::at_offset(text, (start + column.saturating_sub(1)).min(end))
    }
}

/// A range of a text for an editor: where it starts and ends, lines from 1,
/// columns from 1 in UTF-16 code units (as JavaScript and CodeMirror count);
/// the end is exclusive.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct TextSpan {
    /// First line, from 1.
    pub line: usize,
    /// First column, from 1, in UTF-16 code units.
    pub column: usize,
    /// Line of the end, from 1.
    pub end_line: usize,
    /// Column of the end (exclusive), from 1, in UTF-16 code units.
    pub end_column: usize,
}

impl TextSpan {
    /// The span of bytes `from..to` of `text` (clamped, moved back to character boundaries).
    pub fn of_bytes(text: &str, from: usize, to: usize) -> TextSpan {
        let (line, column) = utf16_line_column(text, from);
        let (end_line, end_column) = utf16_line_column(text, to.max(from));
        TextSpan { line, column, end_line, end_column }
    }

    /// The span of the value at JSON path `path` (`checks[2]`, `""`: the whole
    /// document) of `text`; when the path is not there, the first character
    /// of the deepest part of it that is.
    pub fn of_path(text: &str, path: &str) -> TextSpan {
        let (offset, whole) = path_offset(text, path);
        if whole {
            TextSpan::of_bytes(text, offset, value_end(text, offset))
        } else {
            TextSpan::of_bytes(text, offset, next_char(text, offset))
        }
    }
}

/// Line (from 1) and UTF-16 column (from 1) of byte `offset` of `text`.
fn utf16_line_column(text: &str, offset: usize) -> (usize, usize) {
    let p = TextPosition::at_offset(text, offset);
    let line_start = text[..p.offset].rfind('\n').map_or(0, |i| i + 1);
    (p.line, text[line_start..p.offset].encode_utf16().count() + 1)
}

/// The byte offset after the character at `offset` (the text's end at most).
fn next_char(text: &str, offset: usize) -> usize {
    let at = TextPosition::at_offset(text, offset).offset;
    text[at..].chars().next().map_or(at, |c| at + c.len_utf8())
}

/// The byte offset after the JSON value at `offset`, or after its first character when it is not well formed.
fn value_end(text: &str, offset: usize) -> usize {
    let mut s = Scanner { text: text.as_bytes(), at: offset };
    if s.skip() {
        s.at.min(text.len())
    } else {
        next_char(text, offset)
    }
}

/// The byte ranges of the JSON values of `text` along one path: a tolerant
/// scan that stops at the first syntax error or once the path is found.
struct Scanner<'a> {
    text: &'a [u8],
    at: usize,
}

/// One step of a JSON path: an object member or an array element.
#[derive(Debug, PartialEq, Eq)]
enum Step {
    Key(String),
    Index(usize),
}

/// `agents[1].kb[0]` as steps; a key may hold any character but `.` and `[`.
fn steps(path: &str) -> Vec<Step> {
    let mut out = Vec::new();
    for part in path.split('.').filter(|p| !p.is_empty()) {
        let (key, mut rest) = part.split_once('[').map_or((part, ""), |(k, r)| (k, r));
        if !key.is_empty() {
            out.push(Step::Key(key.to_string()));
        }
        while let Some((index, after)) = rest.split_once(']') {
            match index.parse() {
                Ok(i) => out.push(Step::Index(i)),
                Err(_) => return out,
            }
            rest = after.strip_prefix('[').unwrap_or(after);
        }
    }
    out
}

impl Scanner<'_> {
    fn ws(&mut self) {
        while self.at < self.text.len() && matches!(self.text[self.at], b' ' | b'\t' | b'\n' | b'\r') {
            self.at += 1;
        }
    }

    fn peek(&self) -> Option<u8> {
        self.text.get(self.at).copied()
    }

    /// A string at `self.at` (its quote): its decoded text, the scanner after it.
    fn string(&mut self) -> Option<String> {
        let start = self.at;
        self.at += 1;
        while self.at < self.text.len() {
            match self.text[self.at] {
                b'\\' => self.at += 2,
                b'"' => {
                    self.at += 1;
                    let raw = std::str::from_utf8(&self.text[start..self.at]).ok()?;
                    return serde_json::from_str(raw).ok();
                }
                _ => self.at += 1,
            }
        }
        None
    }

    /// Skip one value (iteratively: nesting costs no stack); false at a syntax error.
    fn skip(&mut self) -> bool {
        let mut depth = 0usize;
        loop {
            self.ws();
            match self.peek() {
                Some(b'"') => {
                    if self.string().is_none() {
                        return false;
                    }
                }
                Some(b'{' | b'[') => {
                    depth += 1;
                    self.at += 1;
                    continue;
                }
                Some(b'}' | b']') if depth > 0 => {
                    depth -= 1;
                    self.at += 1;
                }
                Some(b',' | b':') if depth > 0 => {
                    self.at += 1;
                    continue;
                }
                Some(_) => {
                    let start = self.at;
                    while self.at < self.text.len() && !b" \t\r\n,:]}[{\"".contains(&self.text[self.at]) {
                        self.at += 1;
                    }
                    if self.at == start {
                        return false;
                    }
                }
                None => return false,
            }
            if depth == 0 {
                return true;
            }
        }
    }

    /// Skip the member's value at `self.at` and the comma after it; None when no member follows.
    fn past_member(&mut self) -> Option<()> {
        if !self.skip() {
            return None;
        }
        self.ws();
        if self.peek()? != b',' {
            return None;
        }
        self.at += 1;
        Some(())
    }

    /// Go into the value at `self.at` along `step`: the scanner at the member's value; None when absent.
    fn enter(&mut self, step: &Step) -> Option<()> {
        self.ws();
        match (self.peek()?, step) {
            (b'{', Step::Key(want)) => {
                self.at += 1;
                loop {
                    self.ws();
                    if self.peek()? != b'"' {
                        return None;
                    }
                    let key = self.string()?;
                    self.ws();
                    if self.peek()? != b':' {
                        return None;
                    }
                    self.at += 1;
                    if &key == want {
                        self.ws();
                        return Some(());
                    }
                    self.past_member()?;
                }
            }
            (b'[', Step::Index(want)) => {
                self.at += 1;
                for _ in 0..*want {
                    self.past_member()?;
                }
                self.ws();
                (self.peek()? != b']').then_some(())
            }
            _ => None,
        }
    }
}

/// serde_json's "at line L column C" in a message.
fn message_line_column(message: &str) -> Option<(usize, usize)> {
    let rest = &message[message.find("at line ")? + "at line ".len()..];
    let (line, rest) = rest.split_once(" column ")?;
    let column: String = rest.chars().take_while(char::is_ascii_digit).collect();
    Some((line.parse().ok()?, column.parse().ok()?))
}

/// The byte offset in `text` of the deepest value along `path` that exists,
/// and whether the whole path was found.
fn path_offset(text: &str, path: &str) -> (usize, bool) {
    let mut s = Scanner { text: text.as_bytes(), at: 0 };
    s.ws();
    let mut found = s.at;
    for step in steps(path) {
        if s.enter(&step).is_none() {
            return (found, false);
        }
        found = s.at;
    }
    (found, true)
}

/// Byte offset of character `position` of the decoded JSON string whose quote is at `quote`.
fn string_char_offset(text: &str, quote: usize, position: usize) -> usize {
    let bytes = text.as_bytes();
    let mut at = quote + 1;
    for _ in 0..position {
        match bytes.get(at) {
            None | Some(b'"') => break,
            Some(b'\\') => at += if bytes.get(at + 1) == Some(&b'u') { 6 } else { 2 },
            Some(_) => at += text[at..].chars().next().map_or(1, char::len_utf8),
        }
    }
    at.min(text.len())
}

impl Error {
    /// Where this error is in `text`, the contents of the file `file` it
    /// names: a formula's parse error at its character inside the string, a
    /// JSON syntax error where serde_json stopped, a field's error at the
    /// field's value (or, for a field that is missing, at the deepest part of
    /// its path that exists). None when the location names another file.
    pub fn position_in(&self, text: &str, file: &str) -> Option<TextPosition> {
        let path = if self.location == file { "" } else { self.location.strip_prefix(file)?.strip_prefix(": ")? };
        let (offset, whole) = path_offset(text, path);
        let message = match &self.kind {
            ErrorKind::Parse(p) => {
                if whole && text.as_bytes().get(offset) == Some(&b'"') {
                    return Some(TextPosition::at_offset(text, string_char_offset(text, offset, p.position)));
                }
                return Some(TextPosition::at_offset(text, offset));
            }
            ErrorKind::Invalid(m) | ErrorKind::Limit(m) | ErrorKind::NotApplicable(m) | ErrorKind::Io(m) => m,
        };
        let syntax = message.contains("not valid JSON");
        match message_line_column(message) {
            Some((line, column)) if syntax || !whole => Some(TextPosition::at_line_byte_column(text, line, column)),
            _ => Some(TextPosition::at_offset(text, offset)),
        }
    }

    /// The range of `text` (the contents of `file`) an editor marks for this
    /// error: from [`Error::position_in`], the whole value that starts there
    /// (a field's error), or one character (a parse or syntax error, a
    /// missing field). None when the location names another file.
    pub fn span_in(&self, text: &str, file: &str) -> Option<TextSpan> {
        let p = self.position_in(text, file)?;
        let parse = matches!(self.kind, ErrorKind::Parse(_));
        let starts_value = !parse && {
            let path = if self.location == file { "" } else { self.location.strip_prefix(file)?.strip_prefix(": ")? };
            let (offset, whole) = path_offset(text, path);
            !path.is_empty() && whole && offset == p.offset && !self.message_is_syntax()
        };
        let end = if starts_value { value_end(text, p.offset) } else { next_char(text, p.offset) };
        Some(TextSpan::of_bytes(text, p.offset, end))
    }

    /// Is this serde_json's "not valid JSON" (a syntax error: one place, not a value)?
    fn message_is_syntax(&self) -> bool {
        match &self.kind {
            ErrorKind::Parse(_) => false,
            ErrorKind::Invalid(m) | ErrorKind::Limit(m) | ErrorKind::NotApplicable(m) | ErrorKind::Io(m) => {
                m.contains("not valid JSON")
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn position_paths_are_split_into_keys_and_indices() {
        assert_eq!(
            steps("agents[1].kb[0]"),
            [Step::Key("agents".into()), Step::Index(1), Step::Key("kb".into()), Step::Index(0)]
        );
        assert_eq!(steps("m[2][3]"), [Step::Key("m".into()), Step::Index(2), Step::Index(3)]);
        assert!(steps("").is_empty());
    }

    #[test]
    fn position_offsets_count_lines_and_characters() {
        let t = "{\n  \"é\": [1, 2]\n}";
        let p = TextPosition::at_offset(t, t.find('2').unwrap());
        assert_eq!((p.line, p.column), (2, 12));
        assert_eq!(TextPosition::at_line_byte_column(t, 2, 13).offset, t.find('2').unwrap());
        assert_eq!(TextPosition::at_line_byte_column(t, 9, 1).offset, t.len());
        assert_eq!(message_line_column("expected value at line 3 column 14 (x)"), Some((3, 14)));
        assert_eq!(message_line_column("at line x column 1"), None);
    }

    #[test]
    fn position_scanner_finds_values_and_survives_bad_text() {
        let t = r#"{"a": {"b": [10, {"c": "x"}]}, "d": true}"#;
        assert_eq!(path_offset(t, "a.b[1].c"), (t.find("\"x\"").unwrap(), true));
        assert_eq!(path_offset(t, "d"), (t.find("true").unwrap(), true));
        assert_eq!(path_offset(t, "a.b[5]"), (t.find('[').unwrap(), false));
        assert!(!path_offset("[[[[", "[0][0][0][0][0]").1);
        let deep = format!("{}{}", "[".repeat(100_000), "]".repeat(100_000));
        assert!(path_offset(&format!("{{\"x\": {deep}, \"y\": 1}}"), "y").1);
    }
}
