#!/usr/bin/env bash
# End to end: render_server's /metrics flags (docs/http-endpoints.md).
# --metrics-port binds 127.0.0.1 even when --listen is 0.0.0.0; with --token-file GET
# /metrics needs "Authorization: Bearer TOKEN" (401 otherwise); --metrics-listen binds
# the host given and excludes --metrics-port; with --tls-cert/--tls-key /metrics is
# HTTPS only (civetweb's TLS through bathyray's OpenSSL 3 compat shim,
# render_server/service/civetweb_tls_shim.c), and without that shim the server refuses
# to start with an error naming --tls-cert and the shim file instead of serving plain
# HTTP.
set -euo pipefail
render_server=$1
work=$(mktemp -d)
pid=""
cleanup() {
  if [ -n "$pid" ]; then kill -9 "$pid" 2>/dev/null || true; wait "$pid" 2>/dev/null || true; fi
  rm -rf "$work"
}
trap cleanup EXIT
fail() { echo "metrics_security: $*"; [ -f "$work/server.log" ] && tail -5 "$work/server.log"; exit 1; }

# Starts render_server with "$@"; sets pid and url (the metrics URL it prints).
start() {
  rm -f "$work/port"
  "$render_server" --listen 0.0.0.0:0 --port-file "$work/port" --threads 1 "$@" \
    >"$work/server.log" 2>&1 &
  pid=$!
  for _ in $(seq 1 600); do [ -s "$work/port" ] && break; sleep 0.05; done
  [ -s "$work/port" ] || fail "render_server $* did not start"
  url=$(grep -o 'metrics on [^ ]*' "$work/server.log" | sed 's/metrics on //')
  [ -n "$url" ] || fail "no 'metrics on URL' line"
}
stop() { kill -TERM "$pid"; wait "$pid" || true; pid=""; }
code() { curl -s -o /dev/null -w '%{http_code}' "$@" || true; }

od -An -N24 -tx1 /dev/urandom | tr -d ' \n' >"$work/token"
token=$(cat "$work/token")

# Loopback by default, whatever --listen says, and the token is required.
start --metrics-port 0 --token-file "$work/token"
case "$url" in http://127.0.0.1:*/metrics) ;; *) fail "--metrics-port 0 gave $url, not http://127.0.0.1:PORT/metrics" ;; esac
mport=${url#http://127.0.0.1:}; mport=${mport%/metrics}
[ "$(code "$url")" = 401 ] || fail "no token: not 401"
[ "$(code -H "Authorization: Bearer wrong" "$url")" = 401 ] || fail "wrong token: not 401"
curl -s -D "$work/head" -o /dev/null "$url"
grep -qi '^WWW-Authenticate: Bearer' "$work/head" || fail "401 without WWW-Authenticate: Bearer"
body=$(curl -sf -H "Authorization: Bearer $token" "$url") || fail "right token: request failed"
grep -q '^bathyray_serving 1' <<<"$body" || fail "right token: no bathyray_serving 1"
if curl -s --max-time 5 -o /dev/null "http://127.0.0.2:$mport/metrics"; then
  fail "/metrics answers on 127.0.0.2: not bound to 127.0.0.1 only"
fi
stop

# --metrics-listen binds the host given; it excludes --metrics-port.
start --metrics-listen 0.0.0.0:0
case "$url" in http://0.0.0.0:*/metrics) ;; *) fail "--metrics-listen 0.0.0.0:0 gave $url" ;; esac
mport=${url#http://0.0.0.0:}; mport=${mport%/metrics}
body=$(curl -sf --max-time 5 "http://127.0.0.2:$mport/metrics") \
  || fail "--metrics-listen 0.0.0.0: not reachable on 127.0.0.2"
grep -q '^bathyray_serving' <<<"$body" || fail "--metrics-listen 0.0.0.0: no metrics"
stop
if "$render_server" --metrics-port 0 --metrics-listen 127.0.0.1:0 >"$work/both.log" 2>&1; then
  fail "--metrics-port with --metrics-listen was accepted"
fi
grep -q -- '--metrics-listen' "$work/both.log" || fail "the error does not name --metrics-listen"

# TLS: HTTPS only (the LAN how-to's --tls-cert/--tls-key with --metrics-port).
openssl req -x509 -newkey ec -pkeyopt ec_paramgen_curve:P-256 -nodes -days 2 -subj /CN=localhost \
  -addext "subjectAltName=IP:127.0.0.1" -keyout "$work/server.key" -out "$work/server.pem" 2>/dev/null
openssl req -x509 -newkey ec -pkeyopt ec_paramgen_curve:P-256 -nodes -days 2 -subj /CN=other \
  -keyout "$work/other.key" -out "$work/other.pem" 2>/dev/null
start --metrics-port 0 --tls-cert "$work/server.pem" --tls-key "$work/server.key" \
  --token-file "$work/token"
case "$url" in https://127.0.0.1:*/metrics) ;; *) fail "with --tls-cert, metrics on $url" ;; esac
https_code=$(curl -s --max-time 5 -o "$work/https_body" -w '%{http_code}' --cacert "$work/server.pem" \
  -H "Authorization: Bearer $token" "$url") || fail "HTTPS with the right CA failed (curl)"
[ "$https_code" = 200 ] || fail "HTTPS with the right CA and the token: $https_code, not 200"
grep -q '^bathyray_serving 1' "$work/https_body" || fail "HTTPS: no bathyray_serving 1"
[ "$(code --max-time 5 --cacert "$work/server.pem" "$url")" = 401 ] || fail "HTTPS without the token: not 401"
plain=${url/https:/http:}
if curl -s --max-time 5 -o "$work/plain_body" -H "Authorization: Bearer $token" "$plain"; then
  fail "plain HTTP to the TLS port answered ($(head -c 80 "$work/plain_body"))"
fi
if grep -q bathyray_ "$work/plain_body" 2>/dev/null; then fail "plain HTTP got metrics on the TLS port"; fi
if curl -s --max-time 5 -o /dev/null --cacert "$work/other.pem" -H "Authorization: Bearer $token" "$url"; then
  fail "HTTPS accepted with a CA that did not sign the server's certificate"
fi
stop

# Without the compat shim civetweb cannot do TLS: a clear refusal, never plain HTTP.
missing="$work/no_such_dir/libssl.so"
status=0
BATHYRAY_CIVETWEB_TLS_SHIM=$missing "$render_server" --listen 127.0.0.1:0 --threads 1 \
  --metrics-port 0 --tls-cert "$work/server.pem" --tls-key "$work/server.key" \
  --token-file "$work/token" >"$work/server.log" 2>&1 &
pid=$!
for _ in $(seq 1 200); do kill -0 "$pid" 2>/dev/null || break; sleep 0.05; done
if kill -0 "$pid" 2>/dev/null; then fail "without the shim the server kept running"; fi
wait "$pid" || status=$?
pid=""
[ "$status" -ne 0 ] || fail "without the shim: exit status 0"
grep -q -- "--tls-cert '$work/server.pem'.*cannot do TLS.*'$missing'.*BATHYRAY_CIVETWEB_TLS_SHIM" \
  "$work/server.log" || fail "the refusal does not name --tls-cert, the shim file and BATHYRAY_CIVETWEB_TLS_SHIM"
echo "metrics_security: ok (TLS served; refused without the shim)"
