//! Reading JSON files with errors that name the file and the JSON path, the
//! order-preserving name → value objects the formats use, and a compact
//! pretty-printer for writing them back (`docs/formats.md`).

use crate::error::{echo, Error, ErrorKind, Result};
use serde::de::{DeserializeOwned, MapAccess, SeqAccess, Visitor};
use serde::ser::SerializeMap;
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::collections::HashSet;
use std::fmt;
use std::io::Read;
use std::marker::PhantomData;
use std::path::Path;

/// Largest model or action file accepted, in bytes (4 MiB).
pub const MAX_FILE_BYTES: usize = 4 << 20;

/// Deepest nesting of JSON arrays and objects in a file: the same limit as
/// for formulas and constraints ([`crate::logic::MAX_FORMULA_DEPTH`]).
pub const MAX_JSON_DEPTH: usize = crate::logic::MAX_FORMULA_DEPTH;

/// A JSON object `{"name": value, …}` read in document order, duplicates kept
/// (validation reports them with their name). serde_json's `preserve_order`
/// feature is not needed: its deserializer streams object entries in order.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct Named<V>(pub Vec<(String, V)>);

impl<V> Default for Named<V> {
    fn default() -> Self {
        Named(Vec::new())
    }
}

impl<'de, V: Deserialize<'de>> Deserialize<'de> for Named<V> {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> std::result::Result<Self, D::Error> {
        struct NamedVisitor<V>(PhantomData<V>);
        impl<'de, V: Deserialize<'de>> Visitor<'de> for NamedVisitor<V> {
            type Value = Named<V>;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("an object of names")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> std::result::Result<Named<V>, A::Error> {
                let mut out = Vec::new();
                while let Some(key) = map.next_key::<String>()? {
                    let value = map.next_value::<V>()?;
                    out.push((key, value));
                }
                Ok(Named(out))
            }
        }
        deserializer.deserialize_map(NamedVisitor(PhantomData))
    }
}

impl<V: Serialize> Serialize for Named<V> {
    fn serialize<S: Serializer>(&self, serializer: S) -> std::result::Result<S::Ok, S::Error> {
        let mut map = serializer.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            map.serialize_entry(k, v)?;
        }
        map.end()
    }
}

impl<V> Named<V> {
    /// The first name that occurs twice, with the index of its second
    /// occurrence (one pass with a hash set: linear in the number of names).
    pub fn duplicate(&self) -> Option<(usize, &str)> {
        let mut seen = HashSet::with_capacity(self.0.len());
        self.0.iter().position(|(k, _)| !seen.insert(k.as_str())).map(|i| (i, self.0[i].0.as_str()))
    }

    /// The number of names.
    pub fn len(&self) -> usize {
        self.0.len()
    }
}

/// An error unless `count` is at most `max`: "`count` `what` (at most `max`)" at `location`.
pub(crate) fn at_most(count: usize, max: usize, what: &str, location: &str) -> Result<()> {
    if count > max {
        return Err(Error::limit(location, format!("{count} {what} (at most {max})")));
    }
    Ok(())
}

/// The first `max` of `names`, joined with `, ` (and `…` when there are more), for messages.
pub(crate) fn listing<S: AsRef<str>>(names: &[S], max: usize) -> String {
    let mut out: Vec<String> = names.iter().take(max).map(|n| echo(n.as_ref())).collect();
    if names.len() > max {
        out.push(format!("… ({} in all)", names.len()));
    }
    out.join(", ")
}

/// A document that must be a JSON object (serde would also accept a derived
/// struct written as an array of its fields in order).
pub(crate) struct ObjectOnly<T>(pub T);

