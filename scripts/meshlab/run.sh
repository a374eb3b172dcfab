#!/usr/bin/env bash
# Runs a TrueSeams MeshLab script headless: meshlabserver (MeshLab 2020.09) under
# `xvfb-run -a`, on a copy of the script with the parameters you set.
#   scripts/meshlab/run.sh SCRIPT [INPUT.ply] [NAME=VALUE ...] [-- MESHLABSERVER ARGS...]
#   scripts/meshlab/run.sh apply.mlx plan=tests/data/plans/garmentcode-skirt.json outdir=out -- -o layer.ply
#   scripts/meshlab/run.sh inspect.mlx garment.ply units=1
#   scripts/meshlab/run.sh select.mlx out/fabric.ply clearance=0.25 -- -o selected.ply -m ff
#   scripts/meshlab/run.sh section.mlx out/fabric.ply point=10,20,30 at_worst_intersection=false outdir=sections
# SCRIPT is a path, or the name of one in scripts/meshlab/ (inspect, apply, select,
# section; .mlx optional). NAME=VALUE sets the Param NAME (a point: X,Y,Z); every NAME must
# be one of the script's. Which meshlabserver: $TRUESEAMS_MESHLABSERVER if set; else the
# system one when the plugin is installed in MeshLab's plugin folder; else the sandbox the
# build makes (${TRUESEAMS_BUILD_DIR:-build}/plugin/meshlab-sandbox, plugin/make_sandbox.cmake),
# so nothing needs installing. Exit code: meshlabserver's (0 ok; 255 when a filter failed,
# after printing our one-line message).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
# shellcheck source=under_xvfb.sh
. "$here/under_xvfb.sh"
die() { echo "run.sh: $*" >&2; exit 2; }

[ $# -ge 1 ] || die "usage: run.sh SCRIPT [INPUT.ply] [NAME=VALUE ...] [-- MESHLABSERVER ARGS...]"
script=$1; shift
if [ ! -f "$script" ]; then
  for c in "$here/$script" "$here/$script.mlx"; do [ -f "$c" ] && { script=$c; break; }; done
fi
[ -f "$script" ] || die "no script '$script' (a path, or inspect, apply, select, section)"

input=""
sets=()
while [ $# -gt 0 ]; do
  case $1 in
    --) shift; break ;;
    *=*) sets+=("$1") ;;
    *) [ -z "$input" ] || die "two input meshes: '$input' and '$1'"; input=$1 ;;
  esac
  shift
done
[ -z "$input" ] || [ -f "$input" ] || die "no input mesh '$input'"

server=${TRUESEAMS_MESHLABSERVER:-}
if [ -z "$server" ]; then
  arch=$(gcc -dumpmachine 2>/dev/null || echo x86_64-linux-gnu)
  sandbox="${TRUESEAMS_BUILD_DIR:-$root/build}/plugin/meshlab-sandbox/bin/meshlabserver"
  if [ -e "/usr/lib/$arch/meshlab/plugins/libfilter_trueseams.so" ] && command -v meshlabserver >/dev/null; then
    server=$(command -v meshlabserver)
  elif [ -x "$sandbox" ]; then
    server=$sandbox
  else
    die "the TrueSeams plugin is neither installed (/usr/lib/$arch/meshlab/plugins) nor built (no $sandbox): build the filter_trueseams target or set TRUESEAMS_MESHLABSERVER"
  fi
fi
command -v xvfb-run >/dev/null || die "xvfb-run not found (meshlabserver needs a display; scripts/setup.sh installs xvfb)"

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
copy="$tmp/$(basename "$script")"
cp "$script" "$copy"
for kv in ${sets[@]+"${sets[@]}"}; do
  name=${kv%%=*}; value=${kv#*=}
  grep -q "name=\"$name\"" "$copy" || die "$(basename "$script") has no parameter '$name'"
  esc=$(printf '%s' "$value" | sed -e 's/[&|\\]/\\&/g' -e 's/"/\&quot;/g')
  if grep -q "type=\"RichPoint3f\" name=\"$name\"" "$copy"; then
    IFS=, read -r x y z <<<"$value"
    [ -n "${z:-}" ] || die "parameter '$name': expected X,Y,Z, got '$value'"
    sed -i -E "/name=\"$name\"/ s|x=\"[^\"]*\" y=\"[^\"]*\" z=\"[^\"]*\"|x=\"$x\" y=\"$y\" z=\"$z\"|" "$copy"
  else
    sed -i -E "/name=\"$name\"/ s|value=\"[^\"]*\"|value=\"$esc\"|" "$copy"
  fi
done

args=()
[ -z "$input" ] || args+=(-i "$input")
rc=0
under_xvfb "$server" ${args[@]+"${args[@]}"} -s "$copy" "$@" || rc=$?
exit "$rc"
