// vfix view: the page's connection to the engine's view server
// (docs/view.md) and its panels. Read-only unless the server's hello says
// changes are allowed (then the parameters are fields that send `set`).
// Reconnects every second after the connection drops, so a restarted
// engine is picked up without a reload.
import { Scene3D, FIXTURE_COLOURS, elementText } from './scene3d.js';
import { Plots } from './plots.js';

const $ = (id) => document.getElementById(id);
const RECONNECT_MS = 1000;
const MAX_EVENTS = 500;

// What the browser test reads (docs/view.md, "What the page exposes").
const view = {
  connected: false, framesReceived: 0, lastFrame: null, meshesDrawn: 0, errors: [],
  reconnects: 0, source: null, hello: null, scene: null, events: [], contacts: 0, ended: null,
  setResults: [],
  warnings: 0,
};
window.vfixView = view;
window.addEventListener('error', (e) => view.errors.push(`uncaught: ${e.message}`));
window.addEventListener('unhandledrejection', (e) => view.errors.push(`unhandled rejection: ${e.reason}`));

function fail(where, err) {
  const text = `${where}: ${err && err.message ? err.message : err}`;
  view.errors.push(text);
  addEvent({ t: view.lastFrame ? view.lastFrame.t : 0, kind: 'error', text });
}

const scene3d = new Scene3D($('canvas'), $('tooltip'));
view.three = scene3d;  // the test projects the mesh with the page's own camera
const plots = new Plots($('plot-force'), $('plot-distance'), $('plot-slave'));
let fixtureNames = [];
let fixtureRows = [];
let ws = null;
let everOpened = false;
let lastMode = null;

// ---- the status bar --------------------------------------------------------
const sig4 = (x) => (Number.isFinite(x) ? x.toPrecision(4) : '-');
const norm = (f) => (f ? Math.hypot(f[0], f[1], f[2]) : NaN);
const mmText = (d) => (d === null || d === undefined || !Number.isFinite(d) ? '-' : (d * 1000).toFixed(2));

function setLink(up, text) {
  const el = $('link');
  el.className = `link ${up ? 'up' : 'down'}`;
  el.textContent = text;
}

function showFrame(f) {
  $('time').textContent = Number.isFinite(f.t) ? f.t.toFixed(3) : '-';
  $('mode').textContent = f.mode ?? '-';
  $('ramping').hidden = !f.ramping;
  $('master-force').textContent = sig4(norm(f.master && f.master.f));
  $('slave-force').textContent = f.slave ? sig4(norm(f.slave.f)) : '-';
  const d = f.distance || {};
  $('d-surface').textContent = mmText(d.surface);
  $('d-path').textContent = mmText(d.path);
  // the run's final frame comes as a kept message, without a count
  if (f.dropped !== undefined) $('dropped').textContent = String(f.dropped);
  // The scan's progress while a mode follows the scan plan (docs/view.md);
  // the last value stays once the scan is over.
  if (f.scan && Number.isFinite(f.scan.progress)) {
    $('scan-field').hidden = false;
    $('scan-progress').textContent = (100 * f.scan.progress).toFixed(1);
  }
  if (!scrubbing && view.source === 'replay') {
    $('scrub').value = String(f.t);
    $('scrub-text').textContent = `${f.t.toFixed(3)} s`;
  }
  // A replay's playhead is shared by every page (docs/view.md): show its
  // state, whoever changed it (or the end of the bag, where it stops).
  if (f.replay) {
    playing = !!f.replay.playing;
    $('play').textContent = playing ? 'pause' : 'play';
    if (Number.isFinite(f.replay.speed)) {
      const sel = $('speed');
      const opt = [...sel.options].find((o) => Number(o.value) === f.replay.speed);
      if (opt && sel.value !== opt.value && document.activeElement !== sel) sel.value = opt.value;
    }
  }
  if (lastMode !== f.mode) lastMode = f.mode;
}

