#!/usr/bin/env bash
# Builds the arm64 Debian 12 root the cross-build compiles against and qemu runs from:
#   packaging/make_arm64_sysroot.sh <dir> <comma-separated packages>
# mmdebstrap resolves the packages' dependencies for arm64 and only extracts them (no
# maintainer script runs, so no emulation is needed). What the maintainer scripts would have
# done that the build needs is done here: the reference BLAS/LAPACK that libopencv_core links
# are reached through update-alternatives links, which extraction does not create.
set -euo pipefail
root=$1
packages=$2
stamp="$root/.quadfsw-sysroot"
if [ "$(cat "$stamp" 2>/dev/null)" = "$packages" ]; then
  echo "deps: arm64 sysroot present ($root)"
  exit 0
fi
if [ "$(id -u)" != "0" ]; then
  echo "deps: run 'sudo make deps ARCH=arm64' (building the arm64 sysroot needs root)"
  exit 1
fi
rm -rf "$root"
mmdebstrap --variant=extract --architectures=arm64 --include="$packages" bookworm "$root"
libdir="$root/usr/lib/aarch64-linux-gnu"
for alt in blas/libblas.so.3 lapack/liblapack.so.3; do
  if [ -e "$libdir/$alt" ] && [ ! -e "$libdir/$(basename "$alt")" ]; then
    ln -s "$alt" "$libdir/$(basename "$alt")"
  fi
done
echo "$packages" > "$stamp"
echo "deps: arm64 sysroot ready ($root, $(du -sh "$root" | cut -f1))"
