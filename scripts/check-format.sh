#!/usr/bin/env bash
# Fails when a C++ file of the tree is not formatted as .clang-format says, naming each file.
# Fix with: clang-format -i FILE (or git clang-format for the lines a change touched).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
command -v clang-format >/dev/null || { echo "check-format: clang-format not found (Debian package clang-format)" >&2; exit 2; }
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  mapfile -t files < <(git ls-files -- '*.cpp' '*.hpp' '*.h' | grep -v '^idl/')
else
  mapfile -t files < <(find . -path ./build -prune -o -path ./idl -prune -o \( -name '*.cpp' -o -name '*.hpp' -o -name '*.h' \) -print | sed 's|^\./||')
fi
existing=()
for f in "${files[@]}"; do [[ -f "$f" ]] && existing+=("$f"); done
files=("${existing[@]}")
# One clang-format for the whole list (quick); file by file only to name the ones that drift.
if clang-format --style=file --dry-run --Werror "${files[@]}" >/dev/null 2>&1; then
  echo "check-format: ${#files[@]} file(s) formatted as .clang-format says"
  exit 0
fi
bad=()
for f in "${files[@]}"; do
  clang-format --style=file --dry-run --Werror "$f" >/dev/null 2>&1 || bad+=("$f")
done
if [[ ${#bad[@]} -gt 0 ]]; then
  echo "check-format: ${#bad[@]} of ${#files[@]} file(s) differ from .clang-format:" >&2
  for f in "${bad[@]}"; do
    echo "  $f: $(clang-format --style=file "$f" | diff "$f" - | grep -c '^<') line(s); fix: clang-format -i $f" >&2
  done
  exit 1
fi
clang-format --style=file --dry-run --Werror "${files[@]}" >&2 || true
echo "check-format: clang-format failed on the list, though on no single file (see above)" >&2
exit 1
