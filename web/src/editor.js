// The code editor: CodeMirror 6 with TOML highlighting, the server's
// diagnostics as underlines, completion of node types and parameter keys,
// and parameter docs on hover, all from the node metadata (/api/nodes).

import { EditorState } from '@codemirror/state';
import {
  EditorView, keymap, lineNumbers, highlightActiveLine, highlightActiveLineGutter,
  drawSelection, dropCursor, rectangularSelection, crosshairCursor, highlightSpecialChars,
  hoverTooltip,
} from '@codemirror/view';
import { defaultKeymap, history, historyKeymap, indentWithTab } from '@codemirror/commands';
import { searchKeymap, highlightSelectionMatches } from '@codemirror/search';
import {
  autocompletion, completionKeymap, closeBrackets, closeBracketsKeymap,
} from '@codemirror/autocomplete';
import { lintGutter, setDiagnostics, lintKeymap } from '@codemirror/lint';
import {
  StreamLanguage, syntaxHighlighting, HighlightStyle, bracketMatching, indentOnInput,
} from '@codemirror/language';
import { toml } from '@codemirror/legacy-modes/mode/toml';
import { tags as t } from '@lezer/highlight';

const highlight = HighlightStyle.define([
  { tag: t.comment, color: '#6c7686', fontStyle: 'italic' },
  { tag: t.string, color: '#a8d58a' },
  { tag: t.number, color: '#f2b45a' },
  { tag: [t.bool, t.atom], color: '#e58aa8' },
  { tag: [t.propertyName, t.variableName], color: '#8ec6f0' },
  { tag: [t.heading, t.typeName, t.className], color: '#e0a24b', fontWeight: '600' },
  { tag: t.operator, color: '#9aa3b1' },
  { tag: t.punctuation, color: '#9aa3b1' },
]);

const theme = EditorView.theme({
  '&': { backgroundColor: '#15171c', color: '#d8dce3', height: '100%' },
  '.cm-content': { caretColor: '#e0a24b', padding: '6px 0' },
  '.cm-cursor, .cm-dropCursor': { borderLeftColor: '#e0a24b', borderLeftWidth: '2px' },
  '&.cm-focused .cm-selectionBackground, .cm-selectionBackground, ::selection': { backgroundColor: '#2d3d55 !important' },
  '.cm-gutters': { backgroundColor: '#15171c', color: '#566070', border: 'none', borderRight: '1px solid #23272f' },
  '.cm-activeLine': { backgroundColor: '#1b1f27' },
  '.cm-activeLineGutter': { backgroundColor: '#1b1f27', color: '#aab2bf' },
  '.cm-matchingBracket': { backgroundColor: '#33404f', outline: 'none' },
  '.cm-selectionMatch': { backgroundColor: '#273242' },
  '.cm-tooltip': { backgroundColor: '#232730', border: '1px solid #3a404c', color: '#d8dce3' },
  '.cm-tooltip-autocomplete > ul > li[aria-selected]': { backgroundColor: '#2d3d55', color: '#fff' },
  '.cm-panels': { backgroundColor: '#1b1e24', color: '#d8dce3' },
  '.cm-searchMatch': { backgroundColor: '#4a3a22', outline: '1px solid #6b5330' },
  '.cm-lintRange-error': { backgroundImage: 'none', textDecoration: 'underline wavy #f07178', textUnderlineOffset: '3px' },
  '.cm-diagnostic-error': { borderLeftColor: '#f07178' },
}, { dark: true });

// The node table the cursor is in: the nearest `[nodes.NAME]` header above
// and the `type` written under it.
function nodeAt(doc, pos) {
  const line = doc.lineAt(pos);
  for (let n = line.number; n >= 1; n--) {
    const text = doc.line(n).text;
    const m = /^\s*\[\s*nodes\.([^\]\s]+)\s*\]/.exec(text);
    if (m) {
      for (let k = n + 1; k <= doc.lines; k++) {
        const l = doc.line(k).text;
        if (/^\s*\[/.test(l)) break;
        const tm = /^\s*type\s*=\s*"([^"]*)"/.exec(l);
        if (tm) return { name: m[1], type: tm[1] };
      }
      return { name: m[1], type: null };
    }
    if (/^\s*\[/.test(text)) return null;
  }
  return null;
}

function rangeText(kind) {
  if (!kind) return '';
  switch (kind.type) {
    case 'number': return `number${kind.range ? ` in ${kind.range}` : ''}${kind.varying ? ', or a scalar node' : ''}`;
    case 'int': return `integer in [${kind.min}, ${kind.max}]`;
    case 'choice': return `one of ${kind.options.join(', ')}`;
    case 'input': return `a ${kind.of} node (name or inline table)`;
    default: return kind.type;
  }
}

function defaultText(d) {
  if (d === null || d === undefined) return '';
  if (typeof d === 'object' && d.required) return 'required';
  return `default ${JSON.stringify(d)}`;
}

function docDom(spec, p) {
  const el = document.createElement('div');
  el.className = 'cm-param-doc';
  const b = document.createElement('b');
  b.textContent = p ? p.name : spec.name;
  el.append(b, ' ');
  const r = document.createElement('span');
  r.className = 'range';
  r.textContent = p ? `${rangeText(p.kind)}; ${defaultText(p.default)}` : `${spec.category} → ${spec.output}`;
  el.append(r, document.createElement('br'), p ? p.doc : spec.summary);
  return el;
}

