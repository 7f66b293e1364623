#!/bin/sh
# GUI test: install the add-on into a fresh user Mod folder, start FreeCAD
# under xvfb-run, run gui_fit_command.py inside it.  Output (screenshots,
# result.json, FreeCAD's log) goes to $ELASTICA_TEST_OUTPUT or test-output/gui.
set -eu
root=$(cd "$(dirname "$0")/../../.." && pwd)
out=${ELASTICA_TEST_OUTPUT:-$root/test-output/gui}
mkdir -p "$out"
rm -f "$out/result.json"
home=$(mktemp -d)
trap 'rm -rf "$home"' EXIT
HOME=$home XDG_DATA_HOME= "$root/tools/install_addon.sh" >/dev/null
export HOME="$home" ELASTICA_ROOT="$root" ELASTICA_TEST_OUTPUT="$out" QTWEBENGINE_DISABLE_SANDBOX=1
status=0
timeout 600 xvfb-run -a -s "-screen 0 1600x1000x24" freecad "$root/tests/freecad/gui/gui_fit_command.py" \
    >"$out/freecad.log" 2>&1 || status=$?
grep "GUI-TEST" "$out/freecad.log" || true
if [ "$status" -ne 0 ] || ! grep -q '"passed": true' "$out/result.json" 2>/dev/null; then
    echo "GUI test FAILED (exit $status); see $out/freecad.log and $out/result.json" >&2
    exit 1
fi
echo "GUI test passed; screenshots in $out"
