/* MAARCO run viewer: a small hand-written WebGL 1 renderer, no library, no network.
 *
 * DATA FORMAT, version 2 (written by runtime/cli/src/output/report/view.rs). One JSON script element
 * per run, placed where its view should appear: script type="application/json"
 * class="rv-data". This file is inlined into the page, so it must never contain the closing
 * script tag (the data escapes every "<" as \u003c). World frame O, metres, seconds, z = k_O up.
 * {
 *   "version": 2,
 *   "name": "roll_buoyancy",              run name
 *   "title": "5.4.1 roll from buoyancy",  optional caption
 *   "t": [n],                             n >= 1 times, non-decreasing
 *   "pos": [n][3], "quat": [n][4],        the chassis frame R per frame: its origin in O and
 *                                         (w, x, y, z) rotating R components to O components
 *   "bodies": [{ "name": "R",
 *                "shape": "ellipsoid" | "cylinder",
 *                "size": ellipsoid: [sx, sy, sz] semi-axes along body x, y, z;
 *                        cylinder:  [radius, length],
 *                "axis": 0 | 1 | 2,      cylinder long axis, body components (ellipsoid: unused)
 *                "role": "chassis" | "link" | "drive" | other }],
 *   "points": ["px", "py"],               particles (drawn as markers through the hull)
 *   "layout": { "pos":    [m][nbodies][3], body centre, R components
 *               "quat":   [m][nbodies][4], rotating body components to R components
 *               "points": [m][npoints][3] }, particle, R components;
 *                                         m = 1 (the same in every frame) or m = n
 *   "flow": [n][3] or null,               flow velocity vF in O [m/s]; null when zero throughout
 *   "max_turn": 1.08,                     optional: largest turn between two frames [rad]
 *   "figures": [{ "id": "fig-...",        optional: an img of the page showing a figure of
 *                 "width": 1200, "height": 900,   the run, its size in its own pixels, and
 *                 "axes": [[x0, x1, y0, y1, t0, t1]] }]  each time axis: t0 at x0, t1 at x1,
 *                                         plot area from y0 (top) to y1; the view draws its
 *                                         time there and a click there seeks
 * }
 * World pose of a body: p = pos + Rot(quat) layout.pos, attitude quat (x) layout.quat. The
 * frame and the layout are interpolated separately (positions linearly, attitudes by slerp
 * along the shorter arc), so the bodies stay on the chassis between frames however fast it
 * turns; two consecutive attitudes must differ by less than half a turn.
 *
 * URL query ?selftest: measure every view through its own controls, take a picture of each
 * at its first and last time, and write a JSON verdict into a JSON script element with id
 * "rv-selftest" (read and judged by `cargo xtask browser-test`, xtask/src/browser.rs).
 */
