#!/usr/bin/env bash
# The MeshLab 2020.09 GUI, driven as a user drives it, under Xvfb (issue 11):
#
#   meshlab_gui_test.sh MESHLAB CLI WORK SHOTS
#
# MESHLAB is the sandbox's copy of the GUI (it loads our plugin from the sandbox), CLI the
# trueseams binary, WORK a scratch folder (emptied), SHOTS where the screenshots are kept
# as artefacts (docs/images/ holds the README's copies of them).
#
# 1. Filters > Create New Mesh Layer lists "TrueSeams: Apply construction plan": the menu is
#    opened from the keyboard (Alt+L, the submenu, its last entry) and the entry opens the
#    filter's dialog, checked by the dialog window's title. Screenshot: meshlab-menu.png.
# 2. In that dialog the plan is chosen with "..." in Qt's file dialog (MeshLab 2020.09
#    ignores a path typed into a file field), the output folder typed, Apply clicked: the
#    log adds the fabric layer with the CLI's vertex count, and the fabric.ply written is
#    byte for byte the one `trueseams apply` writes for the same plan. Screenshot of the
#    seamed garment in MeshLab's window: meshlab-garment.png (the viewport must have changed).
# 3. Filters > Selection lists "TrueSeams: Select self-intersecting faces"; applied to the
#    fabric layer it selects nothing (the garment validates clean).
#    Before that, Apply with no plan shows our one-line message in MeshLab's "Filter
#    Failure" box and MeshLab goes on. Screenshot: meshlab-error.png.
# 4. Filters > Quality Measure and Computations lists "TrueSeams: Seam cross-section" and
#    "TrueSeams: Inspect garment"; Inspect applied to the fabric layer (its texture
#    coordinates are the pattern) finds its 3 pieces.
#
# Exits 77 (skip) only when Xvfb, xdotool or xwd is missing (scripts/setup.sh installs them).
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"

if [ "${1:-}" != "--inner" ]; then
  [ $# -eq 4 ] || { echo "usage: meshlab_gui_test.sh MESHLAB CLI WORK SHOTS" >&2; exit 2; }
  for tool in xvfb-run xdotool xwd xwininfo; do
    command -v "$tool" >/dev/null || { echo "SKIP: $tool is missing (scripts/setup.sh installs it)"; exit 77; }
  done
  # As scripts/meshlab/under_xvfb.sh, with a screen for MeshLab's 1280x800 window
  # (xvfb-run's default is 640x480x8): the inner run's own exit code, not xvfb-run's.
  rcfile=$(mktemp)
  xvfb-run -a -s "-screen 0 1280x800x24" sh -c '"$@"; echo $? > "$0"' "$rcfile" \
    bash "${BASH_SOURCE[0]}" --inner "$@"
  x=$?
  rc=$(cat "$rcfile" 2>/dev/null)
  rm -f "$rcfile"
  exit "${rc:-$x}"
fi
shift

mkdir -p "$3" "$4" || exit 2
abs() { echo "$(cd "$(dirname "$1")" && pwd -P)/$(basename "$1")"; }
meshlab=$(abs "$1") cli=$(abs "$2") work=$(abs "$3") shots=$(abs "$4")
shot_tool="$here/x11_shot.py"
rm -rf "$work"
mkdir -p "$work/home" "$shots"
chmod 700 "$work/home"   # Qt wants its runtime folder private
log="$work/meshlab.log"
ml_pid=""

fail() {
  echo "FAIL: $*" >&2
  [ -f "$log" ] && { echo "--- MeshLab's output (last 30 lines):" >&2; tail -n 30 "$log" >&2; }
  dump "failure" || true
  [ -n "$ml_pid" ] && kill "$ml_pid" 2>/dev/null
  exit 1
}

# visible: "ID X Y W H NAME" for every viewable top-level window, top of the stack first.
visible() {
  local w info
  for w in $(timeout 5 xwininfo -root -children | awk '$1 ~ /^0x/ {print $1}'); do
    info=$(timeout 2 xwininfo -id "$w" 2>/dev/null) || continue
    grep -q 'Map State: IsViewable' <<<"$info" || continue
    awk -v id="$w" '
      /Absolute upper-left X/ {x = $NF} /Absolute upper-left Y/ {y = $NF}
      /^ *Width:/ {w = $NF} /^ *Height:/ {h = $NF}
      /^xwininfo: Window id:/ {n = $0; sub(/^xwininfo: Window id: [^ ]* /, "", n)}
      END {print id, x, y, w, h, n}' <<<"$info"
  done
}

# wait_window TITLE [SECONDS]: the ID of the viewable window of that title (quoted as
# xwininfo prints it), polled until it appears.
wait_window() {
  local title=$1 limit=${2:-20} t line
  for ((t = 0; t < limit * 4; t++)); do
    line=$(visible | grep -F -- "\"$title\"" | head -n 1)
    [ -n "$line" ] && { echo "${line%% *}"; return 0; }
    sleep 0.25
  done
  return 1
}

# geometry ID: "X Y W H" of a window.
geometry() { visible | awk -v id="$1" '$1 == id {print $2, $3, $4, $5}'; }

# dump NAME: WORK/NAME.xwd (the root) plus one dump per viewable window other than the main
# window, pasted bottom to top into SHOTS/NAME.png.
dump() {
  local name=$1 parts=() k=0 id x y w h rest
  timeout 10 xwd -root -silent >"$work/$name.xwd" || return 1
  while read -r id x y w h rest; do
    case "$rest" in '"MeshLab 2020.09'*) continue ;; esac
    [ "$w" -ge 20 ] && [ "$h" -ge 20 ] || continue
    timeout 10 xwd -id "$id" -silent >"$work/$name.$k.xwd" || continue
    parts=("$work/$name.$k.xwd@$x,$y" "${parts[@]}")
    k=$((k + 1))
  done < <(visible)
  python3 "$shot_tool" png "$shots/$name.png" "$work/$name.xwd" "${parts[@]}"
}