export function createEditor(parent, { text, specs, onChange }) {
  const byName = new Map(specs.map((s) => [s.name, s]));

  const complete = (ctx) => {
    const line = ctx.state.doc.lineAt(ctx.pos);
    const before = line.text.slice(0, ctx.pos - line.from);
    const tm = /type\s*=\s*"([\w]*)$/.exec(before);
    if (tm) {
      return {
        from: ctx.pos - tm[1].length,
        options: specs.map((s) => ({ label: s.name, type: 'class', detail: s.category, info: s.summary })),
        validFor: /^\w*$/,
      };
    }
    const km = /^\s*([\w]*)$/.exec(before);
    if (km) {
      const node = nodeAt(ctx.state.doc, ctx.pos);
      const spec = node && node.type && byName.get(node.type);
      if (!spec) return null;
      return {
        from: ctx.pos - km[1].length,
        options: spec.params.map((p) => ({
          label: p.name,
          type: 'property',
          detail: rangeText(p.kind),
          info: `${p.doc} (${defaultText(p.default)})`,
          apply: `${p.name} = `,
        })),
        validFor: /^\w*$/,
      };
    }
    return null;
  };

  const hover = hoverTooltip((view, pos) => {
    const line = view.state.doc.lineAt(pos);
    const km = /^(\s*)([\w]+)\s*=/.exec(line.text);
    const tm = /type\s*=\s*"([\w]+)"/.exec(line.text);
    if (tm) {
      const start = line.from + tm.index + tm[0].indexOf('"') + 1;
      if (pos >= start && pos <= start + tm[1].length && byName.get(tm[1])) {
        return { pos: start, end: start + tm[1].length, above: true, create: () => ({ dom: docDom(byName.get(tm[1]), null) }) };
      }
    }
    if (!km) return null;
    const from = line.from + km[1].length;
    const to = from + km[2].length;
    if (pos < from || pos > to) return null;
    const node = nodeAt(view.state.doc, pos);
    const spec = node && node.type && byName.get(node.type);
    const p = spec && spec.params.find((x) => x.name === km[2]);
    if (!p) return null;
    return { pos: from, end: to, above: true, create: () => ({ dom: docDom(spec, p) }) };
  });

  const view = new EditorView({
    parent,
    state: EditorState.create({
      doc: text,
      extensions: [
        lineNumbers(),
        highlightActiveLineGutter(),
        highlightSpecialChars(),
        history(),
        drawSelection(),
        dropCursor(),
        EditorState.allowMultipleSelections.of(true),
        indentOnInput(),
        bracketMatching(),
        closeBrackets(),
        autocompletion({ override: [complete], icons: false }),
        rectangularSelection(),
        crosshairCursor(),
        highlightActiveLine(),
        highlightSelectionMatches(),
        lintGutter(),
        hover,
        StreamLanguage.define(toml),
        syntaxHighlighting(highlight),
        theme,
        // Long inline tables and comments wrap: the editor column is narrow.
        EditorView.lineWrapping,
        keymap.of([
          ...closeBracketsKeymap, ...defaultKeymap, ...searchKeymap, ...historyKeymap,
          ...completionKeymap, ...lintKeymap, indentWithTab,
        ]),
        EditorView.updateListener.of((u) => {
          if (u.docChanged) onChange(u);
        }),
      ],
    }),
  });
  return view;
}

// Shows the server's problems as underlines (positions in UTF-16 units).
export function showProblems(view, problems) {
  const len = view.state.doc.length;
  const diags = problems.map((p) => {
    const from = Math.min(p.from, len);
    let to = Math.min(p.to, len);
    if (to <= from) to = Math.min(from + 1, len);
    return {
      from: to > from ? from : Math.max(0, from - 1),
      to: to > from ? to : from,
      severity: 'error',
      source: p.kind,
      message: p.help ? `${p.message}\nhelp: ${p.help}` : p.message,
    };
  });
  view.dispatch(setDiagnostics(view.state, diags));
}

// Replaces the document with `text` as one minimal change (common prefix
// and suffix kept), so the cursor, scroll and undo history survive.
export function replaceText(view, text, userEvent = 'input.panel') {
  const old = view.state.doc.toString();
  if (old === text) return false;
  let a = 0;
  const max = Math.min(old.length, text.length);
  while (a < max && old.charCodeAt(a) === text.charCodeAt(a)) a++;
  let b = 0;
  while (b < max - a && old.charCodeAt(old.length - 1 - b) === text.charCodeAt(text.length - 1 - b)) b++;
  view.dispatch({
    changes: { from: a, to: old.length - b, insert: text.slice(a, text.length - b) },
    userEvent,
  });
  return true;
}

export function jumpTo(view, from, to) {
  const len = view.state.doc.length;
  const a = Math.min(from, len);
  const b = Math.min(Math.max(to, a), len);
  view.dispatch({ selection: { anchor: a, head: b }, scrollIntoView: true });
  view.focus();
}
