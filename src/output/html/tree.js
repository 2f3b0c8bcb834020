// The ray tree panel: one row per ray, collapsible, with the same line as
// `whitted trace` prints, a swatch of the colour it returns and a bar of its
// contribution to the pixel. Subtrees are built when first opened, so a deep tree
// costs only what is shown; a branch the server sent folded (`folded`: its number of
// rays) is fetched when opened. It is an ARIA tree: the selected row is the one in the
// tab order, the arrow keys move (Up, Down), open and close (Right, Left), Home and End
// go to the first and last row. Shared by `whitted serve` and `whitted trace --html`.
'use strict';

window.WhittedTree = (function () {
  const OPEN_ALL_UP_TO = 400;  // trees with at most this many rays open fully
  const OPEN_DEPTH = 3;        // larger ones open down to this depth

  function rgb(c) {
    const q = (v) => Math.round(255 * Math.min(1, Math.max(0, v)));
    return `rgb(${q(c[0])}, ${q(c[1])}, ${q(c[2])})`;
  }

  function luminance(c) { return 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2]; }

  function el(tag, cls, text) {
    const e = document.createElement(tag);
    if (cls) e.className = cls;
    if (text !== undefined) e.textContent = text;
    return e;
  }

  // Builds the panel for `data` (the /api/tree answer) in `container`. `onSelect(id)`
  // is called when a row is chosen; `load(node)`, if given, returns a promise of the
  // branch below a folded node ({tree, info}).
  function render(container, data, selected, onSelect, load) {
    const info = new Map(data.info.map((i) => [i.id, i]));
    const pixelLum = Math.max(1e-12, luminance(data.tree.color));
    const openAll = data.nodes <= OPEN_ALL_UP_TO;
    const rows = new Map();
    const parents = new Map();

    function hasChildren(node) { return node.children.length > 0 || node.folded > 0; }

    function setOpen(li, open) {
      li.classList.toggle('collapsed', !open);
      li.setAttribute('aria-expanded', String(open));
      li.querySelector(':scope > .row > .toggle').textContent = open ? '▾' : '▸';
    }

    function row(node) {
      const li = el('li');
      li.dataset.id = node.id;
      li.setAttribute('role', 'treeitem');
      li.setAttribute('aria-level', String(node.depth));
      li.setAttribute('aria-selected', 'false');
      li.tabIndex = -1;
      const r = el('div', 'row');
      r.dataset.id = node.id;
      const toggle = el('span', 'toggle', hasChildren(node) ? '▾' : '');
      toggle.setAttribute('aria-hidden', 'true');
      r.appendChild(toggle);
      const swatch = el('span', 'swatch');
      swatch.style.background = rgb(node.color);
      swatch.title = 'the colour this ray returns';
      r.appendChild(swatch);
      const line = el('span', 'line');
      const i = info.get(node.id) || { line: '#' + node.id, cut: null };
      const text = i.line;
      const head = text.match(/^(#\d+) (\w+)/);
      if (head) {
        line.appendChild(el('span', 'id', head[1] + ' '));
        line.appendChild(el('span', 'kind-' + head[2], head[2]));
        line.appendChild(document.createTextNode(text.slice(head[0].length)));
      } else {
        line.textContent = text;
      }
      if (i.cut) line.appendChild(el('span', 'cut', ' — ' + i.cut));
      if (node.folded > 0) line.appendChild(el('span', 'folded', ` (${node.folded} more rays below, sent when opened)`));
      r.appendChild(line);
      const share = el('span', 'share');
      share.title = 'its contribution to the pixel, as a share of the pixel\'s luminance';
      const fill = el('div');
      fill.style.width = Math.min(100, 100 * Math.max(0, luminance(node.contribution)) / pixelLum) + '%';
      share.appendChild(fill);
      r.appendChild(share);
      li.appendChild(r);
      rows.set(node.id, li);
      li._node = node;
      li._built = false;
      if (hasChildren(node)) {
        const open = node.children.length > 0 && (openAll || node.depth < OPEN_DEPTH);
        if (open) build(li); else setOpen(li, false);
        if (open) li.setAttribute('aria-expanded', 'true');
      }
      toggle.addEventListener('click', (ev) => { ev.stopPropagation(); flip(li); });
      r.addEventListener('click', () => { focusRow(li); onSelect(node.id); });
      return li;
    }

    function build(li) {
      li._built = true;
      const ul = el('ul');
      ul.setAttribute('role', 'group');
      for (const child of li._node.children) {
        parents.set(child.id, li);
        ul.appendChild(row(child));
      }
      li.appendChild(ul);
    }

    // Opens or closes a row's branch, fetching a folded one first.
    async function flip(li) {
      const node = li._node;
      if (!hasChildren(node)) return;
      const open = li.classList.contains('collapsed');
      if (open && node.folded > 0 && load) {
        const branch = await load(node);
        const got = branch.tree.samples[0];
        node.children = got.children;
        delete node.folded;
        for (const i of branch.info) info.set(i.id, i);
        const folded = li.querySelector(':scope > .row .folded');
        if (folded) folded.remove();
      }
      if (open && !li._built) build(li);
      setOpen(li, open);
    }

    // Opens the branches down to ray `id` (building them if needed) and returns its item.
    function reveal(id) {
      if (rows.has(id)) return rows.get(id);
      for (const node of pathTo(data.tree, id)) {
        const li = rows.get(node.id);
        if (li && !li._built && node.children.length) build(li);
      }
      return rows.get(id);
    }

    // Scrolls the tree panel (never the page) to show a row.
    function scrollRow(r) {
      const c = container.getBoundingClientRect(), b = r.getBoundingClientRect();
      if (b.top < c.top) container.scrollTop -= c.top - b.top;
      else if (b.bottom > c.bottom) container.scrollTop += Math.min(b.top - c.top, b.bottom - c.bottom);
    }

    function visible() {
      return [...container.querySelectorAll('[role=treeitem]')].filter((li) => li.offsetParent !== null);
    }

    function focusRow(li) {
      for (const other of container.querySelectorAll('[role=treeitem][tabindex="0"]')) other.tabIndex = -1;
      li.tabIndex = 0;
      li.focus({ preventScroll: true });
      scrollRow(li.querySelector(':scope > .row'));
    }

    function move(li) {
      if (!li) return;
      focusRow(li);
      onSelect(Number(li.dataset.id));
    }

    container.onkeydown = (e) => {
      const li = e.target.closest && e.target.closest('[role=treeitem]');
      if (!li || !container.contains(li)) return;
      const list = visible();
      const at = list.indexOf(li);
      const node = li._node;
      const expanded = li.getAttribute('aria-expanded') === 'true';
      const keys = {
        ArrowDown: () => move(list[at + 1]),
        ArrowUp: () => move(list[at - 1]),
        Home: () => move(list[0]),
        End: () => move(list[list.length - 1]),
        ArrowRight: () => {
          if (hasChildren(node) && !expanded) flip(li);
          else if (expanded) move(rows.get(node.children[0].id));
        },
        ArrowLeft: () => {
          if (expanded) flip(li);
          else move(parents.get(node.id));
        },
        Enter: () => onSelect(node.id),
        ' ': () => onSelect(node.id),
      };
      if (!keys[e.key]) return;
      e.preventDefault();
      e.stopPropagation();
      keys[e.key]();
    };

    const top = el('ul');
    top.setAttribute('role', 'group');
    for (const sample of data.tree.samples) top.appendChild(row(sample));
    container.replaceChildren(top);
    container.classList.remove('empty');
    container.classList.add('tree');
    container.setAttribute('role', 'tree');
    container.setAttribute('aria-label', 'the ray tree of the pixel');

    const api = {
      select(id) {
        for (const r of container.querySelectorAll('.row.selected')) r.classList.remove('selected');
        for (const r of container.querySelectorAll('[aria-selected=true]')) r.setAttribute('aria-selected', 'false');
        const li = reveal(id);
        if (!li) return;
        let up = li;
        while ((up = parents.get(Number(up.dataset.id)))) setOpen(up, true);
        const r = li.querySelector(':scope > .row');
        r.classList.add('selected');
        li.setAttribute('aria-selected', 'true');
        for (const other of container.querySelectorAll('[role=treeitem][tabindex="0"]')) other.tabIndex = -1;
        li.tabIndex = 0;
        scrollRow(r);
      },
      focus() {
        const li = container.querySelector('[role=treeitem][tabindex="0"]');
        if (li) li.focus();
      },
    };
    api.select(selected);
    return api;
  }

  // The nodes from the viewing ray down to ray `id`.
  function pathTo(tree, id) {
    const path = [];
    function walk(node) {
      path.push(node);
      if (node.id === id) return true;
      for (const c of node.children) if (walk(c)) return true;
      path.pop();
      return false;
    }
    for (const s of tree.samples) if (walk(s)) return path;
    return [];
  }

  function find(tree, id) {
    const path = pathTo(tree, id);
    return path.length ? path[path.length - 1] : null;
  }

  return { render, pathTo, find, rgb, luminance };
})();