// ---- the side panel ----------------------------------------------------------
function buildFixtures(list) {
  const box = $('fixtures');
  box.replaceChildren();
  fixtureRows = [];
  if (!list.length) { box.innerHTML = '<p class="muted">no fixtures</p>'; return; }
  for (const fx of list) {
    const div = document.createElement('div');
    div.className = 'fixture inactive';
    div.style.setProperty('--c', FIXTURE_COLOURS[fx.index % FIXTURE_COLOURS.length]);
    div.innerHTML = `<span class="name"></span> <span class="plugin muted"></span>
      <span class="tag state">inactive</span><span class="tag chosen" hidden>chosen</span>
      <div class="force muted">|f| - N</div><table class="gains"></table>`;
    div.querySelector('.name').textContent = fx.name;
    div.querySelector('.plugin').textContent = fx.plugin ? `(${fx.plugin})` : '';
    box.appendChild(div);
    fixtureRows[fx.index] = div;
  }
}

const gainCell = (x, d) => `<td>${Number.isFinite(x) ? x.toFixed(d) : '-'}</td>`;

function updateFixtures(frame) {
  const seen = new Set();
  for (const fx of frame.fixtures || []) {
    const row = fixtureRows[fx.index];
    if (!row) continue;
    seen.add(fx.index);
    row.classList.toggle('inactive', !fx.active);
    row.querySelector('.state').textContent = fx.active ? 'active' : 'inactive';
    row.querySelector('.chosen').hidden = !fx.chosen;
    row.querySelector('.force').textContent = `|f| ${sig4(norm(fx.f))} N, ${(fx.elements || []).length} element(s)`;
    const el = (fx.elements || [])[0];
    row.querySelector('.gains').innerHTML = el
      ? `<tr><th></th><th>x</th><th>y</th><th>z</th></tr>
         <tr><th>k+ N/m</th>${el.k_pos.map((x) => gainCell(x, 0)).join('')}</tr>
         <tr><th>k- N/m</th>${el.k_neg.map((x) => gainCell(x, 0)).join('')}</tr>
         <tr><th>b+ Ns/m</th>${el.b_pos.map((x) => gainCell(x, 1)).join('')}</tr>
         <tr><th>a+ N</th>${el.a_pos.map((x) => gainCell(x, 3)).join('')}</tr>`
      : '';
  }
  fixtureRows.forEach((row, i) => {
    if (row && !seen.has(i)) { row.classList.add('inactive'); row.querySelector('.state').textContent = 'inactive'; }
  });
}

scene3d.onHover = (info) => {
  fixtureRows.forEach((r) => r && r.classList.remove('hover'));
  if (info && fixtureRows[info.fixture]) {
    fixtureRows[info.fixture].classList.add('hover');
    fixtureRows[info.fixture].title = elementText(info);
  }
};

function showModels() {
  const box = $('models');
  box.replaceChildren();
  for (const m of scene3d.models.values()) {
    const p = document.createElement('p');
    p.className = 'muted';
    let what = m.kind;
    if (m.kind === 'mesh') {
      if (m.pending) what += `, decimating its ${m.triangles} triangles for display`;
      else if (m.decimated && m.drawnTriangles !== undefined) {
        what += `, decimated to ${m.drawnTriangles} of ${m.triangles} triangles`;
        if (m.refining) what += ' (a quick first pass; refining)';
        else if (m.decimation && Number.isFinite(m.decimation.max_error)) what += ` (max error ${(m.decimation.max_error * 1e3).toFixed(3)} mm)`;
      } else {
        what += m.drawnTriangles !== undefined ? `, ${m.drawnTriangles} triangles` : ', waiting for its vertices';
        if (m.triangles !== undefined && m.drawnTriangles !== undefined && m.triangles !== m.drawnTriangles) what += ` of ${m.triangles}`;
      }
    } else if (m.points !== undefined) what += `, ${m.points} points`;
    if (m.ghost) what += ', previous generation shown faint';
    p.textContent = `${m.name}: ${what}, generation ${m.generation ?? '-'}`;
    box.appendChild(p);
  }
  if (!box.children.length) box.innerHTML = '<p class="muted">no models</p>';
}

