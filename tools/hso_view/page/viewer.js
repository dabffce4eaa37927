// hso-view's page: the view (orbit, zoom, pan, the anatomical views), the controls, and the
// frames. Every change starts a ladder of frames: a coarse one (a quarter of the size, four
// times the step, JPEG), then half size, then the full frame (PNG, hso-render's bytes). Each
// rung is asked for when the one before it has arrived; a change while a refining rung is on
// its way cancels its rest, here (AbortController) and in the renderer (the request cancels
// the frame in flight through hso_render_desc.cancel). A change while the ladder's first rung
// is on its way is folded into the next one, so dragging never waits for frames nobody sees.
// Once frames have been timed, the ladder starts at the finest rung that came back within
// INTERACTIVE_MS, so a small volume is dragged at half size and a big one at a quarter.
'use strict';

const token = new URLSearchParams(location.search).get('token') || '';
const $ = (id) => document.getElementById(id);
const DEFAULT_VIEW = { base: '', az: 0, el: 20, dist: 1.5, panx: 0, pany: 0 };
const RUNGS = [{ scale: 4, format: 'jpeg' }, { scale: 2, format: 'jpeg' }, { scale: 1, format: 'png' }];
const FINAL = RUNGS.length - 1;
const INTERACTIVE_MS = 60;
const VIEWS = [  // hso-render --view: [name, letter with a patient frame, the index axis it looks from]
  ['anterior', 'A', '-y'], ['posterior', 'P', '+y'], ['left', 'L', '+x'],
  ['right', 'R', '-x'], ['superior', 'S', '+z'], ['inferior', 'I', '-z']];

// The page's state, also read by the browser test (tests/tools/view/view_browser_test.py).
const hsoView = window.hsoView = {
  state: 'loading',      // 'busy' while a ladder climbs, 'idle' once the full frame shows
  finals: 0,             // full frames shown so far
  previews: 0,           // coarser rungs shown so far
  ladder: [],            // the rungs shown since the last change, in order
  firstFrameMs: null,    // performance.now() when the first frame showed (the page's start is 0)
  fullFrameMs: null,     // and when the first full frame did
  lastFinal: null,       // {query, tfText, blob, renderMs}
  camera: null,          // the frame on screen's camera axes: {right, up, back}
  view: { ...DEFAULT_VIEW },
  mode: 'composite',
  copied: '',            // the text the copy button copied
  screenshots: 0,        // PNGs saved
  info: null,
  parts: {},             // the editor, cube, slices, clips and labels objects (for the tests)
};

let editor = null, cube = null, slices = null, clips = null, labels = null;
let generation = 0;        // bumps with every change
let inFlight = null;       // {controller, rung, generation}
let folded = false;        // a change arrived while the ladder's first rung was on its way
let dragging = null;       // {x, y, how: 'orbit' | 'pan' | 'clip'}
let frameUrl = '';
let screenshotWanted = false;
const roundTripMs = RUNGS.map(() => Infinity);  // the last round trip of each rung
const tfByMode = { composite: null, mip: null, minip: null };

function api(path, options = {}) {
  return fetch(path, { ...options, headers: { 'X-HSO-Token': token, ...(options.headers || {}) } });
}

function showError(text) { $('error').textContent = text; }

function round(v, digits) { const k = 10 ** digits; return Math.round(v * k) / k; }

// A number input's value; NaN when it is empty (Number('') would be 0).
function numberIn(id) { return $(id).value === '' ? NaN : Number($(id).value); }

function sizeSetting() { return Number($('size').value); }

function startRung() {
  let r = 0;
  while (r + 1 < FINAL && roundTripMs[r + 1] <= INTERACTIVE_MS) r += 1;
  return r;
}

// The query of one rung of the current view and settings.
function frameQuery(rung) {
  const v = hsoView.view, size = sizeSetting(), step = Number($('step').value), k = RUNGS[rung].scale;
  const side = Math.max(16, Math.round(size / k));
  const q = {
    az: round(v.az, 2), el: round(v.el, 2), dist: round(v.dist, 4), panx: round(v.panx, 4), pany: round(v.pany, 4),
    w: side, h: side, step: Math.min(64, step * k), format: RUNGS[rung].format,
  };
  if (v.base) q.view = v.base;
  if (hsoView.mode !== 'composite') q.mode = hsoView.mode;
  else q.shade = $('shade').checked ? 1 : 0;
  if (labels) q.labelopacity = Number($('label-opacity-value').value);
  Object.assign(q, clips.query());
  return new URLSearchParams(q).toString();
}

