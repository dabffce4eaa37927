// hso-view's page: the view (orbit, zoom, pan), the controls, and the frames. While the user
// drags, frames come at half size and twice the step as JPEG, one request at a time; when
// input stops, the full frame (PNG, hso-render's bytes) replaces it. A new request cancels the
// frame in flight, here (AbortController) and in the renderer (the server's cancel flag).
'use strict';

const token = new URLSearchParams(location.search).get('token') || '';
const $ = (id) => document.getElementById(id);
const DEFAULT_VIEW = { az: 0, el: 20, dist: 1.5, panx: 0, pany: 0 };
const REFINE_AFTER_MS = 150;  // input quiet this long: render the full frame

// The page's state, also read by the browser test (tests/tools/view_browser_test.py).
const hsoView = window.hsoView = {
  state: 'loading',      // 'busy' while a frame is on its way, 'idle' once the full frame shows
  finals: 0,             // full frames shown so far
  previews: 0,           // reduced frames shown while the input moved
  lastFinal: null,       // {query, tfText, blob, renderMs}
  view: { ...DEFAULT_VIEW },
  info: null,
};

let editor = null;
let inFlight = null;       // {controller, kind}
let previewWanted = false; // input arrived while a preview was on its way
let refineTimer = 0;
let dragging = null;       // {x, y, pan}
let frameUrl = '';

function api(path, options = {}) {
  return fetch(path, { ...options, headers: { 'X-HSO-Token': token, ...(options.headers || {}) } });
}

function showError(text) { $('error').textContent = text; }

function round(v, digits) { const k = 10 ** digits; return Math.round(v * k) / k; }

// The query of a frame: the view and settings, preview or final.
function frameQuery(kind) {
  const v = hsoView.view, size = Number($('size').value), step = Number($('step').value);
  const preview = kind === 'preview';
  const q = new URLSearchParams({
    az: round(v.az, 2), el: round(v.el, 2), dist: round(v.dist, 4),
    panx: round(v.panx, 4), pany: round(v.pany, 4),
    w: preview ? Math.max(16, size >> 1) : size, h: preview ? Math.max(16, size >> 1) : size,
    step: preview ? Math.min(64, step * 2) : step,
    shade: $('shade').checked ? 1 : 0,
    format: preview ? 'jpeg' : 'png',
  });
  return q.toString();
}

async function sendFrame(kind) {
  if (inFlight) inFlight.controller.abort();
  const controller = new AbortController();
  const mine = inFlight = { controller, kind };
  hsoView.state = 'busy';
  const query = frameQuery(kind), tfText = editor.text();
  const started = performance.now();
  try {
    const res = await api('/api/frame?' + query, {
      method: 'POST', body: tfText, signal: controller.signal, headers: { 'Content-Type': 'text/plain' },
    });
    if (res.status === 204) return;  // superseded by a newer frame: that one will show
    if (!res.ok) { showError(await res.text()); hsoView.state = 'error'; return; }
    const blob = await res.blob();
    const renderMs = Number(res.headers.get('X-HSO-Render-Ms'));
    if (inFlight !== mine) return;
    await showFrame(blob);
    if (inFlight !== mine) return;  // something newer started while the image decoded
    showError('');
    const total = performance.now() - started;
    $('frame-info').textContent = `${kind === 'final' ? 'full' : 'preview'} ` +
      `${new URLSearchParams(query).get('w')}², step ${new URLSearchParams(query).get('step')}: ` +
      `render ${renderMs.toFixed(1)} ms, round trip ${total.toFixed(0)} ms`;
    if (kind === 'preview') hsoView.previews += 1;
    if (kind === 'final') {
      hsoView.lastFinal = { query, tfText, blob, renderMs };
      await showCommand(query);
      if (inFlight !== mine) return;
      hsoView.finals += 1;
      hsoView.state = 'idle';
    }
  } catch (e) {
    if (e.name !== 'AbortError') { showError(String(e)); hsoView.state = 'error'; }
    return;
  } finally {
    if (inFlight === mine) inFlight = null;
  }
  if (previewWanted) { previewWanted = false; sendFrame('preview'); }
}

