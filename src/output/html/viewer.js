// The file `whitted trace --html` writes: its data is in the page (the script element
// #data); a click on a ray of the tree, or on a part of the breakdown, shows that
// ray's steps and its breakdown, and marks it in the SVG. Nothing is fetched.
'use strict';

(function () {
  const $ = (id) => document.getElementById(id);
  const data = JSON.parse($('data').textContent);
  const W = (window.whitted = { errors: [], selected: 1, data });
  window.addEventListener('error', (e) => W.errors.push(String(e.message)));
  const num = (x) => { const s = x.toFixed(4); return /^-?[0.]+$/.test(s) ? s.replace('-', '') : s; };
  const [x, y] = data.tree.pixel;
  $('summary').textContent = `${data.scene} · pixel (${x}, ${y}) · ${data.nodes} rays · colour (${data.tree.color.map(num).join(', ')})`;

  let panel = null;
  function select(id) {
    W.selected = id;
    if (panel) panel.select(id);
    const node = window.WhittedTree.find(data.tree, id);
    const steps = data.steps[id];
    $('steps').textContent = steps || (data.steps_left_out ? `The steps of #${id} are not in this file: it keeps those of the first ${Object.keys(data.steps).length} rays (whitted explain --ray ${id} prints them).` : '');
    $('steps').classList.toggle('empty', !steps);
    $('steps').dataset.node = id;
    $('steps-node').textContent = node ? `of #${id} (${node.kind}, depth ${node.depth})` : '';
    window.WhittedBreakdown.render($('breakdown'), data.tree, id, select);
    for (const t of document.querySelectorAll('#svg-holder .picked')) t.classList.remove('picked');
    const label = new RegExp('^#' + id + '(\\D|$)');
    for (const t of document.querySelectorAll('#svg-holder text')) if (label.test(t.textContent)) t.classList.add('picked');
  }
  panel = window.WhittedTree.render($('tree'), data, 1, select);
  select(1);
  W.ready = true;
})();