function tableText() { return labels ? labels.text() : editor.text(); }

async function sendFrame(rung) {
  const controller = new AbortController();
  const mine = inFlight = { controller, rung, generation };
  const query = frameQuery(rung), tfText = tableText();
  const started = performance.now();
  try {
    const res = await api('/api/frame?' + query, {
      method: 'POST', body: tfText, signal: controller.signal, headers: { 'Content-Type': 'text/plain' },
    });
    if (res.status === 204) return;  // superseded by a newer frame: that one will show
    if (!res.ok) { showError(await res.text()); hsoView.state = 'error'; return; }
    const blob = await res.blob();
    if (inFlight !== mine) return;
    await showFrame(blob);
    if (inFlight !== mine) return;  // something newer started while the image decoded
    showError('');
    const total = performance.now() - started;
    roundTripMs[rung] = total;
    if (hsoView.firstFrameMs === null) {
      hsoView.firstFrameMs = performance.now();
      // The slices come after the first frame, so they do not hold it up.
      slices.enabled = true;
      slices.refresh();
      showCursor(slices.cursor);
    }
    const renderMs = Number(res.headers.get('X-HSO-Render-Ms'));
    const camera = res.headers.get('X-HSO-Camera').split(',').map(Number);
    hsoView.camera = { right: camera.slice(0, 3), up: camera.slice(3, 6), back: camera.slice(6, 9) };
    cube.draw(hsoView.camera);
    const q = new URLSearchParams(query);
    $('frame-info').textContent = `${rung === FINAL ? 'full' : 'rung ' + (rung + 1) + '/' + RUNGS.length} ` +
      `${q.get('w')}², step ${q.get('step')}: render ${renderMs.toFixed(1)} ms, round trip ${total.toFixed(0)} ms`;
    if (mine.generation === generation) hsoView.ladder.push(rung);
    if (rung < FINAL) hsoView.previews += 1;
    else if (mine.generation === generation) {
      hsoView.lastFinal = { query, tfText, blob, renderMs };
      await showCommand(query, tfText);
      if (inFlight !== mine) return;
      hsoView.finals += 1;
      hsoView.state = 'idle';
      if (hsoView.fullFrameMs === null) hsoView.fullFrameMs = performance.now();
      if (screenshotWanted) saveScreenshot();
    }
  } catch (e) {
    if (e.name !== 'AbortError') { showError(String(e)); hsoView.state = 'error'; }
    return;
  } finally {
    if (inFlight === mine) inFlight = null;
  }
  if (inFlight) return;
  if (folded || mine.generation !== generation) { folded = false; sendFrame(startRung()); }
  else if (rung < FINAL) sendFrame(rung + 1);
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

function setLink(id, text) {
  const a = $(id);
  if (a.href.startsWith('blob:')) URL.revokeObjectURL(a.href);
  a.href = URL.createObjectURL(new Blob([text], { type: 'text/plain' }));
}

async function showCommand(query, tfText) {
  const res = await api('/api/command?' + query);
  $('command').textContent = (await res.text()).trim();
  setLink(labels ? 'labels-save' : 'tf-save', tfText);
}

// Every change of view or settings: a new ladder. Its first rung goes now, unless the first
// rung of the last change is still on its way (then it follows that one with the newest
// settings); a refining rung on its way is cancelled.
function changed() {
  generation += 1;
  hsoView.state = 'busy';
  hsoView.ladder = [];
  if (inFlight && inFlight.rung > startRung()) { inFlight.controller.abort(); inFlight = null; }
  if (inFlight) { folded = true; return; }
  sendFrame(startRung());
}

function setFrameSize() {
  const size = sizeSetting(), img = $('frame');
  img.style.width = img.style.height = size + 'px';
}

// Three panes side by side under the view, as wide as it together.
function setSliceSize() { slices.setSize(Math.floor((sizeSetting() - 8) / 3)); }

// --- the screenshot and the command -----------------------------------------------------------
function saveScreenshot() {
  if (hsoView.state !== 'idle' || !hsoView.lastFinal) { screenshotWanted = true; return; }
  screenshotWanted = false;
  const a = document.createElement('a');
  a.href = URL.createObjectURL(hsoView.lastFinal.blob);
  a.download = `${hsoView.info.name}.png`;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 10000);
  hsoView.screenshots += 1;
}

