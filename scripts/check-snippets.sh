#!/usr/bin/env bash
# Compiles every C and C++ code block of README.md and docs/design.md against include/, as
# written, with -Wall -Wextra -Werror (C11 -pedantic, C++17): the snippets a user copies build
# without a warning. Each block is a translation unit of its own (compiled, not linked).
#
#   bash scripts/check-snippets.sh [FILE.md...]
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
[ "$#" -gt 0 ] || set -- README.md docs/design.md
cc=${CC:-cc}
cxx=${CXX:-c++}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

status=0
blocks=0
for markdown in "$@"; do
  # Writes each ```c / ```cpp block to $work/<n>.c or .cpp and prints "<n> <ext> <line>".
  while read -r index extension line; do
    source_file="$work/$index.$extension"
    if [ "$extension" = c ]; then
      compile=("$cc" -std=c11 -pedantic)
    else
      compile=("$cxx" -std=c++17 -pedantic)
    fi
    blocks=$((blocks + 1))
    if ! "${compile[@]}" -Wall -Wextra -Werror -I include -c "$source_file" -o "$work/$index.o" 2>"$work/$index.log"; then
      echo "error: the ${extension} block at $markdown:$line does not compile cleanly:" >&2
      sed "s|$source_file|$markdown (block at line $line)|" "$work/$index.log" >&2
      status=1
    fi
  done < <(awk -v dir="$work" -v prefix="$(basename "$markdown" .md)" '
    /^```(c|cpp)[[:space:]]*$/ && !inside {
      inside = 1; count++; extension = substr($0, 4); sub(/[[:space:]]+$/, "", extension)
      file = dir "/" prefix "-" count "." extension
      print prefix "-" count, extension, NR + 1
      next
    }
    /^```/ && inside { inside = 0; close(file); next }
    inside { print > file }
  ' "$markdown")
done
if [ "$blocks" -eq 0 ]; then
  echo "error: no C or C++ block found in $*" >&2
  exit 1
fi
[ "$status" -eq 0 ] && echo "$blocks C/C++ blocks of $* compile without a warning"
exit "$status"
