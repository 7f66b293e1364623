#!/usr/bin/env bash
# Install everything Elastica Workbench needs on Debian 12 (FreeCAD 0.20.2 and the Python
# packages of /usr/bin/python3), then install the add-on into the user's FreeCAD Mod folder.
# Idempotent: packages already present are not fetched again.
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(freecad-python3 python3-numpy python3-scipy python3-nlopt python3-pytest
          python3-matplotlib python3-mpmath python3-hypothesis python3-distributed
          python3-dask python3-pytest-xdist xvfb xauth)

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  $SUDO apt-get update -q
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q "${missing[@]}"
else
  echo "setup: all Debian packages present"
fi

if [ -x tools/install_addon.sh ] || [ -f tools/install_addon.sh ]; then
  bash tools/install_addon.sh
fi
