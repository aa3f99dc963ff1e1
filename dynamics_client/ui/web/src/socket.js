// The console's WebSocket (ws://<page host>/ws, with the page's ?token= if it has one):
// one ConsoleUpdate (protobuf JSON) per server message, one ConsoleCommand per browser
// message. Reconnects with a growing delay; every (re)connection starts over with
// description, history and live updates.
import { withToken } from './token.js';

export class ConsoleSocket {
  constructor({ onOpen, onClose, onUpdate, onStatus }) {
    this.handlers = { onOpen, onClose, onUpdate, onStatus };
    this.socket = null;
    this.delay_ms = 500;
    this.timer = null;
    this.connected = false;
  }

  url() {
    const scheme = window.location.protocol === 'https:' ? 'wss:' : 'ws:';
    return withToken(`${scheme}//${window.location.host}/ws`);
  }

  connect() {
    clearTimeout(this.timer);
    this.handlers.onStatus('connecting');
    const socket = new WebSocket(this.url());
    this.socket = socket;
    socket.addEventListener('open', () => {
      this.connected = true;
      this.delay_ms = 500;
      this.handlers.onStatus('connected');
      this.handlers.onOpen();
    });
    socket.addEventListener('message', (event) => {
      if (typeof event.data !== 'string') {
        return;
      }
      let update;
      try {
        update = JSON.parse(event.data);
      } catch (error) {
        this.handlers.onStatus('bad message', String(error));
        return;
      }
      this.handlers.onUpdate(update);
    });
    socket.addEventListener('close', () => {
      if (this.socket !== socket) {
        return;
      }
      const wasConnected = this.connected;
      this.connected = false;
      this.socket = null;
      this.handlers.onStatus('disconnected');
      if (wasConnected) {
        this.handlers.onClose();
      }
      this.timer = setTimeout(() => this.connect(), this.delay_ms);
      this.delay_ms = Math.min(this.delay_ms * 2, 5000);
    });
  }

  send(command) {
    if (!this.socket || this.socket.readyState !== WebSocket.OPEN) {
      return false;
    }
    this.socket.send(JSON.stringify(command));
    return true;
  }
}
