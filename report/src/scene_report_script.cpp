#include "scene_report_script.h"

#include <string>

#include "view_script.h"

namespace cairn::report {

const char* const kSceneReportStyle = R"CAIRNCSS(
body { font: 14px/1.4 system-ui, sans-serif; margin: 0; color: #222; background: #f6f6f4; }
header { padding: 10px 16px; background: #2d3640; color: #fff; }
header h1 { font-size: 18px; margin: 0 0 4px 0; }
header p { margin: 0; color: #cfd6dd; }
main { display: grid; grid-template-columns: minmax(0, 1fr) minmax(0, 1fr); gap: 12px; padding: 12px; }
section { background: #fff; border: 1px solid #ddd; border-radius: 4px; padding: 8px; min-width: 0; }
section h2 { font-size: 15px; margin: 0 0 6px 0; }
#camera-canvas { width: 100%; height: auto; display: block; background: #fafafa; }
#three { width: 100%; aspect-ratio: 4 / 3; background: #fafafa; position: relative; }
#three canvas { width: 100% !important; height: 100% !important; display: block; }
#graph-svg { width: 100%; height: auto; display: block; }
.edge line { stroke: #3a6; }
.edge.uncertain line { stroke: #e80; stroke-dasharray: 6 4; }
.edge text { font-size: 11px; fill: #333; }
.edge.uncertain text { fill: #b60; font-weight: bold; }
.node circle { stroke: #333; stroke-width: 1.5; }
.node text { font-size: 12px; font-weight: bold; }
.node.removed circle { stroke: #d00; stroke-width: 4; }
.node.braced circle { stroke: #06c; stroke-width: 4; }
.node.at-risk circle { stroke: #f80; stroke-width: 4; }
.node.gone { opacity: 0.25; }
#step-list li { cursor: pointer; padding: 3px 4px; border-radius: 3px; }
#step-list li.selected { background: #ffe9a8; }
#step-list li.unsafe { color: #b00; }
#step-list ul { margin: 2px 0 4px 0; color: #555; font-size: 12px; }
table { border-collapse: collapse; width: 100%; font-size: 12px; }
th, td { border-bottom: 1px solid #eee; padding: 2px 4px; text-align: right; }
th:first-child, td:first-child { text-align: left; }
.swatch { display: inline-block; width: 10px; height: 10px; margin-right: 4px; border: 1px solid #555; }
.bar { display: inline-block; height: 8px; background: #57a; vertical-align: middle; }
.legend { font-size: 12px; color: #555; margin-top: 4px; }
.legend b.r { color: #d00; } .legend b.b { color: #06c; } .legend b.o { color: #e80; }
#status { margin: 0 12px 12px 12px; font: 12px monospace; color: #555; }
.wide { grid-column: 1 / 3; }
@media (max-width: 900px) { main { grid-template-columns: minmax(0, 1fr); } .wide { grid-column: 1; } }
)CAIRNCSS";

const char* const kSceneReportBody = R"CAIRNHTML(
<header><h1 id="title"></h1><p id="meta"></p></header>
<main>
<section><h2>Camera view</h2><canvas id="camera-canvas"></canvas>
<div class="legend">Pixels coloured by object; solid outline: most likely primitive, faint: samples.
With a step selected: <b class="r">removed</b>, <b class="b">braced</b>, <b class="o">at risk</b>.</div></section>
<section><h2>3D view</h2><div id="three"></div>
<div class="legend"><label><input type="checkbox" id="show-samples" checked> sampled primitives</label>
&nbsp; drag to turn, wheel to zoom</div></section>
<section><h2>Support graph</h2><svg id="graph-svg" xmlns="http://www.w3.org/2000/svg"></svg>
<div class="legend">Edge A &rarr; B: A supports B, width and label P(A supports B);
dashed orange: uncertain (0.2 &lt; P &lt; 0.8).</div></section>
<section><h2>Removal plan and grasp schedule</h2><p id="plan-meta"></p><ol id="step-list"></ol>
<button id="clear-step">show all</button></section>
<section class="wide"><h2>Objects</h2><table id="object-table"></table></section>
</main>
<p id="status">drawing&hellip;</p>
)CAIRNHTML";

namespace {

const char* const kScript = R"CAIRNJS(
(function () {
const D = CAIRN_REPORT;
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
const fmt = (v, d) => Number(v).toFixed(d);
const mm = (v) => fmt(1000 * v, 1);

// Objects and their colours (by position in the scene's object list).
const objects = D.objects;
const index = new Map(objects.map((o, k) => [o.id, k]));
const colourOf = (id) => index.has(id) ? cairnColour(index.get(id)) : [160, 160, 160];
const fitted = objects.filter((o) => o.fit);

// The state a selected step puts each object in: removed, braced, at-risk, gone (taken off
// before), or '' (none selected / on the table).
let selected = -1;
function roleOf(id) {
  if (selected < 0) return '';
  const s = D.steps[selected];
  if (s.remove === id) return 'removed';
  if (s.brace.includes(id)) return 'braced';
  if (s.at_risk.some((r) => r[0] === id)) return 'at-risk';
  for (let k = 0; k < selected; ++k) if (D.steps[k].remove === id) return 'gone';
  return '';
}
const roleColour = { removed: [221, 0, 0], braced: [0, 102, 204], 'at-risk': [255, 136, 0] };

// Header.
const H = D.header;
document.getElementById('title').textContent = 'cairn report: ' + H.title;
document.getElementById('meta').textContent = 'scene ' + H.source + ' | method ' + H.method +
  ' | m = ' + H.m + ' | seed ' + H.seed + (H.failed_samples ? ' | failed samples ' + H.failed_samples : '') +
  ' | cairn ' + H.version;

// Camera view.
const camera = D.camera || { fx: 525, fy: 525, cx: 319.5, cy: 239.5, width: 640, height: 480,
                             objects: [], object: '', grey: '', points: 0 };
const canvas = document.getElementById('camera-canvas');
const view = cairnCameraView(canvas, camera, colourOf);
const ctx = canvas.getContext('2d');
const wire = new Map(fitted.map((o) => [o.id, { best: cairnSegments(o.best),
                                                  samples: o.samples.map(cairnSegments) }]));
const drawn = { outlines: 0, samples: 0, marked: 0 };
function drawCamera() {
  ctx.fillStyle = '#fafafa';
  ctx.fillRect(0, 0, canvas.width, canvas.height);
  view.draw(ctx);
  drawn.outlines = 0;
  drawn.samples = 0;
  drawn.marked = 0;
  for (const o of fitted) {
    const role = roleOf(o.id), w = wire.get(o.id);
    const rgb = roleColour[role] || [20, 20, 20];
    ctx.lineWidth = 1;
    ctx.strokeStyle = cairnCss(rgb, role === 'gone' ? 0.08 : 0.25);
    for (const s of w.samples) if (cairnStroke(ctx, view.project, s) > 0) ++drawn.samples;
    ctx.lineWidth = role && role !== 'gone' ? 3 : 1.5;
    ctx.strokeStyle = cairnCss(rgb, role === 'gone' ? 0.25 : 0.95);
    if (cairnStroke(ctx, view.project, w.best) > 0) {
      ++drawn.outlines;
      if (role && role !== 'gone') ++drawn.marked;
    }
    const c = view.project(o.best.c);
    if (c) {
      ctx.font = 'bold 13px sans-serif';
      ctx.fillStyle = '#fff';
      ctx.fillText(String(o.id), c[0] - 7, c[1] + 5);
      ctx.fillStyle = '#000';
      ctx.fillText(String(o.id), c[0] - 8, c[1] + 4);
    }
  }
}

// 3D view (three.js; needs WebGL).
const three = { ok: false, points: 0, meshes: new Map(), samples: [] };
(function build3d() {
  const box = document.getElementById('three');
  const probe = document.createElement('canvas');
  if (typeof THREE === 'undefined' || !(probe.getContext('webgl') || probe.getContext('experimental-webgl'))) {
    box.textContent = 'The 3D view needs WebGL, which this browser does not offer.';
    return;
  }
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setClearColor(0xfafafa);
  box.appendChild(renderer.domElement);
  const scene = new THREE.Scene();
  scene.add(new THREE.AmbientLight(0xffffff, 0.6));
  const light = new THREE.DirectionalLight(0xffffff, 0.5);
  scene.add(light);
  const up = new THREE.Vector3().fromArray(D.table.normal).normalize();
  if (D.cloud && D.cloud.count > 0) {
    const xyz = cairnFloats(D.cloud.xyz), codes = cairnDecode(D.cloud.code);
    const colours = new Float32Array(3 * codes.length);
    for (let i = 0; i < codes.length; ++i) {
      const rgb = codes[i] >= 2 ? colourOf(D.cloud.objects[codes[i] - 2]) : [150, 150, 150];
      colours[3 * i] = rgb[0] / 255; colours[3 * i + 1] = rgb[1] / 255; colours[3 * i + 2] = rgb[2] / 255;
    }
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(xyz, 3));
    g.setAttribute('color', new THREE.BufferAttribute(colours, 3));
    scene.add(new THREE.Points(g, new THREE.PointsMaterial({ size: 0.004, vertexColors: THREE.VertexColors })));
    three.points = codes.length;
  }
  const lines = (segs, colour, opacity) => {
    const pos = new Float32Array(6 * segs.length);
    segs.forEach(([p, q], i) => pos.set([p[0], p[1], p[2], q[0], q[1], q[2]], 6 * i));
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(pos, 3));
    return new THREE.LineSegments(g, new THREE.LineBasicMaterial({ color: colour, transparent: true, opacity }));
  };
  const centre = new THREE.Vector3();
  for (const o of fitted) {
    const p = o.best, rgb = colourOf(o.id), colour = new THREE.Color(rgb[0] / 255, rgb[1] / 255, rgb[2] / 255);
    let geometry, q = new THREE.Quaternion();
    if (p.type === 'box') {
      geometry = new THREE.BoxGeometry(p.s[0], p.s[1], p.s[2]);
      q.set(p.q[1], p.q[2], p.q[3], p.q[0]);
    } else if (p.type === 'cylinder') {
      geometry = new THREE.CylinderGeometry(p.r, p.r, p.h, 32);
      q.setFromUnitVectors(new THREE.Vector3(0, 1, 0), new THREE.Vector3().fromArray(p.axis).normalize());
    } else {
      geometry = new THREE.SphereGeometry(p.r, 24, 16);
    }
    const mesh = new THREE.Mesh(geometry, new THREE.MeshLambertMaterial({ color: colour, transparent: true, opacity: 0.55 }));
    mesh.position.fromArray(p.c);
    mesh.quaternion.copy(q);
    scene.add(mesh);
    const outline = lines(wire.get(o.id).best, 0x202020, 0.9);
    scene.add(outline);
    three.meshes.set(o.id, { mesh, outline, colour });
    for (const s of wire.get(o.id).samples) {
      const l = lines(s, colour, 0.35);
      scene.add(l);
      three.samples.push(l);
    }
    centre.add(new THREE.Vector3().fromArray(p.c));
  }
  if (fitted.length) centre.divideScalar(fitted.length);
  if (D.table.hull.length > 2) {
    const hull = D.table.hull.map((h, i) => [h, D.table.hull[(i + 1) % D.table.hull.length]]);
    scene.add(lines(hull, 0x666666, 0.8));
  }
  // Orbit around the objects' centre about the table's normal; the first view is the camera's.
  const e1 = new THREE.Vector3(...cairnBasis(up.toArray())[0]), e2 = new THREE.Vector3().crossVectors(up, e1);
  const toCamera = centre.clone().negate();
  let radius = Math.max(toCamera.length(), 0.3);
  let yaw = Math.atan2(toCamera.dot(e2), toCamera.dot(e1));
  let pitch = Math.asin(Math.max(-1, Math.min(1, toCamera.dot(up) / radius)));
  const cam = new THREE.PerspectiveCamera(45, 4 / 3, 0.01, 20);
  cam.up.copy(up);
  const render = () => {
    const dir = e1.clone().multiplyScalar(Math.cos(pitch) * Math.cos(yaw))
      .add(e2.clone().multiplyScalar(Math.cos(pitch) * Math.sin(yaw))).add(up.clone().multiplyScalar(Math.sin(pitch)));
    cam.position.copy(centre).add(dir.multiplyScalar(radius));
    cam.lookAt(centre);
    light.position.copy(cam.position);
    const w = box.clientWidth || 640, h = box.clientHeight || 480;
    renderer.setSize(w, h, false);
    cam.aspect = w / h;
    cam.updateProjectionMatrix();
    renderer.render(scene, cam);
  };
  let drag = null;
  renderer.domElement.addEventListener('mousedown', (e) => { drag = [e.clientX, e.clientY]; });
  window.addEventListener('mouseup', () => { drag = null; });
  window.addEventListener('mousemove', (e) => {
    if (!drag) return;
    yaw -= 0.01 * (e.clientX - drag[0]);
    pitch = Math.max(-1.5, Math.min(1.5, pitch + 0.01 * (e.clientY - drag[1])));
    drag = [e.clientX, e.clientY];
    render();
  });
  renderer.domElement.addEventListener('wheel', (e) => {
    e.preventDefault();
    radius = Math.max(0.05, Math.min(10, radius * Math.exp(0.001 * e.deltaY)));
    render();
  }, { passive: false });
  const toggle = document.getElementById('show-samples');
  toggle.addEventListener('change', () => { for (const l of three.samples) l.visible = toggle.checked; render(); });
  window.addEventListener('resize', render);
  three.render = render;
  three.ok = true;
})();
function draw3d() {
  if (!three.ok) return;
  for (const [id, m] of three.meshes) {
    const role = roleOf(id), rgb = roleColour[role];
    m.mesh.material.color.copy(rgb ? new THREE.Color(rgb[0] / 255, rgb[1] / 255, rgb[2] / 255) : m.colour);
    m.mesh.material.opacity = role === 'gone' ? 0.08 : role ? 0.85 : 0.55;
    m.outline.material.opacity = role === 'gone' ? 0.15 : 0.9;
  }
  three.render();
}

// Support graph: levels by the likely (P >= 0.5) supports, ordered left to right as in the image.
const svg = document.getElementById('graph-svg');
let edgeCount = 0;
(function buildGraph() {
  // Level of an object: 1 on the table, else 1 + the highest level among its likely supporters
  // whose centre is lower (height above the table), so a mutual support puts the lower object
  // below; cycles are cut where the walk meets an object it is still visiting.
  const heightOf = (c) => c[0] * D.table.normal[0] + c[1] * D.table.normal[1] + c[2] * D.table.normal[2] +
                          D.table.offset;
  const height = new Map(fitted.map((o) => [o.id, heightOf(o.best.c)]));
  const supporters = new Map(fitted.map((o) => [o.id, []]));
  for (const e of D.edges) {
    if (e.p >= 0.5 && height.has(e.a) && height.has(e.b) && height.get(e.a) < height.get(e.b)) {
      supporters.get(e.b).push(e.a);
    }
  }
  const level = new Map(), visiting = new Set();
  const levelOf = (id) => {
    if (level.has(id)) return level.get(id);
    if (visiting.has(id)) return 0;
    visiting.add(id);
    let l = 1;
    for (const a of supporters.get(id)) l = Math.max(l, levelOf(a) + 1);
    visiting.delete(id);
    level.set(id, l);
    return l;
  };
  for (const o of fitted) levelOf(o.id);
  const rows = Math.max(1, ...level.values());
  const byLevel = [];
  for (const o of fitted) (byLevel[level.get(o.id)] = byLevel[level.get(o.id)] || []).push(o);
  const W = 640, rowH = 90, Hh = rowH * (rows + 1) + 20;
  svg.setAttribute('viewBox', '0 0 ' + W + ' ' + Hh);
  const pos = new Map();
  const u = (o) => o.best.c[0] / Math.max(o.best.c[2], 1e-3);
  for (let l = 1; l <= rows; ++l) {
    const row = (byLevel[l] || []).sort((a, b) => u(a) - u(b));
    row.forEach((o, i) => pos.set(o.id, [W * (i + 0.5) / row.length, Hh - 30 - rowH * l]));
  }
  const defs = el('svg:defs');
  const marker = el('svg:marker', { id: 'arrow', viewBox: '0 0 10 10', refX: 10, refY: 5,
                                    markerUnits: 'userSpaceOnUse', markerWidth: 12, markerHeight: 12,
                                    orient: 'auto-start-reverse' });
  marker.appendChild(el('svg:path', { d: 'M 0 0 L 10 5 L 0 10 z', fill: '#555' }));
  defs.appendChild(marker);
  svg.appendChild(defs);
  svg.appendChild(el('svg:rect', { x: 10, y: Hh - 28, width: W - 20, height: 18, fill: '#a88', rx: 3 }));
  svg.appendChild(el('svg:text', { x: 16, y: Hh - 14, 'font-size': 12, fill: '#fff' }, 'table (1)'));
  const r = 15;
  for (const e of D.edges) {
    const b = pos.get(e.b);
    if (!b) continue;
    const a = e.a === 1 ? [b[0], Hh - 28 + r] : pos.get(e.a);
    if (!a) continue;
    const dx = b[0] - a[0], dy = b[1] - a[1], len = Math.hypot(dx, dy) || 1;
    // Both directions of a mutual support stay visible: each line is moved 5 px to its right.
    const ox = -dy / len * 5, oy = dx / len * 5;
    const g = el('svg:g', { class: 'edge' + (e.p > 0.2 && e.p < 0.8 ? ' uncertain' : ''),
                            'data-a': e.a, 'data-b': e.b });
    g.appendChild(el('svg:line', { x1: a[0] + dx / len * r + ox, y1: a[1] + dy / len * r + oy,
                                   x2: b[0] - dx / len * r + ox, y2: b[1] - dy / len * r + oy,
                                   'stroke-width': 1 + 5 * e.p, 'marker-end': 'url(#arrow)',
                                   opacity: 0.35 + 0.65 * e.p }));
    g.appendChild(el('svg:text', { x: (a[0] + b[0]) / 2 + 3 * ox + 4, y: (a[1] + b[1]) / 2 + 3 * oy + 4 },
                     fmt(e.p, 2) + (e.p > 0.2 && e.p < 0.8 ? '?' : '')));
    g.appendChild(el('svg:title', {}, (e.a === 1 ? 'table' : e.a) + ' supports ' + e.b + ': P = ' +
                     fmt(e.p, 3) + ' (' + e.count + ' of ' + H.m + ' samples)'));
    svg.appendChild(g);
    ++edgeCount;
  }
  for (const o of fitted) {
    const p = pos.get(o.id), g = el('svg:g', { class: 'node', 'data-id': o.id });
    g.appendChild(el('svg:circle', { cx: p[0], cy: p[1], r, fill: cairnCss(colourOf(o.id)) }));
    g.appendChild(el('svg:text', { x: p[0], y: p[1] + 4, 'text-anchor': 'middle' }, String(o.id)));
    svg.appendChild(g);
  }
})();
function drawGraph() {
  for (const g of svg.querySelectorAll('.node')) {
    const role = roleOf(Number(g.dataset.id));
    g.setAttribute('class', 'node' + (role ? ' ' + role : ''));
  }
}

// Plan and schedule steps.
const list = document.getElementById('step-list');
let actionCount = 0;
if (H.plan) {
  document.getElementById('plan-meta').textContent = H.plan.task + ', ' + H.plan.model + ' model, epsilon ' +
    H.plan.epsilon + ', ' + H.plan.hands + ' hands: ' + (H.plan.complete ? 'complete' : 'NOT complete') +
    ', total risk ' + fmt(H.plan.total_risk, 3) +
    (H.schedule ? '; grasp schedule (' + H.schedule.planner + '): ' + H.schedule.steps_planned + ' of ' +
                  H.schedule.steps_total + ' steps planned' : '; no grasp schedule');
} else {
  document.getElementById('plan-meta').textContent = 'no removal plan';
}
D.steps.forEach((s, k) => {
  const li = el('li', { class: 'step' + (s.safe ? '' : ' unsafe'), 'data-step': k });
  li.appendChild(el('span', {}, 'remove ' + s.remove + (s.brace.length ? ', brace ' + s.brace.join(', ') : '') +
    (s.release.length ? ', release ' + s.release.join(', ') : '') + ' (risk ' + fmt(s.risk, 3) + ')' +
    (s.at_risk.length ? ', at risk: ' + s.at_risk.map((r) => r[0] + ' ' + fmt(r[1], 2)).join(', ') : '')));
  li.title = s.reason;
  if (s.actions.length) {
    const ul = el('ul');
    for (const a of s.actions) {
      ul.appendChild(el('li', { class: 'action' }, a.hand + ' ' + a.action + ' ' + a.object + ' (' + a.grasp + ')' +
        (a.planned ? ', ' + a.waypoints + ' waypoints, ' + fmt(a.path_length, 3) + ' m'
                   : ', NOT PLANNED: ' + a.failure + (a.reason ? ' (' + a.reason + ')' : ''))));
      ++actionCount;
    }
    li.appendChild(ul);
  }
  li.addEventListener('click', () => select(k));
  list.appendChild(li);
});
document.getElementById('clear-step').addEventListener('click', () => select(-1));

// Objects table.
(function buildTable() {
  const t = document.getElementById('object-table');
  const head = el('tr');
  for (const h of ['object', 'points', 'P(box)', 'P(cylinder)', 'P(sphere)', 'most likely', 'size [mm]',
                   'centre [mm] (frame C)', 'orientation spread']) head.appendChild(el('th', {}, h));
  t.appendChild(head);
  for (const o of objects) {
    const tr = el('tr', { 'data-id': o.id });
    const name = el('td');
    const sw = el('span', { class: 'swatch' });
    sw.style.background = cairnCss(colourOf(o.id));
    name.appendChild(sw);
    name.appendChild(document.createTextNode(String(o.id)));
    tr.appendChild(name);
    tr.appendChild(el('td', {}, String(o.points)));
    if (!o.fit) {
      const td = el('td', { colspan: 7 }, 'not fitted: ' + o.problem);
      td.style.textAlign = 'left';
      tr.appendChild(td);
      t.appendChild(tr);
      continue;
    }
    for (const p of o.p) {
      const td = el('td', {}, fmt(p, 2) + ' ');
      const bar = el('span', { class: 'bar' });
      bar.style.width = Math.round(40 * p) + 'px';
      td.appendChild(bar);
      tr.appendChild(td);
    }
    tr.appendChild(el('td', {}, o.type));
    const b = o.best, sp = o.spread;
    const sizes = b.type === 'box' ? b.s : b.type === 'cylinder' ? [b.r, b.h] : [b.r];
    const names = b.type === 'box' ? ['', '', ''] : b.type === 'cylinder' ? ['r ', 'h '] : ['r '];
    tr.appendChild(el('td', {}, sizes.map((v, i) => names[i] + mm(v) + ' \u00b1 ' + mm(sp.size[i])).join(', ')));
    tr.appendChild(el('td', {}, b.c.map((v, i) => mm(v) + ' \u00b1 ' + mm(sp.center[i])).join(', ')));
    tr.appendChild(el('td', {}, sp.angle_deg === undefined ? '-' : '\u00b1 ' + fmt(sp.angle_deg, 1) + '\u00b0'));
    t.appendChild(tr);
  }
})();

function select(k) {
  selected = k;
  for (const li of list.querySelectorAll('li.step')) li.classList.toggle('selected', Number(li.dataset.step) === k);
  drawCamera();
  draw3d();
  drawGraph();
  statusEl.dataset.selected = String(k);
}

// "#step=K" in the address selects step K (0-based) when the page opens.
const wanted = /step=(\d+)/.exec(location.hash);
select(wanted && Number(wanted[1]) < D.steps.length ? Number(wanted[1]) : -1);
if (!errors.length) {
  const s = { objects: drawn.outlines, edges: edgeCount, steps: list.querySelectorAll('li.step').length,
              actions: actionCount, points: three.points, samples: drawn.samples,
              pixels: camera.points, webgl: three.ok ? 'yes' : 'no', marked: drawn.marked,
              removed: svg.querySelectorAll('.node.removed').length,
              braced: svg.querySelectorAll('.node.braced').length,
              atRisk: svg.querySelectorAll('.node.at-risk').length,
              gone: svg.querySelectorAll('.node.gone').length };
  for (const k in s) statusEl.dataset[k] = String(s[k]);
  statusEl.textContent = 'drew ' + s.objects + ' objects, ' + s.edges + ' edges, ' + s.steps + ' steps, ' +
    s.actions + ' actions; camera view ' + s.pixels + ' pixels, ' + s.samples + ' sampled outlines; 3D view ' +
    (three.ok ? s.points + ' points' : 'unavailable (no WebGL)');
  statusEl.dataset.done = 'yes';
}
})();
)CAIRNJS";

std::string script() { return std::string(kViewScript) + kScript; }

}  // namespace

const char* const kSceneReportScript = [] {
  static const std::string text = script();
  return text.c_str();
}();

}  // namespace cairn::report
