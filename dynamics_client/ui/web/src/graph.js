// The time graph of one indicator (uPlot): the picked field over the last 120 s of
// simulated time, from the states received (seeded with ConsoleHistory.states).
import uPlot from 'uplot';
import { setText } from './dom.js';
import { displayUnit, isAngle, toDisplay } from './units.js';

export class Graph {
  constructor(root, title, series) {
    this.root = root;
    this.title = title;
    this.series = series;
    this.plot = null;
    this.target = null;
    this.dirty = false;
    new ResizeObserver(() => requestAnimationFrame(() => this.resize())).observe(root);
    setInterval(() => this.redraw(), 500);
  }

  width() {
    return Math.max(200, Math.floor(this.root.clientWidth));
  }

  show(interfaceName, index, field) {
    this.target = { interfaceName, index, field };
    const unit = field.unit || '';
    const shownUnit = isAngle(unit) ? displayUnit(unit) : unit;
    setText(this.title, `${interfaceName} / ${field.name}${shownUnit ? ` [${shownUnit}]` : ''}`);
    if (this.plot) {
      this.plot.destroy();
    }
    this.plot = new uPlot({
      width: this.width(),
      height: 180,
      scales: { x: { time: false } },
      legend: { show: false },
      cursor: { drag: { x: false, y: false } },
      axes: [
        { label: 't (s)', size: 36 },
        { size: 56 },
      ],
      series: [
        {},
        { label: field.name, stroke: '#0d6efd', width: 1.5, spanGaps: false },
      ],
    }, this.data(), this.root);
  }

  data() {
    const { interfaceName, index, field } = this.target;
    const [t, y] = this.series.column(interfaceName, index);
    const unit = field.unit || '';
    return [t, isAngle(unit) ? y.map((v) => (v === null ? null : toDisplay(v, unit))) : y];
  }

  markDirty() {
    this.dirty = true;
  }

  redraw() {
    if (this.plot && this.dirty) {
      this.dirty = false;
      this.plot.setData(this.data());
    }
  }

  resize() {
    if (this.plot) {
      this.plot.setSize({ width: this.width(), height: 180 });
    }
  }
}
