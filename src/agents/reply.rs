//! A reply to a front end as data: `{ok: true, ...value}` or `{ok: false,
//! error: {message, location, kind, caret?, position?, line?, column?,
//! end_line?, end_column?}}` — errors are data, with their place in the
//! text that was sent when there is one (`docs/formats.md`, "Errors").
//! The page's bindings serialise these as they are.

use crate::error::{Error, ErrorKind};
use crate::files::TextSpan;
use serde::Serialize;

/// An error as a front end shows it.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct ErrorData {
    /// The message, without the location.
    pub message: String,
    /// The file and JSON path, or the field, it is about.
    pub location: String,
    /// `parse`, `invalid`, `limit`, `not_applicable`, `io` or `internal`.
    pub kind: &'static str,
    /// For parse errors: the text with a caret under the place.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub caret: Option<String>,
    /// For parse errors: the character (not byte) position, 0-based.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub position: Option<usize>,
    /// Where the error is in the text that was sent ([`Error::span_in`]):
    /// `line`, `column`, `end_line`, `end_column` (columns in UTF-16 code units).
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub span: Option<TextSpan>,
}

impl From<&Error> for ErrorData {
    fn from(e: &Error) -> Self {
        let message = Error { location: String::new(), kind: e.kind.clone() }.to_string();
        let (kind, caret, position) = match &e.kind {
            ErrorKind::Parse(p) => ("parse", Some(p.caret()), Some(p.position)),
            ErrorKind::Invalid(_) => ("invalid", None, None),
            ErrorKind::Limit(_) => ("limit", None, None),
            ErrorKind::NotApplicable(_) => ("not_applicable", None, None),
            ErrorKind::Io(_) => ("io", None, None),
        };
        ErrorData { message, location: e.location.clone(), kind, caret, position, span: None }
    }
}

impl ErrorData {
    /// The error, with its place in `text`, the contents of `file`.
    pub fn in_text(e: &Error, text: &str, file: &str) -> Self {
        ErrorData { span: e.span_in(text, file), ..ErrorData::from(e) }
    }

    /// An error of the front end itself (`kind` `internal`), e.g. a value it cannot pass on.
    pub fn internal(message: String) -> Self {
        ErrorData { kind: "internal", ..ErrorData::from(&Error::invalid("", message)) }
    }
}

/// `{ok: true, ...value}` or `{ok: false, error}`.
#[derive(Serialize)]
pub struct Reply<'a, T: Serialize> {
    /// Did it work?
    pub ok: bool,
    /// The value's fields, on success.
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub value: Option<&'a T>,
    /// The error, on failure.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<ErrorData>,
}

impl<'a, T: Serialize> Reply<'a, T> {
    /// The reply of a result.
    pub fn of(result: &'a std::result::Result<T, ErrorData>) -> Self {
        match result {
            Ok(value) => Reply { ok: true, value: Some(value), error: None },
            Err(e) => Reply { ok: false, value: None, error: Some(e.clone()) },
        }
    }
}

/// A value with the handle a front end keeps it by: `{handle, ...value}`.
#[derive(Serialize)]
pub struct Handled<T: Serialize> {
    /// The handle.
    pub handle: u32,
    /// The value's fields.
    #[serde(flatten)]
    pub value: T,
}

/// The names of a text sent by a front end: the file (empty or absent:
/// `fallback`) and the id (empty or absent: the file's name without `.json`).
pub fn file_and_id(file: Option<String>, id: Option<String>, fallback: &str) -> (String, String) {
    let file = file.filter(|f| !f.is_empty()).unwrap_or_else(|| fallback.to_string());
    let id = id.filter(|f| !f.is_empty()).unwrap_or_else(|| file.trim_end_matches(".json").to_string());
    (file, id)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn replies_are_ok_with_the_values_fields_or_an_error_with_its_place() {
        #[derive(Serialize)]
        struct V {
            a: u32,
        }
        let good = Ok(Handled { handle: 7, value: V { a: 1 } });
        assert_eq!(
            serde_json::to_value(Reply::of(&good)).unwrap(),
            serde_json::json!({"ok": true, "handle": 7, "a": 1})
        );
        let text = "{\n  \"x\": [1,\n  2]\n}";
        let e = Error::invalid("f.json: x", "bad");
        let bad: std::result::Result<V, ErrorData> = Err(ErrorData::in_text(&e, text, "f.json"));
        let v = serde_json::to_value(Reply::of(&bad)).unwrap();
        assert_eq!(v["ok"], false);
        assert_eq!((&v["error"]["kind"], &v["error"]["location"]), (&"invalid".into(), &"f.json: x".into()));
        assert_eq!((v["error"]["line"].as_u64(), v["error"]["column"].as_u64()), (Some(2), Some(8)));
        assert_eq!((v["error"]["end_line"].as_u64(), v["error"]["end_column"].as_u64()), (Some(3), Some(5)));
        let elsewhere = serde_json::to_value(ErrorData::in_text(&e, text, "g.json")).unwrap();
        assert!(elsewhere.get("line").is_none(), "no place in another file's text");
        assert_eq!(file_and_id(None, None, "case.json"), ("case.json".into(), "case".into()));
        assert_eq!(file_and_id(Some("a.json".into()), Some(String::new()), "x"), ("a.json".into(), "a".into()));
    }
}
