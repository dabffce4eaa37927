// The three slice panes under the 3D view (axial, coronal, sagittal for a file with a patient
// frame; xy, xz, yz otherwise): the server cuts each slice from the voxels and lays it out as
// the pane says (info.panes, slice_panes.h); here it is drawn with the voxels' true aspect, the
// crosshair at the cursor voxel, and the letters of what lies at each edge. A click in a pane
// moves the cursor there (and so the other two panes' slices), the wheel steps through slices.
'use strict';

class SlicePanes {
  // api(path, options) -> fetch; look() -> {query: 'lo=..&hi=..' or '', body: label table or ''}
  constructor(container, info, api, look, onCursor) {
    this.info = info;
    this.api = api;
    this.look = look;
    this.onCursor = onCursor;
    this.cursor = info.dims.map((d) => Math.floor(d / 2));
    this.enabled = false;  // set once the first frame is asked for: slices come after it
    this.busy = 0;     // slice requests on their way (the tests wait for none)
    this.loads = 0;    // slice images drawn so far
    this.panes = info.panes.map((p, i) => {
      const figure = document.createElement('figure');
      figure.className = 'pane';
      const canvas = document.createElement('canvas');
      const caption = document.createElement('figcaption');
      figure.append(canvas, caption);
      container.append(figure);
      const pane = { ...p, i, canvas, caption, image: null, index: -1, controller: null, loadedQuery: '' };
      canvas.addEventListener('pointerdown', (e) => this.click(pane, e));
      canvas.addEventListener('wheel', (e) => {
        e.preventDefault();
        this.step(pane, e.deltaY > 0 ? -1 : 1);
      }, { passive: false });
      return pane;
    });
  }

  setSize(side) {
    for (const p of this.panes) p.canvas.width = p.canvas.height = side;
    this.refresh();
  }

  // The voxel at the cursor, along the pane's image axes (column, row).
  pixelOf(p) {
    const w = this.info.dims[p.across], h = this.info.dims[p.down];
    const a = this.cursor[p.across], d = this.cursor[p.down];
    return [p.across_flip ? w - 1 - a : a, p.down_flip ? h - 1 - d : d];
  }

  // Where the slice image lies in the canvas: scaled to fit with the voxels' aspect.
  placement(p) {
    const s = this.info.spacing, w = this.info.dims[p.across], h = this.info.dims[p.down];
    const mmW = w * s[p.across], mmH = h * s[p.down], side = p.canvas.width;
    const k = Math.min(side / mmW, side / mmH);
    const dw = mmW * k, dh = mmH * k;
    return { x: (side - dw) / 2, y: (side - dh) / 2, sx: dw / w, sy: dh / h };
  }

  click(p, e) {
    const r = p.canvas.getBoundingClientRect(), at = this.placement(p);
    const col = Math.floor(((e.clientX - r.left) * p.canvas.width / r.width - at.x) / at.sx);
    const row = Math.floor(((e.clientY - r.top) * p.canvas.height / r.height - at.y) / at.sy);
    const w = this.info.dims[p.across], h = this.info.dims[p.down];
    if (col < 0 || row < 0 || col >= w || row >= h) return;
    this.cursor[p.across] = p.across_flip ? w - 1 - col : col;
    this.cursor[p.down] = p.down_flip ? h - 1 - row : row;
    this.moved();
  }

  step(p, by) {
    const n = this.info.dims[p.normal];
    this.cursor[p.normal] = Math.max(0, Math.min(n - 1, this.cursor[p.normal] + by));
    this.moved();
  }

  setCursor(voxel) {
    this.cursor = voxel.map((v, a) => Math.max(0, Math.min(this.info.dims[a] - 1, Math.round(v))));
    this.moved();
  }

  moved() {
    this.refresh();
    this.onCursor(this.cursor);
  }

  // Fetches each pane whose slice or look changed; redraws the crosshair on the others.
  refresh() {
    if (!this.enabled) return;
    const look = this.look();
    for (const p of this.panes) {
      const index = this.cursor[p.normal];
      const query = `pane=${p.i}&index=${index}` + (look.query ? '&' + look.query : '');
      if (query + look.body !== p.loadedQuery) this.load(p, query, look.body);
      else this.draw(p);
    }
  }

  async load(p, query, body) {
    if (p.controller) p.controller.abort();  // a newer slice replaces the one on its way
    const controller = p.controller = new AbortController();
    this.busy += 1;
    try {
      const res = await this.api('/api/slice?' + query, {
        method: 'POST', body, signal: controller.signal, headers: { 'Content-Type': 'text/plain' },
      });
      if (!res.ok) throw new Error(await res.text());
      const image = await createImageBitmap(await res.blob());
      if (p.controller !== controller) return;
      p.image = image;
      p.index = this.cursor[p.normal];
      p.loadedQuery = query + body;
      this.loads += 1;
      this.draw(p);
    } catch (e) {
      if (e.name !== 'AbortError') showError(String(e.message || e));
    } finally {
      if (p.controller === controller) p.controller = null;
      this.busy -= 1;
    }
  }

  draw(p) {
    const c = p.canvas.getContext('2d'), side = p.canvas.width, at = this.placement(p);
    c.fillStyle = '#000';
    c.fillRect(0, 0, side, side);
    if (p.image) {
      c.imageSmoothingEnabled = false;  // the voxels as they are
      c.drawImage(p.image, at.x, at.y, at.sx * p.image.width, at.sy * p.image.height);
    }
    const [col, row] = this.pixelOf(p);
    const x = at.x + (col + 0.5) * at.sx, y = at.y + (row + 0.5) * at.sy;
    c.strokeStyle = 'rgba(255, 213, 79, 0.8)';
    c.lineWidth = 1;
    c.beginPath();
    c.moveTo(0, y); c.lineTo(side, y);
    c.moveTo(x, 0); c.lineTo(x, side);
    c.stroke();
    c.fillStyle = '#8ab4f8';
    c.font = '11px sans-serif';
    c.textBaseline = 'middle';
    c.textAlign = 'left'; c.fillText(p.left, 2, side / 2 - 8);
    c.textAlign = 'right'; c.fillText(p.right, side - 2, side / 2 - 8);
    c.textAlign = 'center';
    c.textBaseline = 'top'; c.fillText(p.top, side / 2 + 10, 2);
    c.textBaseline = 'bottom'; c.fillText(p.bottom, side / 2 + 10, side - 2);
    p.caption.textContent = `${p.name} ${this.cursor[p.normal] + 1}/${this.info.dims[p.normal]}`;
  }
}
