// The black-box log (seed 000 Fig. 3-e): run events, commands sent from any console and
// operators' comments, the same for every browser. Clicking an entry makes the comment
// box comment on it; with none chosen the comment stands alone.
import { el, setText } from './dom.js';
import { formatNumber } from './units.js';

const KIND_CLASS = { event: 'text-bg-info', command: 'text-bg-primary', comment: 'text-bg-secondary' };

export class BlackBox {
  constructor({ list, target, text, send, clearTarget }, onComment) {
    this.list = list;
    this.targetLabel = target;
    this.text = text;
    this.sendButton = send;
    this.onComment = onComment;
    this.entries = new Map();
    this.nodes = new Map();
    this.targetId = 0;
    this.member = null;
    send.addEventListener('click', () => this.submit());
    text.addEventListener('keydown', (event) => {
      if (event.key === 'Enter') {
        event.preventDefault();
        this.submit();
      }
    });
    clearTarget.addEventListener('click', () => this.setTarget(0));
    this.setEnabled(false);
  }

  // The comment command of the schema (a member whose message has `text`).
  setCommentForm(form) {
    this.member = form;
    this.setEnabled(Boolean(form));
  }

  setEnabled(on) {
    this.text.disabled = !on;
    this.sendButton.disabled = !on;
  }

  clear() {
    this.entries.clear();
    this.nodes.clear();
    this.list.replaceChildren();
    this.setTarget(0);
  }

  setAll(entries) {
    this.clear();
    for (const entry of entries || []) {
      this.add(entry);
    }
  }

  add(entry) {
    const id = entry.id || 0;
    if (this.entries.has(id)) {
      return;
    }
    this.entries.set(id, entry);
    const kind = entry.kind || 'event';
    const stick = this.list.scrollTop + this.list.clientHeight >= this.list.scrollHeight - 4;
    const node = el('li', {
      class: `log-entry list-group-item list-group-item-action py-1 kind-${kind}`,
      testid: 'log-entry',
      'data-id': String(id),
      'data-kind': kind,
      onclick: () => this.setTarget(id),
    },
    el('span', { class: 'log-time', text: `${formatNumber(entry.t_s || 0)} s` }),
    el('span', { class: `badge ${KIND_CLASS[kind] || 'text-bg-light'}`, text: kind }),
    entry.comment_on ? el('span', { class: 'log-ref', text: `↳ #${entry.comment_on}` }) : null,
    el('span', { class: 'log-message', text: entry.message || '' }),
    el('span', { class: 'log-id', text: `#${id}` }));
    // Keep entries in id order (history and live updates may interleave).
    let before = null;
    for (const [otherId, otherNode] of this.nodes) {
      if (otherId > id && (!before || otherId < Number(before.dataset.id))) {
        before = otherNode;
      }
    }
    this.list.insertBefore(node, before);
    this.nodes.set(id, node);
    if (stick) {
      this.list.scrollTop = this.list.scrollHeight;
    }
  }

  setTarget(id) {
    this.targetId = id;
    for (const [otherId, node] of this.nodes) {
      node.classList.toggle('active', otherId === id && id !== 0);
    }
    setText(this.targetLabel, id ? `on #${id}` : 'free');
  }

  submit() {
    const text = this.text.value.trim();
    if (!text || !this.member) {
      return;
    }
    const body = {};
    for (const field of this.member.fields) {
      if (field.kind === 'string') {
        body[field.name] = text;
      } else if (field.kind === 'number' && this.targetId) {
        body[field.name] = this.targetId;
      }
    }
    if (this.onComment(this.member.member, body)) {
      this.text.value = '';
      this.setTarget(0);
    }
  }
}