impl<'de, T: Deserialize<'de>> Deserialize<'de> for ObjectOnly<T> {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> std::result::Result<Self, D::Error> {
        struct ObjectVisitor<T>(PhantomData<T>);
        impl<'de, T: Deserialize<'de>> Visitor<'de> for ObjectVisitor<T> {
            type Value = T;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a JSON object")
            }
            fn visit_map<A: MapAccess<'de>>(self, map: A) -> std::result::Result<T, A::Error> {
                T::deserialize(serde::de::value::MapAccessDeserializer::new(map))
            }
        }
        deserializer.deserialize_map(ObjectVisitor(PhantomData)).map(ObjectOnly)
    }
}

/// `file: path` for an error at `path` inside `file` (just `file` when the path is empty).
pub(crate) fn at_file(mut e: Error, file: &str) -> Error {
    e.location = if e.location.is_empty() { file.to_string() } else { format!("{file}: {}", e.location) };
    e
}

/// Any JSON value, read and dropped: checks the syntax (with the JSON path
/// of an error) without building anything.
struct Skim;

impl<'de> Deserialize<'de> for Skim {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> std::result::Result<Self, D::Error> {
        struct SkimVisitor;
        impl<'de> Visitor<'de> for SkimVisitor {
            type Value = Skim;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a JSON value")
            }
            fn visit_bool<E>(self, _: bool) -> std::result::Result<Skim, E> {
                Ok(Skim)
            }
            fn visit_i64<E>(self, _: i64) -> std::result::Result<Skim, E> {
                Ok(Skim)
            }
            fn visit_u64<E>(self, _: u64) -> std::result::Result<Skim, E> {
                Ok(Skim)
            }
            fn visit_f64<E>(self, _: f64) -> std::result::Result<Skim, E> {
                Ok(Skim)
            }
            fn visit_str<E>(self, _: &str) -> std::result::Result<Skim, E> {
                Ok(Skim)
            }
            fn visit_unit<E>(self) -> std::result::Result<Skim, E> {
                Ok(Skim)
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> std::result::Result<Skim, A::Error> {
                while seq.next_element::<Skim>()?.is_some() {}
                Ok(Skim)
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> std::result::Result<Skim, A::Error> {
                while map.next_key::<String>()?.is_some() {
                    map.next_value::<Skim>()?;
                }
                Ok(Skim)
            }
        }
        deserializer.deserialize_any(SkimVisitor)
    }
}

/// The first place where arrays and objects nest deeper than [`MAX_JSON_DEPTH`],
/// as (line, column), both from 1; one pass over the bytes that skips the
/// inside of strings, and the line and column counted only for the place found.
fn too_deep(text: &str) -> Option<(usize, usize)> {
    let bytes = text.as_bytes();
    let mut depth = 0usize;
    let mut i = 0;
    while i < bytes.len() {
        match bytes[i] {
            b'"' => {
                // To the closing quote; an escaped character is skipped whole.
                i += 1;
                while i < bytes.len() {
                    match bytes[i] {
                        b'\\' => i += 2,
                        b'"' => break,
                        _ => i += 1,
                    }
                }
            }
            b'[' | b'{' => {
                depth += 1;
                if depth > MAX_JSON_DEPTH {
                    return Some(line_and_column(&bytes[..=i]));
                }
            }
            b']' | b'}' => depth = depth.saturating_sub(1),
            _ => {}
        }
        i += 1;
    }
    None
}

/// The line and column (both from 1) of the last byte of `prefix`: lines
/// end at `\n`, and a column counts characters (UTF-8 continuation bytes do not count).
fn line_and_column(prefix: &[u8]) -> (usize, usize) {
    let line = 1 + prefix.iter().filter(|&&b| b == b'\n').count();
    let start = prefix.iter().rposition(|&b| b == b'\n').map_or(0, |k| k + 1);
    let column = prefix[start..].iter().filter(|&&b| b & 0xC0 != 0x80).count();
    (line, column)
}

/// `file: path` for a serde error at `path` (just `file` at the top).
fn serde_error(e: serde_path_to_error::Error<serde_json::Error>, file: &str) -> Error {
    // serde_path_to_error writes `?` for a place it could not name (after the last field).
    let path = e.path().to_string();
    let path = path.trim_end_matches('?').trim_end_matches('.');
    let location = if path.is_empty() || path == "." { file.to_string() } else { format!("{file}: {path}") };
    let inner = e.into_inner();
    let message = match inner.classify() {
        serde_json::error::Category::Syntax | serde_json::error::Category::Eof => {
            format!("{inner} (the file is not valid JSON)")
        }
        _ => inner.to_string(),
    };
    Error::invalid(location, message)
}

/// The size and nesting limits of a JSON file (one pass over the bytes).
fn check_limits(text: &str, file: &str) -> Result<()> {
    if text.len() > MAX_FILE_BYTES {
        return Err(Error::limit(file, format!("the file has {} bytes (at most {MAX_FILE_BYTES})", text.len())));
    }
    if let Some((line, column)) = too_deep(text) {
        return Err(Error::limit(
            file,
            format!("arrays and objects nested deeper than {MAX_JSON_DEPTH} levels at line {line} column {column}"),
        ));
    }
    Ok(())
}

/// The text read as one JSON value of any shape: a syntax error is
/// reported as one (with the JSON path, line and column), whatever the
/// document was to hold.
fn check_syntax(text: &str, file: &str) -> Result<()> {
    let mut de = serde_json::Deserializer::from_str(text);
    serde_path_to_error::deserialize::<_, Skim>(&mut de).map_err(|e| serde_error(e, file))?;
    de.end().map_err(|e| Error::invalid(file, format!("{e} (the file is not valid JSON)")))
}

/// Deserialize a document, with the JSON path of any error (and line/column
/// from serde_json). The limits come first ([`check_limits`]), then the
/// syntax ([`check_syntax`]), then the fields.
/// The text is parsed once when it is a valid document: the syntax is read
/// on its own only when the document fails, so that a syntax error is
/// reported as one even where a field's error comes before it (the same
/// error as checking the syntax first).
pub(crate) fn from_json<T: DeserializeOwned>(text: &str, file: &str) -> Result<T> {
    check_limits(text, file)?;
    let mut de = serde_json::Deserializer::from_str(text);
    let read = serde_path_to_error::deserialize(&mut de)
        .map_err(|e| serde_error(e, file))
        .and_then(|value| de.end().map(|()| value).map_err(|e| Error::invalid(file, e.to_string())));
    match read {
        Ok(value) => Ok(value),
        Err(e) => {
            check_syntax(text, file)?;
            Err(e)
        }
    }
}

/// Read a whole file as UTF-8 text, refusing files larger than [`MAX_FILE_BYTES`].
pub fn read_text(path: &Path) -> Result<String> {
    let name = path.display().to_string();
    let io = |m: String| Error { location: name.clone(), kind: ErrorKind::Io(m) };
    let file = std::fs::File::open(path).map_err(|e| io(format!("cannot open: {e}")))?;
    let mut bytes = Vec::new();
    file.take(MAX_FILE_BYTES as u64 + 1).read_to_end(&mut bytes).map_err(|e| io(format!("cannot read: {e}")))?;
    if bytes.len() > MAX_FILE_BYTES {
        return Err(Error::limit(name, format!("the file is larger than {MAX_FILE_BYTES} bytes")));
    }
    String::from_utf8(bytes)
        .map_err(|e| Error::invalid(name, format!("not UTF-8 text (byte {})", e.utf8_error().valid_up_to())))
}

/// Compact JSON with a space after `,` and `:` — one readable line per value.
pub(crate) fn compact<T: Serialize + ?Sized>(value: &T) -> String {
    struct Spaced;
    impl serde_json::ser::Formatter for Spaced {
        fn begin_array_value<W: ?Sized + std::io::Write>(&mut self, w: &mut W, first: bool) -> std::io::Result<()> {
            if first {
                Ok(())
            } else {
                w.write_all(b", ")
            }
        }
        fn begin_object_key<W: ?Sized + std::io::Write>(&mut self, w: &mut W, first: bool) -> std::io::Result<()> {
            if first {
                Ok(())
            } else {
                w.write_all(b", ")
            }
        }
        fn begin_object_value<W: ?Sized + std::io::Write>(&mut self, w: &mut W) -> std::io::Result<()> {
            w.write_all(b": ")
        }
    }
    let mut out = Vec::new();
    let mut ser = serde_json::Serializer::with_formatter(&mut out, Spaced);
    // Serializing our own plain data types to memory cannot fail.
    if value.serialize(&mut ser).is_err() {
        return "null".to_string();
    }
    String::from_utf8(out).unwrap_or_default()
}

/// A JSON object written two levels deep: top-level fields on their own lines,
/// and for object or array fields one compact line per member.
#[derive(Default)]
pub(crate) struct Layout {
    fields: Vec<String>,
}

/// One member of an expanded field: `"key": value` in an object, `value` in an array.
pub(crate) enum Member {
    /// An object member.
    Keyed(String, String),
    /// An array element.
    Item(String),
}

impl Layout {
    /// A field written on one line.
    pub fn field(&mut self, key: &str, value: String) {
        self.fields.push(format!("  {}: {value}", compact(key)));
    }

