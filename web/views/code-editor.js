// The case editor's code editor: CodeMirror 6 (vendored in web/vendor by
// build.sh) with JSON highlighting, line numbers, bracket matching, undo,
// and the core's errors as lint diagnostics (an underline, a gutter marker
// and the message on hover). JSON syntax is also checked as one types (the
// browser's JSON.parse); the core's errors come from Check / Load.

import { EditorState, Annotation } from "../vendor/codemirror-state.mjs";
import { EditorView, keymap, lineNumbers, highlightActiveLine, highlightActiveLineGutter, drawSelection, highlightSpecialChars } from "../vendor/codemirror-view.mjs";
import { defaultKeymap, history, historyKeymap, indentWithTab } from "../vendor/codemirror-commands.mjs";
import { bracketMatching, syntaxHighlighting, defaultHighlightStyle, indentOnInput, ensureSyntaxTree } from "../vendor/codemirror-language.mjs";
import { json } from "../vendor/codemirror-lang-json.mjs";
import { lintGutter, setDiagnostics, forEachDiagnostic, lintKeymap } from "../vendor/codemirror-lint.mjs";

/** Milliseconds after the last keystroke before the JSON syntax is checked. */
const SYNTAX_DELAY = 400;

/**
 * The first JSON syntax error of the editor's `state` as `{from, to, message}`,
 * or null: the place is the first error node of the Lezer JSON parse (the
 * browser's JSON.parse message often has no position), the words are
 * JSON.parse's.
 */
export function syntaxError(state) {
  const text = state.doc.toString();
  let message;
  try {
    JSON.parse(text);
    return null;
  } catch (e) {
    message = String(e.message);
  }
  let from = null;
  const tree = ensureSyntaxTree(state, state.doc.length, 200);
  if (tree) {
    tree.iterate({
      enter: (n) => {
        if (from !== null) return false;
        if (n.type.isError) from = n.from;
      },
    });
  }
  if (from === null) {
    const pos = /position (\d+)/.exec(message);
    from = pos ? Number(pos[1]) : text.length;
  }
  from = Math.min(from, text.length);
  return { from, to: Math.min(from + 1, text.length), message: `Not valid JSON: ${message}` };
}

/** Marks a transaction that replaced the text from the program, not the person. */
const External = Annotation.define();

const theme = EditorView.theme({
  "&": { fontSize: "13px", border: "1px solid var(--line, #ccc)", borderRadius: "4px", background: "var(--bg, #fff)" },
  "&.cm-focused": { outline: "2px solid var(--accent, #36c)" },
  ".cm-scroller": { fontFamily: "ui-monospace, SFMono-Regular, Menlo, Consolas, monospace", lineHeight: "1.45" },
  ".cm-content": { minHeight: "24em" },
  ".cm-gutters": { background: "var(--panel, #f6f6f6)" },
});

/**
 * A code editor in `host`: `{view, text(), setText(text, {keepHistory}),
 * showErrors([{from, to, message, severity}]), clearErrors(), goTo(from,
 * to)}`. `onChange()` runs after each edit by the person. `contentId`
 * becomes the id of the editable element (so the page's old callers and
 * tests find it), which also gets a textarea-like `value` property.
 */
export function createCodeEditor(host, { text = "", onChange = () => {}, contentId = "editor", label = "Case file" } = {}) {
  let timer = null;

  const checkSyntax = () => {
    const bad = syntaxError(view.state);
    if (bad) {
      view.dispatch(setDiagnostics(view.state, [{ ...bad, severity: "error", source: "JSON" }]));
      return;
    }
    // Valid JSON: drop a syntax error, keep the core's errors where edits moved them.
    const kept = [];
    let stale = false;
    forEachDiagnostic(view.state, (d, from, to) => {
      if (d.source === "JSON") stale = true;
      else kept.push({ ...d, from, to });
    });
    if (stale) view.dispatch(setDiagnostics(view.state, kept));
  };

  const extensions = [
    lineNumbers(),
    highlightActiveLineGutter(),
    highlightSpecialChars(),
    history(),
    drawSelection(),
    indentOnInput(),
    bracketMatching(),
    syntaxHighlighting(defaultHighlightStyle, { fallback: true }),
    highlightActiveLine(),
    json(),
    lintGutter(),
    keymap.of([...defaultKeymap, ...historyKeymap, ...lintKeymap, indentWithTab]),
    EditorView.contentAttributes.of({ id: contentId, "aria-label": label, spellcheck: "false", autocorrect: "off", autocapitalize: "off" }),
    theme,
    EditorView.updateListener.of((u) => {
      if (!u.docChanged || u.transactions.every((t) => t.annotation(External))) return;
      onChange();
      clearTimeout(timer);
      timer = setTimeout(checkSyntax, SYNTAX_DELAY);
    }),
  ];
  const view = new EditorView({ parent: host, state: EditorState.create({ doc: text, extensions }) });

  const api = {
    view,
    /** The whole text. */
    text: () => view.state.doc.toString(),
    /** Replace the whole text (not an edit of the person: `onChange` does not run); `keepHistory` false starts undo afresh. */
    setText(next, { keepHistory = false } = {}) {
      clearTimeout(timer);
      if (keepHistory) {
        view.dispatch({ changes: { from: 0, to: view.state.doc.length, insert: next }, annotations: External.of(true) });
        view.dispatch(setDiagnostics(view.state, []));
      } else {
        view.setState(EditorState.create({ doc: next, extensions }));
      }
    },
    /** Show errors (`{from, to, message}`, offsets in the text) as diagnostics. */
    showErrors(list) {
      const len = view.state.doc.length;
      view.dispatch(
        setDiagnostics(
          view.state,
          list.map((d) => ({ severity: "error", source: "EPike", ...d, from: Math.min(d.from, len), to: Math.min(Math.max(d.to, d.from), len) })),
        ),
      );
    },
    clearErrors() {
      view.dispatch(setDiagnostics(view.state, []));
    },
    /** Put the cursor on `from` (selecting up to `to`), scroll it into view and focus the editor. */
    goTo(from, to = from) {
      const len = view.state.doc.length;
      const a = Math.min(from, len);
      view.dispatch({ selection: { anchor: a, head: Math.min(Math.max(to, a), len) }, scrollIntoView: true });
      view.focus();
    },
  };
  // Textarea-like `value` on the editable element, for callers that set or read it directly.
  Object.defineProperty(view.contentDOM, "value", {
    get: () => api.text(),
    set: (v) => {
      api.setText(String(v), { keepHistory: true });
      onChange();
    },
    configurable: true,
  });
  return api;
}
