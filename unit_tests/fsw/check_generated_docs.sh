#!/usr/bin/env bash
# docs/icd.md and docs/tables.md are generated from the code (fsw_dict). This test fails when
# either no longer matches what the code describes: a message, field or table key changed
# without regenerating, or a generated file was edited by hand.
#   check_generated_docs.sh SOURCE_ROOT FSW_DICT_BINARY
set -u
root=${1:?source root}
dict=${2:?fsw_dict binary}
work=$(mktemp -d /tmp/fsw_docs_XXXXXX)
trap 'rm -rf "$work"' EXIT
"$dict" --icd "$work/icd.md" --tables "$work/tables.md" >/dev/null || { echo "FAIL: fsw_dict failed"; exit 1; }
rc=0
for f in icd.md tables.md; do
  if ! diff -u "$root/docs/$f" "$work/$f" >"$work/$f.diff"; then
    echo "FAIL: docs/$f differs from what the code describes; regenerate it:"
    echo "  build/bin/fsw_dict --icd docs/icd.md --tables docs/tables.md"
    head -40 "$work/$f.diff"
    rc=1
  fi
done
[ $rc -eq 0 ] && echo "docs/icd.md and docs/tables.md match the code"
exit $rc
