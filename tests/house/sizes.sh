#!/usr/bin/env bash
# No C++ source file over 500 lines and no function over 80 (signature line to closing brace,
# lambdas inside counted with their function), in every tracked .h and .cpp of the project
# (tests, bench and fuzz included). Function extents come from Universal Ctags (its end field).
# Prints what is over; exits 1 if anything is.
#   sizes.sh SOURCE_DIR [MAX_FILE_LINES [MAX_FUNCTION_LINES]]
set -euo pipefail
cd "$1"
max_file="${2:-500}" max_fn="${3:-80}"
git rev-parse --git-dir >/dev/null 2>&1 || { echo "SKIPPED: not a git checkout (the file list comes from git ls-files)"; exit 77; }
command -v ctags >/dev/null && ctags --version 2>/dev/null | grep -q 'Universal Ctags' ||
  { echo "SKIPPED: Universal Ctags (Debian package universal-ctags) is not installed"; exit 77; }
mapfile -t files < <(git ls-files '*.h' '*.cpp')
[ ${#files[@]} -gt 0 ] || { echo "no sources found"; exit 1; }
status=0
long_files=$(wc -l "${files[@]}" | awk -v m="$max_file" '$2 != "total" && $1 > m {print $1, $2}')
if [ -n "$long_files" ]; then echo "files over $max_file lines:"; echo "$long_files"; status=1; fi
# f: functions (definitions), one line each: end line, start line, file, name
long_fns=$(ctags -x --kinds-C++=f --fields=+ne --language-force=C++ --_xformat='%{end} %{line} %F %N' -o - "${files[@]}" |
  awk -v m="$max_fn" '$1 != "-" && $1 - $2 + 1 > m {print $1 - $2 + 1, $3 ":" $2, $4}' | sort -rn)
if [ -n "$long_fns" ]; then echo "functions over $max_fn lines:"; echo "$long_fns"; status=1; fi
n_fns=$(ctags -x --kinds-C++=f --language-force=C++ --_xformat='%N' -o - "${files[@]}" | wc -l)
echo "${#files[@]} files, $n_fns functions read; limits $max_file lines a file, $max_fn a function"
exit $status
