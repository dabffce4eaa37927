// The orientation cube in the view's corner: a cube aligned with the world axes, seen as the
// camera of the frame on screen sees it (the server sends the camera's right, up and back with
// each frame), each face labelled with the direction it faces: L R P A S I for a file with a
// patient frame (the world is LPS), +x -x ... for the index axes otherwise.
'use strict';

class OrientationCube {
  constructor(canvas, patient) {
    this.canvas = canvas;
    this.ctx = canvas.getContext('2d');
    // Faces by outward normal: +x, -x, +y, -y, +z, -z.
    this.labels = patient ? ['L', 'R', 'P', 'A', 'S', 'I'] : ['+x', '-x', '+y', '-y', '+z', '-z'];
    this.colours = ['#b5524a', '#b5524a', '#4f9a55', '#4f9a55', '#4a6fb5', '#4a6fb5'];
    this.front = '';  // the label of the face turned most towards the viewer (the tests read it)
  }

  // axes: {right, up, back}, unit vectors in the world.
  draw(axes) {
    const c = this.ctx, w = this.canvas.width, h = this.canvas.height, half = w * 0.27;
    const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    const screen = (p) => [w / 2 + half * dot(p, axes.right), h / 2 - half * dot(p, axes.up)];
    c.clearRect(0, 0, w, h);
    const faces = [];
    for (let k = 0; k < 6; ++k) {
      const axis = k >> 1, sign = k & 1 ? -1 : 1;
      const n = [0, 0, 0];
      n[axis] = sign;
      const facing = dot(n, axes.back);
      if (facing <= 1e-6) continue;
      // The face's corners: the centre n plus or minus the two other axes, in order round it.
      const u = [0, 0, 0], v = [0, 0, 0];
      u[(axis + 1) % 3] = 1;
      v[(axis + 2) % 3] = 1;
      const corners = [[1, 1], [1, -1], [-1, -1], [-1, 1]].map(([a, b]) => [0, 1, 2].map((i) => n[i] + a * u[i] + b * v[i]))
        .map(screen);
      faces.push({ k, facing, corners, centre: screen(n) });
    }
    faces.sort((a, b) => a.facing - b.facing);  // farthest first
    for (const f of faces) {
      c.beginPath();
      f.corners.forEach(([x, y], i) => (i ? c.lineTo(x, y) : c.moveTo(x, y)));
      c.closePath();
      c.globalAlpha = 0.35 + 0.6 * f.facing;
      c.fillStyle = this.colours[f.k];
      c.fill();
      c.globalAlpha = 1;
      c.strokeStyle = '#111';
      c.stroke();
      if (f.facing > 0.25) {
        c.fillStyle = '#fff';
        c.font = `bold ${Math.round(10 + 8 * f.facing)}px sans-serif`;
        c.textAlign = 'center';
        c.textBaseline = 'middle';
        c.fillText(this.labels[f.k], f.centre[0], f.centre[1]);
      }
    }
    this.front = faces.length ? this.labels[faces[faces.length - 1].k] : '';
  }
}
