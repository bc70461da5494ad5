// web/lib/editor-positions.js: the core's error locations become places in the text.
import { test } from "node:test";
import assert from "node:assert/strict";
import { MAX_PLACE_DEPTH, jsonPlaces, offsetAt, lineColumnAt, messageLineColumn, locationPath, errorPlace, placeText } from "../../web/lib/editor-positions.js";

const text = '{\n  "name": "x",\n  "agents": [\n    {"name": "R", "kb": ["a", "b"]},\n    {"name": "H"}\n  ],\n  "empty": {}\n}\n';

test("every value of a JSON text has its place, keyed by the core's JSON paths", () => {
  const p = jsonPlaces(text);
  assert.equal(text.slice(p.get("name").from, p.get("name").to), '"x"');
  assert.equal(text.slice(p.get("agents[0].kb[1]").from, p.get("agents[0].kb[1]").to), '"b"');
  assert.equal(text.slice(p.get("agents[1]").from, p.get("agents[1]").to), '{"name": "H"}');
  assert.equal(p.get("agents[1]").keyFrom, undefined, "an array element has no key");
  assert.equal(text.slice(p.get("empty").from, p.get("empty").to), "{}");
  assert.equal(text.slice(p.get("empty").keyFrom, p.get("empty").keyFrom + 7), '"empty"');
  assert.equal(p.get("").from, 0);
  assert.equal(p.get("").to, text.length - 1);
});

test("a broken or hostile text gives the places read so far, never an exception", () => {
  const p = jsonPlaces('{"a": 1, "b": [1, 2,');
  assert.ok(p.has("a") && p.has("b[1]"));
  assert.ok(!p.has(""));
  const deep = "[".repeat(100000) + "]".repeat(100000);
  const p2 = jsonPlaces(deep);
  assert.ok(p2.size <= MAX_PLACE_DEPTH && !p2.has(""), "deep nesting stops the scan");
  const at = errorPlace(deep, { location: "deep.json", message: "arrays and objects nested deeper than 64 levels at line 1 column 65" }, "deep.json");
  assert.deepEqual([at.from, at.line, at.column], [64, 1, 65]);
  const ok = "[".repeat(MAX_PLACE_DEPTH) + "]".repeat(MAX_PLACE_DEPTH);
  assert.equal(jsonPlaces(ok).get("").to, ok.length);
  assert.equal(jsonPlaces("").size, 0);
});

test("lines and columns: 1-based, serde's byte columns turned into characters", () => {
  assert.deepEqual(lineColumnAt(text, text.indexOf('"agents"')), { line: 3, column: 3 });
  assert.equal(offsetAt(text, 3, 3), text.indexOf('"agents"'));
  const u = '{"é€": 1,\n "ü": x}';
  // "x" is on line 2 at character 7; its bytes: ` "ü": ` is 7 bytes (ü is 2).
  assert.equal(u[offsetAt(u, 2, 8, { bytes: true })], "x");
  assert.equal(offsetAt(u, 9, 1), u.length, "past the end is the end");
  assert.deepEqual(messageLineColumn("expected value at line 4 column 17 (the file is not valid JSON)"), { line: 4, column: 17 });
  assert.equal(messageLineColumn("unknown agent"), null);
});

test("a location names a path after the file", () => {
  assert.equal(locationPath("yours.json: agents[1].kb[0]", "yours.json"), "agents[1].kb[0]");
  assert.equal(locationPath("yours.json", "yours.json"), "");
  assert.equal(locationPath("other.json: a", "yours.json"), "a");
  assert.equal(locationPath(undefined, "yours.json"), "");
});

test("a field error is the field's value; a missing part falls back to what exists", () => {
  const at = errorPlace(text, { kind: "invalid", location: "yours.json: agents[1].name", message: 'unknown agent "H"' }, "yours.json");
  assert.equal(text.slice(at.from, at.to), '"H"');
  assert.deepEqual([at.line, at.column], [5, 14]);
  assert.equal(placeText("yours.json", at), "yours.json: line 5, column 14");
  const missing = errorPlace(text, { kind: "invalid", location: "yours.json: agents[1].plan", message: "missing field" }, "yours.json");
  assert.equal(text.slice(missing.from, missing.from + 13), '{"name": "H"}');
  const under = errorPlace(text, { kind: "invalid", location: "yours.json: empty.x.y", message: "?" }, "yours.json");
  assert.equal(text.slice(under.from, under.from + 7), '"empty"');
});

test("a syntax error is where serde_json stopped; a formula's error is at its character", () => {
  const broken = '{\n  "a": [1,]\n}';
  const at = errorPlace(broken, { kind: "invalid", location: "yours.json: a", message: "expected value at line 2 column 11 (the file is not valid JSON)" }, "yours.json");
  assert.equal(broken[at.from], "]");
  assert.deepEqual([at.line, at.column], [2, 11]);
  const eof = '{"a": 1';
  const e = errorPlace(eof, { kind: "invalid", location: "yours.json", message: "EOF while parsing an object at line 1 column 7 (the file is not valid JSON)" }, "yours.json");
  assert.deepEqual([e.line, e.column], [1, 7]);
  const f = '{"checks": [{"formula": "B[H] \\"in(C1"}]}';
  const p = errorPlace(f, { kind: "parse", location: "yours.json: checks[0].formula", position: 6, message: "parse error" }, "yours.json");
  assert.equal(f.slice(p.from, p.from + 3), "in(", "the escaped quote counts as one character");
});

test("a position from the core wins; an unknown place is the file's start", () => {
  assert.deepEqual(errorPlace(text, { line: 2, column: 3, location: "yours.json: zzz" }, "yours.json").line, 2);
  const astral = '{"😀": x}';
  assert.equal(astral[offsetAt(astral, 1, 7)], "x", "columns count characters, not UTF-16 units");
  const none = errorPlace("", { location: "yours.json: q" }, "yours.json");
  assert.deepEqual([none.from, none.line, none.column], [0, 1, 1]);
});