# click ID DX DY: a left click at (DX, DY) inside window ID.
click() { xdotool mousemove --window "$1" "$2" "$3" click 1; sleep 0.3; }

# The log line MeshLab prints for each of our filter's log entries ("LOG: <level> <text>"),
# looked for after line `from` of the log (0: all of it): an earlier step's line must not
# answer for a later one (under load the GUI's Apply outlasted the click, and the missing
# plan's error of step 2 was read as its result).
since() { tail -n +$(($1 + 1)) "$log"; }
wait_log() {
  local pattern=$1 limit=${2:-120} from=${3:-0} t
  for ((t = 0; t < limit * 4; t++)); do
    since "$from" | grep -qE -- "$pattern" && return 0
    kill -0 "$ml_pid" 2>/dev/null || fail "MeshLab exited while waiting for /$pattern/"
    sleep 0.25
  done
  return 1
}

# open_filter "KEYS" TITLE [SHOT]: Alt+L (Fi&lters), then the keys, then Return; the
# filter's dialog. Keys sent before a menu has opened under load go astray: up to three
# tries, each slower, menus closed with Escape between them.
open_filter() {
  local keys=$1 title=$2 id attempt now
  for attempt in 1 2 3; do
    # The main window looked up again: once, after an Apply that added layers, the id found
    # at the start was gone (BadWindow on focusing it, all three tries).
    now=$(visible | grep -F -- '"MeshLab 2020.09 - [' | head -n 1)
    [ -n "$now" ] && main=${now%% *}
    xdotool mousemove 5 790
    if ! xdotool windowfocus "$main" 2>/dev/null; then
      # Still BadWindow (it happened with the id just looked up, all three tries): the window
      # as X11 names it, else a click on the main window's status bar, under the pointer,
      # gives it the keyboard.
      echo "note: focusing the main window $main failed; windows now: $(visible | tr '\n' ';')" >&2
      now=$(xdotool search --onlyvisible --name '^MeshLab 2020\.09 - \[' 2>/dev/null | head -n 1)
      if [ -n "$now" ] && xdotool windowfocus "$now" 2>/dev/null; then main=$now; else xdotool click 1; fi
    fi
    sleep 0.3
    xdotool key alt+l
    sleep "0.$((attempt * 3))"
    sleep 0.3
    # shellcheck disable=SC2086
    xdotool key --delay $((100 + attempt * 50)) $keys
    sleep "0.$((attempt * 3))"
    sleep 0.3
    [ -n "${3:-}" ] && [ "$attempt" = 1 ] && dump "$3"
    xdotool key Return
    id=$(wait_window "$title" 20) && { echo "$id"; return 0; }
    echo "note: the Filters menu did not open '$title' on try $attempt (keys: $keys)" >&2
    xdotool key Escape
    sleep 0.5
    xdotool key Escape
    sleep 1
  done
  fail "the Filters menu did not open '$title' (keys: $keys), three tries"
}

