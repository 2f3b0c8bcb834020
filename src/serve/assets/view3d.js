// The scene view: the scene's objects and lights and the selected pixel's rays, drawn on
// a 2D canvas with a perspective projection of its own. A scene of many objects is drawn
// as its bounding box and the objects the pixel's rays meet, not every object. It
// starts at the scene's camera, so that it looks like the render; dragging (or the arrow
// keys) orbits around the scene, the wheel (or + and −) zooms and a double-click (or 0)
// goes back to the camera. The selected ray and its path from the eye are drawn thick.
'use strict';

window.WhittedView3D = (function () {
  const KIND = { viewing: '#2563eb', shadow: '#ca8a04', reflection: '#059669', refraction: '#c026d3' };
  const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
  const add = (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
  const mul = (a, s) => [a[0] * s, a[1] * s, a[2] * s];
  const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
  const len = (a) => Math.sqrt(dot(a, a));
  const norm = (a) => { const l = len(a) || 1; return mul(a, 1 / l); };
  const rgba = (c, a) => {
    const q = (v) => Math.round(255 * Math.min(1, Math.max(0, v)));
    return `rgba(${q(c[0])}, ${q(c[1])}, ${q(c[2])}, ${a})`;
  };

  function create(canvas) {
    const ctx = canvas.getContext('2d');
    let scene = null;
    let tree = null;
    let selected = null;
    let view = null;   // {target, yaw, pitch, dist}
    let home = null;
    let handed = 1;    // +1 when the scene's camera right is forward × y
    let extent = 1;
    let queued = false;
    let touched = new Map();   // the objects the pixel's rays meet, by index
    let box = null;            // the scene's bounds [lo, hi]

    function setScene(s) {
      const first = scene === null;
      scene = s;
      // The server's bounds of every object, the lights and the eye (a loop, never a
      // spread of every point into Math.min, which overflows the stack on big scenes).
      const lo = [...s.bounds[0]], hi = [...s.bounds[1]];
      for (let i = 0; i < 3; i++) if (!(lo[i] <= hi[i])) { lo[i] = s.camera.eye[i] - 1; hi[i] = s.camera.eye[i] + 1; }
      box = [lo, hi];
      extent = Math.max(1e-6, len(sub(hi, lo)));
      const f = norm(s.camera.forward);
      const centre = mul(add(lo, hi), 0.5);
      const depth = Math.max(extent * 0.05, dot(sub(centre, s.camera.eye), f));
      const target = add(s.camera.eye, mul(f, depth));
      const back = sub(s.camera.eye, target);
      const dist = len(back);
      // A little behind the eye and to its side, so that the eye, its view and the
      // viewing rays are seen from outside.
      home = {
        target,
        yaw: Math.atan2(back[0], back[2]) + 0.45,
        pitch: Math.max(-1.4, Math.min(1.4, Math.asin(Math.max(-1, Math.min(1, back[1] / dist))) + 0.15)),
        dist: dist * 1.6,
      };
      const r = cross(f, [0, 1, 0]);
      handed = len(r) > 1e-9 && dot(r, s.camera.right) < 0 ? -1 : 1;
      if (first || !view) view = { ...home };
      draw();
    }

    // The circle of a cylinder or cone at its base (end 0) or top (end 1), as n points.
    function ring(o, end, n) {
      const r = end ? o.top_radius : o.base_radius;
      const centre = add(o.base, mul(o.axis, end * o.height));
      const out = [];
      for (let i = 0; i < n; i++) {
        const a = 2 * Math.PI * i / n;
        out.push(add(centre, add(mul(o.u, r * Math.cos(a)), mul(o.v, r * Math.sin(a)))));
      }
      return out;
    }

    function setTree(t, id, objects) {
      tree = t;
      selected = id;
      if (objects) { touched = new Map(); addObjects(objects); }
      draw();
    }
    function addObjects(objects) { for (const o of objects || []) touched.set(o.index, o); draw(); }
    function select(id) { selected = id; draw(); }

    function basis() {
      const { target, yaw, pitch, dist } = view;
      const dir = [Math.cos(pitch) * Math.sin(yaw), Math.sin(pitch), Math.cos(pitch) * Math.cos(yaw)];
      const pos = add(target, mul(dir, dist));
      const f = norm(sub(target, pos));
      let r = cross(f, [0, 1, 0]);
      if (len(r) < 1e-9) r = [1, 0, 0];
      r = mul(norm(r), handed);
      const u = mul(cross(r, f), handed);
      const focal = (canvas.height / 2) / Math.tan((scene.camera.fov_deg * Math.PI / 180) / 2);
      return { pos, f, r, u, focal };
    }

    function toCamera(b, p) {
      const d = sub(p, b.pos);
      return [dot(d, b.r), dot(d, b.u), dot(d, b.f)];
    }

    function near() { return extent * 1e-3; }

    function screen(b, c) {
      return [canvas.width / 2 + (c[0] / c[2]) * b.focal, canvas.height / 2 - (c[1] / c[2]) * b.focal];
    }

    // A segment in camera space, clipped to the near plane; null if wholly behind.
    function clipSegment(a, c) {
      const n = near();
      if (a[2] < n && c[2] < n) return null;
      const cut = (p, q) => { const t = (n - p[2]) / (q[2] - p[2]); return add(p, mul(sub(q, p), t)); };
      if (a[2] < n) a = cut(a, c);
      if (c[2] < n) c = cut(c, a);
      return [a, c];
    }

    function clipPolygon(points) {
      const n = near();
      const out = [];
      for (let i = 0; i < points.length; i++) {
        const p = points[i], q = points[(i + 1) % points.length];
        const pin = p[2] >= n, qin = q[2] >= n;
        if (pin) out.push(p);
        if (pin !== qin) { const t = (n - p[2]) / (q[2] - p[2]); out.push(add(p, mul(sub(q, p), t))); }
      }
      return out;
    }

    function line(b, p, q, color, width, dash) {
      const s = clipSegment(toCamera(b, p), toCamera(b, q));
      if (!s) return null;
      const [a, c] = [screen(b, s[0]), screen(b, s[1])];
      ctx.beginPath();
      ctx.setLineDash(dash || []);
      ctx.strokeStyle = color;
      ctx.lineWidth = width;
      ctx.moveTo(a[0], a[1]);
      ctx.lineTo(c[0], c[1]);
      ctx.stroke();
      ctx.setLineDash([]);
      return [(a[0] + c[0]) / 2, (a[1] + c[1]) / 2];
    }

    function dotAt(b, p, color, radius) {
      const c = toCamera(b, p);
      if (c[2] < near()) return null;
      const s = screen(b, c);
      ctx.beginPath();
      ctx.fillStyle = color;
      ctx.arc(s[0], s[1], radius, 0, 2 * Math.PI);
      ctx.fill();
      return s;
    }

    function drawBox(b) {
      const [lo, hi] = box;
      const corner = (i) => [i & 1 ? hi[0] : lo[0], i & 2 ? hi[1] : lo[1], i & 4 ? hi[2] : lo[2]];
      for (let i = 0; i < 8; i++) {
        for (const bit of [1, 2, 4]) if (!(i & bit)) line(b, corner(i), corner(i | bit), 'rgba(113, 113, 122, 0.5)', 1, [3, 3]);
      }
    }

    function drawObjects(b) {
      const items = [];
      const all = scene.objects_listed ? scene.objects : [...touched.values()];
      if (!scene.objects_listed) drawBox(b);
      for (const o of all) {
        if (o.kind === 'sphere') {
          const c = toCamera(b, o.center);
          items.push({ z: c[2], draw: () => {
            if (c[2] <= o.radius * 0.2 + near()) return;
            const s = screen(b, c);
            const r = o.radius * b.focal / c[2];
            const g = ctx.createRadialGradient(s[0] - r * 0.3, s[1] - r * 0.3, r * 0.1, s[0], s[1], r);
            g.addColorStop(0, rgba(o.color, 0.35));
            g.addColorStop(1, rgba(o.color, 0.12));
            ctx.beginPath();
            ctx.fillStyle = g;
            ctx.strokeStyle = rgba(mul(o.color, 0.6), 0.9);
            ctx.lineWidth = 1;
            ctx.arc(s[0], s[1], r, 0, 2 * Math.PI);
            ctx.fill();
            ctx.stroke();
          } });
        } else if (o.kind === 'tube') {
          const z = toCamera(b, add(o.base, mul(o.axis, o.height / 2)))[2];
          items.push({ z, draw: () => {
            const [low, high] = [ring(o, 0, 24), ring(o, 1, 24)];
            const stroke = rgba(mul(o.color, 0.55), 0.9);
            for (let i = 0; i < 24; i++) {
              line(b, low[i], low[(i + 1) % 24], stroke, 1);
              line(b, high[i], high[(i + 1) % 24], stroke, 1);
              if (i % 6 === 0) line(b, low[i], high[i], stroke, 1);
            }
          } });
        } else {
          const cam = o.vertices.map((v) => toCamera(b, v));
          const z = cam.reduce((s, c) => s + c[2], 0) / cam.length;
          items.push({ z, draw: () => {
            const clipped = clipPolygon(cam);
            if (clipped.length < 3) return;
            ctx.beginPath();
            clipped.map((c) => screen(b, c)).forEach((s, i) => (i ? ctx.lineTo(s[0], s[1]) : ctx.moveTo(s[0], s[1])));
            ctx.closePath();
            ctx.fillStyle = rgba(o.color, 0.16);
            ctx.strokeStyle = rgba(mul(o.color, 0.55), 0.8);
            ctx.lineWidth = 1;
            ctx.fill();
            ctx.stroke();
          } });
        }
      }
      items.sort((a, c) => c.z - a.z).forEach((i) => i.draw());
    }

    function drawCamera(b) {
      const cam = scene.camera;
      const h = Math.tan((cam.fov_deg * Math.PI / 180) / 2) * extent * 0.04;
      const w = h * scene.width / scene.height;
      const centre = add(cam.eye, mul(cam.forward, extent * 0.04));
      const corners = [[-1, -1], [1, -1], [1, 1], [-1, 1]].map(([i, j]) => add(centre, add(mul(cam.right, i * w), mul(cam.up, j * h))));
      for (let i = 0; i < 4; i++) {
        line(b, cam.eye, corners[i], '#1e3a8a', 1);
        line(b, corners[i], corners[(i + 1) % 4], '#1e3a8a', 1);
      }
      const s = dotAt(b, cam.eye, '#1e3a8a', 3);
      if (s) { ctx.fillStyle = '#1e3a8a'; ctx.fillText('eye', s[0] + 5, s[1] - 5); }
    }

    function drawLights(b) {
      scene.lights.forEach((l, i) => {
        const s = dotAt(b, l.position, '#eab308', 5);
        if (s) { ctx.fillStyle = '#854d0e'; ctx.fillText('light ' + i, s[0] + 7, s[1] + 4); }
      });
    }

    function rayEnd(node) {
      if (node.hit) return node.hit.point;
      if (node.kind === 'shadow' && node.light !== undefined && scene.lights[node.light]) return scene.lights[node.light].position;
      if (!node.direction) return null;
      const traced = !['below_min_weight', 'max_depth', 'total_internal_reflection', 'effect_off', 'budget'].includes(node.outcome);
      return add(node.origin, mul(node.direction, traced ? extent * 0.6 : extent * 0.05));
    }

    function drawRays(b) {
      if (!tree) return;
      const path = new Set(window.WhittedTree.pathTo(tree, selected).map((n) => n.id));
      const all = [];
      const walk = (n) => { all.push(n); n.children.forEach(walk); };
      tree.samples.forEach(walk);
      const label = all.length <= 60;
      // The selected path last, so that it is drawn on top.
      all.sort((a, c) => (path.has(a.id) ? 1 : 0) - (path.has(c.id) ? 1 : 0));
      for (const n of all) {
        const end = rayEnd(n);
        if (!end) continue;
        const cut = n.outcome === 'below_min_weight' || n.outcome === 'max_depth' || n.outcome === 'total_internal_reflection' || n.outcome === 'effect_off' || n.outcome === 'budget';
        const dash = n.kind === 'shadow' || cut ? [5, 4] : null;
        const chosen = n.id === selected;
        if (chosen) line(b, n.origin, end, 'rgba(250, 204, 21, 0.9)', 8);
        const width = chosen ? 3.5 : path.has(n.id) ? 2.2 : 1.2;
        const mid = line(b, n.origin, end, KIND[n.kind] || '#000', width, dash);
        if (n.hit) dotAt(b, n.hit.point, '#111', chosen ? 3.5 : 2);
        if (mid && (label || path.has(n.id))) {
          ctx.fillStyle = chosen ? '#000' : KIND[n.kind];
          ctx.font = chosen ? 'bold 12px sans-serif' : '10px sans-serif';
          ctx.fillText('#' + n.id, mid[0] + 3, mid[1] - 3);
          ctx.font = '11px sans-serif';
        }
        if (chosen && n.hit) line(b, n.hit.point, add(n.hit.point, mul(n.hit.normal, extent * 0.05)), '#52525b', 1.5);
      }
    }

    function draw() {
      if (queued) return;
      queued = true;
      requestAnimationFrame(() => {
        queued = false;
        ctx.clearRect(0, 0, canvas.width, canvas.height);
        if (!scene || !view) return;
        ctx.font = '11px sans-serif';
        const b = basis();
        drawObjects(b);
        drawCamera(b);
        drawLights(b);
        drawRays(b);
      });
    }

    let drag = null;
    canvas.addEventListener('pointerdown', (e) => {
      drag = { x: e.clientX, y: e.clientY };
      canvas.setPointerCapture(e.pointerId);
    });
    canvas.addEventListener('pointermove', (e) => {
      if (!drag || !view) return;
      view.yaw -= (e.clientX - drag.x) * 0.008;
      view.pitch = Math.max(-1.5, Math.min(1.5, view.pitch + (e.clientY - drag.y) * 0.008));
      drag = { x: e.clientX, y: e.clientY };
      draw();
    });
    canvas.addEventListener('pointerup', () => { drag = null; });
    canvas.addEventListener('wheel', (e) => {
      if (!view) return;
      e.preventDefault();
      view.dist = Math.max(extent * 0.01, Math.min(extent * 20, view.dist * Math.exp(e.deltaY * 0.001)));
      draw();
    }, { passive: false });
    canvas.addEventListener('dblclick', () => { if (home) { view = { ...home }; draw(); } });
    canvas.addEventListener('keydown', (e) => {
      if (!view) return;
      const turn = e.shiftKey ? 0.25 : 0.08;
      const keys = {
        ArrowLeft: () => { view.yaw += turn; },
        ArrowRight: () => { view.yaw -= turn; },
        ArrowUp: () => { view.pitch = Math.min(1.5, view.pitch + turn); },
        ArrowDown: () => { view.pitch = Math.max(-1.5, view.pitch - turn); },
        '+': () => { view.dist = Math.max(extent * 0.01, view.dist / 1.15); },
        '=': () => { view.dist = Math.max(extent * 0.01, view.dist / 1.15); },
        '-': () => { view.dist = Math.min(extent * 20, view.dist * 1.15); },
        '0': () => { view = { ...home }; },
        Home: () => { view = { ...home }; },
      };
      if (!keys[e.key]) return;
      e.preventDefault();
      keys[e.key]();
      W3.keys += 1;
      draw();
    });

    const W3 = { setScene, setTree, addObjects, select, draw, keys: 0, view: () => ({ ...view }) };
    return W3;
  }

  return { create };
})();