// The command with its transfer function (or label table) written first, so a paste into a
// shell makes the picture on screen.
async function copyCommand() {
  const f = hsoView.lastFinal;
  if (!f) return;
  const file = labels ? 'view-labels.txt' : 'view.tf';
  const text = `cat > ${file} <<'EOF'\n${f.tfText}EOF\n${$('command').textContent}\n`;
  let ok = false;
  try {
    await navigator.clipboard.writeText(text);
    ok = true;
  } catch (e) {
    // Not a secure context (a --bind address other than loopback) or no permission.
    const area = document.createElement('textarea');
    area.value = text;
    document.body.append(area);
    area.select();
    ok = document.execCommand('copy');
    area.remove();
  }
  hsoView.copied = ok ? text : '';
  $('copy-note').textContent = ok ? 'copied' : 'could not copy: select the command above';
}

// --- the view: drag orbits, shift-drag pans, ctrl-drag (or the radio) moves a clip plane ------
function dragMovesPlane(e) {
  return clips.selected >= 0 && (e.ctrlKey || document.querySelector('input[name=drag]:checked').value === 'clip');
}

function worldPerPixel() {
  // The view's height at the target: the orbit's distance (in box diagonals) at 30 degrees.
  const v = hsoView.view;
  return 2 * v.dist * hsoView.info.box.diagonal * Math.tan(15 * Math.PI / 180) / ($('frame').clientHeight || 512);
}

// The clip plane follows the pointer: the drag's part along the normal as the screen shows it.
function dragPlane(dx, dy) {
  const p = clips.planes[clips.selected], c = hsoView.camera;
  if (!p || !c) return;
  const len = Math.hypot(...p.n), dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  const sx = dot(p.n, c.right) / len, sy = dot(p.n, c.up) / len, s2 = sx * sx + sy * sy;
  const screen = s2 > 0.09 ? (dx * sx - dy * sy) / s2 : -dy;  // facing the viewer: up moves it away
  clips.moveSelected(screen * worldPerPixel());
}

