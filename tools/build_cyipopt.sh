#!/bin/sh
# Build cyipopt 1.3.0 for the IPOPT peer of bench/fit_bench.py (Debian 12, run as root).
#
# Debian's coinor-libipopt-dev (IPOPT 3.11) and a venv over the system site packages, so that
# Debian's numpy 1.24 / scipy 1.10 / nlopt are the ones imported. cyipopt is installed with
# --no-deps --no-build-isolation: a newer cyipopt, or an isolated build, pulls a numpy that
# Debian's scipy cannot import. Cython comes from Debian (cython3, 0.29: cyipopt 1.3 needs
# Cython < 3). Idempotent: each step is skipped when already done.
#
#     sh tools/build_cyipopt.sh          # prints the venv's python at the end
#     /var/tmp/elastica-ipopt/bin/python bench/fit_bench.py --table cold
set -eu

VENV=${ELASTICA_IPOPT_VENV:-/var/tmp/elastica-ipopt}
PY=/usr/bin/python3
export DEBIAN_FRONTEND=noninteractive

need=""
for pkg in coinor-libipopt-dev pkg-config cython3 python3-dev python3-venv; do
    if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "ok installed"; then
        if ! apt-cache show "$pkg" >/dev/null 2>&1; then
            echo "build_cyipopt: package $pkg is not known to apt (apt-get update?)" >&2
            exit 1
        fi
        need="$need $pkg"
    fi
done
if [ -n "$need" ]; then
    apt-get install -y $need
fi
pkg-config --exists ipopt || { echo "build_cyipopt: pkg-config does not find ipopt" >&2; exit 1; }

if [ ! -x "$VENV/bin/python" ]; then
    "$PY" -m venv --system-site-packages "$VENV"
fi

if ! "$VENV/bin/python" -c "import cyipopt" >/dev/null 2>&1; then
    "$VENV/bin/python" -m pip install --no-deps --no-build-isolation --no-cache-dir \
        "cyipopt==1.3.0"
fi

# the check: cyipopt and the system's numeric stack import side by side in the venv
"$VENV/bin/python" - <<'EOF'
import cyipopt, numpy, scipy, scipy.optimize, nlopt
print("cyipopt %s, numpy %s (%s), scipy %s, nlopt %s"
      % (cyipopt.__version__, numpy.__version__, numpy.__file__, scipy.__version__,
         nlopt.__version__))
EOF
echo "$VENV/bin/python"
