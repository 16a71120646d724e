#include "view_script.h"

namespace cairn::report {

const char* const kViewScript = R"CAIRNJS(
'use strict';
// base64 -> Uint8Array.
function cairnDecode(text) {
  const bin = atob(text || '');
  const out = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; ++i) out[i] = bin.charCodeAt(i);
  return out;
}
// base64 of little-endian float32 -> Float32Array.
function cairnFloats(text) {
  const bytes = cairnDecode(text);
  return new Float32Array(bytes.buffer, 0, bytes.length / 4);
}
// The colour of the k-th object (golden-angle hues), as [r, g, b] in 0..255.
function cairnColour(k) {
  const h = (k * 137.508 + 20) % 360 / 360, s = 0.75, l = 0.55;
  const f = (n) => {
    const t = (n + h * 12) % 12;
    return Math.round(255 * (l - s * Math.min(l, 1 - l) * Math.max(-1, Math.min(t - 3, 9 - t, 1))));
  };
  return [f(0), f(8), f(4)];
}
function cairnCss(rgb, alpha) {
  return 'rgba(' + rgb[0] + ',' + rgb[1] + ',' + rgb[2] + ',' + (alpha === undefined ? 1 : alpha) + ')';
}
// v rotated by the unit quaternion q = [w, x, y, z].
function cairnRotate(q, v) {
  const [w, x, y, z] = q;
  const tx = 2 * (y * v[2] - z * v[1]), ty = 2 * (z * v[0] - x * v[2]), tz = 2 * (x * v[1] - y * v[0]);
  return [v[0] + w * tx + (y * tz - z * ty), v[1] + w * ty + (z * tx - x * tz),
          v[2] + w * tz + (x * ty - y * tx)];
}
function cairnAdd(a, b, s) { return [a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2]]; }
// Two unit vectors perpendicular to the unit vector a and to each other.
function cairnBasis(a) {
  const t = Math.abs(a[0]) < 0.9 ? [1, 0, 0] : [0, 1, 0];
  let u = [a[1] * t[2] - a[2] * t[1], a[2] * t[0] - a[0] * t[2], a[0] * t[1] - a[1] * t[0]];
  const n = Math.hypot(u[0], u[1], u[2]);
  u = [u[0] / n, u[1] / n, u[2] / n];
  const v = [a[1] * u[2] - a[2] * u[1], a[2] * u[0] - a[0] * u[2], a[0] * u[1] - a[1] * u[0]];
  return [u, v];
}
// The wireframe of a primitive (see primitive_json.h) as line segments [[p, q], ...] in frame C.
function cairnSegments(prim) {
  const segs = [];
  const circle = (c, u, v, r, n) => {
    for (let i = 0; i < n; ++i) {
      const a0 = 2 * Math.PI * i / n, a1 = 2 * Math.PI * (i + 1) / n;
      segs.push([cairnAdd(cairnAdd(c, u, r * Math.cos(a0)), v, r * Math.sin(a0)),
                 cairnAdd(cairnAdd(c, u, r * Math.cos(a1)), v, r * Math.sin(a1))]);
    }
  };
  if (prim.type === 'box') {
    const corner = (i) => cairnAdd(prim.c, cairnRotate(prim.q, [
      (i & 1 ? 0.5 : -0.5) * prim.s[0], (i & 2 ? 0.5 : -0.5) * prim.s[1], (i & 4 ? 0.5 : -0.5) * prim.s[2]]), 1);
    for (let i = 0; i < 8; ++i) {
      for (const bit of [1, 2, 4]) if (!(i & bit)) segs.push([corner(i), corner(i | bit)]);
    }
  } else if (prim.type === 'cylinder') {
    const [u, v] = cairnBasis(prim.axis);
    const top = cairnAdd(prim.c, prim.axis, prim.h / 2), bottom = cairnAdd(prim.c, prim.axis, -prim.h / 2);
    circle(top, u, v, prim.r, 24);
    circle(bottom, u, v, prim.r, 24);
    for (let i = 0; i < 4; ++i) {
      const a = Math.PI * i / 2, d = cairnAdd(cairnAdd([0, 0, 0], u, prim.r * Math.cos(a)), v, prim.r * Math.sin(a));
      segs.push([cairnAdd(top, d, 1), cairnAdd(bottom, d, 1)]);
    }
  } else {
    circle(prim.c, [1, 0, 0], [0, 1, 0], prim.r, 24);
    circle(prim.c, [0, 1, 0], [0, 0, 1], prim.r, 24);
    circle(prim.c, [1, 0, 0], [0, 0, 1], prim.r, 24);
  }
  return segs;
}
// The camera view of `camera` (report data: intrinsics, objects, base64 object codes and grey)
// on `canvas`: the pixels coloured by object (colourOf(id) -> [r, g, b]), the rest grey. Returns
// an object with project(p) -> [u, v] or null, and draw(ctx) that repaints the pixels.
function cairnCameraView(canvas, camera, colourOf) {
  canvas.width = camera.width;
  canvas.height = camera.height;
  const codes = cairnDecode(camera.object), grey = cairnDecode(camera.grey);
  const base = document.createElement('canvas');
  base.width = camera.width;
  base.height = camera.height;
  const bctx = base.getContext('2d');
  const img = bctx.createImageData(camera.width, camera.height);
  const palette = camera.objects.map((id) => colourOf(id));
  for (let i = 0; i < codes.length; ++i) {
    const c = codes[i], g = grey[i];
    let r = 250, gg = 250, b = 250;
    if (c === 1) {
      r = gg = b = 90 + 0.55 * g;
    } else if (c >= 2) {
      const col = palette[c - 2] || [200, 200, 200], k = 0.55 + 0.45 * g / 255;
      r = col[0] * k; gg = col[1] * k; b = col[2] * k;
    }
    img.data[4 * i] = r; img.data[4 * i + 1] = gg; img.data[4 * i + 2] = b; img.data[4 * i + 3] = 255;
  }
  bctx.putImageData(img, 0, 0);
  return {
    project(p) {
      if (!(p[2] > 1e-3)) return null;
      return [camera.fx * p[0] / p[2] + camera.cx, camera.fy * p[1] / p[2] + camera.cy];
    },
    draw(ctx) { ctx.drawImage(base, 0, 0); },
  };
}
// Strokes the wireframe `segs` through `project` on ctx; returns the number of segments drawn.
function cairnStroke(ctx, project, segs) {
  let n = 0;
  ctx.beginPath();
  for (const [p, q] of segs) {
    const a = project(p), b = project(q);
    if (!a || !b) continue;
    ctx.moveTo(a[0], a[1]);
    ctx.lineTo(b[0], b[1]);
    ++n;
  }
  ctx.stroke();
  return n;
}
)CAIRNJS";

}  // namespace cairn::report