function setupViewport() {
  const vp = $('viewport');
  vp.addEventListener('pointerdown', (e) => {
    dragging = { x: e.clientX, y: e.clientY, how: dragMovesPlane(e) ? 'clip' : e.shiftKey ? 'pan' : 'orbit' };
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
    if (dragging.how === 'clip') {
      dragPlane(dx, dy);
      return;
    }
    if (dragging.how === 'pan') {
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

function setupViews(info) {
  const patient = info.orientation.patient, box = $('view-buttons');
  for (const [name, letter, axis] of VIEWS) {
    const b = document.createElement('button');
    b.type = 'button';
    b.id = `view-${name}`;
    b.textContent = patient ? letter : axis;
    b.title = `the ${name} view (hso-render --view ${name})` + (patient ? '' : `: from ${axis}`);
    b.addEventListener('click', () => {
      hsoView.view = { ...DEFAULT_VIEW, base: name, el: 0 };
      changed();
    });
    box.append(b);
  }
  $('view-note').textContent = patient
    ? `Patient frame from the file (${info.orientation.source}; index axes point ${info.orientation.axes}).`
    : 'This file gives no patient frame: the views take its index axes as L, P, S (x to the patient\'s left, ' +
      'y to the back, z to the head), so the buttons name the axis they look from.';
  $('reset-view').addEventListener('click', () => { hsoView.view = { ...DEFAULT_VIEW }; changed(); });
}

// --- the transfer function: presets, points, window/level, modes ----------------------------
function pointsOf(list) { return list.map(([s, r, g, b, a]) => ({ s, r, g, b, a })); }

function hexOf(p) {
  return '#' + [p.r, p.g, p.b].map((c) => Math.round(c * 255).toString(16).padStart(2, '0')).join('');
}

// Window and level follow the points (their scalar span and its centre); setting them
// stretches and shifts the points about the centre. The slices show the same window in grey.
let windowLevel = { w: 1, l: 0 };
function syncWindowLevel() {
  const p = editor.points, s0 = p[0].s, s1 = p[p.length - 1].s;
  windowLevel = { w: Math.max(s1 - s0, 1e-6), l: (s0 + s1) / 2 };
  $('window').value = $('window-value').value = editor.round(windowLevel.w);
  $('level').value = $('level-value').value = editor.round(windowLevel.l);
  if (slices) slices.refresh();  // (none yet while the page starts)
}

function applyWindowLevel(w, l) {
  // A width of zero or less, or a field left empty, puts the numbers back as they were.
  if (!(w > 0) || !Number.isFinite(w) || !Number.isFinite(l)) { syncWindowLevel(); return; }
  const k = w / windowLevel.w;
  for (const p of editor.points) p.s = editor.round(l + (p.s - windowLevel.l) * k);
  editor.draw();
  syncWindowLevel();
  $('preset').value = '';
  changed();
}

function sliceLook() {
  if (labels) return { query: '', body: labels.text() };
  const lo = windowLevel.l - windowLevel.w / 2, hi = windowLevel.l + windowLevel.w / 2;
  return { query: `lo=${editor.round(lo)}&hi=${editor.round(hi)}`, body: '' };
}

// A projection shows the function at one value per pixel: opaque grey over the window.
function greyRamp() {
  const lo = editor.round(windowLevel.l - windowLevel.w / 2), hi = editor.round(windowLevel.l + windowLevel.w / 2);
  return [{ s: lo, r: 0, g: 0, b: 0, a: 1 }, { s: hi, r: 1, g: 1, b: 1, a: 1 }];
}

// Small opacities are the rule (they are per reference voxel): the axis starts where they fit.
function fitOpacityAxis(points) {
  const top = Math.max(...points.map((p) => p.a));
  $('opacity-max').value = ['0.05', '0.2', '0.5', '1'].find((m) => top <= Number(m)) || '1';
  editor.setOpacityMax(Number($('opacity-max').value));
}

function setMode(mode) {
  tfByMode[hsoView.mode] = editor.points.map((p) => ({ ...p }));
  hsoView.mode = mode;
  const points = tfByMode[mode] || greyRamp();
  fitOpacityAxis(points);
  editor.setPoints(points);
  $('shade').disabled = mode !== 'composite';
  $('preset').value = '';
  syncWindowLevel();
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

// The presets made for this dataset first, then those for values like these; the rest when
// "all presets" is ticked.
function fillPresets(info) {
  const select = $('preset'), all = $('all-presets').checked, keep = select.value;
  select.textContent = '';
  select.add(new Option('(edited)', ''));
  const groups = [['own', `for ${info.name}`], ['fits', `for ${info.value_kind}`], ['other', 'for other data']];
  for (const [fit, title] of groups) {
    const list = info.presets.filter((p) => p.fit === fit);
    if (!list.length || (fit === 'other' && !all)) continue;
    const group = document.createElement('optgroup');
    group.label = title;
    for (const p of list) {
      const option = new Option(p.name, p.name);
      option.title = p.description;
      group.append(option);
    }
    select.append(group);
  }
  select.value = [...select.options].some((o) => o.value === keep) ? keep : '';
  const shown = info.presets.filter((p) => p.fit !== 'other').length;
  $('preset-note').textContent = `${info.value_kind}: ${shown} of ${info.presets.length} presets suit them` +
    (all ? '' : ' (tick "all presets" for the rest)');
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
  fillPresets(info);
  $('all-presets').addEventListener('change', () => fillPresets(info));
  $('preset').addEventListener('change', () => {
    const p = info.presets.find((q) => q.name === $('preset').value);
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
  $('window').min = range / 1000;
  $('window').max = 2 * range;
  $('level').min = info.value_min - range;
  $('level').max = info.value_max + range;
  $('window').addEventListener('input', () => applyWindowLevel(Number($('window').value), windowLevel.l));
  $('level').addEventListener('input', () => applyWindowLevel(windowLevel.w, Number($('level').value)));
  $('window-value').addEventListener('change', () => applyWindowLevel(numberIn('window-value'), windowLevel.l));
  $('level-value').addEventListener('change', () => applyWindowLevel(windowLevel.w, numberIn('level-value')));
  for (const radio of document.querySelectorAll('input[name=mode]'))
    radio.addEventListener('change', () => setMode(radio.value));
  const initial = pointsOf(info.initial.points);
  fitOpacityAxis(initial);
  editor.setPoints(initial);
  if (info.presets.some((p) => p.name === info.initial.name)) $('preset').value = info.initial.name;
  syncWindowLevel();
}

function setupLabels(info) {
  $('tf-fields').hidden = true;
  $('label-fields').hidden = false;
  for (const radio of document.querySelectorAll('input[name=mode]')) radio.disabled = radio.value !== 'composite';
  labels = new LabelList($('label-list'), info.labels, () => { slices.refresh(); changed(); });
  const slider = $('label-opacity'), number = $('label-opacity-value');
  slider.value = number.value = info.labels.opacity;
  slider.addEventListener('input', () => { number.value = slider.value; changed(); });
  number.addEventListener('change', () => {
    const v = numberIn('label-opacity-value');
    number.value = Number.isFinite(v) && v >= 0 ? v : slider.value;
    slider.value = number.value;
    changed();
  });
  $('labels-all').addEventListener('click', () => labels.setAll(true));
  $('labels-none').addEventListener('click', () => labels.setAll(false));
}

// --- the cursor the slice panes share ---------------------------------------------------------
async function showCursor(voxel) {
  const res = await api(`/api/voxel?x=${voxel[0]}&y=${voxel[1]}&z=${voxel[2]}`);
  if (!res.ok) return;
  const v = await res.json();
  const entry = labels && labels.entries.find((e) => e.label === Math.round(v.value));
  const world = v.world.map((x) => x.toFixed(1)).join(', ');
  $('cursor-info').textContent = `voxel (${voxel.join(', ')}) = ${v.value}` + (entry ? ` ${entry.name}` : '') +
    ` · ${hsoView.info.orientation.patient ? 'LPS' : 'world'} (${world}) mm`;
}

// The first frame is asked for as soon as what it needs is set up (the transfer function or
// label table, the clip controls); the slice panes and the rest of the page follow.
async function start() {
  const res = await (window.hsoInfoRequest || api('/api/info'));
  if (!res.ok) { showError(await res.text()); hsoView.state = 'error'; return; }
  const info = hsoView.info = await res.json();
  cube = new OrientationCube($('orientation-cube'), info.orientation.patient);
  clips = new ClipControls(info, changed);
  if (info.labels) setupLabels(info); else setupTransferFunction(info);
  setFrameSize();
  changed();

  document.title = `hso-view: ${info.name}`;
  $('title').textContent = info.name;
  $('volume-info').textContent = `${info.dims.join('×')} ${info.type}, spacing ${info.spacing.join(':')}, ` +
    `values ${info.value_min}…${info.value_max} (${info.format}); ${info.threads} render threads`;
  $('notes').textContent = info.notes.join(' · ');
  $('clip-facing').addEventListener('click', () => {
    const back = hsoView.camera ? hsoView.camera.back : [0, 0, 1];
    clips.add(back.map((x) => round(-x, 6)));
  });
  slices = new SlicePanes($('slices'), info, api, sliceLook, showCursor);
  setSliceSize();
  setupViews(info);
  setupViewport();
  hsoView.parts = { editor, cube, slices, clips, labels };
  for (const id of ['step', 'shade']) $(id).addEventListener('change', changed);
  $('size').addEventListener('change', () => { setFrameSize(); setSliceSize(); changed(); });
  $('screenshot').addEventListener('click', saveScreenshot);
  $('copy-command').addEventListener('click', copyCommand);
}

start().catch((e) => { showError(String(e)); hsoView.state = 'error'; });
