#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: install what is needed (tools/setup.sh), then
# run the headless FreeCAD demo on a built-in Bézier: a sketch, its fitted elastica (parametric
# ElasticaFit and an output sketch), saved as ./demo.FCStd with the plot ./demo.png.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
freecadcmd tools/freecad_demo.py
