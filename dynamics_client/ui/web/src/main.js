// The Bathyray console page: wires the WebSocket updates (console.proto ConsoleUpdate)
// to the panels and the panels' commands back to the socket. Everything shown comes from
// the server: the description and schema build the page, the history seeds it, the live
// updates move it; a reconnection starts it over.
import 'bootstrap/dist/css/bootstrap.min.css';
import 'ol/ol.css';
import 'uplot/dist/uPlot.min.css';
import '../console.css';
import { byId, setText } from './dom.js';
import { commandLayout, fetchSchema } from './schema.js';
import { ConsoleSocket } from './socket.js';
import { SeriesStore } from './series.js';
import { withToken } from './token.js';
import { Menu } from './menu.js';
import { Indicators } from './indicators.js';
import { Graph } from './graph.js';
import { ConsoleMap } from './map.js';
import { Waterfall } from './waterfall.js';
import { CameraView } from './camera.js';
import { BlackBox } from './log.js';
import { Controls } from './controls.js';
import { formatNumber } from './units.js';

const series = new SeriesStore();
let description = null;
let layout = null;
let nextCommandId = 1 + Math.floor(Math.random() * 2 ** 30);
const pending = new Map();  // command_id -> performance.now() at send
// What the page saw, for tests and scripts (tests/ui/console_test.mjs reads it).
const probe = { latencies_ms: [], states: 0, commandsSent: 0, lastState: null, lastError: null };
window.bathyrayConsole = probe;

const graph = new Graph(byId('graph'), byId('graph-title'), series);
const indicators = new Indicators(byId('indicators'), byId('indicators-title'), series,
  (iface, index, field) => graph.show(iface, index, field));
const menu = new Menu(byId('menu'), (name) => {
  const iface = findInterface(name);
  indicators.show(iface);
  if (iface && iface.sensor_type === 'side_scan') {
    waterfall.select(name);
  } else if (iface && iface.sensor_type === 'camera') {
    camera.select(name);
  }
  if (probe.lastState) {
    indicators.update(probe.lastState);
  }
});
const map = new ConsoleMap(byId('map'), byId('legend'));
probe.trackPoints = () => map.trackPoints();
probe.coverageQuads = () => map.coverage.getFeatures().length;
const waterfall = new Waterfall(byId('waterfalls'), byId('waterfall-caption'), byId('waterfall-palette'));
const camera = new CameraView(byId('camera'), byId('camera-caption'));
const socket = new ConsoleSocket({
  onOpen: () => loadStatic(),
  onClose: () => resetDynamic(),
  onUpdate: (update) => dispatch(update),
  onStatus: (status) => showConnection(status),
});
const controls = new Controls(byId('controls'), (body) => sendCommand(body));
const blackBox = new BlackBox({
  list: byId('log'), target: byId('comment-target'), text: byId('comment-text'),
  send: byId('comment-send'), clearTarget: byId('comment-free'),
}, (member, body) => sendCommand({ [member]: body }));

byId('map-follow').addEventListener('change', (event) => {
  map.follow = event.target.checked;
});

function findInterface(name) {
  return ((description && description.interfaces) || []).find((i) => i.name === name) || null;
}

function sendCommand(body) {
  const command = { command_id: nextCommandId, ...body };
  if (!socket.send(command)) {
    controls.showError('not connected: command not sent');
    return false;
  }
  pending.set(nextCommandId, performance.now());
  nextCommandId += 1;
  probe.commandsSent += 1;
  return true;
}

function showConnection(status) {
  const badge = byId('connection');
  setText(badge, status);
  badge.className = `badge ${status === 'connected' ? 'text-bg-success' : status === 'connecting' ? 'text-bg-warning' : 'text-bg-danger'}`;
}

function resetDynamic() {
  series.clear();
  map.clearDynamic();
  waterfall.clear();
  camera.clear();
  blackBox.clear();
  pending.clear();
  description = null;
}

