// Where in the editor's text an error of the core is: the core names a file
// and a JSON path (`yours.json: agents[1].kb[0]`), serde_json's messages say
// "at line L column C" (columns in bytes), a formula's parse error has a
// character position inside the formula's string. This module turns those
// into a range of the text (UTF-16 offsets, as CodeMirror counts) and a line
// and column for people (`docs/formats.md`, errors). Pure: no DOM.

/** Deepest nesting read: the core refuses files nested deeper than 64 levels, so no error is deeper. */
export const MAX_PLACE_DEPTH = 256;

/**
 * Every value of a JSON text with its place: a Map from a JSON path as the
 * core writes it (`""` for the whole document, `agents[1].kb[0]`, `a.b`) to
 * `{from, to, keyFrom}` (UTF-16 offsets; `keyFrom` is the key's quote for
 * an object member). Tolerant: it reads as far as the text is well formed
 * and returns what it found (a syntax error, or nesting deeper than
 * MAX_PLACE_DEPTH, stops it; never an exception).
 */
export function jsonPlaces(text) {
  const places = new Map();
  let i = 0;
  const n = text.length;
  const ws = () => {
    while (i < n && (text[i] === " " || text[i] === "\t" || text[i] === "\n" || text[i] === "\r")) i++;
  };
  const stringEnd = () => {
    // text[i] is `"`: the offset after the closing quote, or -1.
    let j = i + 1;
    while (j < n) {
      if (text[j] === "\\") j += 2;
      else if (text[j] === '"') return j + 1;
      else j++;
    }
    return -1;
  };
  const join = (path, key) => (path === "" ? key : `${path}.${key}`);
  // text[i] should start a member `"key":`: its key (i after the colon, keyFrom at its quote), or null.
  const memberKey = () => {
    if (text[i] !== '"') return null;
    const end = stringEnd();
    if (end < 0) return null;
    const key = safeKey(text.slice(i, end));
    keyFrom = i;
    i = end;
    ws();
    if (text[i] !== ":") return null;
    i++;
    return key;
  };
  // An explicit stack (no recursion): deeply nested hostile text cannot overflow.
  const stack = [];
  let path = "";
  let keyFrom;
  for (;;) {
    ws();
    if (i >= n) return places;
    const from = i;
    const c = text[i];
    if (c === "{" || c === "[") {
      if (stack.length >= MAX_PLACE_DEPTH) return places;
      stack.push({ path, from, keyFrom, object: c === "{", index: 0 });
      i++;
      ws();
      if (text[i] === (c === "{" ? "}" : "]")) {
        i++;
        const top = stack.pop();
        places.set(top.path, { from: top.from, to: i, keyFrom: top.keyFrom });
      } else if (c === "{") {
        const key = memberKey();
        if (key === null) return places;
        path = join(stack[stack.length - 1].path, key);
        continue;
      } else {
        keyFrom = undefined;
        path = `${stack[stack.length - 1].path}[0]`;
        continue;
      }
    } else if (c === '"') {
      const end = stringEnd();
      if (end < 0) return places;
      i = end;
      places.set(path, { from, to: i, keyFrom });
    } else {
      const m = /^(?:-?\d+(?:\.\d+)?(?:[eE][+-]?\d+)?|true|false|null)/.exec(text.slice(i, i + 400));
      if (!m) return places;
      i += m[0].length;
      places.set(path, { from, to: i, keyFrom });
    }
    // After a value: close containers, or go on to the next member.
    for (;;) {
      const top = stack[stack.length - 1];
      if (!top) return places;
      ws();
      const close = top.object ? "}" : "]";
      if (text[i] === close) {
        i++;
        stack.pop();
        places.set(top.path, { from: top.from, to: i, keyFrom: top.keyFrom });
        continue;
      }
      if (text[i] !== ",") return places;
      i++;
      ws();
      top.index++;
      if (top.object) {
        const key = memberKey();
        if (key === null) return places;
        path = join(top.path, key);
      } else {
        keyFrom = undefined;
        path = `${top.path}[${top.index}]`;
      }
      break;
    }
  }
}

/** A quoted JSON key as the core writes it in paths (its decoded text). */
function safeKey(quoted) {
  try {
    return JSON.parse(quoted);
  } catch {
    return quoted.slice(1, -1);
  }
}