# --- The same plan through the CLI: what the GUI must reproduce.
"$cli" fixture t_shape --shape sphere-cap --edge-length 10 -o "$work/garment" >/dev/null ||
  fail "trueseams fixture failed"
plan="$work/garment/t_shape.json"
"$cli" apply "$plan" -o "$work/cli" >"$work/cli.log" 2>&1 || fail "trueseams apply failed (see $work/cli.log)"
cli_vertices=$(awk '/^element vertex/ {print $3; exit}' "$work/cli/fabric.ply")

# --- MeshLab, with settings of its own (a fresh HOME: no recent files, default layout).
(cd "$work" && HOME="$work/home" XDG_CONFIG_HOME="$work/home/.config" XDG_RUNTIME_DIR="$work/home" \
  exec "$meshlab" >"$log" 2>&1) &
ml_pid=$!
main=$(wait_window "MeshLab 2020.09 - [Project_1]" 60) || fail "MeshLab's main window did not appear"
xdotool windowsize "$main" 1280 800 windowmove "$main" 0 0
sleep 2
dump empty || fail "could not take a screenshot"
grep -q "Current Plugins Dir is: .*meshlab-sandbox" "$log" || fail "MeshLab did not read the sandbox's plugin folder"

# --- 1. Filters > Create New Mesh Layer > TrueSeams: Apply construction plan. With no mesh
# open, Create New Mesh Layer is the menu's first enabled entry; ours sorts last in it.
dlg=$(open_filter "Right Up" "TrueSeams: Apply construction plan" meshlab-menu) || exit 1
read -r dx dy dw dh <<<"$(geometry "$dlg")"
echo "ok: Filters > Create New Mesh Layer opened 'TrueSeams: Apply construction plan' (${dw}x${dh})"

# --- 2. Apply with no plan: our message in MeshLab's "Filter Failure" box, and MeshLab goes
# on. Then choose the plan with "...", type the output folder, Apply.
xdotool windowmove "$dlg" $((1280 - dw)) 80
sleep 0.5
click "$dlg" $((dw * 3 / 4 - 4)) $((dh - 23))   # Apply
box=$(wait_window "Filter Failure" 30) || fail "Apply without a plan showed no error box"
sleep 0.5
dump meshlab-error
grep -qF "LOG: 0 TrueSeams: parameter 'plan': no plan file given" "$log" ||
  fail "no error message for the missing plan: $(grep -E 'LOG: 0 TrueSeams' "$log" | tail -n 1)"
read -r _ _ bw bh <<<"$(geometry "$box")"
xdotool mousemove --window "$box" $((bw / 2)) $((bh / 2)) windowfocus "$box" key Return
for ((t = 0; t < 20; t++)); do visible | grep -qF '"Filter Failure"' || break; sleep 0.25; done
kill -0 "$ml_pid" 2>/dev/null || fail "MeshLab is not running after the filter error"
echo "ok: Apply without a plan: 'Filter Failure' box with our message; MeshLab goes on"
click "$dlg" $((dw - 60)) 268
open=$(wait_window "Open") || fail "'...' beside Plan did not open the file dialog"
read -r _ _ ow oh <<<"$(geometry "$open")"
xdotool mousemove --window "$open" $((ow / 2)) $((oh / 2))
xdotool type --delay 20 "$plan"
sleep 0.5
# Open; the first click may only close the file name's completion popup.
for ((t = 0; t < 3; t++)); do
  visible | grep -qF '"Open"' || break
  click "$open" $((ow - 45)) $((oh - 55))
  sleep 0.7
done
visible | grep -qF '"Open"' && fail "the file dialog did not take $plan"
click "$dlg" 268 299
xdotool key ctrl+a
xdotool type --delay 20 "$work/gui"
before=$(wc -l <"$log")
click "$dlg" $((dw * 3 / 4 - 4)) $((dh - 23))   # Apply
wait_log "Applied filter TrueSeams: Apply construction plan|Failure|TrueSeams: .*(error|not|no )" 180 "$before" ||
  fail "Apply did not finish within 180 s"
