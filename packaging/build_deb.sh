#!/usr/bin/env bash
# Builds the board's Debian package with dpkg-deb:
#   packaging/build_deb.sh <fsw executable> <debian arch> <build dir>  -> <build dir>/quadfsw_<ver>_<arch>.deb
# Contents: /usr/bin/fsw; the flight tables as conffiles under /etc/quadfsw/tables (with the
# board's settings below and the approved-tables manifest fsw --preflight checks); the systemd
# units; the service user (sysusers.d); docs/operations.md.
set -euo pipefail
fsw=$1
arch=$2
build=$(cd "$3" && pwd)
src=$(cd "$(dirname "$0")/.." && pwd)
version=$(sed -n 's/^CMAKE_PROJECT_VERSION:STATIC=//p' "$build/CMakeCache.txt")
[ -n "$version" ] || { echo "build_deb: no CMAKE_PROJECT_VERSION in $build/CMakeCache.txt"; exit 1; }
root="$build/deb/quadfsw_${version}_${arch}"
rm -rf "$root"
install -D -m 0755 "$fsw" "$root/usr/bin/fsw"
install -D -m 0755 "$src/packaging/approve_tables.sh" "$root/usr/sbin/quadfsw-approve-tables"
install -D -m 0644 "$src/packaging/quadfsw.service" "$root/lib/systemd/system/quadfsw.service"
install -D -m 0644 "$src/packaging/quadfsw-preflight.service" "$root/lib/systemd/system/quadfsw-preflight.service"
install -D -m 0644 "$src/packaging/quadfsw.sysusers" "$root/usr/lib/sysusers.d/quadfsw.conf"
install -D -m 0644 "$src/docs/operations.md" "$root/usr/share/doc/quadfsw/operations.md"

# The flight tables: everything under tables/ but the simulator's scenarios.
tables="$root/etc/quadfsw/tables"
mkdir -p "$tables"
(cd "$src/tables" && find . -name '*.toml' -not -path './scenarios/*' -print0 | xargs -0 -I{} install -D -m 0644 {} "$tables/{}")

# The board's settings, each checked to have taken: the logger's store in the service's state
# directory, and the uplink in flight mode with the installed flight key (docs/ground.md).
set_key() {  # set_key <file> <key> <TOML value>
  sed -i -E "s|^($2[[:space:]]*=[[:space:]]*)[^#]*|\\1$3  |" "$1"
  grep -Eq "^$2[[:space:]]*=[[:space:]]*$(printf '%s' "$3" | sed 's/[.[\*^$/]/\\&/g')" "$1" \
    || { echo "build_deb: could not set $2 in $1"; exit 1; }
}
set_key "$tables/logger.toml" root_dir '"/var/lib/quadfsw/logs"'
set_key "$tables/ci.toml" mode '"flight"'
set_key "$tables/ci.toml" create_dev_key false
set_key "$tables/ci.toml" allow_unauthenticated false
set_key "$tables/ci.toml" key_file '"/etc/quadfsw/flight.key"'
"$src/packaging/approve_tables.sh" "$tables" > /dev/null

# Runtime dependencies from the executable's NEEDED entries; an unknown library stops the build
# so a new dependency is never left out of the control file.
declare -A pkg_of=(
  [libc.so.6]=libc6 [libm.so.6]=libc6 [libstdc++.so.6]=libstdc++6 [libgcc_s.so.1]=libgcc-s1
  [libgpiod.so.2]=libgpiod2 [libsodium.so.23]=libsodium23 [libtomlplusplus.so.3]=libtomlplusplus3
  [libopencv_core.so.406]=libopencv-core406 [libopencv_imgproc.so.406]=libopencv-imgproc406
  [libopencv_imgcodecs.so.406]=libopencv-imgcodecs406 [libopencv_features2d.so.406]=libopencv-features2d406
  [libopencv_calib3d.so.406]=libopencv-calib3d406 [libopencv_video.so.406]=libopencv-video406
  [libopencv_videoio.so.406]=libopencv-videoio406 [libopencv_flann.so.406]=libopencv-flann406
)
deps="systemd"
for lib in $(LC_ALL=C readelf -d "$fsw" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p'); do
  p=${pkg_of[$lib]:-}
  [ -n "$p" ] || { echo "build_deb: no package known for $lib (add it to pkg_of)"; exit 1; }
  case ",$deps," in *",$p,"*|*", $p,"*) ;; *) deps="$deps, $p" ;; esac
done

mkdir -p "$root/DEBIAN"
(cd "$root" && find etc -type f | LC_ALL=C sort | sed 's|^|/|') > "$root/DEBIAN/conffiles"
size_kb=$(du -sk "$root" | cut -f1)
cat > "$root/DEBIAN/control" <<CONTROL
Package: quadfsw
Version: $version
Architecture: $arch
Maintainer: quadfsw developers <quadfsw@localhost>
Installed-Size: $size_kb
Depends: $deps
Section: misc
Priority: optional
Description: quadfsw flight software for the quadrotor's board
 The flight executable (flight configuration: real drivers, no simulator), its tables under
 /etc/quadfsw/tables, and the systemd units quadfsw.service (started on boot with real-time
 rights) and quadfsw-preflight.service (fsw --preflight).
CONTROL
install -m 0755 "$src/packaging/postinst" "$root/DEBIAN/postinst"
install -m 0755 "$src/packaging/prerm" "$root/DEBIAN/prerm"
out="$build/quadfsw_${version}_${arch}.deb"
dpkg-deb --root-owner-group --build "$root" "$out" > /dev/null
echo "package: $out ($(du -h "$out" | cut -f1)); Depends: $deps"
