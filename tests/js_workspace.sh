#!/usr/bin/env bash
# The tests' JavaScript (tests/mcap/js, tests/bridge/js): one npm workspace, tests/package.json, pinned by
# tests/package-lock.json and installed into tests/node_modules.
#   js_workspace.sh install   npm ci, from npm's cache when it holds the packages (offline then), unless
#                             tests/node_modules was installed from this very lockfile (deploy/install-deps.sh)
#   js_workspace.sh check     exit 0 when it is; else 1, saying what to run (the ctest fixture js_installed)
set -euo pipefail
cd "$(dirname "$0")"
stamp=node_modules/.fcs-installed
# What the install depends on: the lockfile and the workspaces' manifests.
want=$(cat package.json package-lock.json mcap/js/package.json bridge/js/package.json | sha256sum | cut -d' ' -f1)

case ${1:-} in
  install)
    if [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$want" ]; then
      echo "js_workspace: tests/node_modules is installed from tests/package-lock.json"
      exit 0
    fi
    command -v npm >/dev/null || { echo "js_workspace: npm not found (deploy/install-deps.sh installs it)" >&2; exit 1; }
    # puppeteer-core never downloads a browser (tests/bridge uses Debian's chromium); this keeps any
    # other package from trying.
    PUPPETEER_SKIP_DOWNLOAD=1 npm ci --prefer-offline --no-audit --no-fund --loglevel=error
    echo "$want" >"$stamp"
    echo "js_workspace: installed tests/node_modules from tests/package-lock.json"
    ;;
  check)
    if [ ! -f "$stamp" ]; then
      echo "FAIL: tests/node_modules is not installed: run deploy/install-deps.sh (or tests/js_workspace.sh install)" >&2
      exit 1
    fi
    if [ "$(cat "$stamp")" != "$want" ]; then
      echo "FAIL: tests/node_modules was installed from another tests/package-lock.json: run deploy/install-deps.sh" >&2
      exit 1
    fi
    echo "js_workspace: tests/node_modules matches tests/package-lock.json"
    ;;
  *)
    echo "usage: $0 install|check" >&2
    exit 2
    ;;
esac
