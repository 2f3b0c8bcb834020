// The page: the render as it progresses, a pixel picked with the mouse or the keyboard,
// its ray tree, the breakdown of its colour, the steps of the selected ray, the scene
// view, the SVG, the settings and the compare view. Everything it shows comes from the
// JSON endpoints (README, "The ray-tree debugger in the browser"), asked with this
// page's session token; the pixel, the ray, the view and the settings are kept in the
// URL, so that a state can be shared, reloaded and pinned in a lesson.
'use strict';

(function () {
  const $ = (id) => document.getElementById(id);
  // What the page did, for the browser test and for anyone curious (open the console).
  const W = (window.whitted = {
    errors: [],
    timings: { clickToTree: [], firstRender: null, firstRenderServer: null },
    tree: null,
    selected: 1,
    pixel: null,
    ready: false,
    generations: [0, 0],
    treePixel: null,
    shownView: [null, null],
  });
  window.addEventListener('error', (e) => W.errors.push(String(e.message)));
  // Tasks that kept the tab busy for more than 50 ms (the benchmark reads them).
  W.longTasks = [];
  try {
    new PerformanceObserver((list) => { for (const e of list.getEntries()) W.longTasks.push({ start: e.startTime, ms: e.duration }); })
      .observe({ type: 'longtask', buffered: true });
  } catch (e) { /* a browser without long-task timing */ }
  window.addEventListener('unhandledrejection', (e) => W.errors.push(String(e.reason)));

  let scene = null;
  let version = 0;
  let compare = false;
  let view = 'image';
  let pixelSeq = 0;
  let treePanel = null;
  const view3d = window.WhittedView3D.create($('view3d'));
  W.view3d = view3d;
  const slots = [0, 1].map(() => ({ generation: 0, rows: -1, fetching: false, again: false, shown: '', picture: null, scale: 1 }));

  const TOKEN = document.querySelector('meta[name=whitted-session]').content;
  class ApiError extends Error {
    constructor(message, status, code) { super(message); this.status = status; this.code = code; }
  }
  // A request with this page's token; `replace` marks a costly one that replaces this
  // page's earlier one of the same endpoint still waiting on the server.
  function api(url, options, replace) {
    const headers = { 'X-Whitted-Session': TOKEN };
    if (replace) headers['X-Whitted-Replace'] = '1';
    return fetch(url, { ...(options || {}), headers });
  }
  async function failed(response) {
    let body = {};
    try { body = await response.json(); } catch (e) { body = {}; }
    if (body.code === 'session') {
      $('error-text').textContent = body.error;
      $('error').hidden = false;
    }
    return new ApiError(body.error || response.statusText, response.status, body.code);
  }
  async function getJSON(url, options, replace) {
    const response = await api(url, options, replace);
    if (!response.ok) throw await failed(response);
    return response.json();
  }

  const num = (x) => {
    const s = x.toFixed(4);
    return /^-?[0.]+$/.test(s) ? s.replace('-', '') : s;
  };
  const vec = (v) => `(${v.map(num).join(', ')})`;

  // ---- settings -------------------------------------------------------------------

  const KERNELS = ['robust', 'naive', 'robust-f32', 'naive-f32'];
  // The settings of a render with the scene's own values, as /api/status reports them.
  const DEFAULTS = { max_depth: null, min_weight: null, effects: null, samples: 1, aa: 'grid', aa_threshold: 0.02, aa_depth: 2, kernels: 'robust' };

  function field(form, label, input) {
    const l = document.createElement('label');
    l.textContent = label;
    l.htmlFor = input.id;
    form.append(l, input);
  }

  function numberInput(id, name, value, min, max, step) {
    const input = document.createElement('input');
    Object.assign(input, { type: 'number', id, name, value, min, max, step: step || '1' });
    return input;
  }

  function select(id, name, options, value) {
    const s = document.createElement('select');
    Object.assign(s, { id, name });
    for (const o of options) s.add(new Option(o, o, false, o === value));
    return s;
  }

  // Builds the settings form of slot `i` from the scene's own values, keeping the values
  // the user changed.
  function buildForm(i) {
    const form = $('settings-' + i);
    const old = {};
    for (const e of form.elements) if (e.dataset.touched) old[e.name + (e.type === 'checkbox' ? ':' + e.value : '')] = e.type === 'checkbox' ? e.checked : e.value;
    form.replaceChildren();
    const head = document.createElement('div');
    head.className = 'head';
    head.textContent = i === 0 ? 'A' : 'B';
    form.append(head);
    const p = 's' + i + '-';
    field(form, 'max_depth', numberInput(p + 'max-depth', 'max_depth', scene.max_depth, 1, scene.limits.max_depth));
    field(form, 'min_weight', numberInput(p + 'min-weight', 'min_weight', scene.min_weight, 0, 1, 'any'));
    const effects = document.createElement('div');
    effects.className = 'effects';
    effects.id = p + 'effects';
    for (const e of scene.effects) {
      const l = document.createElement('label');
      const box = document.createElement('input');
      Object.assign(box, { type: 'checkbox', name: 'effects', value: e, checked: true });
      l.append(box, ' ' + e);
      effects.append(l);
    }
    for (const off of scene.effects_off) {
      const l = document.createElement('label');
      l.className = 'empty';
      l.title = off.reason;
      l.textContent = off.effect + ' (off)';
      effects.append(l);
    }
    const el = document.createElement('label');
    el.textContent = 'effects';
    form.append(el, effects);
    field(form, 'samples', numberInput(p + 'samples', 'samples', 1, 1, scene.limits.samples));
    field(form, 'aa', select(p + 'aa', 'aa', ['grid', 'adaptive'], 'grid'));
    field(form, 'kernels', select(p + 'kernels', 'kernels', KERNELS, 'robust'));
    const message = document.createElement('div');
    message.className = 'head cut';
    message.id = p + 'error';
    form.append(message);
    for (const e of form.elements) {
      const key = e.name + (e.type === 'checkbox' ? ':' + e.value : '');
      if (key in old) {
        if (e.type === 'checkbox') e.checked = old[key]; else e.value = old[key];
        e.dataset.touched = '1';
      }
    }
  }

  // The query of slot `i`'s settings (only what the user changed), names after `prefix`.
  function settingsQuery(i, prefix) {
    const form = $('settings-' + i);
    const q = new URLSearchParams();
    const boxes = [...form.querySelectorAll('input[name=effects]')];
    for (const e of form.elements) {
      if (!e.name || e.name === 'effects' || !e.dataset.touched || e.value === '') continue;
      q.set((prefix || '') + e.name, e.value);
    }
    if (boxes.some((b) => b.dataset.touched) && boxes.some((b) => !b.checked)) {
      const on = boxes.filter((b) => b.checked).map((b) => b.value);
      q.set((prefix || '') + 'effects', on.length ? on.join(',') : 'none');
    }
    return q;
  }

  let settingsTimer = null;
  function onSettings(i, e) {
    if (e && e.target && e.target.name) e.target.dataset.touched = '1';
    clearTimeout(settingsTimer);
    // The browser checks each field's range first; the server checks everything again.
    const form = $('settings-' + i);
    const bad = [...form.elements].find((f) => f.willValidate && !f.checkValidity());
    if (bad) {
      $('s' + i + '-error').textContent = `${bad.name}: ${bad.validationMessage}`;
      return;
    }
    settingsTimer = setTimeout(async () => {
      await startRender(i);
      if (W.pixel) loadPixel();
    }, 120);
  }

  // ---- renders --------------------------------------------------------------------

  async function startRender(i) {
    const q = settingsQuery(i);
    q.set('slot', i);
    try {
      const answer = await getJSON('/api/render?' + q, { method: 'POST' });
      $('s' + i + '-error').textContent = '';
      slots[i].generation = answer.generation;
      slots[i].rows = -1;
      W.generations[i] = answer.generation;
    } catch (e) {
      $('s' + i + '-error').textContent = e.message;
    }
  }

  // Sizes the picture to its column: as wide as the column allows (two side by side in
  // the compare view), at most 4 screen pixels per image pixel.
  function sizeCanvas(i, width, height) {
    const canvas = $('image-' + i);
    if (canvas.width !== width || canvas.height !== height) {
      canvas.width = width;
      canvas.height = height;
    }
    const column = $('images').clientWidth || 320;
    const room = compare ? (column - 8) / 2 : column;
    // Never taller than 60 % of the window, so that the panels below stay in reach.
    const tall = Math.max(120, window.innerHeight * 0.6) / height;
    const scale = Math.max(0.05, Math.min(4, room / width, tall));
    slots[i].scale = scale;
    canvas.style.width = width * scale + 'px';
    canvas.style.height = height * scale + 'px';
    placeMarker(i);
    drawPath();
  }

  async function bitmap(url) {
    const response = await api(url);
    if (!response.ok) throw await failed(response);
    return createImageBitmap(await response.blob());
  }

  async function refreshImage(i, progress) {
    const slot = slots[i];
    if (slot.fetching) { slot.again = true; return; }
    slot.fetching = true;
    // The view asked for: the picture and its legend are drawn only if it is still the
    // one chosen when both have come, so that no picture is left under another's legend.
    const asked = view;
    try {
      const g = progress.generation;
      const picture = await bitmap(`/api/image?slot=${i}&generation=${g}`);
      const scratch = new OffscreenCanvas(picture.width, picture.height).getContext('2d');
      scratch.drawImage(picture, 0, 0);
      slot.picture = scratch.getImageData(0, 0, picture.width, picture.height);
      const shown = asked === 'image' ? picture : await bitmap(`/api/aov?slot=${i}&kind=${asked}&generation=${g}`);
      const legend = asked !== 'image' && i === 0 ? await getJSON(`/api/legend?slot=0&kind=${asked}`) : null;
      if (asked !== view) return;
      sizeCanvas(i, shown.width, shown.height);
      const canvas = $('image-' + i);
      const ctx = canvas.getContext('2d');
      ctx.clearRect(0, 0, shown.width, shown.height);
      ctx.drawImage(shown, 0, 0);
      canvas.dataset.view = asked;
      W.shownView[i] = asked;
      if (i === 0) {
        if (legend) showLegend(legend, asked); else { $('legend').replaceChildren(); $('legend').dataset.view = 'image'; }
      }
      slot.shown = asked + ':' + g + ':' + progress.rows_done + ':' + progress.finished;
      if (progress.finished) W[i ? 'renderedB' : 'rendered'] = { generation: g, version: progress.version, view: asked };
      if (progress.finished && i === 0 && W.timings.firstRender === null) {
        W.timings.firstRender = performance.now();
        W.timings.firstRenderServer = progress.elapsed_ms;
        W.ready = true;
      }
    } catch (e) {
      $('hover').textContent = e.message;
    } finally {
      slot.fetching = false;
    }
    if (slot.again) { slot.again = false; slot.rows = -1; }
  }

  function showLegend(legend, kind) {
    const box = $('legend');
    box.dataset.view = kind;
    const parts = [];
    const title = document.createElement('div');
    title.className = 'title';
    title.textContent = legend.title;
    parts.push(title);
    if (legend.scale) {
      const bar = document.createElement('div');
      bar.className = 'bar';
      bar.style.background = `linear-gradient(to right, ${legend.scale.stops.map((c) => `rgb(${c.join(',')})`).join(', ')})`;
      const ends = document.createElement('div');
      ends.className = 'ends';
      const lo = document.createElement('span'); lo.textContent = legend.scale.min;
      const hi = document.createElement('span'); hi.textContent = legend.scale.max;
      ends.append(lo, hi);
      parts.push(bar, ends);
      if (legend.scale.max_at) {
        const [x, y] = legend.scale.max_at;
        const go = document.createElement('button');
        go.type = 'button';
        go.id = 'go-max';
        go.textContent = `trace the pixel with the most: (${x}, ${y})`;
        go.addEventListener('click', () => selectPixel(x, y));
        parts.push(go);
      }
    }
    for (const e of legend.entries) {
      const entry = document.createElement('span');
      entry.className = 'entry';
      const sw = document.createElement('span');
      sw.className = 'swatch';
      sw.style.background = `rgb(${e.color.join(',')})`;
      entry.append(sw, `${e.label} (${e.pixels} px)`);
      parts.push(entry);
    }
    box.replaceChildren(...parts);
  }

  // ---- the scene and its changes ------------------------------------------------------

  async function reloadScene() {
    scene = await getJSON('/api/scene');
    $('scene-file').textContent = scene.file;
    document.title = 'whitted: ' + scene.file;
    buildForm(0);
    buildForm(1);
    view3d.setScene(scene);
    if (W.pixel) W.pixel = [Math.min(W.pixel[0], scene.width - 1), Math.min(W.pixel[1], scene.height - 1)];
  }

  async function poll() {
    let busy = false;
    try {
      const status = await getJSON('/api/status');
      if (status.error) {
        $('error-text').textContent = status.error;
        $('error').hidden = false;
      } else {
        $('error').hidden = true;
      }
      if (status.version !== version && !status.error) {
        version = status.version;
        W.version = version;
        await reloadScene();
        await startRender(0);
        if (compare) await startRender(1);
        if (W.pixel) loadPixel();
      }
      for (const i of compare ? [0, 1] : [0]) {
        const p = status.slots[i];
        if (!p || p.generation !== slots[i].generation) { busy = true; continue; }
        if (!p.finished) busy = true;
        const key = view + ':' + p.generation + ':' + p.rows_done + ':' + p.finished;
        if (p.rows_done !== slots[i].rows || slots[i].shown !== key) {
          slots[i].rows = p.rows_done;
          refreshImage(i, p);
        }
        if (i === 0) {
          $('progress-bar').style.width = (100 * p.rows_done / Math.max(1, p.height)) + '%';
          const rendered = p.finished ? `rendered in ${p.elapsed_ms.toFixed(0)} ms` : `rendering ${p.rows_done}/${p.height} rows`;
          const last = W.timings.clickToTree.length ? W.timings.clickToTree[W.timings.clickToTree.length - 1].ms : null;
          $('status').textContent = `${p.width}×${p.height} ${rendered}` + (last !== null ? ` · tree and steps in ${last.toFixed(0)} ms` : '');
        }
      }
    } catch (e) {
      $('status').textContent = 'the server does not answer: ' + e.message;
    }
    setTimeout(poll, busy ? 60 : 250);
  }

  // ---- the pixel, its tree, steps, SVG and diff ---------------------------------------

  function pixelAt(i, event) {
    const canvas = $('image-' + i);
    const rect = canvas.getBoundingClientRect();
    const x = Math.floor((event.clientX - rect.left) * canvas.width / rect.width);
    const y = Math.floor((event.clientY - rect.top) * canvas.height / rect.height);
    return [Math.max(0, Math.min(canvas.width - 1, x)), Math.max(0, Math.min(canvas.height - 1, y))];
  }

  function placeMarker(i) {
    const marker = $('marker-' + i);
    if (!W.pixel) { marker.hidden = true; return; }
    const s = slots[i].scale;
    const side = Math.max(6, s);
    marker.hidden = false;
    marker.style.left = (W.pixel[0] + 0.5) * s - side / 2 - 2 + 'px';
    marker.style.top = (W.pixel[1] + 0.5) * s - side / 2 - 2 + 'px';
    marker.style.width = side + 4 + 'px';
    marker.style.height = side + 4 + 'px';
    marker.dataset.pixel = W.pixel.join(',');
  }

  // The selected ray's path, from the eye to that ray, drawn over the picture: each
  // point where a ray of the path starts or ends, projected through the scene's camera.
  function project(p) {
    const c = scene.camera;
    const d = [p[0] - c.eye[0], p[1] - c.eye[1], p[2] - c.eye[2]];
    const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    const z = dot(d, c.forward);
    if (z <= 1e-9) return null;
    const h = Math.tan((c.fov_deg * Math.PI / 180) / 2);
    const w = h * scene.width / scene.height;
    const lr = dot(d, c.right) / dot(c.right, c.right) ** 0.5 / z;
    const lu = dot(d, c.up) / dot(c.up, c.up) ** 0.5 / z;
    return [(lr / w + 1) / 2 * scene.width, (1 - lu / h) / 2 * scene.height];
  }

  function drawPath() {
    for (const i of [0, 1]) {
      const svg = $('path-' + i);
      if (!svg) continue;
      svg.replaceChildren();
      if (!W.tree || !scene || W.tree.root) continue;
      const s = slots[i].scale;
      svg.setAttribute('width', scene.width * s);
      svg.setAttribute('height', scene.height * s);
      const path = window.WhittedTree.pathTo(W.tree.tree, W.selected);
      const points = [];
      for (const n of path) {
        if (!points.length) points.push(project(n.origin));
        const end = n.hit ? n.hit.point : (n.kind === 'shadow' && scene.lights[n.light] ? scene.lights[n.light].position : null);
        points.push(end ? project(end) : null);
      }
      let d = '';
      let pen = false;
      for (const p of points) {
        if (!p || !isFinite(p[0]) || !isFinite(p[1])) { pen = false; continue; }
        d += (pen ? 'L' : 'M') + (p[0] * s).toFixed(1) + ' ' + (p[1] * s).toFixed(1) + ' ';
        pen = true;
      }
      if (!d) continue;
      const ns = 'http://www.w3.org/2000/svg';
      for (const [stroke, width] of [['#000', 4], ['#facc15', 2]]) {
        const line = document.createElementNS(ns, 'path');
        line.setAttribute('d', d);
        line.setAttribute('fill', 'none');
        line.setAttribute('stroke', stroke);
        line.setAttribute('stroke-width', width);
        line.setAttribute('stroke-linejoin', 'round');
        svg.append(line);
      }
      svg.dataset.points = points.filter(Boolean).length;
    }
  }

  // What a whole-image view shows at the pixel under the mouse, asked of the server one
  // at a time (the latest position wins).
  let probing = false;
  let probeNext = null;
  async function probe(i, x, y) {
    if (probing) { probeNext = [i, x, y]; return; }
    probing = true;
    try {
      const a = await getJSON(`/api/probe?slot=${i}&x=${x}&y=${y}`);
      const v = a.values;
      const text = !v ? `${i ? 'B' : 'A'} pixel (${x}, ${y}) not rendered yet` :
        `${i ? 'B' : 'A'} pixel (${x}, ${y}) · depth ${v.depth} · ${v.rays} rays · ${v.tests} tests · object ${v.object === null ? 'none (background)' : v.object} · cut: ${v.cuts.length ? v.cuts.join(', ') : 'none'}`;
      if (view !== 'image') { $('hover').textContent = text; $('hover').dataset.probe = JSON.stringify([x, y]); }
    } catch (e) {
      $('hover').textContent = e.message;
    } finally {
      probing = false;
    }
    if (probeNext) { const n = probeNext; probeNext = null; probe(...n); }
  }

  function hover(i, event) {
    const [x, y] = pixelAt(i, event);
    if (view !== 'image') { probe(i, x, y); return; }
    const data = slots[i].picture;
    let text = `${i ? 'B' : 'A'} pixel (${x}, ${y})`;
    if (data && x < data.width && y < data.height) {
      const k = 4 * (y * data.width + x);
      const c = [data.data[k], data.data[k + 1], data.data[k + 2]];
      text += data.data[k + 3] ? ` colour (${c.map((v) => (v / 255).toFixed(3)).join(', ')}), 8-bit [${c.join(', ')}]` : ' not rendered yet';
    }
    $('hover').textContent = text;
  }

  function selectPixel(x, y) {
    W.pixel = [x, y];
    placeMarker(0);
    placeMarker(1);
    saveState();
    loadPixel();
  }

  function treeQuery(extra) {
    const q = settingsQuery(0);
    q.set('x', W.pixel[0]);
    q.set('y', W.pixel[1]);
    for (const [k, v] of Object.entries(extra || {})) q.set(k, v);
    return q;
  }

  // Shows that the tree is not (yet) of the marked pixel, so that the marker and the
  // tree never show two different pixels.
  function treeNotShown(x, y, message) {
    W.tree = null;
    W.treePixel = null;
    treePanel = null;
    $('tree').replaceChildren();
    $('tree').textContent = `pixel (${x}, ${y}): ${message}`;
    $('tree').classList.add('empty');
    $('tree-summary').textContent = '';
    delete $('tree-summary').dataset.nodes;
    $('breakdown').textContent = '';
    view3d.setTree(null, null, []);
    drawPath();
  }

  async function loadPixel(attempt) {
    const seq = ++pixelSeq;
    const started = performance.now();
    const [x, y] = W.pixel;
    let data;
    try {
      data = await getJSON('/api/tree?' + treeQuery({ node: W.selected }), undefined, true);
    } catch (e) {
      if (seq !== pixelSeq || e.status === 409) return;
      const busy = e.status === 503 && (attempt || 0) < 20;
      treeNotShown(x, y, busy ? 'the server is busy; trying again…' : e.message);
      if (busy) setTimeout(() => { if (seq === pixelSeq) loadPixel((attempt || 0) + 1); }, 250);
      return;
    }
    if (seq !== pixelSeq) return;
    W.tree = data;
    W.treePixel = [x, y];
    W.selected = data.steps ? data.steps.node : 1;
    treePanel = window.WhittedTree.render($('tree'), data, W.selected, selectNode, loadBranch);
    $('tree').dataset.pixel = x + ',' + y;
    const summary = $('tree-summary');
    summary.textContent = `pixel (${x}, ${y}) · ${data.nodes} rays · colour ${vec(data.tree.color)} · traced in ${data.trace_ms.toFixed(1)} ms` +
      (data.over_budget ? ` · over the tree budget of ${data.max_rays} rays` : '') +
      (data.sent < data.nodes ? ` · ${data.sent} sent, deeper branches when opened` : '');
    summary.dataset.nodes = data.nodes;
    view3d.setTree(data.tree, W.selected, data.objects);
    showBreakdown();
    drawPath();
    if (data.steps) showSteps(data.steps);
    const ms = performance.now() - started;
    W.timings.clickToTree.push({ pixel: [x, y], ms });
    W.lastClickMs = ms;
    saveState();
    loadSvg(seq);
    if (compare) loadDiff(seq);
  }

  // The branch below a ray the server sent folded.
  async function loadBranch(node) {
    const branch = await getJSON('/api/tree?' + treeQuery({ root: node.id }));
    view3d.addObjects(branch.objects);
    setTimeout(() => { view3d.setTree(W.tree.tree, W.selected); showBreakdown(); }, 0);
    return branch;
  }

  function showBreakdown() {
    if (!W.tree) return;
    window.WhittedBreakdown.render($('breakdown'), W.tree.tree, W.selected, (id) => selectNode(id, true));
  }

  function selectNode(id, fromBreakdown) {
    if (id === W.selected && !fromBreakdown) return;
    W.selected = id;
    if (treePanel) treePanel.select(id);
    view3d.select(id);
    markSvg();
    showBreakdown();
    drawPath();
    saveState();
    loadSteps(id, pixelSeq, false);
  }

  function showSteps(answer) {
    const id = answer.node;
    const node = window.WhittedTree.find(W.tree.tree, id);
    $('steps').textContent = answer.text;
    $('steps').classList.remove('empty');
    $('steps').dataset.node = id;
    $('steps-node').textContent = node ? `of #${id} (${node.kind}, depth ${node.depth})` : `of #${id}`;
    const folded = /\d+ (other )?objects? missed/.test(answer.text) && !answer.misses;
    $('misses').hidden = !folded;
  }

  async function loadSteps(id, seq, misses) {
    try {
      const answer = await getJSON('/api/explain?' + treeQuery(misses ? { node: id, misses: 1 } : { node: id }), undefined, true);
      if (seq !== pixelSeq || id !== W.selected) return;
      showSteps(answer);
    } catch (e) {
      if (e.status === 409) return;
      $('steps').textContent = e.message;
    }
  }

  async function loadSvg(seq) {
    const holder = $('svg-holder');
    try {
      const response = await api('/api/svg?' + treeQuery(), undefined, true);
      const text = await response.text();
      if (seq !== pixelSeq || response.status === 409) return;
      if (!response.ok) { holder.textContent = JSON.parse(text).error; return; }
      const doc = new DOMParser().parseFromString(text, 'image/svg+xml');
      holder.replaceChildren(document.importNode(doc.documentElement, true));
      holder.classList.remove('empty');
      markSvg();
    } catch (e) {
      holder.textContent = e.message;
    }
  }

  // Marks the selected ray's labels (#n) in the SVG.
  function markSvg() {
    const holder = $('svg-holder');
    for (const t of holder.querySelectorAll('.picked')) t.classList.remove('picked');
    const label = new RegExp('^#' + W.selected + '(\\D|$)');
    for (const t of holder.querySelectorAll('text')) if (label.test(t.textContent)) t.classList.add('picked');
  }

  // Two numbers printed with the digits that show how they differ: four decimals, or
  // as many significant digits as it takes for the two to print differently (at most
  // 17, enough for any two doubles).
  function differing(a, b) {
    if (a === b || typeof a !== 'number' || typeof b !== 'number') return [num(a), num(b)];
    let [sa, sb] = [num(a), num(b)];
    for (let p = 5; sa === sb && p <= 17; p++) [sa, sb] = [a.toPrecision(p), b.toPrecision(p)];
    return [sa, sb];
  }
  W.differing = differing;

  function values(a, b) {
    const one = (v) => (v === null ? '—' : typeof v === 'number' ? num(v) : Array.isArray(v) ? vec(v) : String(v));
    if (typeof a === 'number' && typeof b === 'number') return differing(a, b);
    if (Array.isArray(a) && Array.isArray(b) && a.length === b.length && a.every((x) => typeof x === 'number')) {
      const pairs = a.map((x, k) => differing(x, b[k]));
      return [`(${pairs.map((p) => p[0]).join(', ')})`, `(${pairs.map((p) => p[1]).join(', ')})`];
    }
    return [one(a), one(b)];
  }

  async function loadDiff(seq) {
    const q = treeQuery();
    for (const [k, v] of settingsQuery(1, 'b.')) q.set(k, v);
    try {
      const d = await getJSON('/api/diff?' + q, undefined, true);
      if (seq !== pixelSeq) return;
      const [ca, cb] = values(d.colors[0], d.colors[1]);
      const agree = d.count === 0 ? 'the trees agree' : `${d.count} ${d.count === 1 ? 'quantity differs' : 'quantities differ'}, first ${d.first.text}`;
      $('diff-summary').textContent = `A: ${d.nodes[0]} rays, colour ${ca} · B: ${d.nodes[1]} rays, colour ${cb} · ${d.rays_compared} compared · ${agree}`;
      const table = document.createElement('table');
      const head = table.insertRow();
      for (const h of ['ray', 'what differs', 'A', 'B', '|Δ|']) { const th = document.createElement('th'); th.textContent = h; head.append(th); }
      for (const c of d.differences) {
        const row = table.insertRow();
        // A ray only one tree has: it appeared in B or vanished from A.
        if (c.quantity === 'rays') row.className = c.a === null ? 'appeared' : 'vanished';
        const [va, vb] = values(c.a, c.b);
        for (const text of [c.ray, c.quantity, va, vb, c.delta === null ? '' : c.delta.toExponential(2)]) row.insertCell().textContent = text;
      }
      if (d.count > d.differences.length) table.insertRow().insertCell().textContent = `… and ${d.count - d.differences.length} more`;
      $('diff').replaceChildren(table);
    } catch (e) {
      if (e.status === 409) return;
      $('diff').textContent = e.message;
    }
  }

  // ---- the URL: pixel, ray, view and settings -----------------------------------------

  function saveState() {
    const q = settingsQuery(0);
    if (compare) {
      q.set('compare', '1');
      for (const [k, v] of settingsQuery(1, 'b.')) q.set(k, v);
    }
    if (view !== 'image') q.set('view', view);
    if (W.pixel) { q.set('x', W.pixel[0]); q.set('y', W.pixel[1]); }
    if (W.pixel && W.selected !== 1) q.set('node', W.selected);
    const url = location.pathname + (String(q) ? '?' + q : '');
    if (url !== location.pathname + location.search) history.replaceState(null, '', url);
  }

  // Puts the settings of the URL into slot `i`'s form (names after `prefix`).
  function loadSettings(q, i, prefix) {
    const form = $('settings-' + i);
    for (const e of form.elements) {
      if (!e.name) continue;
      const v = q.get(prefix + e.name);
      if (v === null) continue;
      if (e.name === 'effects') {
        const on = v === 'none' ? [] : v.split(',');
        e.checked = on.includes(e.value);
      } else {
        e.value = v;
      }
      e.dataset.touched = '1';
    }
  }

  function restoreState() {
    const q = new URLSearchParams(location.search);
    loadSettings(q, 0, '');
    if (q.get('compare') === '1') {
      compare = true;
      $('compare').checked = true;
      showCompare();
      loadSettings(q, 1, 'b.');
    }
    const v = q.get('view');
    if (v && [...$('view').options].some((o) => o.value === v)) { view = v; $('view').value = v; }
    const x = Number(q.get('x')), y = Number(q.get('y'));
    if (q.has('x') && q.has('y') && Number.isInteger(x) && Number.isInteger(y) && x >= 0 && y >= 0 && x < scene.width && y < scene.height) {
      W.pixel = [x, y];
      const node = Number(q.get('node'));
      if (Number.isInteger(node) && node > 0) W.selected = node;
    }
  }

  // ---- wiring ---------------------------------------------------------------------

  function showCompare() {
    $('figure-1').hidden = !compare;
    $('settings-1').hidden = !compare;
    $('diff-panel').hidden = !compare;
    $('caption-0').textContent = compare ? 'A' : '';
  }

  for (const i of [0, 1]) {
    const canvas = $('image-' + i);
    canvas.addEventListener('mousemove', (e) => hover(i, e));
    canvas.addEventListener('click', (e) => { canvas.focus(); selectPixel(...pixelAt(i, e)); });
    $('settings-' + i).addEventListener('change', (e) => { onSettings(i, e); saveState(); });
    $('settings-' + i).addEventListener('submit', (e) => e.preventDefault());
  }
  // The keyboard: on the picture, Enter or Space picks a pixel (the middle one first),
  // the arrow keys move it (with Shift, by 10).
  document.addEventListener('keydown', (e) => {
    if (!scene || ['INPUT', 'SELECT', 'TEXTAREA', 'BUTTON'].includes(e.target.tagName)) return;
    const onImage = e.target.classList && e.target.classList.contains('image');
    if (!onImage && (!W.pixel || e.target.closest('[role=tree], #view3d'))) return;
    const step = e.shiftKey ? 10 : 1;
    const moves = { ArrowLeft: [-step, 0], ArrowRight: [step, 0], ArrowUp: [0, -step], ArrowDown: [0, step], Enter: [0, 0], ' ': [0, 0] };
    const m = moves[e.key];
    if (!m) return;
    e.preventDefault();
    const from = W.pixel || [Math.floor(scene.width / 2), Math.floor(scene.height / 2)];
    const x = Math.max(0, Math.min(scene.width - 1, from[0] + (W.pixel ? m[0] : 0)));
    const y = Math.max(0, Math.min(scene.height - 1, from[1] + (W.pixel ? m[1] : 0)));
    selectPixel(x, y);
  });
  $('view').addEventListener('change', () => {
    view = $('view').value;
    for (const s of slots) s.shown = '';
    saveState();
  });
  $('compare').addEventListener('change', async () => {
    compare = $('compare').checked;
    showCompare();
    for (const s of slots) s.shown = '';
    saveState();
    if (compare) await startRender(1);
    if (W.pixel) loadPixel();
  });
  $('misses').addEventListener('click', () => loadSteps(W.selected, pixelSeq, true));
  // A new column width sizes the pictures again, in the next frame (sizing them in the
  // observer's own call could change the width it observes).
  let columnWidth = 0;
  new ResizeObserver(() => requestAnimationFrame(() => {
    const now = $('images').clientWidth;
    if (now === columnWidth) return;
    columnWidth = now;
    for (const i of [0, 1]) {
      const c = $('image-' + i);
      if (c.width > 1) sizeCanvas(i, c.width, c.height);
    }
  })).observe($('images'));

  (async function init() {
    try {
      await reloadScene();
      restoreState();
      const status = await getJSON('/api/status');
      version = status.version;
      W.version = version;
      // The server starts a render with the scene's own settings; take it if it is that.
      const first = status.slots[0];
      const own = first && first.version === version && Object.keys(DEFAULTS).every((k) => first.settings[k] === DEFAULTS[k]);
      if (own && [...settingsQuery(0)].length === 0) slots[0].generation = W.generations[0] = first.generation;
      else await startRender(0);
      if (compare) await startRender(1);
      W.sceneReady = true;
      if (W.pixel) { placeMarker(0); placeMarker(1); loadPixel(); }
    } catch (e) {
      $('status').textContent = 'cannot start: ' + e.message;
    }
    poll();
  })();
})();
