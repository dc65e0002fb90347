#!/usr/bin/env bash
# Set up (scripts/setup.sh), then render the default scene with lamina-render.
# Arguments go to lamina-render; with none it writes lamina.png in the current folder.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/setup.sh" >&2
if [ $# -eq 0 ]; then set -- -o lamina.png; fi
exec "${LAMINA_BUILD_DIR:-$root/build}/bin/lamina-render" "$@"
