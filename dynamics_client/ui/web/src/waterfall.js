// The live side-scan waterfall: each WaterfallRows row is 2 * samples bytes (port far ->
// near, then starboard near -> far), drawn newest on top with the copper palette (or
// grey); older rows scroll down and off the canvas. One canvas per side-scan; the one
// shown is the first seen or the side-scan last chosen in the menu.
import { el, setText } from './dom.js';
import { formatNumber } from './units.js';

const HEIGHT_ROWS = 400;

function base64Bytes(text) {
  const binary = atob(text || '');
  const bytes = new Uint8Array(binary.length);
  for (let i = 0; i < binary.length; i += 1) {
    bytes[i] = binary.charCodeAt(i);
  }
  return bytes;
}

function palette(name) {
  const lut = new Uint8ClampedArray(256 * 4);
  for (let v = 0; v < 256; v += 1) {
    const x = v / 255;
    const rgb = name === 'grey' ? [x, x, x] : [Math.min(1, 1.25 * x), 0.7812 * x, 0.4975 * x];
    lut.set([rgb[0] * 255, rgb[1] * 255, rgb[2] * 255, 255], v * 4);
  }
  return lut;
}

export class Waterfall {
  constructor(root, caption, paletteSelect) {
    this.root = root;
    this.caption = caption;
    this.views = new Map();  // sensor -> { canvas, context, samples, rows, t_s }
    this.shown = null;
    this.lut = palette(paletteSelect.value);
    paletteSelect.addEventListener('change', () => {
      this.lut = palette(paletteSelect.value);
    });
  }

  clear() {
    this.views.clear();
    this.root.replaceChildren();
    this.shown = null;
    setText(this.caption, 'no side-scan rows yet');
  }

  // Shows the named side-scan (a menu choice); unknown names wait for their first rows.
  select(sensor) {
    this.shown = sensor;
    for (const [name, view] of this.views) {
      view.canvas.hidden = name !== sensor;
    }
    this.describe();
  }

  view(sensor, samples) {
    let view = this.views.get(sensor);
    if (!view) {
      const canvas = el('canvas', { class: 'waterfall', testid: `waterfall-${sensor}` });
      view = { canvas, context: canvas.getContext('2d'), samples: 0, rows: 0, t_s: 0 };
      this.views.set(sensor, view);
      this.root.append(canvas);
      if (this.shown === null) {
        this.shown = sensor;
      }
      canvas.hidden = sensor !== this.shown;
    }
    if (samples !== view.samples) {
      view.samples = samples;
      view.canvas.width = 2 * samples;
      view.canvas.height = HEIGHT_ROWS;
      view.context.fillStyle = '#000';
      view.context.fillRect(0, 0, 2 * samples, HEIGHT_ROWS);
    }
    return view;
  }

  add(update) {
    const samples = update.samples || 0;
    const bytes = base64Bytes(update.rows);
    const width = 2 * samples;
    if (!width || bytes.length < width) {
      return;
    }
    const sensor = update.sensor || 'side-scan';
    const view = this.view(sensor, samples);
    const rows = Math.floor(bytes.length / width);
    const shown = Math.min(rows, HEIGHT_ROWS);
    const { context, canvas } = view;
    context.drawImage(canvas, 0, 0, width, HEIGHT_ROWS - shown, 0, shown, width, HEIGHT_ROWS - shown);
    const image = context.createImageData(width, shown);
    for (let r = 0; r < shown; r += 1) {
      // Rows arrive oldest first; the newest goes on the top line.
      const source = (rows - 1 - r) * width;
      for (let i = 0; i < width; i += 1) {
        const k = bytes[source + i] * 4;
        const o = (r * width + i) * 4;
        image.data[o] = this.lut[k];
        image.data[o + 1] = this.lut[k + 1];
        image.data[o + 2] = this.lut[k + 2];
        image.data[o + 3] = 255;
      }
    }
    context.putImageData(image, 0, 0);
    view.rows += rows;
    const times = update.t_s || [];
    view.t_s = times.length ? times[times.length - 1] : view.t_s;
    if (sensor === this.shown) {
      this.describe();
    }
  }

  describe() {
    const view = this.views.get(this.shown);
    if (view) {
      const others = this.views.size > 1 ? ` (1 of ${this.views.size}: choose in the menu)` : '';
      setText(this.caption, `${this.shown} · ${view.samples} samples/side · t ${formatNumber(view.t_s)} s · ${view.rows} rows${others}`);
    }
  }
}