// ---- parameters (docs/view.md, the scene's "instances") ----------------------
// Each plugin instance's parameters with their values; an editable one
// (read_only false, a fixture's or behaviour's number, vector, flag or
// string) is a field whose submit sends `set`. The answer is shown under
// the field it came from, found by its parameter (a change's new scene
// rebuilds the panel before its answer arrives).
let shownInstances = null;
let setId = 0;
const pendingSets = new Map();  // id -> "instance.parameter"

function paramResult(param) {
  return document.querySelector(`#params .param[data-param="${CSS.escape(param)}"] .set-result`);
}

function showParams(instances, fixtures) {
  if (!Array.isArray(instances)) return;
  // A model update sends the same instances again: keep what is being typed.
  const key = JSON.stringify(instances);
  if (key === shownInstances) return;
  const kept = new Map();
  for (const el of document.querySelectorAll('#params .param')) {
    const r = el.querySelector('.set-result');
    if (r && r.textContent) kept.set(el.dataset.param, [r.textContent, r.className]);
  }
  shownInstances = key;
  const box = $('params');
  box.replaceChildren();
  const editable = view.hello && view.hello.read_only === false;
  $('params-note').textContent = editable
    ? 'changes are checked as a script\'s values and swapped in, ramped, as a --watch reload'
    : 'read-only (vfix run --view-allow-changes lets the page change them)';
  for (const inst of instances) {
    const div = document.createElement('div');
    div.className = 'instance';
    const leaf = fixtures.find((f) => f.name === inst.name);
    if (inst.role === 'fixture' && leaf) div.style.setProperty('--c', FIXTURE_COLOURS[leaf.index % FIXTURE_COLOURS.length]);
    const head = document.createElement('div');
    head.innerHTML = '<span class="name"></span> <span class="muted"></span>';
    head.querySelector('.name').textContent = inst.name;
    const what = inst.role === 'behavior' ? 'mode' : inst.role;
    head.querySelector('.muted').textContent = `${what}, ${inst.plugin}${inst.restart ? ' (a restart changes it)' : ''}`;
    div.appendChild(head);
    for (const p of inst.params || []) {
      const param = `${inst.name}.${p.name}`;
      const row = document.createElement(p.editable ? 'form' : 'div');
      row.className = 'param';
      row.dataset.param = param;
      row.title = [p.doc, p.range ? `range ${p.range}` : '', p.unit ? `unit ${p.unit}` : ''].filter(Boolean).join('\n');
      const label = document.createElement('label');
      label.textContent = p.name;
      row.appendChild(label);
      if (p.editable) {
        const input = document.createElement('input');
        input.name = 'value';
        input.value = p.text;
        input.spellcheck = false;
        row.append(input);
        const button = document.createElement('button');
        button.type = 'submit';
        button.textContent = 'set';
        row.append(button);
        row.addEventListener('submit', (e) => {
          e.preventDefault();
          const id = ++setId;
          pendingSets.set(id, param);
          send({ type: 'set', param, value: input.value.trim(), id });
          const r = row.querySelector('.set-result');
          r.textContent = 'sent';
          r.className = 'set-result muted';
        });
      } else {
        const v = document.createElement('span');
        v.className = 'value';
        v.textContent = p.text;
        row.append(v, document.createElement('span'));
      }
      const result = document.createElement('div');
      result.className = 'set-result';
      const before = kept.get(param);
      if (before) [result.textContent, result.className] = before;
      row.appendChild(result);
      div.appendChild(row);
    }
    box.appendChild(div);
  }
  $('params-section').hidden = instances.length === 0;
}

