#!/usr/bin/env bash
# The console page ships built (dynamics_client/ui/www) so that no build needs Node.js.
# This rebuilds it from its sources (dynamics_client/ui/web, esbuild is deterministic)
# and fails when the shipped files differ: after editing the sources, rebuild with
# `node dynamics_client/ui/web/build.mjs --out dynamics_client/ui/www` (or configure with
# -DBATHYRAY_CONSOLE=ON) and commit the result.
set -euo pipefail
source_dir=$1
web="$source_dir/dynamics_client/ui/web"
command -v node >/dev/null || { echo "node is missing: run scripts/install-deps.sh"; exit 1; }
[ -f "$web/node_modules/esbuild/package.json" ] || { echo "$web/node_modules is missing: run scripts/install-deps.sh"; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
(cd "$web" && node build.mjs --out "$work/www" >/dev/null)
if ! diff -r "$work/www" "$source_dir/dynamics_client/ui/www"; then
  echo "FAIL: dynamics_client/ui/www is not the build of dynamics_client/ui/web (rebuild and commit it)"
  exit 1
fi
echo "ok: the shipped console page is the build of its sources ($(ls "$work/www" | wc -l) files)"
