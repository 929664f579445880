#!/usr/bin/env bash
# Install what fuelplan needs on a fresh machine, then run it.
#   bash tools/run.sh [fuelplan arguments]   build and install, then `fuelplan ...` (default: replay)
#   bash tools/run.sh test [pytest args]     build and install with the test extras, then the tests
#   bash tools/run.sh test-debug [args]      the same with a debug build of the core (gfortran
#                                            -fcheck=all,no-recursion, warnings), in .venv-debug
# gfortran comes from Debian's package when it is missing; the package is built by pip
# (meson-python) into a virtual environment at .venv in the repository.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"

if ! command -v gfortran >/dev/null 2>&1; then
  echo "fuelplan: gfortran is missing; installing Debian's gfortran with apt-get" >&2
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq gfortran >/dev/null
fi

venv="${FUELPLAN_VENV:-$root/.venv}"
build_args=()
if [ "${1:-}" = "test-debug" ]; then
  venv="${FUELPLAN_DEBUG_VENV:-$root/.venv-debug}"
  build_args=(-Csetup-args=-Dbuildtype=debug)
fi
if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
fi
py="$venv/bin/python"
"$py" -m pip install -q --upgrade pip >/dev/null 2>&1 || true

if [ "${1:-}" = "test" ] || [ "${1:-}" = "test-debug" ]; then
  shift
  "$py" -m pip install -q --disable-pip-version-check "${build_args[@]}" "$root[test]"
  # Run from the repository root: the package lives under python/, so the installed copy is
  # the one imported.
  exec "$py" -m pytest "$@"
fi
"$py" -m pip install -q --disable-pip-version-check "$root"
exec "$venv/bin/fuelplan" "${@:-replay}"
