#!/usr/bin/env bash
# Re-makes assets/replay/three.min.js, the 3-D library inlined into every replay.html
# (src/report/replay.rs), from the npm registry: three.js as published (ES modules only since
# r160, in two files, three.module.js importing three.core.js), bundled by esbuild into ONE
# minified classic script that defines the global `THREE`, so that a page opened from file://
# runs it inline with no module loading (an inline <script type="module"> cannot import a
# second file from file://). The licence is kept: a header naming the version and the MIT
# licence (the full text in assets/replay/LICENSE-three.txt, from the package).
#
#   scripts/vendor_three.sh            # needs node and npm; writes nothing else in the repo
set -euo pipefail
THREE_VERSION=0.187.0
ESBUILD_VERSION=0.25.12
repo="$(cd "$(dirname "$0")/.." && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cd "$work"
npm init -y >/dev/null
npm install --silent --no-audit --no-fund "three@$THREE_VERSION" "esbuild@$ESBUILD_VERSION"
echo "export * from 'three';" > entry.js
./node_modules/.bin/esbuild entry.js --bundle --minify --format=iife --global-name=THREE \
  --legal-comments=none --target=es2020 --log-level=warning --outfile=bundle.js
{
  printf '/*! three.js r%s (npm three@%s), https://threejs.org\n' "${THREE_VERSION#0.}" "$THREE_VERSION" | sed 's/r\([0-9]*\)\.0 /r\1 /'
  printf ' * Copyright 2010-2026 Three.js Authors. SPDX-License-Identifier: MIT (assets/replay/LICENSE-three.txt).\n'
  printf ' * Bundled unmodified into one IIFE defining the global THREE by esbuild %s (scripts/vendor_three.sh). */\n' "$ESBUILD_VERSION"
  cat bundle.js
} > "$repo/assets/replay/three.min.js"
cp node_modules/three/LICENSE "$repo/assets/replay/LICENSE-three.txt"
echo "wrote assets/replay/three.min.js ($(wc -c < "$repo/assets/replay/three.min.js") bytes), three $THREE_VERSION"
