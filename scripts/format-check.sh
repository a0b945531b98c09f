#!/usr/bin/env bash
# Fails if any C or C++ file of the repository differs from .clang-format (clang-format 14).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
mapfile -t files < <(git ls-files '*.c' '*.h' '*.cpp' '*.hpp')
clang-format-14 --dry-run -Werror "${files[@]}"
echo "format-check: ${#files[@]} files as .clang-format says"
