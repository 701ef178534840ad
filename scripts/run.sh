#!/usr/bin/env bash
# The main job, from a fresh clone: install what is missing, build (Release), run.
#   scripts/run.sh              runs the default job
#   scripts/run.sh ARGS...      runs `shoal ARGS...`
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
"$here/scripts/deps.sh"
mkdir -p "$here/build"
"$here/scripts/build.sh" "$here/build/release" -DCMAKE_BUILD_TYPE=Release
cd "$here"
if [ $# -eq 0 ]; then
  set -- run scenarios/starfish_survey.yaml
fi
exec "$here/build/release/shoal" "$@"