function showFrame(blob) {
  return new Promise((resolve) => {
    const img = $('frame'), url = URL.createObjectURL(blob);
    img.onload = img.onerror = () => {
      if (frameUrl) URL.revokeObjectURL(frameUrl);
      frameUrl = url;
      resolve();
    };
    img.src = url;
  });
}

async function showCommand(query) {
  const res = await api('/api/command?' + query);
  $('command').textContent = await res.text();
  const tf = $('tf-save');
  if (tf.href.startsWith('blob:')) URL.revokeObjectURL(tf.href);
  tf.href = URL.createObjectURL(new Blob([editor.text()], { type: 'text/plain' }));
}

// Every change of view or settings: a preview now (or as soon as the one on its way arrives),
// the full frame once input has been quiet for a moment.
function changed() {
  if (inFlight && inFlight.kind === 'final') { inFlight.controller.abort(); inFlight = null; }
  if (inFlight) previewWanted = true; else sendFrame('preview');
  hsoView.state = 'busy';
  clearTimeout(refineTimer);
  refineTimer = setTimeout(refine, REFINE_AFTER_MS);
}

function refine() {
  if (dragging) { refineTimer = setTimeout(refine, REFINE_AFTER_MS); return; }
  previewWanted = false;
  sendFrame('final');
}

function setFrameSize() {
  const size = Number($('size').value), img = $('frame');
  img.style.width = img.style.height = size + 'px';
}

// --- the view: drag orbits, shift-drag pans, the wheel zooms ---------------------------------
function setupViewport() {
  const vp = $('viewport');
  vp.addEventListener('pointerdown', (e) => {
    dragging = { x: e.clientX, y: e.clientY, pan: e.shiftKey };
    vp.setPointerCapture(e.pointerId);
    vp.classList.add('dragging');
  });
  vp.addEventListener('pointermove', (e) => {
    if (!dragging) return;
    const dx = e.clientX - dragging.x, dy = e.clientY - dragging.y;
    if (dx === 0 && dy === 0) return;
    dragging.x = e.clientX;
    dragging.y = e.clientY;
    const v = hsoView.view, height = $('frame').clientHeight || 512;
    if (dragging.pan) {
      // The camera moves against the drag, so the volume follows the pointer.
      v.panx -= dx / height;
      v.pany += dy / height;
    } else {
      v.az -= dx * 0.4;
      v.el = Math.max(-89, Math.min(89, v.el + dy * 0.4));
    }
    changed();
  });
  const end = (e) => {
    if (!dragging) return;
    dragging = null;
    vp.classList.remove('dragging');
    if (vp.hasPointerCapture(e.pointerId)) vp.releasePointerCapture(e.pointerId);
  };
  vp.addEventListener('pointerup', end);
  vp.addEventListener('pointercancel', end);
  vp.addEventListener('wheel', (e) => {
    e.preventDefault();
    const v = hsoView.view;
    v.dist = Math.max(0.2, Math.min(20, v.dist * Math.exp(e.deltaY * 0.001)));
    changed();
  }, { passive: false });
}

// --- the transfer function: presets, points, window/level ------------------------------------
function pointsOf(list) { return list.map(([s, r, g, b, a]) => ({ s, r, g, b, a })); }

function hexOf(p) {
  return '#' + [p.r, p.g, p.b].map((c) => Math.round(c * 255).toString(16).padStart(2, '0')).join('');
}

// Window and level follow the points (their scalar span and its centre); moving the sliders
// stretches and shifts the points about the centre.
let windowLevel = { w: 1, l: 0 };
function syncWindowLevel() {
  const p = editor.points, s0 = p[0].s, s1 = p[p.length - 1].s;
  windowLevel = { w: Math.max(s1 - s0, 1e-6), l: (s0 + s1) / 2 };
  $('window').value = windowLevel.w;
  $('level').value = windowLevel.l;
}

