#!/usr/bin/env bash
# The main job: installs dependencies, builds (Release) and runs ppfc's showcase.
# Arguments are passed to the program (default: the embedded default scenario).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh >&2
./scripts/build.sh release >&2
if [ $# -eq 0 ]; then set -- simulate --out out/bioprinting; fi
exec ./build/apps/ppfc "$@"
