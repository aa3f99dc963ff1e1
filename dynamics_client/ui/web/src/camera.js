// The camera view: the latest CameraImage (JPEG) as a data URL. The last frame of every
// camera is kept; the one shown is the first seen or the camera last chosen in the menu.
import { setText } from './dom.js';
import { formatNumber } from './units.js';

export class CameraView {
  constructor(img, caption) {
    this.img = img;
    this.caption = caption;
    this.latest = new Map();  // sensor -> CameraImage
    this.shown = null;
  }

  clear() {
    this.latest.clear();
    this.shown = null;
    this.img.removeAttribute('src');
    this.img.hidden = true;
    setText(this.caption, 'no camera frame yet');
  }

  select(sensor) {
    this.shown = sensor;
    const image = this.latest.get(sensor);
    if (image) {
      this.draw(image);
    }
  }

  show(image) {
    if (!image.jpeg) {
      return;
    }
    const sensor = image.sensor || 'camera';
    this.latest.set(sensor, image);
    if (this.shown === null) {
      this.shown = sensor;
    }
    if (sensor === this.shown) {
      this.draw(image);
    }
  }

  draw(image) {
    this.img.src = `data:image/jpeg;base64,${image.jpeg}`;
    this.img.hidden = false;
    const others = this.latest.size > 1 ? ` (1 of ${this.latest.size}: choose in the menu)` : '';
    setText(this.caption, `${image.sensor || 'camera'} · ${image.width_px || 0}×${image.height_px || 0} · t ${formatNumber(image.t_s || 0)} s${others}`);
  }
}
