// The transfer-function editor: control points (scalar in voxel units, colour, opacity per
// reference voxel, as in hso-render's --tf files) drawn over the volume's histogram. Click an
// empty spot to add a point, drag a point to move it (never past its neighbours: the scalars
// must not decrease), double-click it to delete it. onChange(points) fires on every edit.
'use strict';

class TfEditor {
  constructor(canvas, histogram, valueMin, valueMax, onChange) {
    this.canvas = canvas;
    this.ctx = canvas.getContext('2d');
    this.histogram = histogram;  // [[lo, hi, count], ...]
    this.lo = valueMin;
    this.hi = valueMax > valueMin ? valueMax : valueMin + 1;
    this.opacityMax = 1;
    this.points = [];            // {s, r, g, b, a}, scalars non-decreasing
    this.selected = -1;
    this.dragging = false;
    this.onChange = onChange;
    this.onSelect = () => {};
    canvas.addEventListener('pointerdown', (e) => this.pointerDown(e));
    canvas.addEventListener('pointermove', (e) => this.pointerMove(e));
    canvas.addEventListener('pointerup', (e) => this.pointerUp(e));
    canvas.addEventListener('dblclick', (e) => this.doubleClick(e));
  }

  setPoints(points) {
    this.points = points.map((p) => ({ ...p }));
    this.selected = -1;
    this.draw();
    this.onSelect(this.selected);
  }

  setOpacityMax(m) { this.opacityMax = m; this.draw(); }

  // The --tf file text of the points (what the server parses and hso-render reads).
  text() {
    return this.points.map((p) => [p.s, p.r, p.g, p.b, p.a].join(' ')).join('\n') + '\n';
  }

  // Canvas position <-> (scalar, opacity).
  x(s) { return (s - this.lo) / (this.hi - this.lo) * (this.canvas.width - 1); }
  y(a) { return (1 - Math.min(a, this.opacityMax) / this.opacityMax) * (this.canvas.height - 1); }
  scalarAt(x) { return this.lo + x / (this.canvas.width - 1) * (this.hi - this.lo); }
  opacityAt(y) { return Math.max(0, Math.min(1, (1 - y / (this.canvas.height - 1)) * this.opacityMax)); }

  eventPosition(e) {
    const r = this.canvas.getBoundingClientRect();
    return [(e.clientX - r.left) * this.canvas.width / r.width, (e.clientY - r.top) * this.canvas.height / r.height];
  }

  pointNear(px, py) {
    let best = -1, bestD = 8 * 8;
    this.points.forEach((p, i) => {
      const d = (this.x(p.s) - px) ** 2 + (this.y(p.a) - py) ** 2;
      if (d <= bestD) { best = i; bestD = d; }
    });
    return best;
  }

  // The function's colour at scalar s (linear between points, constant outside them).
  colourAt(s) {
    const p = this.points;
    if (!p.length) return [1, 1, 1];
    if (s <= p[0].s) return [p[0].r, p[0].g, p[0].b];
    for (let i = 1; i < p.length; ++i) {
      if (s <= p[i].s) {
        const t = p[i].s > p[i - 1].s ? (s - p[i - 1].s) / (p[i].s - p[i - 1].s) : 1;
        return ['r', 'g', 'b'].map((c) => p[i - 1][c] + t * (p[i][c] - p[i - 1][c]));
      }
    }
    const l = p[p.length - 1];
    return [l.r, l.g, l.b];
  }

  pointerDown(e) {
    const [px, py] = this.eventPosition(e);
    let i = this.pointNear(px, py);
    if (i < 0) {
      const s = this.round(this.scalarAt(px)), a = this.round(this.opacityAt(py));
      const [r, g, b] = this.colourAt(s).map((c) => this.round(c));
      i = this.points.findIndex((p) => p.s > s);
      if (i < 0) i = this.points.length;
      this.points.splice(i, 0, { s, r, g, b, a });
      this.changed();
    }
    this.selected = i;
    this.dragging = true;
    this.canvas.setPointerCapture(e.pointerId);
    this.draw();
    this.onSelect(this.selected);
  }

  pointerMove(e) {
    if (!this.dragging || this.selected < 0) return;
    const [px, py] = this.eventPosition(e);
    this.movePoint(this.selected, this.scalarAt(px), this.opacityAt(py));
  }

  pointerUp(e) {
    this.dragging = false;
    if (this.canvas.hasPointerCapture(e.pointerId)) this.canvas.releasePointerCapture(e.pointerId);
  }

  doubleClick(e) {
    const [px, py] = this.eventPosition(e);
    const i = this.pointNear(px, py);
    if (i >= 0) this.deletePoint(i);
  }

  // Moves point i to (s, a), s kept between its neighbours' scalars.
  movePoint(i, s, a) {
    const p = this.points;
    const lo = i > 0 ? p[i - 1].s : -Infinity, hi = i + 1 < p.length ? p[i + 1].s : Infinity;
    p[i].s = this.round(Math.max(lo, Math.min(hi, s)));
    p[i].a = this.round(Math.max(0, Math.min(1, a)));
    this.changed();
  }

  setColour(i, r, g, b) {
    Object.assign(this.points[i], { r: this.round(r), g: this.round(g), b: this.round(b) });
    this.changed();
  }

  deletePoint(i) {
    if (this.points.length <= 1) return;  // a function needs one point at least
    this.points.splice(i, 1);
    this.selected = -1;
    this.changed();
    this.onSelect(this.selected);
  }

  // Six significant digits: the file stays readable and the server reads what the page shows.
  round(v) { return Number(v.toPrecision(6)); }

  changed() { this.draw(); this.onChange(this.points); }

  draw() {
    const c = this.ctx, w = this.canvas.width, h = this.canvas.height;
    c.clearRect(0, 0, w, h);
    // Histogram, log counts, in grey.
    const maxLog = Math.max(1, ...this.histogram.map((b) => Math.log1p(b[2])));
    c.fillStyle = '#3b3f47';
    for (const [lo, hi, count] of this.histogram) {
      const x0 = this.x(lo - 0.5), x1 = Math.max(x0 + 1, this.x(hi + 0.5));
      const bh = Math.log1p(count) / maxLog * (h - 1);
      c.fillRect(x0, h - bh, x1 - x0, bh);
    }
    // The colour the function gives along the scalar axis, as a strip at the bottom.
    for (let x = 0; x < w; x += 2) {
      const [r, g, b] = this.colourAt(this.scalarAt(x));
      c.fillStyle = `rgb(${r * 255},${g * 255},${b * 255})`;
      c.fillRect(x, h - 6, 2, 6);
    }
    // Opacity, clipped to the axis' top.
    c.strokeStyle = '#e8e8e8';
    c.lineWidth = 1.5;
    c.beginPath();
    const p = this.points;
    if (p.length) {
      c.moveTo(0, this.y(p[0].a));
      for (const q of p) c.lineTo(this.x(q.s), this.y(q.a));
      c.lineTo(w, this.y(p[p.length - 1].a));
    }
    c.stroke();
    p.forEach((q, i) => {
      c.beginPath();
      c.arc(this.x(q.s), this.y(q.a), i === this.selected ? 6 : 4.5, 0, 2 * Math.PI);
      c.fillStyle = `rgb(${q.r * 255},${q.g * 255},${q.b * 255})`;
      c.fill();
      c.strokeStyle = i === this.selected ? '#ffd54f' : '#000';
      c.stroke();
    });
  }
}
