#!/usr/bin/env bash
# Install what fuelplan needs on a fresh machine, then run it.
#   bash tools/run.sh [fuelplan arguments]   build and install, then `fuelplan ...` (default: replay)
#   bash tools/run.sh test [pytest args]     build and install with the test extras, then the tests
#   bash tools/run.sh test-debug [args]      the same with a debug build of the core (gfortran
#                                            -fcheck=all,no-recursion, warnings), in .venv-debug
# gfortran comes from Debian's package when it is missing; the package is built by pip
# (meson-python) into a virtual environment at .venv in the repository. It is rebuilt only
# when the sources changed: a hash of the files under fortran/, python/, tools/, fixtures/ and
# of meson.build, meson.options, pyproject.toml is kept in the venv (.fuelplan-stamp-*), and
# pip runs only when it differs (FUELPLAN_REBUILD=1 forces it).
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

# The hash of what the installed package is built from.
sources_hash() {
  local paths=(fortran python tools fixtures meson.build meson.options pyproject.toml)
  {
    if git -C "$root" rev-parse --is-inside-work-tree >/dev/null 2>&1; then
      # tracked and untracked-but-not-ignored files, as the working tree has them
      git -C "$root" ls-files -z --cached --others --exclude-standard -- "${paths[@]}" \
        | LC_ALL=C sort -z | xargs -0 -r sha256sum 2>/dev/null
    else
      find "${paths[@]}" -type f ! -name '*.pyc' -print0 2>/dev/null \
        | LC_ALL=C sort -z | xargs -0 -r sha256sum
    fi
    printf 'build args: %s\n' "${build_args[*]:-}"
  } | sha256sum | cut -d' ' -f1
}

# install SPEC STAMP [STAMP...]: pip install SPEC unless one of the stamps (the first is the
# one written; a test install also serves a plain run) says these sources are installed.
install() {
  local spec="$1" stamp="$venv/.fuelplan-stamp-$2" want name
  want="$(sources_hash)"
  shift
  if [ "${FUELPLAN_REBUILD:-0}" != "1" ]; then
    for name in "$@"; do
      if [ -f "$venv/.fuelplan-stamp-$name" ] && [ "$(cat "$venv/.fuelplan-stamp-$name")" = "$want" ]; then
        return 0
      fi
    done
  fi
  rm -f "$venv"/.fuelplan-stamp-*
  "$py" -m pip install -q --upgrade pip >/dev/null 2>&1 || true
  "$py" -m pip install -q --disable-pip-version-check "${build_args[@]}" "$spec"
  echo "$want" > "$stamp"
}

if [ "${1:-}" = "test" ] || [ "${1:-}" = "test-debug" ]; then
  shift
  install "$root[test]" test
  # Run from the repository root: the package lives under python/, so the installed copy is
  # the one imported.
  exec "$py" -m pytest "$@"
fi
install "$root" run test
exec "$venv/bin/fuelplan" "${@:-replay}"
