// "Why this colour?": the pixel's colour taken apart along the recursion of the lecture,
// color = Il + Ks·Is + Kt·It, one ray at a time. Each node's contribution (the
// tree's `contribution`, the part of the pixel from that node's own term) adds up over
// a subtree to that subtree's part of the pixel, so a ray's part splits exactly into
//   Il     its own term and its shadow rays' (the local intensity, weighted),
//   Ks·Is  the part of its reflection subtree,
//   Kt·It  the part of its refraction subtree,
// each shown as a segment of a bar as wide as its share of the pixel's luminance; a
// click on a segment goes down to that ray. The ray's own numbers (Il, and Is, It with
// the coefficient each was weighted by, child weight / weight) are listed beside.
// Shared by `whitted serve` and `whitted trace --html`.
'use strict';

window.WhittedBreakdown = (function () {
  const lum = (c) => 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
  const addc = (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
  const mulc = (a, s) => [a[0] * s, a[1] * s, a[2] * s];
  const ZERO = [0, 0, 0];
  const fmt = (x) => {
    const s = x.toFixed(4);
    return /^-?[0.]+$/.test(s) ? s.replace('-', '') : s;
  };
  const vec = (v) => `(${v.map(fmt).join(', ')})`;
  const pct = (x) => (x >= 0.1 || x === 0 ? x.toFixed(1) : x.toPrecision(2)) + ' %';

  function el(tag, cls, text) {
    const e = document.createElement(tag);
    if (cls) e.className = cls;
    if (text !== undefined) e.textContent = text;
    return e;
  }

  // Each node's subtree total: the sum of the contributions below and at it.
  function totals(tree) {
    const out = new Map();
    const walk = (n) => {
      let t = n.contribution;
      for (const c of n.children) t = addc(t, walk(c));
      if (n.folded > 0 && n.subtotal) t = n.subtotal;
      out.set(n.id, t);
      return t;
    };
    tree.samples.forEach(walk);
    return out;
  }

  // The parts of ray `node`'s share of the pixel: [{term, color, child, local}].
  function parts(node, sums) {
    let own = node.contribution;
    const out = [];
    for (const c of node.children) if (c.kind === 'shadow') own = addc(own, sums.get(c.id) || ZERO);
    out.push({ term: 'Il', what: 'local intensity (ambient, and each light through its shadow ray)', color: own, child: null });
    for (const [kind, term, what] of [['reflection', 'Ks·Is', 'reflection'], ['refraction', 'Kt·It', 'refraction']]) {
      const c = node.children.find((x) => x.kind === kind);
      if (c) out.push({ term, what, color: sums.get(c.id) || ZERO, child: c });
    }
    return out;
  }

  // Draws the breakdown of ray `id` of `tree` in `container`; `onSelect(id)` goes to
  // another ray.
  function render(container, tree, id, onSelect) {
    const sums = totals(tree);
    const pixelLum = lum(tree.color);
    const share = (c) => (pixelLum > 0 ? Math.max(0, 100 * lum(c) / pixelLum) : 0);
    const path = window.WhittedTree.pathTo(tree, id);
    const node = path[path.length - 1];
    container.replaceChildren();
    container.classList.remove('empty');
    if (!node) return;
    const crumbs = el('div', 'crumbs');
    crumbs.append('pixel ' + vec(tree.color));
    for (const n of path) {
      crumbs.append(' › ');
      const b = el('button', 'crumb', `#${n.id} ${n.kind}`);
      b.type = 'button';
      b.addEventListener('click', () => onSelect(n.id));
      crumbs.append(b);
    }
    container.append(crumbs);
    const total = sums.get(node.id) || ZERO;
    container.append(el('div', 'subtotal', `#${node.id} and the rays below it give ${vec(total)}: ${pct(share(total))} of the pixel`));
    const bar = el('div', 'bar');
    bar.setAttribute('role', 'group');
    bar.setAttribute('aria-label', `the parts of #${node.id}'s share of the pixel`);
    const list = el('table', 'terms');
    const head = list.insertRow();
    for (const h of ['term', 'part of the pixel', 'share', 'this ray\'s own numbers']) head.append(el('th', '', h));
    for (const p of parts(node, sums)) {
      const s = share(p.color);
      const seg = el(p.child ? 'button' : 'span', 'seg seg-' + (p.child ? p.child.kind : 'local'));
      seg.style.width = Math.min(100, s) + '%';
      seg.title = `${p.term}: ${vec(p.color)}, ${pct(s)} of the pixel` + (p.child ? ` (go to #${p.child.id})` : '');
      seg.dataset.term = p.term;
      if (p.child) {
        seg.type = 'button';
        seg.addEventListener('click', () => onSelect(p.child.id));
      }
      bar.append(seg);
      const row = list.insertRow();
      row.dataset.term = p.term;
      const term = row.insertCell();
      if (p.child) {
        const go = el('button', 'go', `${p.term} → #${p.child.id}`);
        go.type = 'button';
        go.addEventListener('click', () => onSelect(p.child.id));
        term.append(go);
      } else {
        term.textContent = p.term;
      }
      row.insertCell().textContent = vec(p.color);
      row.insertCell().textContent = pct(s);
      row.insertCell().textContent = ownNumbers(node, p);
    }
    container.append(bar, list);
    container.dataset.node = node.id;
  }

  // What the lecture's recursion has at this ray for one term.
  function ownNumbers(node, p) {
    if (!p.child) return node.local ? `Il = ${vec(node.local)}` : (node.hit ? '' : 'a miss: the background');
    const k = node.weight > 0 ? p.child.weight / node.weight : 0;
    const name = p.term[0] === 'K' && p.term[1] === 's' ? ['Ks', 'Is'] : ['Kt', 'It'];
    return `${name[1]} = ${vec(p.child.color)}, ${name[0]} = ${fmt(k)}, ${p.term} = ${vec(mulc(p.child.color, k))}`;
  }

  return { render, totals, parts };
})();