/** The UTF-16 offset of 1-based `line` and `column` (in characters; `bytes`: in UTF-8 bytes, as serde_json counts). */
export function offsetAt(text, line, column, { bytes = false } = {}) {
  let start = 0;
  for (let l = 1; l < line; l++) {
    const nl = text.indexOf("\n", start);
    if (nl < 0) return text.length;
    start = nl + 1;
  }
  let end = text.indexOf("\n", start);
  if (end < 0) end = text.length;
  // Walk the line's characters, counting them (or their UTF-8 bytes).
  let count = 0;
  let i = start;
  while (i < end && count < column - 1) {
    const cp = text.codePointAt(i);
    count += !bytes ? 1 : cp < 0x80 ? 1 : cp < 0x800 ? 2 : cp < 0x10000 ? 3 : 4;
    i += cp >= 0x10000 ? 2 : 1;
  }
  return i;
}

/** The 1-based line and column (in characters) of a UTF-16 offset. */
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

/** serde_json's "at line L column C" in a message, or null. */
export function messageLineColumn(message) {
  const m = /\bat line (\d+) column (\d+)/.exec(message || "");
  return m ? { line: Number(m[1]), column: Number(m[2]) } : null;
}

/** The JSON path of a location `file: path` (`""` when it names the file only). */
export function locationPath(location, file) {
  const loc = String(location || "");
  if (file && loc === file) return "";
  if (file && loc.startsWith(`${file}: `)) return loc.slice(file.length + 2);
  const i = loc.indexOf(": ");
  return i >= 0 ? loc.slice(i + 2) : "";
}

/** The raw offset inside a JSON string literal (`from` its opening quote) of character `position` of its decoded text. */
function stringCharOffset(text, from, to, position) {
  let i = from + 1;
  for (let k = 0; k < position && i < to - 1; k++) {
    if (text[i] === "\\") i += text[i + 1] === "u" ? 6 : 2;
    else i += text.codePointAt(i) >= 0x10000 ? 2 : 1;
  }
  return Math.min(i, to - 1);
}

/**
 * Where an error of the core (`{message, location, kind, position?, line?,
 * column?}`; line and column in characters, as `Error::position_in` gives
 * them) is in `text`, the file `file`: `{from, to, line, column}`
 * (offsets UTF-16, line and column 1-based, in characters). In order: a
 * position the core gives (`line`/`column`), a formula's parse
 * position inside its string, the JSON path's value (a missing or unknown
 * path falls back to its deepest part that exists), serde_json's line and
 * column in the message; the whole file's start as a last resort, so there is
 * always a place.
 */
export function errorPlace(text, error, file) {
  const d = error || {};
  const range = (from, to) => {
    const f = Math.max(0, Math.min(from, text.length));
    const t = Math.max(f, Math.min(to, text.length));
    return { from: f, to: t, ...lineColumnAt(text, f) };
  };
  const places = jsonPlaces(text);
  if (Number.isInteger(d.line) && Number.isInteger(d.column)) {
    // The core's place (`Error::position_in`); a value that starts there is marked whole.
    const o = offsetAt(text, d.line, d.column);
    let to = o + 1;
    if (d.kind !== "parse") for (const p of places.values()) if (p.from === o) to = Math.max(to, p.to);
    return range(o, to);
  }
  const path = locationPath(d.location, file);
  const exact = places.get(path);
  const fromMessage = messageLineColumn(d.message);
  if (exact) {
    if (d.kind === "parse" && Number.isInteger(d.position) && text[exact.from] === '"') {
      const o = stringCharOffset(text, exact.from, exact.to, d.position);
      return range(o, o + 1);
    }
    // A syntax error inside a value that was read so far: serde's place is sharper.
    if (fromMessage && /not valid JSON/.test(d.message || "")) {
      const o = offsetAt(text, fromMessage.line, fromMessage.column, { bytes: true });
      return range(o, o + 1);
    }
    if (path === "") {
      // The whole file: a limit's message may say where ("at line L column C", in characters).
      if (fromMessage) {
        const o = offsetAt(text, fromMessage.line, fromMessage.column);
        return range(o, o + 1);
      }
      return range(exact.from, exact.from + 1);
    }
    return range(exact.from, exact.to);
  }
  if (fromMessage) {
    // serde_json's line and column are those of the last character it read.
    const o = offsetAt(text, fromMessage.line, fromMessage.column, { bytes: true });
    return range(o, o + 1);
  }
  // The deepest part of the path that exists (`agents[1]` for `agents[1].kb`).
  let p = path;
  while (p) {
    p = p.replace(/(\[\d+\]|\.[^.[]*|^[^.[]*)$/, "");
    const place = places.get(p);
    if (place) return range(place.keyFrom ?? place.from, (place.keyFrom ?? place.from) + 1);
  }
  return range(0, Math.min(1, text.length));
}

/** "FILE: line L, column C" for people. */
export function placeText(file, place) {
  return `${file}: line ${place.line}, column ${place.column}`;
}
