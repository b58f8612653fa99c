#!/usr/bin/env bash
# Set-up for the browser tests (tests/web/test_browser.py): Debian's Chromium, driven by Playwright
# (the Python package, from the dev extra) through `executable_path`; Playwright's own browser
# download is never used. Also builds the page's JavaScript bundle (three.js from npm).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
if ! command -v chromium >/dev/null 2>&1; then
  echo "[chromium.sh] installing Debian's chromium" >&2
  SUDO=""
  if [ "$(id -u)" != 0 ]; then SUDO="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get install -y -q chromium >/dev/null 2>&1 || { $SUDO apt-get update -q >/dev/null && $SUDO apt-get install -y -q chromium >/dev/null; }
fi
"$ROOT/bin/build-web"
