#include "eval_page_script.h"

#include <string>

#include "view_script.h"

namespace cairn::report {

const char* const kEvalPageStyle = R"CAIRNCSS(
body { font: 14px/1.4 system-ui, sans-serif; margin: 0; color: #222; background: #f6f6f4; }
header { padding: 10px 16px; background: #2d3640; color: #fff; }
header h1 { font-size: 18px; margin: 0; }
section { background: #fff; border: 1px solid #ddd; border-radius: 4px; padding: 8px; margin: 12px; }
section h2 { font-size: 15px; margin: 0 0 6px 0; }
table { border-collapse: collapse; font-size: 13px; }
th, td { border-bottom: 1px solid #eee; padding: 2px 8px; text-align: right; }
th:first-child, td:first-child { text-align: left; }
.charts { display: flex; flex-wrap: wrap; gap: 12px; }
.charts svg { background: #fff; }
#scene-list { display: flex; flex-wrap: wrap; gap: 10px; }
.scene { border: 1px solid #ddd; border-radius: 4px; padding: 6px; width: 260px; font-size: 12px; }
.scene canvas { width: 256px; height: auto; display: block; background: #fafafa; }
.scene h3 { font-size: 13px; margin: 0 0 4px 0; }
.miss { color: #b00; } .false { color: #a60; }
#status { margin: 0 12px 12px 12px; font: 12px monospace; color: #555; }
)CAIRNCSS";

const char* const kEvalPageBody = R"CAIRNHTML(
<header><h1 id="title"></h1></header>
<section><h2>Scores (all pairs | without the table's pairs)</h2><table id="score-table"></table></section>
<section><h2>Per category F1 and reliability</h2><div class="charts"><svg id="category-bars"></svg>
<svg id="reliability"></svg></div></section>
<section><h2>Scenes, worst first</h2><div id="scene-list"></div></section>
<p id="status">drawing&hellip;</p>
)CAIRNHTML";

namespace {

const char* const kScript = R"CAIRNJS(
(function () {
const D = CAIRN_EVAL;
const statusEl = document.getElementById('status');
const errors = [];
window.addEventListener('error', (e) => {
  errors.push(String(e.message));
  statusEl.dataset.error = errors.join('; ');
  statusEl.textContent = 'error: ' + errors.join('; ');
});
const el = (tag, attrs, text) => {
  const e = tag.startsWith('svg:') ? document.createElementNS('http://www.w3.org/2000/svg', tag.slice(4))
                                   : document.createElement(tag);
  for (const k in attrs || {}) e.setAttribute(k, attrs[k]);
  if (text !== undefined) e.textContent = text;
  return e;
};
const fmt = (v) => Number(v).toFixed(3);
document.getElementById('title').textContent = D.title;
const methodColour = (k) => cairnCss(cairnColour(k));

// Table.
const table = document.getElementById('score-table');
const head = el('tr');
for (const h of ['method', 'P', 'R', 'F1', 'Brier', 'ECE', '|', 'P', 'R', 'F1', 'Brier', 'edges', 'pairs'])
  head.appendChild(el('th', {}, h));
table.appendChild(head);
for (const m of D.methods) {
  const tr = el('tr', { class: 'method' });
  const a = m.all, n = m.no_table;
  for (const v of [m.name, fmt(a.precision), fmt(a.recall), fmt(a.f1), fmt(a.brier), fmt(a.ece), '|',
                   fmt(n.precision), fmt(n.recall), fmt(n.f1), fmt(n.brier), a.edges, a.pairs])
    tr.appendChild(el('td', {}, String(v)));
  table.appendChild(tr);
}

// Per-category F1 bars.
const cats = [...new Set(D.methods.flatMap((m) => Object.keys(m.categories)))].sort();
const bars = document.getElementById('category-bars');
const bw = 14, gap = 10, left = 170, rowH = D.methods.length * bw + gap;
const BW = left + 260, BH = 30 + rowH * cats.length;
bars.setAttribute('width', BW);
bars.setAttribute('height', BH);
bars.setAttribute('viewBox', '0 0 ' + BW + ' ' + BH);
let barCount = 0;
cats.forEach((c, i) => {
  const y0 = 20 + i * rowH;
  bars.appendChild(el('svg:text', { x: 4, y: y0 + bw, 'font-size': 12 }, c));
  D.methods.forEach((m, k) => {
    const s = m.categories[c];
    if (!s) return;
    const w = 240 * s.f1;
    const r = el('svg:rect', { class: 'bar', x: left, y: y0 + k * bw, width: w, height: bw - 2, fill: methodColour(k) });
    r.appendChild(el('svg:title', {}, m.name + ' ' + c + ': F1 ' + fmt(s.f1) + ', Brier ' + fmt(s.brier)));
    bars.appendChild(r);
    bars.appendChild(el('svg:text', { x: left + w + 3, y: y0 + k * bw + bw - 4, 'font-size': 10 }, fmt(s.f1)));
    ++barCount;
  });
});
D.methods.forEach((m, k) => {
  bars.appendChild(el('svg:rect', { x: left + 70 * k, y: 4, width: 10, height: 10, fill: methodColour(k) }));
  bars.appendChild(el('svg:text', { x: left + 70 * k + 14, y: 13, 'font-size': 11 }, m.name));
});

// Reliability diagram: observed frequency of true edges against the bin's mean predicted P.
const rel = document.getElementById('reliability');
const S = 260, pad = 36;
rel.setAttribute('width', S + 2 * pad);
rel.setAttribute('height', S + 2 * pad);
const X = (p) => pad + S * p, Y = (f) => pad + S * (1 - f);
rel.appendChild(el('svg:rect', { x: pad, y: pad, width: S, height: S, fill: 'none', stroke: '#999' }));
rel.appendChild(el('svg:line', { x1: X(0), y1: Y(0), x2: X(1), y2: Y(1), stroke: '#bbb', 'stroke-dasharray': '4 3' }));
rel.appendChild(el('svg:text', { x: pad, y: S + pad + 28, 'font-size': 11 }, 'predicted P (bin mean)'));
rel.appendChild(el('svg:text', { x: 4, y: pad - 8, 'font-size': 11 }, 'observed frequency'));
for (const t of [0, 0.5, 1]) {
  rel.appendChild(el('svg:text', { x: X(t) - 6, y: S + pad + 14, 'font-size': 10 }, String(t)));
  rel.appendChild(el('svg:text', { x: pad - 22, y: Y(t) + 4, 'font-size': 10 }, String(t)));
}
let relPoints = 0;
D.methods.forEach((m, k) => {
  const pts = m.reliability.map((b) => [X(b.mean_p), Y(b.frequency), b]);
  if (pts.length > 1) {
    rel.appendChild(el('svg:polyline', { points: pts.map((p) => p[0] + ',' + p[1]).join(' '), fill: 'none',
                                         stroke: methodColour(k), 'stroke-width': 1.5 }));
  }
  for (const [x, y, b] of pts) {
    const c = el('svg:circle', { class: 'bin', cx: x, cy: y, r: 2 + Math.min(6, Math.log10(1 + b.count)), fill: methodColour(k) });
    c.appendChild(el('svg:title', {}, m.name + ' P in [' + b.lo + ', ' + b.hi + '): ' + b.count +
                     ' pairs, mean P ' + fmt(b.mean_p) + ', true ' + fmt(b.frequency)));
    rel.appendChild(c);
    ++relPoints;
  }
});

// Scenes.
const list = document.getElementById('scene-list');
let thumbs = 0;
for (const s of D.scenes) {
  const card = el('div', { class: 'scene', 'data-name': s.name });
  card.appendChild(el('h3', {}, s.name + ' (' + s.category + ')'));
  if (s.camera) {
    const canvas = el('canvas');
    const ids = s.camera.objects;
    const view = cairnCameraView(canvas, s.camera, (id) => cairnColour(ids.indexOf(id)));
    view.draw(canvas.getContext('2d'));
    card.appendChild(canvas);
    ++thumbs;
  }
  card.appendChild(el('div', {}, D.methods.map((m) => m.name + ' F1 ' + fmt(s.scores[m.name].f1) +
                                                   ' Brier ' + fmt(s.scores[m.name].brier)).join('; ')));
  const miss = s.missed.map((e) => e[0] + ' (' + Number(e[1]).toFixed(2) + ')').join(', ');
  const fals = s.false.map((e) => e[0] + ' (' + Number(e[1]).toFixed(2) + ')').join(', ');
  card.appendChild(el('div', { class: 'miss' }, D.primary + ' missed: ' + (miss || 'none')));
  card.appendChild(el('div', { class: 'false' }, D.primary + ' false: ' + (fals || 'none')));
  list.appendChild(card);
}

if (!errors.length) {
  const st = { methods: table.querySelectorAll('tr.method').length, scenes: list.children.length,
               categories: cats.length, bars: barCount, bins: relPoints, thumbnails: thumbs };
  for (const k in st) statusEl.dataset[k] = String(st[k]);
  statusEl.textContent = 'drew ' + st.methods + ' methods, ' + st.scenes + ' scenes (' + st.thumbnails +
    ' thumbnails), ' + st.categories + ' categories (' + st.bars + ' bars), ' + st.bins + ' reliability bins';
  statusEl.dataset.done = 'yes';
}
})();
)CAIRNJS";

std::string script() { return std::string(kViewScript) + kScript; }

}  // namespace

const char* const kEvalPageScript = [] {
  static const std::string text = script();
  return text.c_str();
}();

}  // namespace cairn::report
