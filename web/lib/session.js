// Late replies. A call to the core worker may come back after the page
// has moved on (another case, a new run, another state asked for): its
// reply must then be dropped. Every such place asks one question, "is the
// world this call was made in still the current one?", through a ticket:
//
//   const t = session.ticket();            // or session.begin() for a new run
//   try {
//     run = await t.reply(core.call(...));  // throws STALE if moved on
//   } catch (e) {
//     if (!isStale(e)) showError("...", e);
//     return;
//   }
//
// Pure: no DOM, no worker; unit-tested in tests/web/.

/** What `reply` throws when the page moved on while the call ran. */
export const STALE = Object.freeze({ stale: true, message: "a reply for a view the page has left" });

export function isStale(e) {
  return e === STALE;
}

export class Session {
  constructor() {
    this.generation = 0;
  }

  /** Something new begins (a run, a model): replies to earlier calls are stale from now on. */
  begin(still) {
    this.generation++;
    return this.ticket(still);
  }

  /**
   * A ticket for calls made now: live while no `begin` came after it and
   * `still()` (optional: a further condition, e.g. "the same batch") holds.
   */
  ticket(still = () => true) {
    const generation = this.generation;
    const live = () => generation === this.generation && Boolean(still());
    return {
      live,
      /**
       * Await `promise`; if the ticket is no longer live by then, throw
       * STALE instead of its value or its error (`dispose(value)` is called
       * with a value that arrived too late, e.g. to free a handle).
       */
      async reply(promise, dispose = null) {
        let value;
        try {
          value = await promise;
        } catch (e) {
          if (!live()) throw STALE;
          throw e;
        }
        if (!live()) {
          if (dispose) dispose(value);
          throw STALE;
        }
        return value;
      },
    };
  }
}
