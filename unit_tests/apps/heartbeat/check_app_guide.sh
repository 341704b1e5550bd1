#!/usr/bin/env bash
# docs/app_guide.md shows the heartbeat app's files verbatim, each after a line
# "<!-- file: PATH -->" and inside a ```cpp block. This test fails when a block and its file
# differ, so the guide cannot drift from the model app.
#   check_app_guide.sh SOURCE_ROOT
set -u
root=${1:?source root}
guide="$root/docs/app_guide.md"
work=$(mktemp -d /tmp/app_guide_XXXXXX)
trap 'rm -rf "$work"' EXIT
n=0
rc=0
for path in $(sed -n 's/^<!-- file: \(.*\) -->$/\1/p' "$guide"); do
  awk -v p="$path" '
    $0 == "<!-- file: " p " -->" { want = 1; next }
    want && $0 == "```cpp" { inside = 1; next }
    inside && $0 == "```" { exit }
    inside { print }
  ' "$guide" >"$work/block"
  n=$((n + 1))
  if ! diff -u "$root/$path" "$work/block" >"$work/diff"; then
    echo "FAIL: docs/app_guide.md's copy of $path differs from the file:"
    head -20 "$work/diff"
    rc=1
  fi
done
if [ $n -eq 0 ]; then echo "FAIL: no file blocks found in docs/app_guide.md"; exit 1; fi
[ $rc -eq 0 ] && echo "docs/app_guide.md: $n file blocks match the tree"
exit $rc
