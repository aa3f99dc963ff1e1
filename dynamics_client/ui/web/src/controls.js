// The control panel (seed 000 Fig. 3-b), built from /api/schema: commands (the boolean
// members of ConsoleCommand's oneof) are buttons sent once; control values (its message
// members: autopilot set-points, actuator commands) are forms sent once by their Send
// button or every 200 ms (5 Hz) while "drive" is on. Angles are typed in degrees and sent
// in radians. Map members get one input per thruster / fin of the vehicle.
import { el, setText } from './dom.js';
import { mapKeys, humanize } from './schema.js';
import { displayUnit, fromDisplay, stripUnit, toDisplay } from './units.js';

const DRIVE_PERIOD_MS = 200;

// Form fields that start from the vehicle's present state (TrueState, NED).
const FROM_STATE = {
  depth_m: (s) => s.z_m || 0,
  heading_rad: (s) => (((s.yaw_rad || 0) % (2 * Math.PI)) + 2 * Math.PI) % (2 * Math.PI),
  speed_mps: (s) => (s.nu_B || [0])[0] || 0,
};

export class Controls {
  constructor(root, send) {
    this.root = root;
    this.send = send;
    this.layout = null;
    this.vehicle = null;
    this.inputs = [];       // { member, field, key, unit, input, dirty }
    this.driveMember = null;
    this.driving = false;
    this.timer = null;
    this.lastState = null;
    this.lastValues = [];
    this.interfaces = [];
    this.status = null;
    this.errors = null;
  }

  build(layout, description) {
    const previous = new Map(this.inputs.map((i) => [i.input.dataset.testid, i]));
    this.layout = layout;
    this.vehicle = description.vehicle || {};
    this.interfaces = description.interfaces || [];
    this.inputs = [];
    this.root.replaceChildren();

    const buttons = el('div', { class: 'd-flex flex-wrap gap-1 mb-2' });
    for (const member of layout.buttons) {
      const danger = member === 'abort';
      buttons.append(el('button', {
        type: 'button',
        class: `btn btn-sm ${danger ? 'btn-danger' : 'btn-outline-primary'}`,
        testid: `cmd-${member}`,
        onclick: () => {
          if (member === 'abort' && !window.confirm('Abort the run (failsafe: thrusters 0, fins 0)?')) {
            return;
          }
          this.send({ [member]: true });
        },
      }, humanize(member)));
    }
    this.root.append(buttons);

    const driveButton = el('button', {
      type: 'button', class: 'btn btn-sm btn-outline-success', testid: 'drive-toggle',
      'aria-pressed': 'false', onclick: () => this.setDriving(!this.driving),
    }, 'drive (5 Hz)');
    this.driveButton = driveButton;
    this.root.append(el('div', { class: 'd-flex align-items-center gap-2 mb-2' }, driveButton,
      el('span', { class: 'small text-body-secondary', text: 'sends the chosen form by timer' })));

    if (!layout.forms.some((f) => f.member === this.driveMember)) {
      this.driveMember = layout.forms.length ? layout.forms[0].member : null;
    }
    for (const form of layout.forms) {
      this.root.append(this.buildForm(form, previous));
    }
    this.status = el('div', { class: 'small text-body-secondary mt-1', testid: 'command-status' }, 'no command sent');
    this.errors = el('div', { class: 'small mt-1', testid: 'command-errors' });
    this.root.append(this.status, this.errors);
    this.setDriving(this.driving);
    if (this.lastState) {
      this.fillUntouched();
    }
  }

  buildForm(form, previous) {
    const body = el('div', { class: 'row g-1' });
    const addInput = (field, key, unit) => {
      const testid = key ? `input-${form.member}-${field.name}-${key}` : `input-${form.member}-${field.name}`;
      const old = previous.get(testid);
      const input = el('input', {
        type: 'number', step: 'any', inputmode: 'decimal', class: 'form-control form-control-sm',
        testid, id: testid, 'aria-label': `${humanize(form.member)} ${key || humanize(field.name)}`,
      });
      const entry = { member: form.member, field: field.name, key, unit, input, dirty: false };
      if (old) {
        input.value = old.input.value;
        entry.dirty = old.dirty;
      }
      input.addEventListener('input', () => {
        entry.dirty = true;
      });
      this.inputs.push(entry);
      const unitLabel = displayUnit(unit);
      body.append(el('div', { class: 'col-6 col-sm-4' },
        el('label', { class: 'form-label small mb-0', for: testid },
          `${key || humanize(stripUnit(field.name))}${unitLabel ? ` (${unitLabel})` : ''}`),
        input));
    };
    for (const field of form.fields) {
      if (field.kind === 'number') {
        addInput(field, null, field.unit);
      } else if (field.kind === 'map') {
        const keys = mapKeys(field.name, this.vehicle);
        if (keys.length) {
          body.append(el('div', { class: 'col-12 small fw-semibold mt-1', text: humanize(stripUnit(field.name)) }));
        }
        for (const k of keys) {
          addInput(field, k.name, k.unit || field.unit);
        }
      }
    }
    const radio = el('input', {
      class: 'form-check-input', type: 'radio', name: 'drive-with', id: `drive-with-${form.member}`,
      testid: `drive-with-${form.member}`, checked: this.driveMember === form.member,
      onchange: () => {
        this.driveMember = form.member;
      },
    });
    return el('div', { class: 'card mb-2' },
      el('div', { class: 'card-header py-1 d-flex align-items-center gap-2' },
        el('span', { class: 'fw-semibold me-auto', text: humanize(form.member) }),
        el('div', { class: 'form-check form-check-inline m-0' }, radio,
          el('label', { class: 'form-check-label small', for: `drive-with-${form.member}`, text: 'drive' })),
        el('button', {
          type: 'button', class: 'btn btn-sm btn-outline-secondary', testid: `fill-${form.member}`,
          title: 'fill from the vehicle', onclick: () => this.fill(form.member, true),
        }, '↺'),
        el('button', {
          type: 'button', class: 'btn btn-sm btn-primary', testid: `cmd-${form.member}`,
          onclick: () => this.sendForm(form.member),
        }, 'send')),
      el('div', { class: 'card-body p-2' }, body));
  }

