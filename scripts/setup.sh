#!/usr/bin/env bash
# Installs every system package TrueSeams needs on a Debian 12 machine, the MeshLab
# source package the 2020.09 plugin builds against (Debian's MeshLab ships no headers), and
# a project Python environment (.venv at the project root) with pymeshlab==2025.7.post1 for
# the MeshLab 2025.07 / PyMeshLab plugin and its tests.
# Idempotent: quiet and fast when everything is already there. Run as root (or via sudo).
# Environment: TRUESEAMS_VENV (default <project>/.venv).
set -euo pipefail

PACKAGES=(
  cmake ninja-build g++ pkg-config python3 python3-venv
  libopenmesh-dev libeigen3-dev libnlopt-cxx-dev libnlopt-dev
  libcgal-dev libgmp-dev libmpfr-dev libtbb-dev
  libvtk9-dev catch2 nlohmann-json3-dev libcli11-dev
  meshlab qtbase5-dev libqt5opengl5-dev libglew-dev
  xvfb xauth libx11-dev dpkg-dev xdotool x11-apps
  clang libclang-rt-14-dev
)
MESHLAB_SRC_ROOT="${TRUESEAMS_MESHLAB_SRC_ROOT:-/usr/local/src/trueseams}"

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

updated=0
apt_update() {
  if [ "$updated" -eq 0 ]; then
    $SUDO apt-get update -qq >/dev/null
    updated=1
  fi
}

if [ "${#missing[@]}" -gt 0 ]; then
  echo "setup: installing ${#missing[@]} package(s): ${missing[*]}"
  apt_update
  $SUDO apt-get install -y -qq "${missing[@]}" >/dev/null
fi

# MeshLab source of exactly the installed version, for the plugin's headers.
ml_version=$(dpkg-query -W -f='${Version}' meshlab)
ml_upstream=${ml_version#*:}; ml_upstream=${ml_upstream%-*}; ml_upstream=${ml_upstream%+dfsg*}
ml_dir="$MESHLAB_SRC_ROOT/meshlab-$ml_upstream"
if [ ! -f "$ml_dir/src/common/interfaces.h" ] && [ ! -f "$ml_dir/src/common/interfaces/filter_plugin_interface.h" ]; then
  # apt-get source needs a deb-src entry: derive one from the machine's own deb822 source
  # file by changing its Types line (no host name is written here).
  if ! grep -rqs '^Types:.*deb-src' /etc/apt/sources.list.d/ && ! grep -qs '^deb-src' /etc/apt/sources.list; then
    src_file=""
    for f in /etc/apt/sources.list.d/debian.sources /etc/apt/sources.list.d/*.sources; do
      if [ -f "$f" ] && grep -q '^Types:.*deb' "$f"; then src_file="$f"; break; fi
    done
    if [ -n "$src_file" ]; then
      sed 's/^Types:.*/Types: deb-src/' "$src_file" | $SUDO tee /etc/apt/sources.list.d/trueseams-deb-src.sources >/dev/null
    elif [ -f /etc/apt/sources.list ]; then
      grep '^deb ' /etc/apt/sources.list | sed 's/^deb /deb-src /' | $SUDO tee /etc/apt/sources.list.d/trueseams-deb-src.list >/dev/null
    fi
    updated=0
  fi
  apt_update
  echo "setup: fetching the MeshLab $ml_upstream source package into $MESHLAB_SRC_ROOT"
  $SUDO mkdir -p "$MESHLAB_SRC_ROOT"
  (cd "$MESHLAB_SRC_ROOT" && $SUDO apt-get source -qq "meshlab=$ml_version" >/dev/null 2>&1) || {
    echo "setup: error: 'apt-get source meshlab=$ml_version' failed (is a deb-src entry reachable?)" >&2
    exit 1
  }
  found=$(find "$MESHLAB_SRC_ROOT" -maxdepth 1 -type d -name 'meshlab-*' | head -n1)
  if [ -n "$found" ] && [ "$found" != "$ml_dir" ]; then $SUDO ln -sfn "$found" "$ml_dir"; fi
fi

# PyMeshLab (MeshLab 2025.07, double precision) in a project venv, never in the system
# Python. Debian's /usr/bin/python3 is preferred over whatever python3 is first on PATH
# (e.g. a pyenv shim): the plugin is built with Debian's gcc and Qt, and Debian's Python
# has venv + ensurepip from python3-venv. Any python3 that can make a venv will do.
PYMESHLAB_VERSION=2025.7.post1
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
venv="${TRUESEAMS_VENV:-$root/.venv}"
have_pymeshlab() {
  [ -x "$venv/bin/python" ] &&
    "$venv/bin/python" -c "import importlib.metadata as m, sys; sys.exit(m.version('pymeshlab') != '$PYMESHLAB_VERSION')" 2>/dev/null
}
if ! have_pymeshlab; then
  base_python=""
  for py in /usr/bin/python3 "$(command -v python3 || true)"; do
    if [ -n "$py" ] && [ -x "$py" ] && "$py" -c "import venv, ensurepip" 2>/dev/null; then base_python=$py; break; fi
  done
  if [ -z "$base_python" ]; then
    echo "setup: error: no python3 with the venv and ensurepip modules (install python3-venv)" >&2
    exit 1
  fi
  # A venv that exists but cannot run (its Python was removed or upgraded) is made anew.
  if [ -e "$venv" ] && ! "$venv/bin/python" -c "" 2>/dev/null; then rm -rf "$venv"; fi
  if [ ! -x "$venv/bin/python" ]; then
    echo "setup: creating the Python environment $venv ($base_python)"
    "$base_python" -m venv "$venv"
  fi
  echo "setup: installing pymeshlab==$PYMESHLAB_VERSION into $venv"
  "$venv/bin/python" -m pip install -q --disable-pip-version-check "pymeshlab==$PYMESHLAB_VERSION" || {
    echo "setup: error: 'pip install pymeshlab==$PYMESHLAB_VERSION' failed in $venv" >&2
    exit 1
  }
  have_pymeshlab || { echo "setup: error: pymeshlab $PYMESHLAB_VERSION is not importable from $venv" >&2; exit 1; }
fi
