// Where in the editor's text an error or a failed check of the core is:
// the core gives the range itself (`line`, `column`, `end_line`,
// `end_column`; lines from 1, columns from 1 in UTF-16 code units — its
// `TextSpan`, from `Error::span_in` for errors and `CaseSummary::of_text`
// for checks; `docs/formats.md`, "Errors"). This module turns that range
// into UTF-16 offsets (as CodeMirror counts) and a line and column for
// people. Pure: no DOM.

/** The UTF-16 offset of 1-based `line` and `column` (in UTF-16 code units), clamped to that line. */
export function offsetAt(text, line, column) {
  let start = 0;
  for (let l = 1; l < line; l++) {
    const nl = text.indexOf("\n", start);
    if (nl < 0) return text.length;
    start = nl + 1;
  }
  let end = text.indexOf("\n", start);
  if (end < 0) end = text.length;
  return Math.min(start + Math.max(0, column - 1), end);
}

/** The 1-based line and column (in characters, for people) of a UTF-16 offset. */
export function lineColumnAt(text, offset) {
  const o = Math.max(0, Math.min(offset, text.length));
  let line = 1;
  let start = 0;
  for (let i = text.indexOf("\n"); i >= 0 && i < o; i = text.indexOf("\n", i + 1)) {
    line++;
    start = i + 1;
  }
  return { line, column: [...text.slice(start, o)].length + 1 };
}

/** The JSON path of a location `file: path` (`""` when it names the file only). */
export function locationPath(location, file) {
  const loc = String(location || "");
  if (file && loc === file) return "";
  if (file && loc.startsWith(`${file}: `)) return loc.slice(file.length + 2);
  const i = loc.indexOf(": ");
  return i >= 0 ? loc.slice(i + 2) : "";
}

/**
 * Where the core's range `span` (`{line, column, end_line?, end_column?}`,
 * as an error or a check of the core carries it) is in `text`: `{from, to,
 * line, column}` (offsets UTF-16; line and column for people, 1-based, in
 * characters). Without an end, one character; without a range (the core
 * found no place in this text), the file's start, so there is always a place.
 */
export function spanPlace(text, span) {
  const d = span || {};
  const range = (from, to) => {
    const f = Math.max(0, Math.min(from, text.length));
    const t = Math.max(f, Math.min(to, text.length));
    return { from: f, to: t, ...lineColumnAt(text, f) };
  };
  if (!Number.isInteger(d.line) || !Number.isInteger(d.column)) return range(0, Math.min(1, text.length));
  const from = offsetAt(text, d.line, d.column);
  const hasEnd = Number.isInteger(d.end_line) && Number.isInteger(d.end_column);
  const to = hasEnd ? offsetAt(text, d.end_line, d.end_column) : from + 1;
  return range(from, Math.max(to, Math.min(from + 1, text.length)));
}

/** "FILE: line L, column C" for people. */
export function placeText(file, place) {
  return `${file}: line ${place.line}, column ${place.column}`;
}
