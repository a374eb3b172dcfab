# Sourced by scripts/meshlab/run.sh and tests/plugin/meshlabserver_test.sh.
# under_xvfb CMD...: runs CMD under `xvfb-run -a` and returns CMD's own exit code. xvfb-run
# sometimes fails its own cleanup after the program has ended ("problem while cleaning up
# temporary directory", exit 5, seen with two runs at once), which would hide the code.
under_xvfb() {
  local rcfile rc x
  rcfile=$(mktemp)
  xvfb-run -a sh -c '"$@"; echo $? > "$0"' "$rcfile" "$@"
  x=$?
  rc=$(cat "$rcfile" 2>/dev/null)
  rm -f "$rcfile"
  return "${rc:-$x}"
}
