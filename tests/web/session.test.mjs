// web/lib/session.js: the one stale-reply helper.
import { test } from "node:test";
import assert from "node:assert/strict";
import { Session, STALE, isStale } from "../../web/lib/session.js";

const later = (value, ms = 5) => new Promise((r) => setTimeout(() => r(value), ms));
const failLater = (error, ms = 5) => new Promise((_, j) => setTimeout(() => j(error), ms));

test("a live ticket passes values and errors on", async () => {
  const s = new Session();
  const t = s.ticket();
  assert.equal(await t.reply(later(7)), 7);
  await assert.rejects(t.reply(failLater(new Error("boom"))), /boom/);
  assert.equal(t.live(), true);
});

test("a reply after begin() is stale, value or error, and a late value is disposed of", async () => {
  const s = new Session();
  const t = s.ticket();
  const pending = t.reply(later({ handle: 3 }));
  const failing = t.reply(failLater(new Error("boom")));
  const disposed = [];
  const withDispose = t.reply(later({ handle: 4 }), (v) => disposed.push(v.handle));
  const fresh = s.begin();
  await assert.rejects(pending, (e) => isStale(e));
  await assert.rejects(failing, (e) => e === STALE, "an error of a stale call is not shown");
  await assert.rejects(withDispose, (e) => isStale(e));
  assert.deepEqual(disposed, [4]);
  assert.equal(t.live(), false);
  assert.equal(fresh.live(), true);
  assert.equal(await fresh.reply(later(1)), 1);
});

test("a ticket's own condition makes it stale too", async () => {
  const s = new Session();
  let batch = "a";
  const t = s.ticket(() => batch === "a");
  const p = t.reply(later(1));
  batch = "b";
  await assert.rejects(p, (e) => isStale(e));
  assert.equal(isStale(new Error("x")), false);
});