function applyWindowLevel() {
  const w = Math.max(Number($('window').value), 1e-6), l = Number($('level').value);
  const k = w / windowLevel.w;
  for (const p of editor.points) p.s = editor.round(l + (p.s - windowLevel.l) * k);
  windowLevel = { w, l };
  editor.draw();
  changed();
}

function showSelected(i) {
  const on = i >= 0;
  for (const id of ['point-scalar', 'point-opacity', 'point-colour', 'point-delete']) $(id).disabled = !on;
  if (!on) return;
  const p = editor.points[i];
  $('point-scalar').value = p.s;
  $('point-opacity').value = p.a;
  $('point-colour').value = hexOf(p);
}

function setupTransferFunction(info) {
  const range = info.value_max - info.value_min || 1;
  editor = new TfEditor($('tf-editor'), info.histogram, info.value_min, info.value_max, () => {
    syncWindowLevel();
    showSelected(editor.selected);
    $('preset').value = '';
    changed();
  });
  editor.onSelect = showSelected;
  const preset = $('preset');
  preset.add(new Option('(edited)', ''));
  for (const p of info.presets) {
    const option = new Option(p.name, p.name);
    option.title = p.description;
    preset.add(option);
  }
  preset.addEventListener('change', () => {
    const p = info.presets.find((q) => q.name === preset.value);
    if (!p) return;
    editor.setPoints(pointsOf(p.points));
    syncWindowLevel();
    changed();
  });
  $('opacity-max').addEventListener('change', () => editor.setOpacityMax(Number($('opacity-max').value)));
  $('point-scalar').addEventListener('change', () => {
    const i = editor.selected;
    if (i >= 0) editor.movePoint(i, Number($('point-scalar').value), editor.points[i].a);
  });
  $('point-opacity').addEventListener('change', () => {
    const i = editor.selected;
    if (i >= 0) editor.movePoint(i, editor.points[i].s, Number($('point-opacity').value));
  });
  $('point-colour').addEventListener('input', () => {
    const i = editor.selected, hex = $('point-colour').value;
    if (i >= 0) editor.setColour(i, ...[1, 3, 5].map((k) => parseInt(hex.slice(k, k + 2), 16) / 255));
  });
  $('point-delete').addEventListener('click', () => editor.deletePoint(editor.selected));
  for (const id of ['window', 'level']) {
    const el = $(id);
    el.min = id === 'window' ? range / 1000 : info.value_min - range;
    el.max = id === 'window' ? 2 * range : info.value_max + range;
    el.addEventListener('input', applyWindowLevel);
  }
  const initial = pointsOf(info.initial.points);
  // Small opacities are the rule (they are per reference voxel): start the axis where they fit.
  const top = Math.max(...initial.map((p) => p.a));
  $('opacity-max').value = ['0.05', '0.2', '0.5', '1'].find((m) => top <= Number(m)) || '1';
  editor.setOpacityMax(Number($('opacity-max').value));
  editor.setPoints(initial);
  if (info.presets.some((p) => p.name === info.initial.name)) preset.value = info.initial.name;
  syncWindowLevel();
}

async function start() {
  const res = await api('/api/info');
  if (!res.ok) { showError(await res.text()); hsoView.state = 'error'; return; }
  const info = hsoView.info = await res.json();
  document.title = `hso-view: ${info.name}`;
  $('title').textContent = info.name;
  $('volume-info').textContent = `${info.dims.join('×')} ${info.type}, spacing ${info.spacing.join(':')}, ` +
    `values ${info.value_min}…${info.value_max} (${info.format}); ${info.threads} render threads`;
  setupTransferFunction(info);
  setupViewport();
  for (const id of ['step', 'shade']) $(id).addEventListener('change', changed);
  $('size').addEventListener('change', () => { setFrameSize(); changed(); });
  $('reset-view').addEventListener('click', () => { hsoView.view = { ...DEFAULT_VIEW }; changed(); });
  setFrameSize();
  sendFrame('final');
}

start().catch((e) => { showError(String(e)); hsoView.state = 'error'; });
