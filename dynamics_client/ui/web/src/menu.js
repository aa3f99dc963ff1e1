// The top menu (seed 000 Fig. 3-a): one entry per ConsoleInterface, coloured by its
// InterfaceStatus (OFF grey, OK green, WARNING amber, ERROR red) with the detail as tooltip.
// Choosing an entry switches the indicators panel to that interface.
import { el } from './dom.js';

const STATE_CLASS = {
  INTERFACE_STATE_OFF: 'iface-off',
  INTERFACE_STATE_OK: 'iface-ok',
  INTERFACE_STATE_WARNING: 'iface-warning',
  INTERFACE_STATE_ERROR: 'iface-error',
};

export class Menu {
  constructor(root, onSelect) {
    this.root = root;
    this.onSelect = onSelect;
    this.items = new Map();
    this.selected = null;
  }

  build(interfaces) {
    this.root.replaceChildren();
    this.items.clear();
    for (const iface of interfaces) {
      const button = el('button', {
        type: 'button',
        class: 'btn btn-sm iface iface-off',
        testid: `menu-${iface.name}`,
        title: iface.kind || '',
        'data-state': 'INTERFACE_STATE_OFF',
        onclick: () => this.select(iface.name),
      }, iface.name);
      this.items.set(iface.name, button);
      this.root.append(button);
    }
    if (!this.items.has(this.selected)) {
      this.selected = interfaces.length ? interfaces[0].name : null;
    }
    this.markSelected();
  }

  select(name) {
    this.selected = name;
    this.markSelected();
    this.onSelect(name);
  }

  markSelected() {
    for (const [name, button] of this.items) {
      button.classList.toggle('selected', name === this.selected);
      button.setAttribute('aria-pressed', name === this.selected ? 'true' : 'false');
    }
  }

  setStatuses(statuses) {
    for (const status of statuses || []) {
      const button = this.items.get(status.name);
      if (!button) {
        continue;
      }
      const state = status.state || 'INTERFACE_STATE_OFF';
      if (button.dataset.state !== state) {
        button.classList.remove(...Object.values(STATE_CLASS));
        button.classList.add(STATE_CLASS[state] || 'iface-off');
        button.dataset.state = state;
      }
      const tooltip = `${state.replace('INTERFACE_STATE_', '')}${status.detail ? `: ${status.detail}` : ''}`;
      if (button.title !== tooltip) {
        button.title = tooltip;
      }
    }
  }
}
