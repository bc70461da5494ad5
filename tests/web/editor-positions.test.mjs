// web/lib/editor-positions.js: the core's ranges (errors and failed checks) become places in the text.
import { test } from "node:test";
import assert from "node:assert/strict";
import { offsetAt, lineColumnAt, locationPath, spanPlace, placeText } from "../../web/lib/editor-positions.js";

const text = '{\n  "name": "x",\n  "agents": [\n    {"name": "R", "kb": ["a", "b"]},\n    {"name": "H"}\n  ],\n  "empty": {}\n}\n';

test("lines from 1; the core's columns in UTF-16 units, people's in characters", () => {
  assert.deepEqual(lineColumnAt(text, text.indexOf('"agents"')), { line: 3, column: 3 });
  assert.equal(offsetAt(text, 3, 3), text.indexOf('"agents"'));
  const astral = '{"😀": x}';
  // "x" is after 7 UTF-16 units (the emoji is two) and 6 characters.
  assert.equal(astral[offsetAt(astral, 1, 8)], "x");
  assert.deepEqual(lineColumnAt(astral, 7), { line: 1, column: 7 });
  assert.equal(offsetAt(text, 9, 1), text.length, "past the end is the end");
  assert.equal(offsetAt(text, 2, 99), text.indexOf("\n", 2), "past a line's end is that line's end");
});

test("a location names a path after the file", () => {
  assert.equal(locationPath("yours.json: agents[1].kb[0]", "yours.json"), "agents[1].kb[0]");
  assert.equal(locationPath("yours.json", "yours.json"), "");
  assert.equal(locationPath("other.json: a", "yours.json"), "a");
  assert.equal(locationPath(undefined, "yours.json"), "");
});

test("the core's range is marked as it is; without an end, one character", () => {
  const from = text.indexOf('{"name": "H"}');
  const at = spanPlace(text, { line: 5, column: 5, end_line: 5, end_column: 18 });
  assert.equal(text.slice(at.from, at.to), '{"name": "H"}');
  assert.deepEqual([at.from, at.line, at.column], [from, 5, 5]);
  assert.equal(placeText("yours.json", at), "yours.json: line 5, column 5");
  const one = spanPlace(text, { line: 2, column: 11 });
  assert.equal(text.slice(one.from, one.to), '"');
  const across = spanPlace(text, { line: 3, column: 13, end_line: 6, end_column: 4 });
  assert.ok(text.slice(across.from, across.to).startsWith("[") && text.slice(across.from, across.to).endsWith("]"));
  const empty = spanPlace(text, { line: 2, column: 3, end_line: 2, end_column: 3 });
  assert.equal(empty.to - empty.from, 1, "an empty range still marks a character");
});

test("no range from the core is the file's start; a range past the text is clamped", () => {
  const none = spanPlace(text, { message: "no place", location: "other.json: q" });
  assert.deepEqual([none.from, none.to, none.line, none.column], [0, 1, 1, 1]);
  const blank = spanPlace("", undefined);
  assert.deepEqual([blank.from, blank.to, blank.line, blank.column], [0, 0, 1, 1]);
  const past = spanPlace("{}", { line: 4, column: 2, end_line: 9, end_column: 9 });
  assert.deepEqual([past.from, past.to], [2, 2]);
});