function onSetResult(m) {
  view.setResults.push(m);
  const param = m.param ?? pendingSets.get(m.id);
  pendingSets.delete(m.id);
  const r = param ? paramResult(param) : null;
  if (!r) return;
  r.textContent = m.ok ? `ok: ${m.message ?? ''}` : (m.message ?? 'refused');
  r.className = `set-result ${m.ok ? 'ok' : 'error'}`;
}

function addEvent(e) {
  view.events.push(e);
  if (view.events.length > MAX_EVENTS) view.events.shift();
  const li = document.createElement('li');
  li.className = `k-${e.kind}`;
  const t = document.createElement('span'); t.className = 't'; t.textContent = Number.isFinite(e.t) ? e.t.toFixed(3) : '';
  const k = document.createElement('span'); k.className = 'kind'; k.textContent = e.kind;
  li.append(t, k, document.createTextNode(e.text ?? ''));
  const list = $('events');
  list.prepend(li);
  while (list.children.length > MAX_EVENTS) list.lastChild.remove();
  if (e.kind === 'warning') showWarning(e);
}

// Warnings (docs/view.md: once per episode, the report's words): counted
// in the top bar, the latest shown in a banner until clicked away.
let lastWarning = null;
function showWarning(e) {
  view.warnings += 1;
  lastWarning = e;
  const b = $('warnings');
  b.hidden = false;
  b.textContent = `${view.warnings} warning${view.warnings === 1 ? '' : 's'}`;
  $('warning-banner').textContent = `warning: ${e.text ?? ''}`;
  $('warning-banner').hidden = false;
}
$('warning-banner').addEventListener('click', () => { $('warning-banner').hidden = true; });
$('warnings').addEventListener('click', () => { if (lastWarning) $('warning-banner').hidden = false; });

// ---- messages ------------------------------------------------------------------
function onHello(m) {
  view.hello = m;
  view.source = m.source;
  view.ended = null;
  scene3d.clear();
  plots.clear();
  fixtureNames = [];
  buildFixtures([]);
  $('events').replaceChildren();
  view.events = [];
  view.contacts = 0;
  view.warnings = 0;
  lastWarning = null;
  $('warnings').hidden = true;
  $('warning-banner').hidden = true;
  $('scan-field').hidden = true;
  $('contacts-count').textContent = 'contacts: 0';
  $('source').textContent = m.source ?? '-';
  $('script').textContent = m.script ? `${m.script}${m.vfix_version ? `, vfix ${m.vfix_version}` : ''}` : '';
  view.setResults = [];
  shownInstances = null;
  $('params').replaceChildren();
  $('params-section').hidden = true;
  $('timeline').hidden = m.source !== 'replay';
  if (m.source === 'replay') setLink(true, 'replay');
  $('banner').hidden = true;
}

function onScene(m) {
  view.scene = m;
  fixtureNames = (m.fixtures || []).map((f) => f.name);
  buildFixtures(m.fixtures || []);
  plots.setFixtures(fixtureNames);
  scene3d.setScene(m);
  showModels();
  showParams(m.instances, m.fixtures || []);
}

function onFrame(m) {
  view.framesReceived += 1;
  view.lastFrame = m;
  if (lastT !== null && m.t < lastT) scene3d.clearTrail();
  lastT = m.t;
  scene3d.setFrame(m, fixtureNames);
  plots.push(m, fixtureNames.length);
  showFrame(m);
  updateFixtures(m);
}
let lastT = null;

function onText(data) {
  let m;
  try { m = JSON.parse(data); } catch (e) { fail('a message that is not JSON', e); return; }
  switch (m.type) {
    case 'hello': onHello(m); break;
    case 'scene': onScene(m); break;
    case 'frame': onFrame(m); break;
    case 'event': addEvent(m); break;
    case 'contacts':
      scene3d.addContacts(m.points || []);
      view.contacts = scene3d.contactCount;
      $('contacts-count').textContent = `contacts: ${scene3d.contactCount}`;
      break;
    case 'timeline':
      $('scrub').min = String(m.t0); $('scrub').max = String(m.t1);
      $('timeline').hidden = false;
      break;
    case 'end':
      view.ended = m.reason ?? 'ended';
      $('banner').textContent = `the run ended (${view.ended}); waiting for the next one`;
      $('banner').hidden = false;
      addEvent({ t: lastT ?? 0, kind: 'end', text: `run ended: ${view.ended}` });
      break;
    case 'set_result': onSetResult(m); break;
    default: break;  // newer servers may send more; an unknown type is not an error
  }
}

