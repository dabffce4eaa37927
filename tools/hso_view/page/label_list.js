// A label map's labels (hso-view --labels FILE): each with its colour and name and a box that
// shows or hides it; text() is the table as an ITK-SNAP label file (its visible flag carries
// the boxes, opacities are written as the numbers the server sent, so they read back exactly),
// which the frames, the slices and the page's hso-render command use.
'use strict';

class LabelList {
  constructor(list, labels, onChange) {
    this.entries = labels.entries.map((e) => ({ ...e }));
    this.onChange = onChange;
    this.boxes = this.entries.map((e) => {
      const li = document.createElement('li');
      const box = Object.assign(document.createElement('input'), { type: 'checkbox', checked: e.visible });
      box.dataset.label = e.label;
      box.addEventListener('change', () => { e.visible = box.checked; this.onChange(); });
      const swatch = document.createElement('span');
      swatch.className = 'swatch';
      swatch.style.backgroundColor = `rgb(${e.rgba.slice(0, 3).map((c) => Math.round(c * 255)).join(',')})`;
      const label = document.createElement('label');
      label.append(box, swatch, `${e.label} ${e.name}` + (e.rgba[3] === 0 ? ' (opacity 0)' : ''));
      li.append(label);
      list.append(li);
      return box;
    });
  }

  setAll(visible) {
    this.entries.forEach((e, i) => { e.visible = visible; this.boxes[i].checked = visible; });
    this.onChange();
  }

  // ITK-SNAP: index R G B A visible mesh "name"
  text() {
    return this.entries.map((e) => {
      const [r, g, b] = e.rgba.slice(0, 3).map((c) => Math.round(c * 255));
      return `${e.label} ${r} ${g} ${b} ${e.rgba[3]} ${e.visible ? 1 : 0} 1 "${e.name}"`;
    }).join('\n') + '\n';
  }
}