async function loadStatic() {
  try {
    const [schema, fetched] = await Promise.all([
      fetchSchema(),
      fetch(withToken('/api/description'), { cache: 'no-store' }).then((r) => {
        if (!r.ok) {
          throw new Error(`/api/description: HTTP ${r.status}`);
        }
        return r.json();
      }).then((body) => body.description || body),
    ]);
    layout = commandLayout(schema);
    blackBox.setCommentForm(layout.comment);
    const newer = description && (description.version || 0) > (fetched.version || 0);
    applyDescription(newer ? description : fetched);
  } catch (error) {
    controls.showError(String(error.message || error));
  }
}

function applyDescription(next) {
  if (description && (next.version || 0) < (description.version || 0)) {
    return;
  }
  description = next;
  const vehicle = next.vehicle || {};
  setText(byId('run-name'), [vehicle.scenario, vehicle.vehicle, vehicle.mode].filter(Boolean).join(' · '));
  menu.build(next.interfaces || []);
  indicators.show(findInterface(menu.selected));
  map.setDescription(next);
  if (layout) {
    controls.build(layout, next);
  }
  if (probe.lastState) {
    indicators.update(probe.lastState);
  }
}

// proto3 JSON writes NaN and infinities as strings.
function numbers(list) {
  return (list || []).map((v) => (typeof v === 'number' ? v : Number(v)));
}

function normalizeState(state) {
  state.values = (state.values || []).map((fv) => ({ ...fv, values: numbers(fv.values) }));
  state.state = state.state || {};
  state.state.nu_B = numbers(state.state.nu_B);
  return state;
}

function showState(state) {
  const s = state.state;
  setText(byId('sim-time'), (state.t_s || 0).toFixed(1));
  setText(byId('driver'), state.driver || '—');
  byId('paused').hidden = !state.paused;
  byId('finished').hidden = !state.finished;
  setText(byId('vehicle-north'), formatNumber(s.x_m || 0));
  setText(byId('vehicle-east'), formatNumber(s.y_m || 0));
  setText(byId('vehicle-depth'), formatNumber(s.z_m || 0));
  const yaw_deg = ((s.yaw_rad || 0) * 180 / Math.PI + 360) % 360;
  setText(byId('vehicle-yaw'), formatNumber(yaw_deg));
  setText(byId('vehicle-speed'), formatNumber((s.nu_B || [0])[0] || 0));
  setText(byId('distance'), formatNumber(state.distance_m || 0));
  setText(byId('coverage'), formatNumber(state.coverage_m2 || 0));
}

function onState(state, live) {
  normalizeState(state);
  probe.lastState = state;
  probe.states += 1;
  series.pushState(state);
  showState(state);
  menu.setStatuses(state.interfaces);
  indicators.update(state);
  graph.markDirty();
  map.setVehicle(state.state);
  map.setFleet(state.fleet);
  controls.onState(state);
  const applied = state.last_command_id || 0;
  if (live && pending.has(applied)) {
    const latency_ms = performance.now() - pending.get(applied);
    probe.latencies_ms.push(latency_ms);
    controls.showStatus(`command #${applied} applied after ${formatNumber(latency_ms)} ms`);
    for (const id of pending.keys()) {
      if (id <= applied) {
        pending.delete(id);
      }
    }
  }
}

function dispatch(update) {
  if (update.description) {
    applyDescription(update.description);
  } else if (update.history) {
    const history = update.history;
    series.clear();
    map.setHistory(history);
    blackBox.setAll(history.log);
    waterfall.clear();
    (history.waterfall || []).forEach((rows) => waterfall.add(rows));
    (history.cameras || []).forEach((image) => camera.show(image));
    const states = history.states || [];
    states.forEach((s) => series.pushState(normalizeState(s)));
    if (states.length) {
      onState(states[states.length - 1], false);
    }
  } else if (update.state) {
    onState(update.state, true);
  } else if (update.track) {
    map.addTrack(update.track);
  } else if (update.coverage) {
    map.addCoverage(update.coverage);
  } else if (update.waterfall) {
    waterfall.add(update.waterfall);
  } else if (update.camera) {
    camera.show(update.camera);
  } else if (update.log) {
    blackBox.add(update.log);
  } else if (update.error) {
    probe.lastError = update.error;
    controls.showError(`command #${update.error.command_id || 0} refused: ${update.error.message || ''}`);
  }
}

socket.connect();
