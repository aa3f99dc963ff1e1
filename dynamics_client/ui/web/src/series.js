// Time series of every indicator, kept for the last WINDOW_S seconds of simulated time:
// seeded from ConsoleHistory.states, then one sample per ConsoleState. The graph reads
// them; the indicator bars read their seen range.
const WINDOW_S = 120;

export class SeriesStore {
  constructor() {
    this.byInterface = new Map();  // name -> { t: [], rows: [[values]] }
    this.ranges = new Map();       // "iface/index" -> { min, max }
  }

  clear() {
    this.byInterface.clear();
    this.ranges.clear();
  }

  push(fieldValues) {
    const name = fieldValues.interface || '';
    const values = fieldValues.values || [];
    const t_s = fieldValues.t_s || 0;
    let series = this.byInterface.get(name);
    if (!series) {
      series = { t: [], rows: [] };
      this.byInterface.set(name, series);
    }
    const last = series.t.length ? series.t[series.t.length - 1] : -Infinity;
    if (t_s < last) {
      series.t.length = 0;
      series.rows.length = 0;
    } else if (t_s === last) {
      return;
    }
    series.t.push(t_s);
    series.rows.push(values);
    let drop = 0;
    while (drop < series.t.length && series.t[drop] < t_s - WINDOW_S) {
      drop += 1;
    }
    if (drop > 0) {
      series.t.splice(0, drop);
      series.rows.splice(0, drop);
    }
    values.forEach((v, i) => {
      if (!Number.isFinite(v)) {
        return;
      }
      const key = `${name}/${i}`;
      const r = this.ranges.get(key);
      if (!r) {
        this.ranges.set(key, { min: v, max: v });
      } else {
        r.min = Math.min(r.min, v);
        r.max = Math.max(r.max, v);
      }
    });
  }

  pushState(state) {
    for (const fv of state.values || []) {
      this.push(fv);
    }
  }

  range(interfaceName, index) {
    return this.ranges.get(`${interfaceName}/${index}`);
  }

  // -> [t[], y[]] for uPlot.
  column(interfaceName, index) {
    const series = this.byInterface.get(interfaceName);
    if (!series) {
      return [[], []];
    }
    return [series.t.slice(), series.rows.map((row) => {
      const v = row[index];
      return Number.isFinite(v) ? v : null;
    })];
  }
}