since "$before" | grep -q "Applied filter TrueSeams: Apply construction plan" ||
  fail "Apply failed: $(since "$before" | grep -E 'LOG: 0 TrueSeams' | tail -n 1)"
gui_vertices=$(sed -nE "s/.*added layer 't_shape fabric': ([0-9]+) vertices.*/\1/p" "$log" | tail -n 1)
[ "$gui_vertices" = "$cli_vertices" ] ||
  fail "the GUI's fabric layer has '${gui_vertices:-no}' vertices, the CLI's fabric.ply $cli_vertices"
cmp -s "$work/gui/fabric.ply" "$work/cli/fabric.ply" || fail "the GUI's fabric.ply differs from the CLI's"
echo "ok: Apply from the GUI: layer 't_shape fabric' of $gui_vertices vertices, fabric.ply = the CLI's"
click "$dlg" $((dw / 4)) $((dh - 23))   # Close
# Turn the garment a little so the picture shows it in 3D: a drag in the viewport.
xdotool mousemove 430 420 mousedown 1 mousemove 470 380 mousemove 520 330 mouseup 1
sleep 3
dump meshlab-garment || fail "could not take a screenshot"
moved=$(python3 "$shot_tool" changed "$work/empty.xwd" "$work/meshlab-garment.xwd" 0 70 860 600)
awk -v f="$moved" 'BEGIN {exit !(f > 0.05)}' ||
  fail "the viewport looks empty after Apply (only $moved of its pixels changed)"
echo "ok: the seamed garment is drawn ($moved of the viewport's pixels changed)"

# --- 3. Filters > Selection > TrueSeams: Select self-intersecting faces. "Apply filter" (the
# last one) is now the first enabled entry: two down to Selection; ours sorts last in it.
dlg=$(open_filter "Down Down Right Up" "TrueSeams: Select self-intersecting faces") || exit 1
read -r dx dy dw dh <<<"$(geometry "$dlg")"
click "$dlg" $((dw * 3 / 4 - 4)) $((dh - 23))   # Apply
wait_log "LOG: [0-9]+ selected [0-9]+ of [0-9]+ faces" 120 || fail "Select self-intersecting faces logged no count"
sel=$(grep -E "LOG: [0-9]+ selected [0-9]+ of [0-9]+ faces" "$log" | tail -n 1)
grep -qE "selected 0 of [0-9]+ faces: 0 intersecting pairs" <<<"$sel" || fail "unexpected selection: $sel"
echo "ok: Filters > Selection > TrueSeams: Select self-intersecting faces: ${sel#*LOG: ? }"
click "$dlg" $((dw / 4)) $((dh - 23))

# --- 4. Filters > Quality Measure and Computations (seven below Selection): from its top,
# up wraps to the last entry, then our two above it.
dlg=$(open_filter "Down Down Down Down Down Down Down Down Down Right Up Up" "TrueSeams: Seam cross-section") || exit 1
echo "ok: Filters > Quality Measure and Computations opened 'TrueSeams: Seam cross-section'"
read -r dx dy dw dh <<<"$(geometry "$dlg")"
click "$dlg" $((dw / 4)) $((dh - 23))
dlg=$(open_filter "Down Down Down Down Down Down Down Down Down Right Up Up Up" "TrueSeams: Inspect garment") || exit 1
echo "ok: Filters > Quality Measure and Computations opened 'TrueSeams: Inspect garment'"
read -r dx dy dw dh <<<"$(geometry "$dlg")"
click "$dlg" $((dw * 3 / 4 - 4)) $((dh - 23))   # Apply, on the fabric layer
wait_log "Applied filter TrueSeams: Inspect garment" 60 || fail "Inspect on the fabric layer did not finish"
grep -qE "LOG: [0-9]+ 3 piece\(s\), " "$log" || fail "Inspect did not find the fabric's 3 pieces"
echo "ok: Inspect on the fabric layer: $(grep -E 'LOG: [0-9]+ 3 piece\(s\)' "$log" | tail -n 1 | sed -E 's/^LOG: [0-9]+ //')"
click "$dlg" $((dw / 4)) $((dh - 23))
kill -0 "$ml_pid" 2>/dev/null || fail "MeshLab is not running at the end"

kill "$ml_pid" 2>/dev/null
wait "$ml_pid" 2>/dev/null
echo "screenshots: $shots/meshlab-menu.png $shots/meshlab-garment.png $shots/meshlab-error.png"
exit 0
