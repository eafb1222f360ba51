#include "reports/html/page_assets.h"

namespace lr::html {

std::string_view PageStyle() {
  return R"css(
body { font-family: Helvetica, Arial, sans-serif; margin: 0; color: #222; background: #fafafa; }
header { background: #2b3a4a; color: #fff; padding: 12px 24px; }
header h1 { margin: 0; font-size: 22px; }
header p { margin: 4px 0 0; font-size: 13px; color: #cfd8e3; }
nav { background: #e8edf2; padding: 6px 24px; font-size: 14px; position: sticky; top: 0; z-index: 2; }
nav a { margin-right: 16px; color: #1d4f85; text-decoration: none; }
section { padding: 8px 24px 16px; border-bottom: 1px solid #ddd; }
h2 { font-size: 19px; margin: 12px 0 8px; }
h3 { font-size: 15px; margin: 10px 0 6px; }
h4 { font-size: 13px; margin: 6px 0 2px; }
table { border-collapse: collapse; font-size: 13px; margin: 4px 0 10px; }
th, td { border: 1px solid #ccc; padding: 3px 7px; text-align: left; vertical-align: top; }
th { background: #eef1f4; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
.hidden { display: none !important; }
body.test-view section:not(#execution) { display: none; }
.empty { color: #666; font-style: italic; }
#verdict { display: inline-block; padding: 4px 12px; border-radius: 4px; font-weight: bold; }
#verdict.pass { background: #d5f0d5; color: #145214; }
#verdict.fail { background: #f6d0d0; color: #7a1010; }
.finding { background: #fff; border: 1px solid #ddd; border-left: 5px solid #999; margin: 8px 0; padding: 6px 10px; }
.finding.sev-error { border-left-color: #c62828; }
.finding.sev-warning { border-left-color: #e0a000; }
.finding.sev-note { border-left-color: #3a7bd5; }
.finding .head { font-weight: bold; }
.sev-error .severity { color: #c62828; }
.sev-warning .severity { color: #a86f00; }
.sev-note .severity { color: #3a7bd5; }
.finding .location { font-family: monospace; font-size: 12px; color: #555; }
pre.excerpt { background: #f4f4f4; padding: 4px 8px; margin: 4px 0; font-size: 12px; overflow-x: auto; }
pre.excerpt .ln { color: #888; }
pre.excerpt mark { background: #ffe08a; }
pre.source { background: #fff; border: 1px solid #ddd; padding: 6px 10px; font-size: 12px; overflow-x: auto; }
.action { border-top: 2px solid #ccc; margin-top: 8px; }
.finding ul, .finding ol { margin: 2px 0; font-size: 13px; }
.finding .help { color: #145214; font-size: 13px; margin: 2px 0; }
.net svg { max-width: 100%; height: auto; }
.node.kind-action path, .node.kind-action polygon { fill: #f4f6f8; }
.node.kind-skill path, .node.kind-skill polygon { fill: #e6f0fa; }
.node.kind-task path, .node.kind-task polygon { fill: #ebe6fa; }
.node.kind-process path, .node.kind-process polygon { fill: #f7e9f2; }
.node.kind-outcome path, .node.kind-outcome polygon { fill: #f0f0f0; }
.node.sev-note path, .node.sev-note polygon, .node.sev-note ellipse { fill: #d6e8fa; stroke: #3a7bd5; stroke-width: 2; }
.node.sev-warning path, .node.sev-warning polygon, .node.sev-warning ellipse { fill: #fde8b0; stroke: #c08000; stroke-width: 2; }
.node.sev-error path, .node.sev-error polygon, .node.sev-error ellipse { fill: #f8c8c8; stroke: #c62828; stroke-width: 2; }
.node.unreachable { opacity: 0.55; }
.node.unreachable path, .node.unreachable polygon { stroke-dasharray: 4 3; }
.edge.dead path { stroke: #c62828; stroke-dasharray: 5 4; }
.edge.dead polygon { fill: #c62828; stroke: #c62828; }
.edge.dead text { fill: #c62828; }
.edge.sev-note path { stroke: #3a7bd5; stroke-width: 2; }
.edge.sev-note polygon { fill: #3a7bd5; stroke: #3a7bd5; }
.edge.sev-warning path { stroke: #c08000; stroke-width: 2; }
.edge.sev-warning polygon { fill: #c08000; stroke: #c08000; }
.edge.sev-error path { stroke: #c62828; stroke-width: 2; }
.edge.sev-error polygon { fill: #c62828; stroke: #c62828; }
.edge.sev-error text { fill: #c62828; }
.node.active path, .node.active polygon, .node.active ellipse { fill: #9cc8ff; stroke: #0b57d0; stroke-width: 3; }
.node.active-parent path, .node.active-parent polygon { stroke: #0b57d0; stroke-width: 2.5; }
.legend span { display: inline-block; margin-right: 12px; font-size: 12px; }
.swatch { display: inline-block; width: 12px; height: 12px; border: 1px solid #999; vertical-align: middle; margin-right: 3px; }
svg.chart text { font-size: 11px; fill: #333; }
svg.chart rect.bar { fill: #7a9cc6; }
svg.chart rect.bar.ok { fill: #4caf50; }
svg.chart rect.bar.fail { fill: #e57373; }
svg.chart rect.frame { fill: none; stroke: #bbb; }
svg.chart line.tick { stroke: #666; }
svg.chart line.grid { stroke: #e4e4e4; }
svg.chart .tick-label { font-size: 10px; fill: #444; }
svg.chart .axis-title { font-size: 11px; fill: #333; }
svg.chart line.minimum { stroke: #e0a000; stroke-width: 1.5; stroke-dasharray: 5 3; }
svg.chart .minimum-label { font-size: 10px; fill: #a86f00; }
svg.chart polyline.profile { fill: none; stroke: #1d4f85; stroke-width: 1.5; }
svg.chart circle.collision { fill: #c62828; }
table.motions td.plot { min-width: 420px; }
table.motions td.verdict .why { font-size: 12px; color: #555; max-width: 320px; margin-top: 2px; }
.controls { margin: 6px 0; }
.controls .slider { width: 420px; vertical-align: middle; }
.exec-grid { display: flex; flex-wrap: wrap; gap: 12px; }
.views { display: flex; gap: 8px; }
figure.view { margin: 0; }
figure.view figcaption { font-size: 11px; color: #666; text-align: center; }
svg.workcell { width: 340px; height: 300px; background: #fff; border: 1px solid #ccc; }
svg.workcell .body { stroke-width: 2; }
svg.workcell .obstacle { fill: #d8d8d8; stroke: #999; }
svg.workcell .object { fill: #ffe08a; stroke: #b58a00; }
svg.workcell .held { fill: #ffb74d; stroke: #c66900; }
svg.workcell .robot { fill: #90b4e0; stroke: #2b5c9a; fill-opacity: 0.75; }
svg.workcell .tool { fill: #7fc8a9; stroke: #2e7d5b; fill-opacity: 0.8; }
svg.workcell .tcp { fill: #c62828; }
table.state td { font-family: monospace; font-size: 12px; min-width: 160px; }
.exec-diagrams { display: flex; flex-direction: column; }
.exec-net svg { max-width: 100%; height: auto; }
/* The numbers of the second column sit in the gap: wider than the list's indent, so that a
   highlighted row never runs under them; a long path wraps inside its column. */
ol.steps { font-family: monospace; font-size: 12px; columns: 2; padding-left: 3.5em; column-gap: 4em; }
ol.steps li { cursor: pointer; overflow-wrap: anywhere; break-inside: avoid; }
ol.steps li.current { background: #9cc8ff; }
)css";
}

std::string_view PageScript() {
  return R"js(
(function () {
  'use strict';
  var SVGNS = 'http://www.w3.org/2000/svg';

  // Diagrams: one net at a time; `#net-K` (a clicked node, the list) selects net K.
  var nets = Array.prototype.slice.call(document.querySelectorAll('#diagrams .net'));
  var actions = Array.prototype.slice.call(document.querySelectorAll('#diagrams .action'));
  function showAction(k) {
    actions.forEach(function (a) { a.classList.toggle('hidden', a.id !== 'action-' + k); });
  }
  function showNet(k) {
    showAction(-1);
    nets.forEach(function (n) { n.classList.toggle('hidden', n.getAttribute('data-net') !== String(k)); });
    var list = document.getElementById('net-select');
    if (list) list.value = String(k);
    document.body.setAttribute('data-shown-net', String(k));
  }
  var list = document.getElementById('net-select');
  if (list) list.addEventListener('change', function () { location.hash = '#net-' + list.value; });

  // Execution view.
  var traces = typeof LR_TRACES === 'undefined' ? [] : LR_TRACES;
  var current = 0;
  var timer = null;
  function fmt(v, d) { return v === null || v === undefined ? '' : Number(v).toFixed(d); }
  function clearActive() {
    document.querySelectorAll('.node.active, .node.active-parent').forEach(function (e) {
      e.classList.remove('active');
      e.classList.remove('active-parent');
    });
  }
  function drawBodies(svg, bodies, index, tcpPoint) {
    if (!svg) return;
    while (svg.firstChild) svg.removeChild(svg.firstChild);
    bodies.forEach(function (b) {
      var p = document.createElementNS(SVGNS, 'path');
      p.setAttribute('class', 'body ' + b[0]);
      p.setAttribute('d', b[index]);
      var title = document.createElementNS(SVGNS, 'title');
      title.textContent = b[1];
      p.appendChild(title);
      svg.appendChild(p);
    });
    if (tcpPoint) {
      var c = document.createElementNS(SVGNS, 'circle');
      c.setAttribute('class', 'tcp');
      c.setAttribute('cx', tcpPoint[0]);
      c.setAttribute('cy', tcpPoint[1]);
      c.setAttribute('r', '8');
      svg.appendChild(c);
    }
  }
  function render(t, s) {
    var trace = traces[t];
    if (!trace || trace.steps.length === 0) return;
    s = Math.max(0, Math.min(trace.steps.length - 1, s));
    var step = trace.steps[s];
    var slider = document.getElementById('slider-' + t);
    if (slider) slider.value = String(s);
    var label = document.getElementById('step-label-' + t);
    if (label) label.textContent = 'step ' + s + ' of ' + (trace.steps.length - 1) + ': ' + step.path + ':' + step.outcome;
    var state = document.getElementById('state-' + t);
    if (state) {
      var fields = {
        action: step.action, chain: step.chain.join(' \u25b8 '), call: step.call, kind: step.kind,
        outcome: step.outcome, time: fmt(step.time, 3) + ' s (this step ' + fmt(step.duration, 3) + ' s)',
        held: step.held || '\u2014',
        clearance: step.clearance === null ? '\u2014' : fmt(step.clearance * 1000, 1) + ' mm',
        tcp: step.tcp ? '(' + step.tcp.map(function (v) { return fmt(v * 1000, 1); }).join(', ') + ') mm, rpy (' +
          step.rpy.map(function (v) { return fmt(v, 1); }).join(', ') + ') deg' : 'not known',
        note: step.note || ''
      };
      state.querySelectorAll('td[data-field]').forEach(function (td) { td.textContent = fields[td.getAttribute('data-field')]; });
      state.querySelectorAll('td[data-joint]').forEach(function (td) {
        var j = Number(td.getAttribute('data-joint'));
        td.textContent = step.q ? fmt(step.q[j], 2) + ' deg' : 'not known';
      });
    }
    var tcpTop = step.tcp ? [step.tcp[0] * 1000, -step.tcp[1] * 1000] : null;
    var tcpSide = step.tcp ? [step.tcp[0] * 1000, -step.tcp[2] * 1000] : null;
    drawBodies(document.getElementById('top-' + t + '-moving'), step.bodies, 2, tcpTop);
    drawBodies(document.getElementById('side-' + t + '-moving'), step.bodies, 3, tcpSide);
    clearActive();
    var ids = [];
    var shown = {};
    step.active.forEach(function (a, level) {
      if (a[0] < 0) return;
      shown[a[0]] = level + 1;
      var cls = level === step.active.length - 1 ? 'active' : 'active-parent';
      ['d-' + a[0] + '-' + a[1], 'x' + t + '-' + a[0] + '-' + a[1]].forEach(function (id) {
        var e = document.getElementById(id);
        if (e) { e.classList.add(cls); ids.push(id); }
      });
    });
    var diagrams = document.getElementById('exec-diagrams-' + t);
    if (diagrams) {
      // The process on top, then the task, the skill: the chain's order.
      diagrams.querySelectorAll('.exec-net').forEach(function (d) {
        var level = shown[d.getAttribute('data-net')];
        d.classList.toggle('hidden', !level);
        d.style.order = String(level || 0);
      });
    }
    document.querySelectorAll('#trace-' + t + ' ol.steps li').forEach(function (li) {
      li.classList.toggle('current', li.getAttribute('data-step') === String(s));
    });
    document.body.setAttribute('data-active-trace', String(t));
    document.body.setAttribute('data-active-step', String(s));
    document.body.setAttribute('data-active-action', step.path);
    document.body.setAttribute('data-active-nodes', ids.join(' '));
  }
  function stop(t) {
    if (timer !== null) { clearInterval(timer); timer = null; }
    var b = document.getElementById('play-' + t);
    if (b) b.textContent = 'play';
  }
  function selectTrace(t) {
    stop(current);
    current = t;
    document.querySelectorAll('#execution .trace').forEach(function (d) {
      d.classList.toggle('hidden', d.id !== 'trace-' + t);
    });
    var select = document.getElementById('trace-select');
    if (select) select.value = String(t);
    render(t, 0);
  }
  traces.forEach(function (trace, t) {
    var slider = document.getElementById('slider-' + t);
    if (slider) slider.addEventListener('input', function () { stop(t); render(t, Number(slider.value)); });
    var play = document.getElementById('play-' + t);
    if (play) play.addEventListener('click', function () {
      if (timer !== null) { stop(t); return; }
      var s = Number(slider.value);
      if (s >= trace.steps.length - 1) s = -1;
      play.textContent = 'pause';
      timer = setInterval(function () {
        s += 1;
        render(t, s);
        if (s >= trace.steps.length - 1) stop(t);
      }, 700);
    });
    document.querySelectorAll('#trace-' + t + ' ol.steps li').forEach(function (li) {
      li.addEventListener('click', function () { stop(t); render(t, Number(li.getAttribute('data-step'))); });
    });
  });
  var select = document.getElementById('trace-select');
  if (select) select.addEventListener('change', function () { selectTrace(Number(select.value)); });

  function onHash() {
    var hash = location.hash.replace(/^#/, '');
    var net = /^net-(\d+)$/.exec(hash);
    if (net) { showNet(Number(net[1])); return; }
    // An action node: its source below the net it was clicked in.
    var action = /^action-(\d+)$/.exec(hash);
    if (action) { showAction(Number(action[1])); return; }
    // The test hook: `#test-step=N[&trace=T]` shows step N, so a DOM dump shows its highlight.
    var test = /(?:^|&)test-step=(\d+)/.exec(hash);
    if (test) {
      var t = /(?:^|&)trace=(\d+)/.exec(hash);
      var which = t ? Number(t[1]) : 0;
      if (which !== current) selectTrace(which);
      render(which, Number(test[1]));
      // Screenshots of the hook show the execution view first (headless Chromium captures the
      // top of the page).
      document.body.classList.add('test-view');
    }
  }
  window.addEventListener('hashchange', onHash);
  if (nets.length > 0) showNet(0);
  if (traces.length > 0) selectTrace(0);
  onHash();
})();
)js";
}

}  // namespace lr::html
