// Clip planes and the crop box, as hso-render's --clip NX NY NZ D (world units: keeps the
// points p with n.p + d >= 0; up to 6) and --crop X0 X1 Y0 Y1 Z0 Z1 (voxels, inclusive). Each
// plane is set by numbers, by a slider that slides it through the volume, or with the mouse
// (moveSelected, from a drag in the view); "flip" keeps the other side.
'use strict';

const MAX_CLIP_PLANES = 6;

class ClipControls {
  constructor(info, onChange) {
    this.info = info;
    this.onChange = onChange;
    this.planes = [];    // {n: [x, y, z], d, on}
    this.selected = -1;
    this.list = $('clip-planes');
    const axisName = info.orientation.patient ? ['x (L)', 'y (P)', 'z (S)'] : ['x', 'y', 'z'];
    ['clip-x', 'clip-y', 'clip-z'].forEach((id, a) => {
      $(id).textContent = axisName[a];
      $(id).addEventListener('click', () => this.add([0, 1, 2].map((k) => (k === a ? 1 : 0))));
    });
    this.crop = info.dims.flatMap((d) => [0, d - 1]);
    const rows = [0, 1, 2].map((a) => {
      const row = document.createElement('div');
      row.className = 'row';
      row.append(`${'xyz'[a]} from `);
      $('crop-box').append(row);
      return row;
    });
    this.cropInputs = this.crop.map((v, i) => {
      const input = document.createElement('input');
      Object.assign(input, { type: 'number', min: 0, max: info.dims[i >> 1] - 1, step: 1, value: v });
      input.id = `crop-${'xyz'[i >> 1]}${i & 1}`;
      input.title = `${'xyz'[i >> 1]}: the ${i & 1 ? 'last' : 'first'} voxel kept`;
      input.addEventListener('change', () => this.setCrop(i, input.value === '' ? NaN : Number(input.value)));
      rows[i >> 1].append(input, i & 1 ? ` of 0 .. ${info.dims[i >> 1] - 1}` : ' to ');
      return input;
    });
    $('crop').addEventListener('change', () => this.onChange());
  }

  // The plane through the box's centre with normal n (need not be unit length).
  add(n) {
    if (this.planes.length >= MAX_CLIP_PLANES) return;
    const c = this.info.box.centre;
    this.planes.push({ n, d: -(n[0] * c[0] + n[1] * c[1] + n[2] * c[2]), on: true });
    this.selected = this.planes.length - 1;
    this.render();
    this.onChange();
  }

  // Where the plane can be along its unit normal: from the box's nearest corner to its farthest.
  extent(p) {
    const len = Math.hypot(...p.n);
    const along = this.info.box.corners.map((q) => (p.n[0] * q[0] + p.n[1] * q[1] + p.n[2] * q[2]) / len);
    return { lo: Math.min(...along), hi: Math.max(...along), len };
  }

  // Moves the selected plane by t world units along its normal (a drag in the view).
  moveSelected(t) {
    const p = this.planes[this.selected];
    if (!p) return false;
    const e = this.extent(p);
    const position = Math.max(e.lo, Math.min(e.hi, -p.d / e.len + t));
    p.d = round(-position * e.len, 6);
    this.render();
    this.onChange();
    return true;
  }

  setCrop(i, v) {
    const last = this.info.dims[i >> 1] - 1;
    if (!Number.isFinite(v)) { this.cropInputs[i].value = this.crop[i]; return; }  // left empty: as it was
    v = Math.max(0, Math.min(last, Math.round(v)));
    this.crop[i] = v;
    // First never after last: the other end follows.
    if (i & 1) this.crop[i - 1] = Math.min(this.crop[i - 1], v); else this.crop[i + 1] = Math.max(this.crop[i + 1], v);
    this.cropInputs.forEach((input, k) => { input.value = this.crop[k]; });
    $('crop').checked = true;
    this.onChange();
  }

  // The frame query's clip and crop parameters.
  query() {
    const q = {};
    const on = this.planes.filter((p) => p.on);
    if (on.length) q.clip = on.map((p) => [...p.n, p.d].join(',')).join(';');
    if ($('crop').checked) q.crop = this.crop.join(',');
    return q;
  }

  render() {
    this.list.textContent = '';
    this.planes.forEach((p, i) => {
      const li = document.createElement('li');
      const pick = Object.assign(document.createElement('input'), { type: 'radio', name: 'clip-selected', checked: i === this.selected });
      pick.title = 'the plane a drag moves';
      pick.addEventListener('change', () => { this.selected = i; });
      const on = Object.assign(document.createElement('input'), { type: 'checkbox', checked: p.on, title: 'on' });
      on.addEventListener('change', () => { p.on = on.checked; this.onChange(); });
      const slider = Object.assign(document.createElement('input'), {
        type: 'range', step: 'any', title: 'slide the plane through the volume',
      });
      const placeSlider = () => {
        const e = this.extent(p);
        Object.assign(slider, { min: e.lo, max: e.hi, value: -p.d / e.len });
      };
      const numbers = [...p.n, p.d].map((v, k) => {
        const input = Object.assign(document.createElement('input'), { type: 'number', step: 'any', value: v });
        input.title = ['normal x', 'normal y', 'normal z', 'd'][k];
        input.className = `clip-${['nx', 'ny', 'nz', 'd'][k]}`;
        input.addEventListener('change', () => {
          const value = input.value === '' ? NaN : Number(input.value);
          const n = k < 3 ? p.n.map((x, j) => (j === k ? value : x)) : p.n;
          if (!Number.isFinite(value) || Math.hypot(...n) === 0) { input.value = k < 3 ? p.n[k] : p.d; return; }
          if (k < 3) p.n = n; else p.d = value;
          placeSlider();
          this.onChange();
        });
        return input;
      });
      placeSlider();
      slider.addEventListener('input', () => {
        p.d = round(-Number(slider.value) * this.extent(p).len, 6);
        numbers[3].value = p.d;
        this.onChange();
      });
      const flip = Object.assign(document.createElement('button'), { type: 'button', textContent: 'flip', title: 'keep the other side' });
      flip.addEventListener('click', () => { p.n = p.n.map((x) => -x); p.d = -p.d; this.render(); this.onChange(); });
      const remove = Object.assign(document.createElement('button'), { type: 'button', textContent: '×', title: 'remove' });
      remove.addEventListener('click', () => {
        this.planes.splice(i, 1);
        this.selected = Math.min(this.selected, this.planes.length - 1);
        this.render();
        this.onChange();
      });
      li.append(pick, on, ...numbers, slider, flip, remove);
      this.list.append(li);
    });
    for (const id of ['clip-facing', 'clip-x', 'clip-y', 'clip-z']) $(id).disabled = this.planes.length >= MAX_CLIP_PLANES;
  }
}