function onBinary(buf) {
  try {
    scene3d.addMesh(buf);
    view.meshesDrawn = scene3d.meshesDrawn;
    showModels();
  } catch (e) { fail('mesh', e); }
}

// ---- the connection ----------------------------------------------------------------
function socketUrl() {
  const u = new URL('ws', window.location.href);
  u.protocol = window.location.protocol === 'https:' ? 'wss:' : 'ws:';
  u.search = '';
  const token = new URLSearchParams(window.location.search).get('token');
  if (token) u.searchParams.set('token', token);
  return u.href;
}

function connect() {
  setLink(false, everOpened ? 'reconnecting' : 'connecting');
  ws = new WebSocket(socketUrl());
  ws.binaryType = 'arraybuffer';
  ws.onopen = () => {
    if (everOpened) view.reconnects += 1;
    everOpened = true;
    view.connected = true;
    setLink(true, 'live');
  };
  ws.onmessage = (e) => {
    try {
      if (typeof e.data === 'string') onText(e.data); else onBinary(e.data);
    } catch (err) { fail('message', err); }
  };
  ws.onclose = () => {
    const was = view.connected;
    view.connected = false;
    setLink(false, was ? 'disconnected' : 'no server');
    setTimeout(connect, RECONNECT_MS);
  };
}

function send(m) {
  if (ws && ws.readyState === WebSocket.OPEN) ws.send(JSON.stringify(m));
}
// A replay's seek, as the timeline sends it when let go (for tests and the console).
view.seek = (t) => send({ type: 'seek', t: Number(t) });

// ---- controls ------------------------------------------------------------------------
$('arrow-scale').addEventListener('input', (e) => {
  scene3d.arrowScale = Number(e.target.value) / 1000;
  if (view.lastFrame) scene3d.setFrame(view.lastFrame, fixtureNames);
  $('arrow-scale-text').textContent = e.target.value;
});
$('show-elements').addEventListener('change', (e) => scene3d.setShow('elements', e.target.checked));
$('show-fixture-forces').addEventListener('change', (e) => scene3d.setShow('fixtureForces', e.target.checked));
$('show-contacts').addEventListener('change', (e) => scene3d.setShow('contacts', e.target.checked));
$('show-ghost').addEventListener('change', (e) => scene3d.setShow('ghost', e.target.checked));
$('reset-camera').addEventListener('click', () => scene3d.fit());

let scrubbing = false;
let playing = true;
$('scrub').addEventListener('input', (e) => { scrubbing = true; $('scrub-text').textContent = `${Number(e.target.value).toFixed(3)} s`; });
$('scrub').addEventListener('change', (e) => { scrubbing = false; send({ type: 'seek', t: Number(e.target.value) }); });
$('play').addEventListener('click', () => {
  playing = !playing;
  send({ type: playing ? 'play' : 'pause' });
  $('play').textContent = playing ? 'pause' : 'play';
});
$('speed').addEventListener('change', (e) => send({ type: 'speed', x: Number(e.target.value) }));


window.addEventListener('resize', () => plots.resize());

function animate() {
  try {
    scene3d.render();
    plots.draw();
  } catch (e) { fail('render', e); return; }
  requestAnimationFrame(animate);
}

if (window.location.protocol === 'file:') {
  // Opened from the build tree without a server: the libraries load and the
  // scene draws, but there is nothing to connect to.
  setLink(false, 'no server (opened as a file)');
} else {
  connect();
}
requestAnimationFrame(animate);
