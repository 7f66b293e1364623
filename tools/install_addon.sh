#!/bin/sh
# Install the Elastica Workbench into FreeCAD's user Mod folder (idempotent).
#
#   tools/install_addon.sh            link this checkout as <Mod>/ElasticaWorkbench
#   tools/install_addon.sh --copy     copy it instead (for a checkout that moves)
#   MOD_DIR=/some/Mod tools/install_addon.sh   install into another Mod folder
#
# The Mod folder defaults to the one FreeCAD itself reports
# (App.getUserAppDataDir()/Mod, ~/.local/share/FreeCAD/Mod for 0.20 on Linux).
set -eu

here=$(cd "$(dirname "$0")/.." && pwd)
mode=link
[ "${1:-}" = "--copy" ] && mode=copy

if [ -z "${MOD_DIR:-}" ]; then
    if command -v freecadcmd >/dev/null 2>&1; then
        data=$(freecadcmd -c "import FreeCAD; print('ELASTICA_DATA=' + FreeCAD.getUserAppDataDir())" 2>/dev/null \
               | sed -n 's/^ELASTICA_DATA=//p' | tail -n 1)
    fi
    MOD_DIR="${data:-${XDG_DATA_HOME:-$HOME/.local/share}/FreeCAD/}Mod"
fi
target="$MOD_DIR/ElasticaWorkbench"
mkdir -p "$MOD_DIR"

# replace an earlier install of either kind, never anything else
if [ -L "$target" ]; then
    rm "$target"
elif [ -d "$target" ]; then
    if [ ! -f "$target/package.xml" ] || ! grep -q "<classname>ElasticaWorkbench</classname>" "$target/package.xml"; then
        echo "install_addon: $target exists and is not an Elastica Workbench; not touching it" >&2
        exit 1
    fi
    rm -rf "$target"
fi

if [ "$mode" = copy ]; then
    mkdir -p "$target"
    (cd "$here" && tar cf - --exclude=.git --exclude=__pycache__ --exclude=test-output \
        Init.py InitGui.py package.xml resources freecad_elastica tests) | (cd "$target" && tar xf -)
else
    ln -s "$here" "$target"
fi
echo "Elastica Workbench installed ($mode): $target"
