#!/bin/sh
# Writes the approved-tables manifest fsw --preflight checks (table-crc line):
#   approve_tables.sh <tables dir>        -> <tables dir>/tables.crc
# One line per *.toml under the directory: "<CRC-32 hex> <relative path>". The CRC-32 is the
# IEEE one fsw::crc32 computes; gzip stores exactly that CRC of its input in the last 8 bytes of
# its output (RFC 1952: CRC32, then ISIZE, little-endian), which is read here, so nothing but
# POSIX tools and gzip is needed on the build machine or the board.
# Run it again after an intentional table edit on the board (docs/operations.md).
set -eu
dir=$1
out="$dir/tables.crc"
tmp="$out.tmp"
{
  echo "# approved tables: CRC-32 (IEEE) and path relative to this directory (approve_tables.sh)"
  (cd "$dir" && find . -name '*.toml' -type f | LC_ALL=C sort | sed 's|^\./||') | while read -r rel; do
    crc=$(gzip -c < "$dir/$rel" | tail -c 8 | od -An -tx1 -N4 | awk '{print $4 $3 $2 $1}')
    echo "$crc $rel"
  done
} > "$tmp"
mv "$tmp" "$out"
echo "approve_tables: $(grep -vc '^#' "$out") tables in $out"