  setDriving(on) {
    this.driving = on && Boolean(this.driveMember);
    clearInterval(this.timer);
    this.timer = null;
    if (this.driving) {
      this.sendForm(this.driveMember);
      this.timer = setInterval(() => this.sendForm(this.driveMember), DRIVE_PERIOD_MS);
    }
    if (this.driveButton) {
      this.driveButton.classList.toggle('btn-success', this.driving);
      this.driveButton.classList.toggle('btn-outline-success', !this.driving);
      this.driveButton.setAttribute('aria-pressed', this.driving ? 'true' : 'false');
    }
  }

  // -> the member's message, or null (with the reason shown) when an input is empty.
  formValue(member) {
    const message = {};
    for (const entry of this.inputs.filter((i) => i.member === member)) {
      const typed = parseFloat(entry.input.value);
      if (!Number.isFinite(typed)) {
        entry.input.classList.add('is-invalid');
        this.showError(`${humanize(member)}: ${entry.key || humanize(entry.field)} is empty`);
        return null;
      }
      entry.input.classList.remove('is-invalid');
      const value = fromDisplay(typed, entry.unit);
      if (entry.key) {
        message[entry.field] = message[entry.field] || {};
        message[entry.field][entry.key] = value;
      } else {
        message[entry.field] = value;
      }
    }
    return message;
  }

  sendForm(member) {
    const message = this.formValue(member);
    if (message) {
      this.send({ [member]: message });
    } else if (this.driving) {
      this.setDriving(false);
    }
  }

  // The present value of a map entry: the interface named like the map's list (thrusters,
  // fins) has a field per entry.
  presentMapValue(key, field) {
    const listName = Object.keys(this.vehicle).find((n) => Array.isArray(this.vehicle[n]) &&
        this.vehicle[n].includes(key) && field.startsWith(n.replace(/s$/, '')));
    const iface = this.interfaces.find((i) => i.name === listName);
    if (!iface) {
      return undefined;
    }
    const index = (iface.fields || []).findIndex((f) => f.name === key || f.name.startsWith(`${key}_`));
    const fv = this.lastValues.find((v) => v.interface === iface.name);
    return fv && index >= 0 ? (fv.values || [])[index] : undefined;
  }

  fill(member, force) {
    if (!this.lastState) {
      return;
    }
    for (const entry of this.inputs.filter((i) => !member || i.member === member)) {
      if (!force && (entry.dirty || document.activeElement === entry.input)) {
        continue;
      }
      let value;
      if (entry.key) {
        value = this.presentMapValue(entry.key, entry.field);
        if (!Number.isFinite(value) && !entry.input.value) {
          value = 0;
        }
      } else if (FROM_STATE[entry.field]) {
        value = FROM_STATE[entry.field](this.lastState);
      }
      const text = Number.isFinite(value) ? String(Number(toDisplay(value, entry.unit).toFixed(3))) : null;
      if (text !== null && entry.input.value !== text) {
        entry.input.value = text;
        entry.dirty = force ? true : entry.dirty;
        entry.input.classList.remove('is-invalid');
      }
    }
  }

  fillUntouched() {
    if (!this.driving) {
      this.fill(null, false);
    }
  }

  onState(state) {
    this.lastState = state.state || {};
    this.lastValues = state.values || [];
    // Untouched inputs follow the vehicle until the operator edits them or drives.
    this.fillUntouched();
  }

  showStatus(text) {
    if (this.status) {
      setText(this.status, text);
    }
  }

  showError(message) {
    if (!this.errors) {
      return;
    }
    const alert = el('div', { class: 'alert alert-danger py-1 px-2 mb-1', role: 'alert', testid: 'command-error', text: message });
    this.errors.prepend(alert);
    while (this.errors.children.length > 3) {
      this.errors.lastChild.remove();
    }
    setTimeout(() => alert.remove(), 15000);
  }
}
