#!/usr/bin/env bash
# End to end: the browser console. dynamics_client flies tests/e2e/ui_console.yaml in real
# time with --ui-port 0; tests/ui/console_test.mjs drives the page in headless Chromium
# (playwright-core from dynamics_client/ui/web/node_modules, Debian's /usr/bin/chromium):
# it loads with no console errors, the vehicle moves, every interface is in the menu, an
# autopilot heading sent from the page turns the vehicle, a second browser sees the same
# state and log, and desktop and phone screenshots are saved to ARTIFACTS. The console
# runs with --ui-token-file: without the token it answers 401, and the page is opened as
# /?token=TOKEN, as a user would (it passes the token on to /api and /ws, and its own
# files come with the cookie it gets). Then the black box (console_log.csv) must hold
# the operator's comment and command, and a Ctrl-C (SIGINT) must stop the run cleanly
# with status 130.
set -euo pipefail
dynamics_client=$1
source_dir=$2
artifacts=$3
work=$(mktemp -d)
client_pid=""
cleanup() {
  if [ -n "$client_pid" ]; then kill -9 "$client_pid" 2>/dev/null || true; wait "$client_pid" 2>/dev/null || true; fi
  rm -rf "$work"
}
trap cleanup EXIT
command -v node >/dev/null || { echo "node is missing: run scripts/install-deps.sh"; exit 1; }
[ -x "${BATHYRAY_CHROMIUM:-/usr/bin/chromium}" ] || { echo "chromium is missing: run scripts/install-deps.sh"; exit 1; }
mkdir -p "$artifacts"

token=$(od -An -N24 -tx1 /dev/urandom | tr -d ' \n')
printf '%s\n' "$token" >"$work/ui.token"
"$dynamics_client" run --scenario "$source_dir/tests/e2e/ui_console.yaml" --ui-port 0 \
  --ui-port-file "$work/port" --ui-token-file "$work/ui.token" --out "$work/out" \
  >"$work/client.log" 2>&1 &
client_pid=$!
for _ in $(seq 1 600); do [ -s "$work/port" ] && break; sleep 0.05; done
[ -s "$work/port" ] || { echo "dynamics_client did not open its console"; cat "$work/client.log"; exit 1; }
port=$(cat "$work/port")

# Closed without the token, the page and the API alike.
for path in / /api/state /api/log.csv; do
  code=$(curl -s -o /dev/null -w '%{http_code}' "http://127.0.0.1:$port$path")
  [ "$code" = 401 ] || { echo "GET $path without the token: HTTP $code, not 401"; exit 1; }
done

node "$source_dir/tests/ui/console_test.mjs" --url "http://127.0.0.1:$port/?token=$token" \
  --artifacts "$artifacts" \
  || { echo "console test failed; client log:"; tail -20 "$work/client.log"; exit 1; }

# The black box has the comment and the command the page sent.
curl -sf -H "Authorization: Bearer $token" "http://127.0.0.1:$port/api/log.csv" >"$work/log_api.csv" \
  || { echo "GET /api/log.csv failed"; exit 1; }
grep -q ',comment,' "$work/out/console_log.csv" || { echo "no operator comment in console_log.csv"; cat "$work/out/console_log.csv"; exit 1; }
grep -q ',command,' "$work/out/console_log.csv" || { echo "no command in console_log.csv"; exit 1; }
cmp <(tail -n +2 "$work/log_api.csv" | head -n 5) <(tail -n +2 "$work/out/console_log.csv" | head -n 5) \
  || { echo "/api/log.csv and console_log.csv disagree"; exit 1; }
cp "$work/out/console_log.csv" "$artifacts/console_log.csv"

# Ctrl-C stops the run at its next step: status 130, the console closes.
kill -INT "$client_pid"
status=0
wait "$client_pid" || status=$?
client_pid=""
[ "$status" -eq 130 ] || { echo "after SIGINT dynamics_client exited $status, not 130"; tail -5 "$work/client.log"; exit 1; }
grep -q "stopped by a signal" "$work/client.log" || { echo "no clean-stop message"; tail -5 "$work/client.log"; exit 1; }
echo "ui_console: ok (artefacts in $artifacts)"
