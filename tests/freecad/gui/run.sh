#!/bin/sh
# GUI tests: install the add-on into a fresh user Mod folder, start FreeCAD
# under xvfb-run once per script (gui_fit_command.py, gui_piecewise_design.py,
# gui_worker.py, gui_surface.py, gui_panels.py: last, as it sets and then clears preferences).
# Output (screenshots, result*.json, FreeCAD's logs) goes to
# $ELASTICA_TEST_OUTPUT or test-output/gui.
set -eu
root=$(cd "$(dirname "$0")/../../.." && pwd)
out=${ELASTICA_TEST_OUTPUT:-$root/test-output/gui}
mkdir -p "$out"
rm -f "$out"/result*.json
home=$(mktemp -d)
trap 'rm -rf "$home"' EXIT
HOME=$home XDG_DATA_HOME= "$root/tools/install_addon.sh" >/dev/null
export HOME="$home" ELASTICA_ROOT="$root" ELASTICA_TEST_OUTPUT="$out" QTWEBENGINE_DISABLE_SANDBOX=1
failed=0
for pair in gui_fit_command:result gui_piecewise_design:result_piecewise_design gui_worker:result_worker gui_surface:result_surface gui_panels:result_panels; do
    script=${pair%%:*}
    result=${pair#*:}
    status=0
    timeout 600 xvfb-run -a -s "-screen 0 1600x1000x24" freecad "$root/tests/freecad/gui/$script.py" \
        >"$out/$script.log" 2>&1 || status=$?
    grep "GUI-TEST" "$out/$script.log" || true
    if [ "$status" -ne 0 ] || ! grep -q '"passed": true' "$out/$result.json" 2>/dev/null; then
        echo "GUI test $script FAILED (exit $status); see $out/$script.log and $out/$result.json" >&2
        failed=1
    fi
done
[ "$failed" -eq 0 ] || exit 1
echo "GUI tests passed; screenshots in $out"
