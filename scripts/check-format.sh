#!/usr/bin/env bash
# scripts/check-format.sh: every tracked *.cpp and *.h is formatted as .clang-format says (clang-format 14, Debian's
# clang-format package). Changes nothing: prints the files clang-format would change and exits 1 if there is one,
# 2 if clang-format is missing or fails on a file.
# Usage: scripts/check-format.sh [FILE...]   (paths from the top of the tree; default: every tracked *.cpp and *.h;
#   CLANG_FORMAT names the binary)
# To format a file: clang-format -i FILE.
set -euo pipefail
cd "$(dirname "$0")/.."
clang_format=${CLANG_FORMAT:-clang-format}
command -v "$clang_format" > /dev/null || { echo "check-format: $clang_format not found (apt-get install clang-format)" >&2; exit 2; }
[ -f .clang-format ] || { echo "check-format: no .clang-format at the top of the tree" >&2; exit 2; }

files=()
if [ $# -gt 0 ]; then
  files=("$@")
else
  while IFS= read -r -d '' file; do files+=("$file"); done < <(git ls-files -z -- '*.cpp' '*.h')
fi
[ ${#files[@]} -gt 0 ] || { echo "check-format: no files to check" >&2; exit 2; }
for file in "${files[@]}"; do
  [ -f "$file" ] && [ -r "$file" ] || { echo "check-format: $file: not a readable file" >&2; exit 2; }
done

# One clang-format for all files: --dry-run --Werror reports each change as
# "FILE:LINE:COL: error: code should be clang-formatted [-Wclang-format-violations]" and exits non-zero.
report=$(mktemp)
trap 'rm -f "$report"' EXIT
status=0
"$clang_format" --style=file --dry-run --Werror "${files[@]}" > /dev/null 2> "$report" || status=$?
unformatted=$(sed -n 's/^\(.*\):[0-9]*:[0-9]*: error: code should be clang-formatted \[-Wclang-format-violations\]$/\1/p' \
  "$report" | awk '!seen[$0]++')
if [ "$status" != 0 ] && [ -z "$unformatted" ]; then
  head -5 "$report" >&2
  echo "check-format: clang-format failed (exit $status)" >&2
  exit 2
fi
if [ -n "$unformatted" ]; then
  echo "$unformatted"
  echo "check-format: $(wc -l <<<"$unformatted") of ${#files[@]} files are not formatted (clang-format -i FILE formats one)" >&2
  exit 1
fi
echo "check-format: ok (${#files[@]} files)"
