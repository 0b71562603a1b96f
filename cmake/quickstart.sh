#!/usr/bin/env bash
# README's two commands:
#   bash cmake/quickstart.sh        installs what is missing, builds, renders the default scene
#   bash cmake/quickstart.sh test   installs what is missing, builds, runs the whole test suite
# PRESET=asan selects the sanitizer build instead of the default one.
set -euo pipefail
cd "$(dirname "$0")/.."

preset=${PRESET:-default}
bash cmake/install-deps.sh
cmake --preset "$preset" >/dev/null
cmake --build --preset "$preset"

case "${1:-render}" in
  render)
    ./build/"$preset"/umbra render -o default.png
    echo "default scene: $(pwd)/default.png"
    ;;
  test)
    ctest --preset "$preset" -j "$(nproc)"
    ;;
  *)
    echo "usage: bash cmake/quickstart.sh [render|test]" >&2
    exit 2
    ;;
esac
