#!/usr/bin/env bash
# Installs the board package into a fresh arm64 root and runs the installed fsw there:
#   packaging/check_install.sh <build dir with quadfsw_*.deb> <arm64 sysroot>
# The root is the sysroot's files (hard links, no copy) with an empty dpkg database. Its
# libraries were extracted, not registered, so dpkg is told --force-depends; what the Depends
# line promises is checked instead by running the installed executable on those libraries under
# qemu-aarch64 -L <root>. The maintainer scripts run chrootless (DPKG_ROOT), as for any
# foreign-architecture root without binfmt_misc.
set -euo pipefail
build=$(cd "$1" && pwd)
sysroot=$(cd "$2" && pwd)
deb=$(ls -t "$build"/quadfsw_*_arm64.deb | head -1)
root="$build/install-root"
rm -rf "$root"
cp -al "$sysroot" "$root"
rm -rf "$root/var/lib/dpkg"
mkdir -p "$root/var/lib/dpkg/info" "$root/var/lib/dpkg/updates" "$root/etc/systemd/system"
: > "$root/var/lib/dpkg/status"
dpkg --root="$root" --add-architecture arm64
dpkg --root="$root" --force-depends --force-script-chrootless -i "$deb"
echo "--- installed:"
dpkg --root="$root" -l quadfsw | tail -1
ls -l "$root/etc/systemd/system/multi-user.target.wants/quadfsw.service"
grep -q '^quadfsw:' "$root/etc/passwd" && echo "user: $(grep '^quadfsw:' "$root/etc/passwd")"
echo "--- fsw --version (qemu-aarch64 -L $root):"
qemu-aarch64 -L "$root" "$root/usr/bin/fsw" --version
echo "--- fsw --preflight (no CAN, GPIO, camera or mocap here: NO-GO expected):"
set +e
# The unit's own command line: under -L, absolute paths that exist in the root (/etc/quadfsw)
# are opened there.
(cd "$root/var/lib" && qemu-aarch64 -L "$root" "$root/usr/bin/fsw" --tables /etc/quadfsw/tables \
  --flight /etc/quadfsw/tables/hil/board.toml --rt-priority 50 --preflight)
rc=$?
set -e
echo "--- preflight exit code $rc"
[ "$rc" -eq 1 ] || { echo "check_install: preflight must say NO-GO (exit 1) without the board's hardware"; exit 1; }
