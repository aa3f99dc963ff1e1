// The indicators panel (seed 000 Fig. 3-c): the fields of the chosen interface, each with
// its value (angles in rad and deg), unit and a bar scaled by the field's range when the
// description gives one, else by the values seen so far. Clicking a field graphs it.
import { el, setText } from './dom.js';
import { displayUnit, formatNumber, isAngle, toDisplay } from './units.js';

export class Indicators {
  constructor(root, title, series, onPick) {
    this.root = root;
    this.title = title;
    this.series = series;
    this.onPick = onPick;
    this.iface = null;
    this.rows = [];
    this.picked = null;
  }

  show(iface) {
    this.iface = iface;
    this.rows = [];
    this.root.replaceChildren();
    if (!iface) {
      setText(this.title, 'Indicators');
      return;
    }
    const rate = iface.rate_hz ? ` · ${formatNumber(iface.rate_hz)} Hz` : '';
    setText(this.title, `${iface.name}${iface.sensor_type ? ` (${iface.sensor_type})` : ''}${rate}`);
    const fields = iface.fields || [];
    if (!fields.length) {
      this.root.append(el('div', { class: 'text-body-secondary small p-2',
        text: 'No indicators yet (they appear with the first reading).' }));
    }
    fields.forEach((field, index) => {
      const value = el('span', { class: 'ind-value', testid: `value-${iface.name}-${field.name}` }, '—');
      const fill = el('div', { class: 'ind-fill' });
      const row = el('button', {
        type: 'button',
        class: 'ind-row list-group-item list-group-item-action',
        testid: `indicator-${iface.name}-${field.name}`,
        onclick: () => this.pick(index),
      },
      el('span', { class: 'ind-name', text: field.name }),
      value,
      el('span', { class: 'ind-unit', text: field.unit || '' }),
      el('div', { class: 'ind-bar' }, fill));
      this.rows.push({ field, value, fill, row });
      this.root.append(row);
    });
    this.markPicked();
  }

  pick(index) {
    if (!this.iface) {
      return;
    }
    this.picked = { iface: this.iface.name, index };
    this.markPicked();
    this.onPick(this.iface.name, index, this.iface.fields[index]);
  }

  markPicked() {
    this.rows.forEach((r, i) => {
      const on = this.picked && this.iface && this.picked.iface === this.iface.name &&
          this.picked.index === i;
      r.row.classList.toggle('active', Boolean(on));
    });
  }

  update(state) {
    if (!this.iface) {
      return;
    }
    const fv = (state.values || []).find((v) => v.interface === this.iface.name);
    const values = fv ? fv.values || [] : [];
    const valid = fv ? Boolean(fv.valid) : false;
    this.root.classList.toggle('ind-invalid', Boolean(fv) && !valid);
    this.rows.forEach((r, i) => {
      const v = values[i];
      let text = formatNumber(v);
      if (isAngle(r.field.unit) && Number.isFinite(v)) {
        text += ` (${formatNumber(toDisplay(v, r.field.unit))} ${displayUnit(r.field.unit)})`;
      }
      setText(r.value, text);
      let lo;
      let hi;
      if (r.field.has_range) {
        lo = r.field.min || 0;
        hi = r.field.max || 0;
      } else {
        const seen = this.series.range(this.iface.name, i);
        lo = seen ? seen.min : 0;
        hi = seen ? seen.max : 0;
      }
      let fraction = 0;
      if (Number.isFinite(v) && hi > lo) {
        fraction = Math.min(1, Math.max(0, (v - lo) / (hi - lo)));
      } else if (Number.isFinite(v) && hi === lo) {
        fraction = 0.5;
      }
      r.fill.style.width = `${(fraction * 100).toFixed(1)}%`;
    });
  }
}
