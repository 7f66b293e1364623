#!/bin/sh
# Run the headless FreeCAD tests under FreeCAD 1.0 (Debian 13: Python 3.13, numpy 2, scipy 1.15)
# in a chroot, built on first use (debootstrap, a few minutes; needs root and the network).
#
#   tools/freecad1_chroot.sh                 build if missing, run tests/freecad
#   tools/freecad1_chroot.sh --build         build if missing, run nothing
#   tools/freecad1_chroot.sh tests/freecad/test_feature.py tests/engine/test_cli_fit.py
#   ELASTICA_CHROOT=/some/dir tools/freecad1_chroot.sh
#
# The checkout is copied to <chroot>/work/elastica (no .git); /proc is bound
# for the run and unbound afterwards (where bind mounts are not allowed the tests run
# without /proc).  tools/test.sh, and so .ci/run, runs it after the FreeCAD 0.20.2 suites.
set -eu
here=$(cd "$(dirname "$0")/.." && pwd)
dir=${ELASTICA_CHROOT:-/var/tmp/elastica-trixie}
mirror=${DEBIAN_MIRROR:-http://deb.debian.org/debian}
[ "$#" -gt 0 ] || set -- tests/freecad

packages="freecad python3-numpy python3-scipy python3-nlopt python3-pytest python3-pytest-xdist \
python3-matplotlib python3-mpmath python3-hypothesis python3-distributed python3-dask"
# a chroot built with another package list gets the missing ones (the list is kept in a stamp)
if [ ! -x "$dir/usr/bin/freecadcmd" ] || [ "$(cat "$dir/.elastica-packages" 2>/dev/null)" != "$packages" ]; then
    command -v debootstrap >/dev/null 2>&1 || apt-get install -y --no-install-recommends debootstrap
    [ -x "$dir/usr/bin/apt-get" ] || debootstrap --variant=minbase trixie "$dir" "$mirror"
    cp /etc/resolv.conf "$dir/etc/resolv.conf"
    chroot "$dir" sh -c "apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y \
        --no-install-recommends $packages"
    echo "$packages" > "$dir/.elastica-packages"
fi

[ "$1" != "--build" ] || exit 0

if ! mountpoint -q "$dir/proc"; then
    if mount --bind /proc "$dir/proc" 2>/dev/null; then
        trap 'umount "$dir/proc"' EXIT
    else
        echo "FreeCAD 1.0 chroot: /proc could not be bound here; running without it"
    fi
fi
rm -rf "$dir/work/elastica"
mkdir -p "$dir/work/elastica"
(cd "$here" && tar cf - --exclude=.git --exclude=__pycache__ --exclude=test-output .) \
    | (cd "$dir/work/elastica" && tar xf -)
lib=$(chroot "$dir" sh -c 'ls -d /usr/lib/freecad-python3/lib /usr/lib/freecad/lib 2>/dev/null | head -n 1')
echo "FreeCAD 1.0 chroot: $dir (FreeCAD lib $lib)"
chroot "$dir" env HOME=/root FREECAD_LIB="$lib" PYTHONDONTWRITEBYTECODE=1 \
    sh -c 'cd /work/elastica && python3 -m pytest -q -p no:cacheprovider -W "error:Conversion of an array with ndim:DeprecationWarning" "$@"' pytest "$@"