    /// A field whose members each get a line (`{}` or `[]` when empty).
    pub fn expanded(&mut self, key: &str, object: bool, members: Vec<Member>) {
        let (open, close) = if object { ('{', '}') } else { ('[', ']') };
        if members.is_empty() {
            self.fields.push(format!("  {}: {open}{close}", compact(key)));
            return;
        }
        let lines: Vec<String> = members
            .into_iter()
            .map(|m| match m {
                Member::Keyed(k, v) => format!("    {}: {v}", compact(&k)),
                Member::Item(v) => format!("    {v}"),
            })
            .collect();
        self.fields.push(format!("  {}: {open}\n{}\n  {close}", compact(key), lines.join(",\n")));
    }

    /// The document, ending with a newline.
    pub fn finish(self) -> String {
        format!("{{\n{}\n}}\n", self.fields.join(",\n"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn json_named_keeps_document_order_and_duplicates() {
        let n: Named<u32> = serde_json::from_str(r#"{"b": 1, "a": 2, "b": 3}"#).unwrap();
        assert_eq!(n.0, [("b".to_string(), 1), ("a".to_string(), 2), ("b".to_string(), 3)]);
        assert_eq!(n.duplicate(), Some((2, "b")));
        assert_eq!(compact(&n), r#"{"b": 1, "a": 2, "b": 3}"#);
    }

    #[test]
    fn json_errors_name_file_path_line_and_column() {
        let e = from_json::<Named<Vec<u32>>>("{\"x\": [1, \"two\"]}", "f.json").unwrap_err();
        assert_eq!(e.location, "f.json: x[1]");
        assert!(e.to_string().contains("line 1 column"), "{e}");
        let e = from_json::<Named<u32>>("{} trailing", "f.json").unwrap_err();
        assert_eq!(e.location, "f.json");
    }

    #[test]
    fn json_refuses_files_over_the_limit() {
        let big = format!("[{}0]", "0,".repeat(MAX_FILE_BYTES / 2));
        let e = from_json::<Vec<u32>>(&big, "big.json").unwrap_err();
        assert!(matches!(e.kind, ErrorKind::Limit(_)), "{e}");
    }

    #[test]
    fn json_deep_nesting_is_an_error_not_a_crash() {
        let deep = format!("{}{}", "[".repeat(10_000), "]".repeat(10_000));
        assert!(from_json::<Named<u32>>(&deep, "deep.json").is_err());
    }

    #[test]
    fn json_nesting_is_counted_outside_strings_only() {
        let ok = format!("{}\"[[{{\\\"[\"{}", "[".repeat(MAX_JSON_DEPTH), "]".repeat(MAX_JSON_DEPTH));
        assert_eq!(too_deep(&ok), None, "{ok}");
        let deep = format!("[\n{}", "[".repeat(MAX_JSON_DEPTH));
        assert_eq!(too_deep(&deep), Some((2, MAX_JSON_DEPTH)));
        let e = from_json::<Named<u32>>(&deep, "d.json").unwrap_err();
        assert!(matches!(e.kind, ErrorKind::Limit(_)), "{e}");
        let e = from_json::<Named<Vec<u32>>>("{\"a\": [1,]}", "t.json").unwrap_err();
        assert_eq!(e.location, "t.json: a");
        assert!(e.to_string().contains("at line 1 column 10 (the file is not valid JSON)"), "{e}");
    }

    /// The first scan written (line and column tracked at every byte), as the reference.
    fn too_deep_reference(text: &str) -> Option<(usize, usize)> {
        let (mut depth, mut line, mut column) = (0usize, 1, 0);
        let (mut in_string, mut escaped) = (false, false);
        for &b in text.as_bytes() {
            if b == b'\n' {
                line += 1;
                column = 0;
            } else if b & 0xC0 != 0x80 {
                column += 1;
            }
            if in_string {
                match b {
                    _ if escaped => escaped = false,
                    b'\\' => escaped = true,
                    b'"' => in_string = false,
                    _ => {}
                }
                continue;
            }
            match b {
                b'"' => in_string = true,
                b'[' | b'{' => {
                    depth += 1;
                    if depth > MAX_JSON_DEPTH {
                        return Some((line, column));
                    }
                }
                b']' | b'}' => depth = depth.saturating_sub(1),
                _ => {}
            }
        }
        None
    }

    #[test]
    fn the_nesting_scan_finds_the_place_the_reference_scan_finds() {
        // Random texts of brackets, quotes, escapes, newlines and multi-byte characters.
        let pieces = ["[", "[", "[", "[", "[", "{", "{", "]", "}", "\"", "\\", "\\\"", "\n", "é", "→", "a"];
        let mut seed = 11u64;
        let mut deep = 0;
        for _ in 0..3000 {
            let mut text = String::new();
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            let len = 1 + (seed >> 33) as usize % (10 * MAX_JSON_DEPTH);
            for _ in 0..len {
                seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                text.push_str(pieces[(seed >> 33) as usize % pieces.len()]);
            }
            let found = too_deep(&text);
            assert_eq!(found, too_deep_reference(&text), "{text:?}");
            deep += usize::from(found.is_some());
        }
        // Both outcomes are met often.
        assert!((300..2700).contains(&deep), "{deep} of 3000 texts too deep");
    }

    #[test]
    fn a_syntax_error_is_reported_before_a_field_error_that_comes_first() {
        // The field error (`x[0]` is no number) comes first in the text, but
        // the file is not JSON at all: the syntax error is the one reported.
        let text = "{\"x\": [\"two\"], \"y\": [1,]}";
        let e = from_json::<Named<Vec<u32>>>(text, "t.json").unwrap_err();
        assert_eq!(e.location, "t.json: y");
        assert!(e.to_string().contains("(the file is not valid JSON)"), "{e}");
        // Without the syntax error, the field error.
        let e = from_json::<Named<Vec<u32>>>("{\"x\": [\"two\"], \"y\": [1]}", "t.json").unwrap_err();
        assert_eq!(e.location, "t.json: x[0]");
    }

    #[test]
    fn json_layout_writes_two_levels() {
        let mut l = Layout::default();
        l.field("a", compact(&[1, 2]));
        l.expanded("b", true, vec![Member::Keyed("k".into(), compact("v"))]);
        l.expanded("c", false, vec![]);
        assert_eq!(l.finish(), "{\n  \"a\": [1, 2],\n  \"b\": {\n    \"k\": \"v\"\n  },\n  \"c\": []\n}\n");
    }
}