(function () {
  'use strict';

  const VERSION = 2;
  const QUERY = new URLSearchParams(location.search);
  const problems = []; // errors and failed loads, for the self-test verdict
  addEventListener('error', (e) => {
    if (e.target && e.target !== window) problems.push('failed to load ' + (e.target.src || e.target.href));
    else problems.push('error: ' + e.message + ' at ' + e.filename + ':' + e.lineno);
  }, true);
  addEventListener('unhandledrejection', (e) => problems.push('unhandled rejection: ' + e.reason));

  // ---- small math: 4x4 column-major matrices, quaternions (w, x, y, z) ----
  const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
  const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
  const norm = (a) => { const l = Math.hypot(a[0], a[1], a[2]) || 1; return [a[0] / l, a[1] / l, a[2] / l]; };
  function mul(a, b) {
    const o = new Float32Array(16);
    for (let c = 0; c < 4; c++) for (let r = 0; r < 4; r++) {
      let s = 0;
      for (let k = 0; k < 4; k++) s += a[k * 4 + r] * b[c * 4 + k];
      o[c * 4 + r] = s;
    }
    return o;
  }
  function perspective(fovy, aspect, near, far) {
    const f = 1 / Math.tan(fovy / 2), o = new Float32Array(16);
    o[0] = f / aspect; o[5] = f; o[10] = (far + near) / (near - far); o[11] = -1;
    o[14] = 2 * far * near / (near - far);
    return o;
  }
  // Camera basis too: the background and the 2-D overlay need it.
  function lookAt(eye, target) {
    const f = norm(sub(target, eye)), s = norm(cross(f, [0, 0, 1])), u = cross(s, f);
    const o = new Float32Array(16);
    o[0] = s[0]; o[4] = s[1]; o[8] = s[2]; o[1] = u[0]; o[5] = u[1]; o[9] = u[2];
    o[2] = -f[0]; o[6] = -f[1]; o[10] = -f[2]; o[15] = 1;
    o[12] = -dot(s, eye); o[13] = -dot(u, eye); o[14] = dot(f, eye);
    return { m: o, f, s, u };
  }
  function quatCols(q) { // columns of the rotation matrix
    const [w, x, y, z] = q;
    return [[1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y)],
      [2 * (x * y - w * z), 1 - 2 * (x * x + z * z), 2 * (y * z + w * x)],
      [2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)]];
  }
  const qmul = (a, b) => [a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
    a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
    a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
    a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]];
  function rotate(q, v) {
    const c = quatCols(q);
    return [0, 1, 2].map((k) => c[0][k] * v[0] + c[1][k] * v[1] + c[2][k] * v[2]);
  }
  const lerp3 = (a, b, s) => [0, 1, 2].map((k) => a[k] + s * (b[k] - a[k]));
  function slerp(a, b, s) {
    let d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
    const sg = d < 0 ? -1 : 1; // q and -q are one attitude: take the shorter arc
    d = Math.abs(d);
    let ka = 1 - s, kb = s;
    if (d < 0.9995) {
      const th = Math.acos(d), sn = Math.sin(th);
      ka = Math.sin((1 - s) * th) / sn; kb = Math.sin(s * th) / sn;
    }
    const q = [0, 1, 2, 3].map((i) => ka * a[i] + sg * kb * b[i]);
    const l = Math.hypot(q[0], q[1], q[2], q[3]);
    return q.map((v) => v / l);
  }
  // Model matrix (and normal matrix) of a unit shape: scale s along the unit shape's axes,
  // which map to body axes axis, axis+1, axis+2 (a cyclic, proper permutation).
  function modelOf(p, q, axis, s) {
    const R = quatCols(q), m = new Float32Array(16), n = new Float32Array(9);
    for (let j = 0; j < 3; j++) {
      const col = R[(axis + j) % 3];
      for (let r = 0; r < 3; r++) { m[j * 4 + r] = col[r] * s[j]; n[j * 3 + r] = col[r] / s[j]; }
    }
    m[12] = p[0]; m[13] = p[1]; m[14] = p[2]; m[15] = 1;
    return { m, n };
  }
  function project(vp, p, w, h) {
    const x = vp[0] * p[0] + vp[4] * p[1] + vp[8] * p[2] + vp[12];
    const y = vp[1] * p[0] + vp[5] * p[1] + vp[9] * p[2] + vp[13];
    const ww = vp[3] * p[0] + vp[7] * p[1] + vp[11] * p[2] + vp[15];
    return ww <= 0 ? null : [(x / ww + 1) * w / 2, (1 - y / ww) * h / 2];
  }

  // ---- data: check shapes, flatten into typed arrays ----
  function readRun(raw) {
    const where = 'run "' + (raw && raw.name) + '": ';
    const fail = (m) => { throw new Error(where + m); };
    if (!raw || raw.version !== VERSION) fail('version must be ' + VERSION + ', found ' + (raw && raw.version));
    if (typeof raw.name !== 'string' || !raw.name) fail('"name" must be a non-empty string');
    const t = raw.t, n = Array.isArray(t) ? t.length : 0;
    if (n < 1) fail('"t" must be a list of at least one time');
    for (let i = 0; i < n; i++) {
      if (!Number.isFinite(t[i]) || (i && t[i] < t[i - 1])) fail('t[' + i + '] is not finite or decreases');
    }
    const bodies = raw.bodies, points = raw.points || [];
    if (!Array.isArray(bodies) || !bodies.length) fail('"bodies" must list at least one body');
    bodies.forEach((b, i) => {
      const want = b.shape === 'ellipsoid' ? 3 : b.shape === 'cylinder' ? 2 : 0;
      if (!want) fail('bodies[' + i + '].shape must be "ellipsoid" or "cylinder"');
      if (!Array.isArray(b.size) || b.size.length !== want || !b.size.every((v) => v > 0)) {
        fail('bodies[' + i + '].size must be ' + want + ' positive numbers');
      }
      if (b.shape === 'cylinder' && ![0, 1, 2].includes(b.axis)) fail('bodies[' + i + '].axis must be 0, 1 or 2');
    });
    if (!Array.isArray(points) || !points.every((p) => typeof p === 'string')) fail('"points" must list names');
    // frames x count x width numbers; count null: each frame is one vector.
    const grab = (arr, key, frames, count, width) => {
      if (!Array.isArray(arr) || arr.length !== frames) fail('"' + key + '" must have ' + frames + ' frames');
      const per = count == null ? 1 : count, out = new Float64Array(frames * per * width);
      arr.forEach((fr, i) => {
        if (count != null && (!Array.isArray(fr) || fr.length !== count)) fail(key + '[' + i + '] must have ' + count + ' entries');
        (count == null ? [fr] : fr).forEach((v, j) => {
          if (!Array.isArray(v) || v.length !== width || !v.every(Number.isFinite)) {
            fail(key + '[' + i + ']' + (count == null ? '' : '[' + j + ']') + ' must be ' + width + ' finite numbers');
          }
          out.set(v, (i * per + j) * width);
        });
      });
      return out;
    };
    const lay = raw.layout || fail('"layout" is missing');
    const m = Array.isArray(lay.pos) ? lay.pos.length : 0;
    if (m !== 1 && m !== n) fail('"layout" must have 1 or ' + n + ' frames, found ' + m);
    const figures = raw.figures || [];
    figures.forEach((f, i) => {
      if (typeof f.id !== 'string' || !(f.width > 0) || !(f.height > 0) || !Array.isArray(f.axes) ||
        !f.axes.every((a) => Array.isArray(a) && a.length === 6 && a.every(Number.isFinite))) {
        fail('figures[' + i + '] must have an id, a size and axes of 6 numbers');
      }
    });
    const run = {
      name: raw.name, title: raw.title || '', t: Float64Array.from(t), n, bodies, points, m,
      pos: grab(raw.pos, 'pos', n, null, 3),
      quat: grab(raw.quat, 'quat', n, null, 4),
      lpos: grab(lay.pos, 'layout.pos', m, bodies.length, 3),
      lquat: grab(lay.quat, 'layout.quat', m, bodies.length, 4),
      lpts: grab(lay.points || [], 'layout.points', points.length ? m : 0, points.length, 3),
      flow: raw.flow == null ? null : grab(raw.flow, 'flow', n, null, 3),
      maxTurn: Number.isFinite(raw.max_turn) ? raw.max_turn : 0,
      figures,
    };
    for (const [key, q] of [['quat', run.quat], ['layout.quat', run.lquat]]) {
      for (let i = 0; i < q.length; i += 4) {
        const l = Math.hypot(q[i], q[i + 1], q[i + 2], q[i + 3]);
        if (l < 0.5 || l > 1.5) fail(key + ' has a quaternion that is not a unit one (entry ' + i / 4 + ')');
      }
    }
    return run;
  }

  // ---- one WebGL context for all views (browsers cap live contexts near 16; a batch
  // report can have more runs): each view is drawn there and copied to its own 2-D canvas ----
  const VS = 'attribute vec3 aPos; attribute vec3 aNrm; uniform mat4 uVP, uM; uniform mat3 uN;' +
    'varying vec3 vN, vL; void main() { vL = aPos; vN = uN * aNrm; gl_Position = uVP * uM * vec4(aPos, 1.0); }';
  const FS = 'precision mediump float; uniform vec3 uC, uC2, uLight; uniform int uMode; varying vec3 vN, vL;' +
    'void main() { if (uMode == 1) { gl_FragColor = vec4(uC, 1.0); return; }' +
    ' vec3 c = uC;' +
    // Drives: a two-start helix on the side surface, so they read as screws, not tubes.
    ' if (uMode == 2 && abs(vL.x) < 0.499 && fract(vL.x * 6.0 + atan(vL.z, vL.y) / 3.14159) < 0.3) c = uC2;' +
    // Chassis: the nose cap (+x) coloured, so the heading and pitch are plain.
    ' if (uMode == 3 && vL.x > 0.6) c = uC2;' +
    ' vec3 n = normalize(vN); float d = max(dot(n, uLight), 0.0);' +
    ' gl_FragColor = vec4(c * (0.28 + 0.17 * n.z + 0.62 * d), 1.0); }';
  // Background: the view direction's elevation gives water above and below the horizon.
  const BG_VS = 'attribute vec2 aXY; varying vec2 vXY; void main() { vXY = aXY; gl_Position = vec4(aXY, 0.999, 1.0); }';
  const BG_FS = 'precision mediump float; uniform vec3 uF, uS, uU; varying vec2 vXY;' +
    'void main() { vec3 d = normalize(uF + vXY.x * uS + vXY.y * uU);' +
    ' vec3 up = mix(vec3(0.80, 0.88, 0.94), vec3(0.62, 0.76, 0.88), clamp(d.z * 2.0, 0.0, 1.0));' +
    ' vec3 dn = mix(vec3(0.66, 0.71, 0.74), vec3(0.48, 0.54, 0.58), clamp(-d.z * 2.0, 0.0, 1.0));' +
    ' gl_FragColor = vec4(d.z > 0.0 ? up : dn, 1.0); }';

  const COLOR = {
    chassis: [0.95, 0.78, 0.25], nose: [0.85, 0.30, 0.18], link: [0.42, 0.45, 0.50],
    drive: [0.10, 0.58, 0.62], stripe: [0.04, 0.22, 0.26], other: [0.6, 0.6, 0.6],
    point: [0.85, 0.12, 0.35], path: [0.10, 0.14, 0.30], future: [0.45, 0.52, 0.62],
    grid: [0.40, 0.46, 0.50], shadow: [0.30, 0.35, 0.38], flow: [0.55, 0.20, 0.75],
    axes: [[0.85, 0.15, 0.15], [0.10, 0.60, 0.15], [0.15, 0.30, 0.90]],
  };
  const AXIS_CSS = ['#c22', '#182', '#24c'];
  const LIGHT = norm([0.35, -0.5, 0.8]);

  let G = null; // { gl, canvas, prog, bg, unit shapes }
  function glInit() {
    if (G) return G;
    const canvas = document.createElement('canvas');
    const gl = canvas.getContext('webgl', { antialias: true, alpha: false });
    if (!gl) throw new Error('WebGL is not available in this browser');
    const compile = (vs, fs) => {
      const p = gl.createProgram();
      for (const [type, src] of [[gl.VERTEX_SHADER, vs], [gl.FRAGMENT_SHADER, fs]]) {
        const s = gl.createShader(type);
        gl.shaderSource(s, src); gl.compileShader(s);
        if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) throw new Error('shader: ' + gl.getShaderInfoLog(s));
        gl.attachShader(p, s);
      }
      gl.linkProgram(p);
      if (!gl.getProgramParameter(p, gl.LINK_STATUS)) throw new Error('link: ' + gl.getProgramInfoLog(p));
      const loc = { p };
      for (const k of ['uVP', 'uM', 'uN', 'uC', 'uC2', 'uLight', 'uMode', 'uF', 'uS', 'uU']) loc[k] = gl.getUniformLocation(p, k);
      for (const k of ['aPos', 'aNrm', 'aXY']) loc[k] = gl.getAttribLocation(p, k);
      return loc;
    };
    G = { gl, canvas, prog: compile(VS, FS), bg: compile(BG_VS, BG_FS) };
    G.sphere = mesh(sphereGeom(24, 16));
    G.cylinder = mesh(cylinderGeom(28));
    G.cone = mesh(coneGeom(20));
    G.quad = buffer(new Float32Array([-1, -1, 3, -1, -1, 3]));
    return G;
  }
  function buffer(data) {
    const b = G.gl.createBuffer();
    G.gl.bindBuffer(G.gl.ARRAY_BUFFER, b);
    G.gl.bufferData(G.gl.ARRAY_BUFFER, data, G.gl.STATIC_DRAW);
    return b;
  }
  // Triangles, non-indexed, interleaved position + normal.
  function mesh(tris) { return { buf: buffer(new Float32Array(tris)), count: tris.length / 6 }; }
  function sphereGeom(nu, nv) {
    const v = [], P = (i, j) => {
      const th = Math.PI * j / nv, ph = 2 * Math.PI * i / nu;
      const p = [Math.cos(th), Math.sin(th) * Math.cos(ph), Math.sin(th) * Math.sin(ph)];
      return [...p, ...p];
    };
    for (let j = 0; j < nv; j++) for (let i = 0; i < nu; i++) {
      v.push(...P(i, j), ...P(i, j + 1), ...P(i + 1, j + 1), ...P(i, j), ...P(i + 1, j + 1), ...P(i + 1, j));
    }
    return v;
  }
  function cylinderGeom(nu) { // radius 1, x from -0.5 to 0.5
    const v = [];
    for (let i = 0; i < nu; i++) {
      const a0 = 2 * Math.PI * i / nu, a1 = 2 * Math.PI * (i + 1) / nu;
      const c0 = Math.cos(a0), s0 = Math.sin(a0), c1 = Math.cos(a1), s1 = Math.sin(a1);
      v.push(-0.5, c0, s0, 0, c0, s0, 0.5, c0, s0, 0, c0, s0, 0.5, c1, s1, 0, c1, s1,
        -0.5, c0, s0, 0, c0, s0, 0.5, c1, s1, 0, c1, s1, -0.5, c1, s1, 0, c1, s1);
      for (const x of [-0.5, 0.5]) v.push(x, 0, 0, 2 * x, 0, 0, x, c0, s0, 2 * x, 0, 0, x, c1, s1, 2 * x, 0, 0);
    }
    return v;
  }
  function coneGeom(nu) { // base radius 1 at x = 0, apex at x = 1
    const v = [], k = Math.SQRT1_2;
    for (let i = 0; i < nu; i++) {
      const a0 = 2 * Math.PI * i / nu, a1 = 2 * Math.PI * (i + 1) / nu;
      const c0 = Math.cos(a0), s0 = Math.sin(a0), c1 = Math.cos(a1), s1 = Math.sin(a1);
      v.push(0, c0, s0, k, k * c0, k * s0, 1, 0, 0, k, k * (c0 + c1) / 2, k * (s0 + s1) / 2, 0, c1, s1, k, k * c1, k * s1);
      v.push(0, 0, 0, -1, 0, 0, 0, c1, s1, -1, 0, 0, 0, c0, s0, -1, 0, 0);
    }
    return v;
  }

  // ---- one view ----
  const views = [];
  const SPEEDS = [0.1, 0.25, 0.5, 1, 2, 5];

  function el(tag, cls, parent, text) {
    const e = document.createElement(tag);
    if (cls) e.className = cls;
    if (text != null) e.textContent = text;
    if (parent) parent.appendChild(e);
    return e;
  }

  class View {
    constructor(script, index) {
      let raw;
      try { raw = JSON.parse(script.textContent); } catch (e) { throw new Error('view ' + index + ': data is not JSON: ' + e.message); }
      this.run = readRun(raw);
      this.root = el('div', 'rv');
      script.parentNode.insertBefore(this.root, script);
      this.stage = el('div', 'rv-stage', this.root);
      this.canvas = el('canvas', 'rv-canvas', this.stage);
      this.root.dataset.run = this.run.name;
      this.frames = 0;
      this.time = this.run.t[0];
      this.playing = false;
      this.speed = 1;
      this.buildControls();
      this.buildScene();
      this.resetCamera();
      this.bindMouse();
      new ResizeObserver(() => this.resize()).observe(this.stage);
      this.resize();
    }

    buildControls() {
      const bar = el('div', 'rv-bar', this.root), r = this.run;
      this.playBtn = el('button', 'rv-play', bar, 'Play');
      this.playBtn.type = 'button';
      this.playBtn.onclick = () => this.setPlaying(!this.playing);
      const lab = el('label', 'rv-speed', bar, 'speed ');
      this.speedSel = el('select', '', lab);
      for (const s of SPEEDS) el('option', '', this.speedSel, s + '\u00d7').value = s;
      this.speedSel.value = '1';
      this.speedSel.onchange = () => { this.speed = +this.speedSel.value; };
      this.slider = el('input', 'rv-slider', bar);
      Object.assign(this.slider, { type: 'range', min: r.t[0], max: r.t[r.n - 1], step: 'any', value: r.t[0] });
      this.slider.setAttribute('aria-label', 'time [s]');
      this.slider.oninput = () => { this.setPlaying(false); this.seek(+this.slider.value); };
      this.readout = el('span', 'rv-time', bar);
      const fl = el('label', 'rv-follow', bar);
      this.follow = el('input', '', fl);
      this.follow.type = 'checkbox'; this.follow.checked = true;
      fl.appendChild(document.createTextNode(' follow'));
      this.follow.onchange = () => { this.resetCamera(); this.dirty(); };
      const reset = el('button', 'rv-reset', bar, 'Reset view');
      reset.type = 'button';
      reset.onclick = () => { this.resetCamera(); this.dirty(); };
      this.bindFigures();
    }

    // The run's time axes in its figures (img elements of the page): a cursor line at the
    // view's time on each, and a click on one seeks there.
    bindFigures() {
      this.cursors = [];
      for (const f of this.run.figures) {
        const img = document.getElementById(f.id);
        if (!img) { // the view works without it; the page is still wrong
          const m = 'run "' + this.run.name + '": no figure element #' + f.id;
          problems.push(m); console.error(m);
          continue;
        }
        const wrap = document.createElement('span');
        wrap.className = 'rv-figwrap';
        img.parentNode.insertBefore(wrap, img);
        wrap.appendChild(img);
        const pct = (v, of) => (100 * v / of) + '%';
        for (const [x0, x1, y0, y1, t0, t1] of f.axes) {
          const c = el('div', 'rv-cursor', wrap);
          c.style.top = pct(y0, f.height); c.style.height = pct(y1 - y0, f.height);
          this.cursors.push({ c, f, x0, x1, y0, y1, t0, t1 });
        }
        img.classList.add('rv-seekable');
        img.addEventListener('click', (e) => {
          const b = img.getBoundingClientRect();
          const x = (e.clientX - b.left) / b.width * f.width, y = (e.clientY - b.top) / b.height * f.height;
          const a = f.axes.find(([x0, x1, y0, y1]) => y >= y0 && y <= y1 && x >= x0 - 8 && x <= x1 + 8);
          if (!a) return;
          const [x0, x1, , , t0, t1] = a;
          this.setPlaying(false);
          this.seek(t0 + Math.min(1, Math.max(0, (x - x0) / (x1 - x0))) * (t1 - t0));
        });
      }
      this.moveCursors();
    }

    moveCursors() {
      for (const k of this.cursors) {
        const u = k.t1 > k.t0 ? Math.min(1, Math.max(0, (this.time - k.t0) / (k.t1 - k.t0))) : 0;
        k.px = k.x0 + u * (k.x1 - k.x0); // figure pixels, for the self-test
        k.c.style.left = (100 * k.px / k.f.width) + '%';
      }
    }

    // World-fixed geometry: path, grid below everything the run reaches, axes at the origin.
    buildScene() {
      const r = this.run, nb = r.bodies.length, gl = glInit().gl;
      const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
      let reach = 0; // largest distance of a body's surface from the chassis centre
      for (let i = 0; i < r.n; i++) for (let b = 0; b < nb; b++) {
        const p = this.pose(b, i, 0).p, c = this.frameVec(r.pos, i, 0);
        const ext = Math.max(...r.bodies[b].size) * (r.bodies[b].shape === 'cylinder' ? 0.5 : 1);
        for (let k = 0; k < 3; k++) { lo[k] = Math.min(lo[k], p[k] - ext); hi[k] = Math.max(hi[k], p[k] + ext); }
        reach = Math.max(reach, Math.hypot(...sub(p, c)) + ext);
      }
      this.reach = reach;
      // Markers a fifth of the hull's smallest semi-axis (a tenth of the reach without a hull).
      const hull = r.bodies.find((b) => b.role === 'chassis' && b.shape === 'ellipsoid');
      this.pointRadius = hull ? 0.2 * Math.min(...hull.size) : 0.1 * reach;
      this.lo = lo; this.hi = hi;
      const path = new Float32Array(r.n * 6);
      for (let i = 0; i < r.n; i++) {
        for (let k = 0; k < 3; k++) path[i * 6 + k] = r.pos[i * 3 + k];
      }
      this.pathBuf = buffer(path);
      this.dynBuf = gl.createBuffer(); // the current path segment and the drop line
      // Grid: a round spacing near the rover's size, at most ~50 lines across the larger side.
      const zg = lo[2] - 0.25 * reach, margin = Math.max(3 * reach, 0.15 * Math.max(hi[0] - lo[0], hi[1] - lo[1]));
      const gx0 = lo[0] - margin, gx1 = hi[0] + margin, gy0 = lo[1] - margin, gy1 = hi[1] + margin;
      const span = Math.max(gx1 - gx0, gy1 - gy0);
      const step = [0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1, 2, 5, 10, 20, 50, 100, 200, 500]
        .find((m) => m >= 0.5 * reach && span / m <= 50) || 1000;
      // One segment per cell edge: a long line that passes behind the camera is dropped whole
      // by some rasterisers (SwiftShader).
      const g = [], i0 = Math.ceil(gx0 / step), i1 = Math.floor(gx1 / step);
      const j0 = Math.ceil(gy0 / step), j1 = Math.floor(gy1 / step);
      for (let i = i0; i <= i1; i++) for (let j = j0; j <= j1; j++) {
        const x = i * step, y = j * step;
        if (j < j1) g.push(x, y, zg, 0, 0, 1, x, y + step, zg, 0, 0, 1);
        if (i < i1) g.push(x, y, zg, 0, 0, 1, x + step, y, zg, 0, 0, 1);
      }
      this.grid = { buf: buffer(new Float32Array(g)), count: g.length / 6, z: zg, step };
      const L = 1.5 * reach;
      this.axesBuf = buffer(new Float32Array([0, 0, 0, 0, 0, 1, L, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 1, 0, L, 0, 0, 0, 1,
        0, 0, 0, 0, 0, 1, 0, 0, L, 0, 0, 1]));
      this.axisLen = L;
      let fmax = 0;
      if (r.flow) for (let i = 0; i < r.n; i++) fmax = Math.max(fmax, Math.hypot(r.flow[i * 3], r.flow[i * 3 + 1], r.flow[i * 3 + 2]));
      this.flowMax = fmax;
    }

    resetCamera() {
      if (this.follow.checked) {
        this.cam = { az: -2.2, el: 0.3, dist: 3.0 * this.reach };
      } else {
        const size = Math.max(this.hi[0] - this.lo[0], this.hi[1] - this.lo[1], this.hi[2] - this.lo[2]);
        this.cam = { az: -2.2, el: 0.5, dist: 1.6 * size + 3 * this.reach };
      }
      this.center = this.follow.checked ? null : [0, 1, 2].map((k) => (this.lo[k] + this.hi[k]) / 2);
    }

    bindMouse() {
      const c = this.canvas;
      let last = null;
      c.onpointerdown = (e) => { last = [e.clientX, e.clientY]; capture(c, e); };
      c.onpointerup = () => { last = null; };
      c.onpointermove = (e) => {
        if (!last) return;
        this.cam.az -= (e.clientX - last[0]) * 0.01;
        this.cam.el = Math.max(-1.5, Math.min(1.5, this.cam.el + (e.clientY - last[1]) * 0.01));
        last = [e.clientX, e.clientY];
        this.dirty();
      };
      c.addEventListener('wheel', (e) => {
        e.preventDefault(); // zoom the view, not scroll the page
        this.cam.dist *= Math.exp(Math.max(-1, Math.min(1, e.deltaY * 0.0015)));
        this.dirty();
      }, { passive: false });
      c.ondblclick = () => { this.resetCamera(); this.dirty(); };
    }

    resize() {
      const dpr = Math.min(2, window.devicePixelRatio || 1), b = this.stage.getBoundingClientRect();
      this.w = Math.max(1, Math.round(b.width * dpr));
      this.h = Math.max(1, Math.round(b.height * dpr));
      this.dpr = dpr;
      this.canvas.width = this.w; this.canvas.height = this.h;
      this.draw();
    }

    setPlaying(p) {
      const r = this.run;
      if (p && this.time >= r.t[r.n - 1]) this.time = r.t[0];
      this.playing = p && r.n > 1;
      this.playBtn.textContent = this.playing ? 'Pause' : 'Play';
      if (this.playing) schedule();
    }

    seek(t) {
      this.time = Math.min(this.run.t[this.run.n - 1], Math.max(this.run.t[0], t));
      this.moveCursors();
      this.dirty();
    }
    advance(dt) {
      const end = this.run.t[this.run.n - 1];
      this.seek(this.time + dt * this.speed);
      if (this.time >= end) this.setPlaying(false);
    }
    dirty() { this.stale = true; schedule(); }

    // Frame index i and fraction s with t[i] <= time < t[i+1].
    frameAt(time) {
      const t = this.run.t;
      let lo = 0, hi = t.length - 1;
      if (time >= t[hi]) return [hi, 0];
      while (hi - lo > 1) { const m = (lo + hi) >> 1; if (t[m] <= time) lo = m; else hi = m; }
      return [lo, t[hi] > t[lo] ? (time - t[lo]) / (t[hi] - t[lo]) : 0];
    }
    // Frame i + s of per-frame vectors (width 3 or 4); attitudes slerped.
    frameVec(arr, i, s) {
      const n = this.run.n, j = i + 1 < n ? i + 1 : i;
      return lerp3(arr.subarray(i * 3, i * 3 + 3), arr.subarray(j * 3, j * 3 + 3), s);
    }
    frameQuat(arr, i, s) {
      const n = this.run.n, j = i + 1 < n ? i + 1 : i;
      return slerp(Array.from(arr.subarray(i * 4, i * 4 + 4)), Array.from(arr.subarray(j * 4, j * 4 + 4)), s);
    }
    // Entry k of `count` per layout frame (one layout frame: the same throughout).
    layoutVec(arr, k, count, i, s) {
      const r = this.run, a = r.m === 1 ? 0 : i, b = r.m === 1 || i + 1 >= r.n ? a : i + 1;
      return lerp3(arr.subarray((a * count + k) * 3, (a * count + k) * 3 + 3), arr.subarray((b * count + k) * 3, (b * count + k) * 3 + 3), s);
    }
    chassisPose(i, s) { return { p: this.frameVec(this.run.pos, i, s), q: this.frameQuat(this.run.quat, i, s) }; }
    // World pose of body b: the chassis frame's pose composed with the body's layout.
    pose(b, i, s, c) {
      const r = this.run, nb = r.bodies.length, f = c || this.chassisPose(i, s);
      const a = r.m === 1 ? 0 : i, e = r.m === 1 || i + 1 >= r.n ? a : i + 1;
      const lq = slerp(Array.from(r.lquat.subarray((a * nb + b) * 4, (a * nb + b) * 4 + 4)),
        Array.from(r.lquat.subarray((e * nb + b) * 4, (e * nb + b) * 4 + 4)), s);
      const lp = this.layoutVec(r.lpos, b, nb, i, s);
      const d = rotate(f.q, lp);
      return { p: [f.p[0] + d[0], f.p[1] + d[1], f.p[2] + d[2]], q: qmul(f.q, lq) };
    }
    point(k, i, s, c) {
      const f = c || this.chassisPose(i, s), lp = this.layoutVec(this.run.lpts, k, this.run.points.length, i, s);
      const d = rotate(f.q, lp);
      return [f.p[0] + d[0], f.p[1] + d[1], f.p[2] + d[2]];
    }

    camera(target) {
      const c = this.cam, tg = this.center || target;
      const eye = [tg[0] + c.dist * Math.cos(c.el) * Math.cos(c.az), tg[1] + c.dist * Math.cos(c.el) * Math.sin(c.az),
        tg[2] + c.dist * Math.sin(c.el)];
      const la = lookAt(eye, tg), fovy = 0.7, aspect = this.w / this.h;
      const span = Math.max(this.hi[0] - this.lo[0], this.hi[1] - this.lo[1], this.hi[2] - this.lo[2]);
      la.vp = mul(perspective(fovy, aspect, c.dist * 0.02, c.dist * 4 + 4 * span), la.m);
      la.tanY = Math.tan(fovy / 2); la.tanX = la.tanY * aspect;
      return la;
    }

    // Draws into the shared context. mode: "full", "nobodies" (self-test reference) or "mask".
    render(mode) {
      const { gl, prog: P } = glInit(), r = this.run, nb = r.bodies.length;
      const [i, s] = this.frameAt(this.time);
      const frame = this.chassisPose(i, s), poses = r.bodies.map((_, b) => this.pose(b, i, s, frame));
      const cen = frame.p, cam = this.camera(cen);
      this.lastCam = cam; this.lastFrame = frame;
      if (G.canvas.width < this.w || G.canvas.height < this.h) {
        G.canvas.width = Math.max(G.canvas.width, this.w); G.canvas.height = Math.max(G.canvas.height, this.h);
      }
      gl.viewport(0, 0, this.w, this.h);
      gl.clearColor(0, 0, 0, 1);
      gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
      if (mode !== 'mask') { // background
        gl.disable(gl.DEPTH_TEST);
        gl.useProgram(G.bg.p);
        gl.uniform3fv(G.bg.uF, cam.f);
        gl.uniform3fv(G.bg.uS, cam.s.map((v) => v * cam.tanX));
        gl.uniform3fv(G.bg.uU, cam.u.map((v) => v * cam.tanY));
        gl.bindBuffer(gl.ARRAY_BUFFER, G.quad);
        gl.enableVertexAttribArray(G.bg.aXY);
        gl.vertexAttribPointer(G.bg.aXY, 2, gl.FLOAT, false, 0, 0);
        gl.drawArrays(gl.TRIANGLES, 0, 3);
        gl.disableVertexAttribArray(G.bg.aXY);
      }
      gl.enable(gl.DEPTH_TEST);
      gl.depthFunc(gl.LEQUAL);
      gl.useProgram(P.p);
      gl.uniformMatrix4fv(P.uVP, false, cam.vp);
      gl.uniform3fv(P.uLight, LIGHT);
      gl.enableVertexAttribArray(P.aPos);
      const I4 = new Float32Array([1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]);
      const draw = (buf, prim, first, count, m, n, mode2, c, c2) => {
        gl.uniformMatrix4fv(P.uM, false, m || I4);
        gl.uniformMatrix3fv(P.uN, false, n || new Float32Array([1, 0, 0, 0, 1, 0, 0, 0, 1]));
        gl.uniform1i(P.uMode, mode2);
        gl.uniform3fv(P.uC, c);
        gl.uniform3fv(P.uC2, c2 || c);
        gl.bindBuffer(gl.ARRAY_BUFFER, buf);
        gl.vertexAttribPointer(P.aPos, 3, gl.FLOAT, false, 24, 0);
        if (prim === gl.TRIANGLES) {
          gl.enableVertexAttribArray(P.aNrm);
          gl.vertexAttribPointer(P.aNrm, 3, gl.FLOAT, false, 24, 12);
        } else {
          gl.disableVertexAttribArray(P.aNrm);
        }
        gl.drawArrays(prim, first, count);
      };
      const shape = (sh, p, q, axis, sz, m2, c, c2) => { const M = modelOf(p, q, axis, sz); draw(sh.buf, gl.TRIANGLES, 0, sh.count, M.m, M.n, m2, c, c2); };
      if (mode !== 'mask') {
        draw(this.grid.buf, gl.LINES, 0, this.grid.count, null, null, 1, COLOR.grid);
        for (let a = 0; a < 3; a++) draw(this.axesBuf, gl.LINES, 2 * a, 2, null, null, 1, COLOR.axes[a]);
        // Drop line to the grid (no depth write, so a path along it wins), then the path:
        // travelled part dark, the rest faint, the last piece ends at the rover.
        const p0 = this.frameVec(r.pos, i, 0);
        gl.bindBuffer(gl.ARRAY_BUFFER, this.dynBuf);
        gl.bufferData(gl.ARRAY_BUFFER, new Float32Array([...p0, 0, 0, 1, ...cen, 0, 0, 1,
          ...cen, 0, 0, 1, cen[0], cen[1], this.grid.z, 0, 0, 1]), gl.DYNAMIC_DRAW);
        gl.depthMask(false);
        draw(this.dynBuf, gl.LINES, 2, 2, null, null, 1, COLOR.shadow);
        gl.depthMask(true);
        draw(this.pathBuf, gl.LINE_STRIP, 0, i + 1, null, null, 1, COLOR.path);
        if (i + 1 < r.n) draw(this.pathBuf, gl.LINE_STRIP, i + 1, r.n - i - 1, null, null, 1, COLOR.future);
        draw(this.dynBuf, gl.LINES, 0, 2, null, null, 1, COLOR.path);
        // A flat disc on the grid under the rover: where it is, seen from any angle.
        shape(G.cylinder, [cen[0], cen[1], this.grid.z + 0.001], [Math.SQRT1_2, 0, -Math.SQRT1_2, 0], 0,
          [0.002, 0.3 * this.reach, 0.3 * this.reach], 1, COLOR.shadow);
        if (r.flow) {
          const v = this.frameVec(r.flow, i, s), sp = Math.hypot(...v);
          if (sp > 1e-9) {
            // Centred above the rover, inside the default view; length grows with the speed.
            const len = this.reach * (0.35 + 0.45 * sp / this.flowMax), d = norm(v);
            const base = [cen[0] - d[0] * len / 2, cen[1] - d[1] * len / 2, cen[2] + 0.7 * this.reach - d[2] * len / 2];
            const q = quatTo(d), rad = 0.02 * this.reach;
            shape(G.cylinder, base.map((x, k) => x + d[k] * len * 0.4), q, 0, [len * 0.8, rad, rad], 0, COLOR.flow);
            shape(G.cone, base.map((x, k) => x + d[k] * len * 0.8), q, 0, [len * 0.2, 3 * rad, 3 * rad], 0, COLOR.flow);
            this.flowMid = { p: base.map((x, k) => x + d[k] * len / 2), v: sp };
          } else this.flowMid = null;
        }
      }
      if (mode !== 'nobodies') {
        r.bodies.forEach((b, k) => {
          const { p, q } = poses[k];
          if (mode === 'mask') {
            const sz = b.shape === 'cylinder' ? [b.size[1], b.size[0], b.size[0]] : b.size;
            shape(b.shape === 'cylinder' ? G.cylinder : G.sphere, p, q, b.shape === 'cylinder' ? b.axis : 0, sz, 1, [1, 1, 1]);
          } else if (b.shape === 'cylinder') {
            const c = COLOR[b.role] || COLOR.other;
            shape(G.cylinder, p, q, b.axis, [b.size[1], b.size[0], b.size[0]], b.role === 'drive' ? 2 : 0, c, COLOR.stripe);
          } else {
            shape(G.sphere, p, q, 0, b.size, b.role === 'chassis' ? 3 : 0, COLOR[b.role] || COLOR.other, COLOR.nose);
          }
        });
        if (mode === 'full') {
          // The sliding masses ride inside the hull: drawn through it.
          gl.disable(gl.DEPTH_TEST);
          const rr = this.pointRadius;
          r.points.forEach((_, k) => {
            shape(G.sphere, this.point(k, i, s, frame), [1, 0, 0, 0], 0, [rr, rr, rr], 0, COLOR.point);
          });
        }
      }
      gl.disableVertexAttribArray(P.aPos);
      gl.disableVertexAttribArray(P.aNrm);
    }

    pixels() { // of the last render, read right after drawing (no preserveDrawingBuffer needed)
      const gl = G.gl, px = new Uint8Array(this.w * this.h * 4);
      gl.readPixels(0, 0, this.w, this.h, gl.RGBA, gl.UNSIGNED_BYTE, px);
      return px;
    }

    draw() {
      if (!this.w) return;
      this.stale = false;
      this.render('full');
      const ctx = this.canvas.getContext('2d');
      ctx.drawImage(G.canvas, 0, G.canvas.height - this.h, this.w, this.h, 0, 0, this.w, this.h);
      this.overlay(ctx);
      const r = this.run;
      this.slider.value = this.time;
      this.readout.textContent = 't = ' + this.time.toFixed(2) + ' s / ' + r.t[r.n - 1].toFixed(2) + ' s';
      this.frames++;
    }

    // Labels, the axis gizmo and the time: 2-D text over the 3-D image.
    overlay(ctx) {
      const cam = this.lastCam, d = this.dpr, r = this.run;
      ctx.save();
      ctx.font = (13 * d) + 'px sans-serif';
      ctx.textBaseline = 'middle';
      const names = ['x', 'y', 'z (up)'];
      for (let a = 0; a < 3; a++) {
        const tip = [0, 0, 0]; tip[a] = this.axisLen * 1.08;
        const p = project(cam.vp, tip, this.w, this.h);
        if (p) { ctx.fillStyle = AXIS_CSS[a]; ctx.fillText(names[a], p[0], p[1]); }
      }
      if (this.flowMid) {
        const p = project(cam.vp, this.flowMid.p, this.w, this.h);
        if (p) { ctx.fillStyle = '#527'; ctx.fillText('vF ' + this.flowMid.v.toFixed(2) + ' m/s', p[0] - 30 * d, p[1] + 16 * d); }
      }
      // Gizmo: world axes as seen from the camera, always in the corner.
      const gx = 40 * d, gy = this.h - 40 * d, gs = 26 * d;
      ctx.lineWidth = 2 * d;
      for (let a = 0; a < 3; a++) {
        const e = [0, 0, 0]; e[a] = 1;
        const x = gx + gs * dot(e, cam.s), y = gy - gs * dot(e, cam.u);
        ctx.strokeStyle = ctx.fillStyle = AXIS_CSS[a];
        ctx.beginPath(); ctx.moveTo(gx, gy); ctx.lineTo(x, y); ctx.stroke();
        ctx.fillText(['x', 'y', 'z'][a], x + (x - gx) * 0.25, y + (y - gy) * 0.25);
      }
      ctx.fillStyle = '#123';
      ctx.font = 'bold ' + (14 * d) + 'px sans-serif';
      ctx.textBaseline = 'top';
      ctx.fillText((r.title || r.name) + '   t = ' + this.time.toFixed(2) + ' s', 10 * d, 10 * d);
      ctx.font = (11 * d) + 'px sans-serif';
      ctx.fillStyle = '#345';
      ctx.fillText('grid ' + this.grid.step + ' m \u00b7 drag: orbit \u00b7 wheel: zoom \u00b7 double-click: reset', 10 * d, 30 * d);
      if (r.maxTurn > Math.PI / 2) { // the slerp cannot show what happened between such frames
        ctx.fillStyle = '#a40';
        ctx.fillText('fast turns undersampled: up to ' + r.maxTurn.toFixed(1) + ' rad between frames', 10 * d, 46 * d);
      }
      ctx.restore();
    }

    onScreen() {
      const b = this.root.getBoundingClientRect();
      return b.bottom > 0 && b.top < innerHeight;
    }
  }

  // Keep a drag going outside the element; a synthetic event (self-test) has no pointer to capture.
  function capture(elem, e) { try { elem.setPointerCapture(e.pointerId); } catch (_) { /* no such pointer */ } }

  function quatTo(d) { // attitude whose x axis is d (unit)
    const c = d[0];
    if (c < -0.999999) return [0, 0, 0, 1];
    const ax = cross([1, 0, 0], d), w = 1 + c, l = Math.hypot(w, ...ax);
    return [w / l, ax[0] / l, ax[1] / l, ax[2] / l];
  }

  // ---- animation: only views that changed and are on screen are drawn ----
  // Headless Chromium under a virtual-time budget starves requestAnimationFrame, so the
  // self-test drives the same loop with timers.
  const nextFrame = QUERY.has('selftest') ? (f) => setTimeout(() => f(performance.now()), 16) : requestAnimationFrame;
  let pending = false, lastTs = null;
  function schedule() { if (!pending) { pending = true; nextFrame(tick); } }
  function tick(ts) {
    pending = false;
    const dt = lastTs == null ? 0 : Math.min(0.1, (ts - lastTs) / 1000);
    let playing = false;
    for (const v of views) {
      if (v.playing) { v.advance(dt); playing = v.playing || playing; }
      if (v.stale && v.onScreen()) v.draw();
    }
    lastTs = playing ? ts : null;
    if (playing) schedule();
  }
  addEventListener('scroll', schedule, { passive: true });

  function fail(script, err) {
    const box = el('div', 'rv rv-error', null, '3-D view unavailable: ' + err.message);
    script.parentNode.insertBefore(box, script);
    problems.push(err.message);
    console.error(err);
  }

  function init() {
    const scripts = [...document.querySelectorAll('script.rv-data')];
    for (const s of scripts) {
      try { views.push(new View(s, views.length)); } catch (e) { fail(s, e); }
    }
    if (QUERY.has('selftest')) selftest(scripts.length).catch((e) => { problems.push('self-test: ' + e.message); report({}); });
  }

  // ---- self-test: measure what each view drew, through its own controls ----
  const frame = () => new Promise((res) => setTimeout(res, 20));
  function countDiff(a, b, mask) { // pixels (inside mask when given) where a and b differ
    let n = 0;
    for (let i = 0; i < a.length; i += 4) {
      if (mask && !mask[i]) continue;
      if (Math.abs(a[i] - b[i]) + Math.abs(a[i + 1] - b[i + 1]) + Math.abs(a[i + 2] - b[i + 2]) > 24) n++;
    }
    return n;
  }
  function measure(v) {
    v.render('mask'); const mask = v.pixels();
    v.render('nobodies'); const bare = v.pixels();
    v.render('full'); const full = v.pixels();
    let area = 0;
    for (let i = 0; i < mask.length; i += 4) if (mask[i]) area++;
    return { mask, full, area, visible: countDiff(full, bare, mask), pose: v.lastFrame };
  }
  function setSlider(v, t) {
    v.slider.value = t;
    v.slider.dispatchEvent(new Event('input'));
  }
  const turnOf = (a, b) => 2 * Math.acos(Math.min(1, Math.abs(a.reduce((s, x, j) => s + x * b[j], 0))));
  // How far a pose moved: its centre, plus its turn times the rover's reach.
  const motion = (a, b, reach) => Math.hypot(...sub(b.p, a.p)) + turnOf(a.q, b.q) * reach;
  function snapshot(v) { v.draw(); return v.canvas.toDataURL('image/png'); }
  async function selftest(blocks) {
    await frame(); await frame();
    const out = [];
    for (const v of views) {
      const r = v.run, t0 = r.t[0], t1 = r.t[r.n - 1], px = v.w * v.h;
      const drawn = v.frames;
      setSlider(v, t0); const a = measure(v), shotStart = snapshot(v);
      setSlider(v, t1); const b = measure(v), shotEnd = snapshot(v);
      const seekOk = Math.abs(v.time - t1) < 1e-9;
      // Every figure cursor at the end of its axis now (figure pixels).
      const cursorErr = v.cursors.reduce((e, k) => Math.max(e, Math.abs(k.px - k.x1)), 0);
      let move = 0; // largest motion of any body from the first frame to the last, in data
      for (let k = 0; k < r.bodies.length; k++) move = Math.max(move, motion(v.pose(k, 0, 0), v.pose(k, r.n - 1, 0), v.reach));
      const chassisMove = motion(v.chassisPose(0, 0), v.chassisPose(r.n - 1, 0), v.reach);
      const shift = motion(a.pose, b.pose, v.reach); // what the slider did to the view
      // A click in the middle of a figure's first time axis seeks to the middle of it.
      let figureSeek = null;
      const k0 = v.cursors[0];
      if (k0) {
        const img = document.getElementById(k0.f.id), bx = img.getBoundingClientRect();
        img.dispatchEvent(new MouseEvent('click', {
          bubbles: true, clientX: bx.left + (k0.x0 + k0.x1) / 2 / k0.f.width * bx.width,
          clientY: bx.top + (k0.y0 + k0.y1) / 2 / k0.f.height * bx.height,
        }));
        figureSeek = Math.abs(v.time - (k0.t0 + k0.t1) / 2) <= 0.01 * (k0.t1 - k0.t0) + 1e-9;
      }
      // Orbit and zoom through the mouse handlers: the camera and the picture must change.
      const cam0 = Object.assign({}, v.cam), pic0 = measure(v).full, c = v.canvas, box = c.getBoundingClientRect();
      const at = (type, dx, buttons) => c.dispatchEvent(new PointerEvent(type,
        { clientX: box.left + 100 + dx, clientY: box.top + 100, buttons, pointerId: 1, bubbles: true }));
      at('pointerdown', 0, 1); at('pointermove', 60, 1); at('pointerup', 60, 0);
      const orbited = v.cam.az !== cam0.az, pic1 = measure(v).full;
      c.dispatchEvent(new WheelEvent('wheel', { deltaY: 300, bubbles: true, cancelable: true }));
      const zoomed = v.cam.dist > cam0.dist, pic2 = measure(v).full;
      c.dispatchEvent(new MouseEvent('dblclick', { bubbles: true }));
      const reset = v.cam.az === cam0.az && v.cam.dist === cam0.dist;
      setSlider(v, t0);
      v.setPlaying(true);
      for (let k = 0; k < 10 && v.playing; k++) await frame();
      const played = v.time > t0;
      v.setPlaying(false);
      setSlider(v, t0);
      out.push({
        name: r.name, frames: r.n, width: v.w, height: v.h, drawn_before_test: drawn,
        rover_px_start: a.area, rover_px_end: b.area, pixels: px,
        rover_visible_start: a.area ? a.visible / a.area : 0, rover_visible_end: b.area ? b.visible / b.area : 0,
        frame_diff: countDiff(a.full, b.full) / px, data_motion_m: move, chassis_motion_m: chassisMove,
        slider_motion_m: shift, seek_ok: seekOk, played,
        axes: r.figures.reduce((n, f) => n + f.axes.length, 0), cursors: v.cursors.length,
        cursor_error_px: cursorErr, figure_seek_ok: figureSeek,
        orbit_diff: orbited ? countDiff(pic0, pic1) / px : 0, zoom_diff: zoomed ? countDiff(pic1, pic2) / px : 0,
        reset_ok: reset, shot_start: shotStart, shot_end: shotEnd,
      });
    }
    report({ data_blocks: blocks, views: out });
  }
  function report(v) {
    // Loads that failed before this script was listening, and anything not inline.
    const imgs = [...document.images].filter((im) => im.complete && im.naturalWidth === 0).map((im) => 'failed to load ' + im.src)
      .concat([...document.querySelectorAll('link[rel~=stylesheet]')].filter((l) => !l.sheet).map((l) => 'failed to load ' + l.href))
      .concat([...document.querySelectorAll('script[src]')].map((e) => 'external script ' + e.src + ' (the page must be self-contained)'));
    const res = performance.getEntriesByType('resource').map((e) => e.name);
    const verdict = Object.assign({ version: 2, data_blocks: 0, views: [] }, v, {
      problems: problems.concat(imgs.filter((m) => !problems.includes(m))), resources: res,
    });
    const s = document.createElement('script');
    s.type = 'application/json'; s.id = 'rv-selftest';
    s.textContent = JSON.stringify(verdict).replace(/</g, '\\u003c');
    document.body.appendChild(s);
  }

  if (document.readyState === 'loading') addEventListener('DOMContentLoaded', init); else init();
})();
