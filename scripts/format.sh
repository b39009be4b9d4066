#!/usr/bin/env bash
# \brief Check (default) or apply (--fix) clang-format on grainlab's C++ sources.
#   scripts/format.sh          exit 1 and list files that are not formatted
#   scripts/format.sh --fix    reformat in place
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
cf="$(command -v clang-format || command -v clang-format-14 || true)"
[ -n "$cf" ] || { echo "format.sh: clang-format not found (apt-get install clang-format)" >&2; exit 1; }
mapfile -t files < <(git ls-files '*.hpp' '*.cpp' '*.h' '*.cc')
if [ "${1:-}" = "--fix" ]; then
  "$cf" -i "${files[@]}"; exit 0
fi
bad=()
for f in "${files[@]}"; do
  if ! "$cf" --dry-run --Werror "$f" >/dev/null 2>&1; then bad+=("$f"); fi
done
if [ ${#bad[@]} -gt 0 ]; then
  printf 'not clang-formatted (run scripts/format.sh --fix):\n'; printf '  %s\n' "${bad[@]}"; exit 1
fi
echo "format.sh: ${#files[@]} files formatted"
