#!/usr/bin/env bash
# Install what is needed (tools/setup.sh), then run every test: the engine and headless
# FreeCAD suites with pytest under /usr/bin/python3 (both on both cores with pytest-xdist),
# the GUI test under xvfb-run (one FreeCAD at a time: it times the GUI's responsiveness),
# then the headless FreeCAD and engine tests again under FreeCAD 1.0 in a Debian 13 chroot
# (tools/freecad1_chroot.sh; built on first use, ~2 min).
# Fails when any suite fails or when pytest collects no test (exit code 5).
set -uo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh || exit 1
export PYTHONDONTWRITEBYTECODE=1
export QTWEBENGINE_DISABLE_SANDBOX=1
mkdir -p test-output
# the FreeCAD 1.0 chroot is built (downloads, unpacking) while the engine tests run
sh tools/freecad1_chroot.sh --build > test-output/freecad1-build.log 2>&1 &
build_pid=$!

status=0
verdict() {  # name, pytest's exit code: a failure or an empty collection (5) fails the run
  local name=$1 rc=$2
  if [ "$rc" -eq 5 ]; then echo "$name: pytest collected no tests — failing"; rc=1; fi
  [ "$rc" -eq 0 ] || { echo "$name: FAILED (exit $rc)"; status=1; }
}
run_pytest() {  # name, pytest arguments...
  local name=$1; shift
  echo "=== $name"
  /usr/bin/python3 -m pytest -q -p no:cacheprovider "$@"
  verdict "$name" $?
}

run_pytest "engine tests" -n 2 --durations=25 tests/engine   # pytest-xdist: both cores
run_pytest "headless FreeCAD tests" -n 2 tests/freecad   # each test its own documents
echo "=== GUI tests (FreeCAD under xvfb-run)"
sh tests/freecad/gui/run.sh || { echo "GUI tests: FAILED"; status=1; }
run_freecad1() {  # name, pytest arguments... (inside the Debian 13 chroot)
  local name=$1; shift
  echo "=== $name"
  sh tools/freecad1_chroot.sh "$@"
  verdict "$name" $?
}
if wait $build_pid; then
  run_freecad1 "headless FreeCAD tests under FreeCAD 1.0 (Debian 13 chroot)" -n 2 tests/freecad
  run_freecad1 "engine tests under FreeCAD 1.0's Python 3.13, numpy 2, scipy 1.15" -n 2 tests/engine
else
  echo "FreeCAD 1.0 chroot: the build FAILED; its log:"; tail -n 40 test-output/freecad1-build.log
  status=1
fi
exit $status
