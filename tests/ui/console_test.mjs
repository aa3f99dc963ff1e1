// End-to-end test of the browser console of `dynamics_client run --ui-port PORT`, in
// headless Chromium driven by playwright-core (a devDependency of dynamics_client/ui/web):
//   node tests/ui/console_test.mjs --url http://127.0.0.1:PORT --artifacts DIR
// Checks: (1) the page loads with no console error or warning and no failed request;
// (2) the vehicle moves and the map has a track; (3) every interface of /api/description
// is in the menu; (4) an autopilot heading sent from the page turns the vehicle towards
// it; (5) a second browser sees the same log (a comment posted on the first appears) and
// the same simulated time; (6) desktop and phone screenshots, no horizontal scroll on the
// phone. Prints one line per check and the command -> applied latency; exits 1 on failure.
// Env: BATHYRAY_CHROMIUM (default /usr/bin/chromium).
import { createRequire } from 'node:module';
import { mkdirSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const webPackage = path.join(here, '..', '..', 'dynamics_client', 'ui', 'web', 'package.json');
const { chromium } = createRequire(webPackage)('playwright-core');

const CHROMIUM_ARGS = ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync'];
const DESKTOP = { width: 1366, height: 850 };
const PHONE = { viewport: { width: 390, height: 844 }, isMobile: true, hasTouch: true, deviceScaleFactor: 2 };
const MOVE_WAIT_MS = 3000;
const TURN_WAIT_MS = 10000;
// The heading error must shrink by at least this much within TURN_WAIT_MS (a 90 deg
// step; any vehicle of the catalogue turns faster than 1.5 deg/s under its autopilot).
const MIN_TURN_DEG = 15;
const SAME_TIME_S = 0.5;

function argument(name, fallback) {
  const i = process.argv.indexOf(name);
  return i >= 0 && process.argv[i + 1] ? process.argv[i + 1] : fallback;
}

const url = argument('--url', null);
const artifacts = path.resolve(argument('--artifacts', 'console_artifacts'));
if (!url) {
  console.error('usage: node tests/ui/console_test.mjs --url http://127.0.0.1:PORT --artifacts DIR');
  process.exit(2);
}
mkdirSync(artifacts, { recursive: true });

class CheckFailed extends Error {}

let passed = 0;
function pass(n, text) {
  passed += 1;
  console.log(`ok ${n} - ${text}`);
}
function expect(condition, n, text) {
  if (!condition) {
    throw new CheckFailed(`not ok ${n} - ${text}`);
  }
}

// Console messages, page errors and failed requests of every page, as one list.
const problems = [];
function watch(page, label) {
  page.on('console', (message) => {
    if (message.type() === 'error' || message.type() === 'warning') {
      problems.push(`${label}: console ${message.type()}: ${message.text()}`);
    }
  });
  page.on('pageerror', (error) => problems.push(`${label}: page error: ${error.message}`));
  page.on('requestfailed', (request) => {
    problems.push(`${label}: request failed: ${request.url()} (${request.failure()?.errorText})`);
  });
  page.on('response', (response) => {
    if (response.status() >= 400) {
      problems.push(`${label}: HTTP ${response.status()} for ${response.url()}`);
    }
  });
}

// The last ConsoleState seen on the page's own WebSocket (to cross-check the indicators).
function tapStates(page) {
  const tap = { state: null };
  page.on('websocket', (socket) => {
    socket.on('framereceived', ({ payload }) => {
      if (typeof payload !== 'string' || !payload.startsWith('{"state"')) {
        return;
      }
      try {
        tap.state = JSON.parse(payload).state;
      } catch {
        // A malformed frame is the page's business (it would log it); the tap ignores it.
      }
    });
  });
  return tap;
}

async function openConsole(context, label) {
  const page = await context.newPage();
  watch(page, label);
  const tap = tapStates(page);
  try {
    await page.goto(url, { waitUntil: 'load' });
  } catch (error) {
    throw new CheckFailed(`not ok 1 - ${label}: ${url} does not load: ${error.message.split('\n')[0]}`);
  }
  await page.waitForFunction(() => {
    const p = window.bathyrayConsole;
    return p && p.states > 0 && document.querySelector('[data-testid=connection]').textContent === 'connected' &&
        document.querySelectorAll('[data-testid^=menu-]').length > 0 &&
        document.querySelector('[data-testid=cmd-autopilot]') !== null;
  }, null, { timeout: 20000 }).catch(() => {
    throw new CheckFailed(`not ok 1 - ${label}: the console did not connect, build its menu and show a state within 20 s:\n  ${problems.join('\n  ')}`);
  });
  return { page, tap };
}

const number = async (page, testid) => Number(await page.getByTestId(testid).textContent());
const probe = (page, expression) => page.evaluate(expression);

function headingError_deg(target_deg, yaw_deg) {
  return Math.abs(((target_deg - yaw_deg + 540) % 360) - 180);
}

function median(values) {
  const sorted = [...values].sort((a, b) => a - b);
  const mid = Math.floor(sorted.length / 2);
  return sorted.length % 2 ? sorted[mid] : (sorted[mid - 1] + sorted[mid]) / 2;
}

const browser = await chromium.launch({
  executablePath: process.env.BATHYRAY_CHROMIUM || '/usr/bin/chromium',
  headless: true,
  args: CHROMIUM_ARGS,  // a plain launch runs in a fresh temporary profile
});
let exitCode = 0;
let first = null;
try {
  const desktop = await browser.newContext({ viewport: DESKTOP });
  first = await openConsole(desktop, 'page 1');
  const page = first.page;
  await page.waitForTimeout(1000);
  expect(problems.length === 0, 1, `page loads cleanly:\n  ${problems.join('\n  ')}`);
  pass(1, 'page loads, no console errors or warnings, no failed requests');

  const north0 = await number(page, 'vehicle-north');
  const east0 = await number(page, 'vehicle-east');
  const t0 = await number(page, 'sim-time');
  await page.waitForTimeout(MOVE_WAIT_MS);
  const north1 = await number(page, 'vehicle-north');
  const east1 = await number(page, 'vehicle-east');
  const t1 = await number(page, 'sim-time');
  const moved_m = Math.hypot(north1 - north0, east1 - east0);
  const trackPoints = await probe(page, () => window.bathyrayConsole.trackPoints());
  expect(t1 > t0, 2, `simulated time advances (${t0} s -> ${t1} s)`);
  expect(moved_m > 0.05, 2, `vehicle moves: ${moved_m.toFixed(3)} m in ${MOVE_WAIT_MS} ms (N ${north0}->${north1}, E ${east0}->${east1})`);
  expect(trackPoints >= 2, 2, `map track has ${trackPoints} points`);
  expect(await page.locator('[data-testid=map] canvas').count() > 0, 2, 'map canvas is drawn');
  pass(2, `vehicle moves ${moved_m.toFixed(2)} m in ${(t1 - t0).toFixed(1)} s simulated; track has ${trackPoints} points`);

  const body = await (await page.request.get(new URL('/api/description', url).href)).json();
  const description = body.description || body;  // a ConsoleUpdate {description}
  const names = (description.interfaces || []).map((i) => i.name);
  const missing = [];
  for (const name of names) {
    if (!(await page.getByTestId(`menu-${name}`).isVisible())) {
      missing.push(name);
    }
  }
  expect(names.length > 0, 3, '/api/description lists interfaces');
  expect(missing.length === 0, 3, `menu lacks interfaces: ${missing.join(', ')}`);
  pass(3, `menu shows all ${names.length} interfaces (${names.join(', ')})`);

  const yaw0_deg = await number(page, 'vehicle-yaw');
  const target_deg = (yaw0_deg + 90) % 360;
  await page.getByTestId('drive-with-autopilot').check();
  await page.getByTestId('input-autopilot-heading_rad').fill(target_deg.toFixed(1));
  const sent0 = await probe(page, () => window.bathyrayConsole.commandsSent);
  await page.getByTestId('drive-toggle').click();
  const start = Date.now();
  let best_deg = 90;
  let driver = '';
  while (Date.now() - start < TURN_WAIT_MS) {
    await page.waitForTimeout(250);
    best_deg = Math.min(best_deg, headingError_deg(target_deg, await number(page, 'vehicle-yaw')));
    driver = await page.getByTestId('driver').textContent();
    if (90 - best_deg >= 2 * MIN_TURN_DEG) {
      break;
    }
  }
  const pageYaw_deg = await number(page, 'vehicle-yaw');
  const tapYaw_deg = first.tap.state ? ((((first.tap.state.state || {}).yaw_rad || 0) * 180 / Math.PI) + 360) % 360 : NaN;
  await page.getByTestId('drive-toggle').click();
  const sent = (await probe(page, () => window.bathyrayConsole.commandsSent)) - sent0;
  const latencies = await probe(page, () => window.bathyrayConsole.latencies_ms);
  const errors = await page.getByTestId('command-error').allTextContents();
  expect(errors.length === 0, 4, `no command refused: ${errors.join(' | ')}`);
  expect(sent > 0, 4, 'drive sent autopilot commands');
  expect(90 - best_deg >= MIN_TURN_DEG, 4, `heading error went 90 -> ${best_deg.toFixed(1)} deg in ${TURN_WAIT_MS} ms (target ${target_deg.toFixed(1)} deg, driver ${driver})`);
  expect(Number.isFinite(tapYaw_deg) && headingError_deg(pageYaw_deg, tapYaw_deg) < 5, 4,
    `page yaw ${pageYaw_deg} deg matches WebSocket yaw ${tapYaw_deg.toFixed(1)} deg`);
  expect(latencies.length > 0, 4, 'state.last_command_id echoed a command sent from the page');
  pass(4, `autopilot heading ${target_deg.toFixed(1)} deg from the page: error 90 -> ${best_deg.toFixed(1)} deg, driver ${driver}, ${sent} commands sent`);
  console.log(`ui command latency median ${median(latencies).toFixed(1)} ms over ${latencies.length}`);
  await page.getByTestId('cmd-release_control').click();

  const second = await openConsole(await browser.newContext({ viewport: DESKTOP }), 'page 2');
  const note = `ui test comment ${Date.now()}`;
  await page.getByTestId('comment-text').fill(note);
  await page.getByTestId('comment-send').click();
  const entry = (p) => p.getByTestId('log-entry').filter({ hasText: note });
  await entry(second.page).first().waitFor({ timeout: 10000 });
  await entry(page).first().waitFor({ timeout: 10000 });
  const ids = (p) => p.getByTestId('log-entry').evaluateAll((nodes) => nodes.map((n) => `${n.dataset.id}:${n.querySelector('.log-message').textContent}`));
  await page.waitForTimeout(300);
  const [log1, log2] = await Promise.all([ids(page), ids(second.page)]);
  expect(JSON.stringify(log1) === JSON.stringify(log2), 5, `both pages show the same log (${log1.length} vs ${log2.length} entries)`);
  const times = await Promise.all([page, second.page].map((p) => probe(p, () => window.bathyrayConsole.lastState.t_s)));
  expect(Math.abs(times[0] - times[1]) < SAME_TIME_S, 5, `sim times ${times[0]} s and ${times[1]} s differ by < ${SAME_TIME_S} s`);
  pass(5, `second browser: same ${log1.length} log entries (comment included), sim time ${times[0].toFixed(2)} vs ${times[1].toFixed(2)} s`);

  const desktopShot = path.join(artifacts, 'console_desktop.png');
  await page.screenshot({ path: desktopShot, fullPage: true });
  const phone = await openConsole(await browser.newContext(PHONE), 'phone');
  await phone.page.waitForTimeout(1500);
  const widths = await probe(phone.page, () => ({ scroll: document.scrollingElement.scrollWidth, inner: window.innerWidth }));
  const phoneShot = path.join(artifacts, 'console_phone.png');
  await phone.page.screenshot({ path: phoneShot, fullPage: true });
  expect(widths.scroll <= widths.inner + 1, 6, `phone layout scrolls sideways: scrollWidth ${widths.scroll} > innerWidth ${widths.inner}`);
  pass(6, `screenshots ${desktopShot}, ${phoneShot}; phone scrollWidth ${widths.scroll} <= innerWidth ${widths.inner}`);

  expect(problems.length === 0, 7, `no console errors or warnings during the run:\n  ${problems.join('\n  ')}`);
  pass(7, 'no console errors, warnings or failed requests in any page during the run');
} catch (error) {
  exitCode = 1;
  console.error(error instanceof CheckFailed ? error.message : `not ok - ${error.stack || error}`);
  if (first) {
    await first.page.screenshot({ path: path.join(artifacts, 'console_failure.png'), fullPage: true }).catch(() => {});
  }
} finally {
  await browser.close();
}
console.log(`${passed} passed, ${exitCode ? 1 : 0} failed`);
process.exit(exitCode);
