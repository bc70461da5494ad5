// The page's side of the worker protocol (protocol.js): calls are promises,
// progress arrives through a callback, and cancel() terminates the worker
// and starts a fresh one (the only way to stop wasm that is busy).
//
// Events (EventTarget): "state" whenever busy/ready changes (detail:
// {ready, busy, progress}), "restart" after the worker was replaced (detail:
// {reason}); whatever lived in the old worker (model handles) is gone.

/** An error from a worker call: the bindings' error data, as an Error. */
export class WorkerError extends Error {
  constructor(error) {
    super(error && error.message ? error.message : "error");
    this.name = "WorkerError";
    this.data = { kind: "internal", location: "", ...(error || {}) };
  }
  get kind() {
    return this.data.kind;
  }
}

export class WorkerClient extends EventTarget {
  /** `url`: the worker module, relative to the page. */
  constructor(url, name) {
    super();
    this.url = url;
    this.name = name;
    this.nextId = 1;
    this.pending = new Map(); // id -> {resolve, reject, onProgress, method, promise}
    this.info = null;
    this.progress = null;
    this.#start();
  }

  #start() {
    this.ready = false;
    this.info = null;
    this.worker = new Worker(new URL(this.url, import.meta.url), { type: "module", name: this.name });
    const worker = this.worker;
    this.whenReady = new Promise((resolve, reject) => {
      worker.onmessage = (event) => {
        const msg = event.data || {};
        if ("ready" in msg && !("id" in msg)) {
          if (msg.ready) {
            this.ready = true;
            this.info = msg.info;
            resolve(msg.info);
          } else {
            reject(new WorkerError(msg.error));
          }
          this.#changed();
          return;
        }
        this.#onMessage(msg);
      };
      worker.onerror = (event) => {
        // A module that fails to load (e.g. web/pkg not built) ends here.
        event.preventDefault();
        const error = new WorkerError({
          message: `${this.name} worker failed: ${event.message || "could not load " + this.url}`,
          kind: "worker",
        });
        reject(error);
        this.#failAll(error);
      };
    });
    // The first caller reports the failure; do not warn about it twice.
    this.whenReady.catch(() => {});
  }

  #onMessage(msg) {
    const call = this.pending.get(msg.id);
    if (!call) return;
    if ("progress" in msg && !("ok" in msg)) {
      this.progress = msg.progress;
      if (call.onProgress) call.onProgress(msg.progress);
      this.#changed();
      return;
    }
    this.pending.delete(msg.id);
    this.progress = null;
    if (Number.isFinite(msg.ms)) call.promise.ms = msg.ms;
    if (msg.ok) {
      call.resolve(msg.result);
    } else {
      const error = new WorkerError(msg.error);
      call.reject(error);
      if (msg.error && msg.error.fatal) this.restart("the worker crashed: " + error.message);
    }
    this.#changed();
  }

  #failAll(error) {
    for (const call of this.pending.values()) call.reject(error);
    this.pending.clear();
    this.progress = null;
    this.#changed();
  }

  #changed() {
    this.dispatchEvent(
      new CustomEvent("state", { detail: { ready: this.ready, busy: this.pending.size, progress: this.progress } }),
    );
  }

  /** Is a call running (or queued)? */
  get busy() {
    return this.pending.size > 0;
  }

  /**
   * Call `method(...args)` in the worker. Resolves with the result; rejects
   * with a WorkerError (kind "cancelled" when cancel() stopped it). Once it
   * has settled, the promise's `ms` is the worker's own time in the call
   * (its reply's, protocol.js), when the worker answered.
   */
  call(method, args = [], { onProgress } = {}) {
    const id = this.nextId++;
    const worker = this.worker;
    const entry = { resolve: null, reject: null, onProgress, method, promise: null };
    entry.promise = new Promise((resolve, reject) => {
      entry.resolve = resolve;
      entry.reject = reject;
      this.pending.set(id, entry);
      this.#changed();
      this.whenReady.then(
        () => {
          if (this.worker === worker) worker.postMessage({ id, method, args });
        },
        (e) => {
          if (this.pending.delete(id)) {
            reject(e);
            this.#changed();
          }
        },
      );
    });
    return entry.promise;
  }

  /** Stop whatever runs: terminate the worker, reject its calls, start a new one. */
  cancel() {
    this.restart("cancelled");
  }

  restart(reason) {
    this.worker.terminate();
    const kind = reason === "cancelled" ? "cancelled" : "restarted";
    const message = reason === "cancelled" ? "cancelled" : reason;
    this.#failAll(new WorkerError({ message, kind }));
    this.#start();
    this.dispatchEvent(new CustomEvent("restart", { detail: { reason } }));
    this.#changed();
  }
}
