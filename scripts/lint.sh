#!/usr/bin/env bash
# `make lint`: clang-format (check only) and clang-tidy on the C++ files changed against a base.
#   LINT_BASE=REV  compare against REV (default: origin/main if it exists, else HEAD~1)
#   LINT_ALL=1     check every tracked C++ file instead
#   LINT_FILES="a.cpp b.hpp"  check exactly these files
#   BUILD=DIR      the build folder whose compile_commands.json clang-tidy reads (default: build);
#                  sources it does not build (fuzz/ targets) are looked up in LINT_EXTRA_BUILDS
#                  (default: build-fuzz build-asan) when those folders exist
# Changed files = committed since the base, staged, unstaged and untracked. Exits non-zero on
# any formatting difference or clang-tidy finding.
set -uo pipefail
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build}
LINT_EXTRA_BUILDS=${LINT_EXTRA_BUILDS:-build-fuzz build-asan}
CLANG_FORMAT=${CLANG_FORMAT:-clang-format}
CLANG_TIDY=${CLANG_TIDY:-clang-tidy}

is_cxx() { case "$1" in *.cpp|*.hpp|*.cc|*.h) return 0 ;; *) return 1 ;; esac; }

files=()
if [ -n "${LINT_FILES:-}" ]; then
  read -r -a files <<<"$LINT_FILES"
elif [ "${LINT_ALL:-0}" = 1 ]; then
  mapfile -t files < <(git ls-files -- '*.cpp' '*.hpp' '*.cc' '*.h')
else
  base=${LINT_BASE:-}
  if [ -z "$base" ]; then
    if git rev-parse -q --verify origin/main >/dev/null; then base=origin/main
    elif git rev-parse -q --verify HEAD~1 >/dev/null; then base=HEAD~1
    else base=HEAD
    fi
  fi
  echo "lint: files changed against $base"
  mapfile -t files < <({ git diff --name-only --diff-filter=d "$base" --;
                         git ls-files --others --exclude-standard; } | sort -u)
fi

checked=()
for f in "${files[@]}"; do
  [ -f "$f" ] && is_cxx "$f" && checked+=("$f")
done
if [ ${#checked[@]} -eq 0 ]; then
  echo "lint: no C++ files to check"
  exit 0
fi
echo "lint: ${#checked[@]} file(s)"

status=0
echo "== clang-format"
if ! "$CLANG_FORMAT" --dry-run -Werror "${checked[@]}"; then
  echo "lint: formatting differs; fix with: $CLANG_FORMAT -i <file>" >&2
  status=1
fi

echo "== clang-tidy"
if [ ! -f "$BUILD/compile_commands.json" ]; then
  echo "lint: $BUILD/compile_commands.json missing (configure first: make configure)" >&2
  exit 1
fi
# Sources are checked with the compile command of the first build folder that compiles them;
# headers through the sources that include them (HeaderFilterRegex in .clang-tidy) and on their
# own with the project's include path.
db_for() {
  local b
  for b in "$BUILD" $LINT_EXTRA_BUILDS; do
    [ -f "$b/compile_commands.json" ] && grep -q "\"file\": \"\(.*/\)\?$1\"" "$b/compile_commands.json" &&
      { echo "$b"; return 0; }
  done
  return 1
}
log=$(mktemp)
trap 'rm -f "$log"' EXIT
for f in "${checked[@]}"; do
  case "$f" in
    *.hpp|*.h)
      extra=()  # python/'s headers include pybind11, hence Python.h
      case "$f" in python/*) extra=(-isystem "$("${PYTHON:-/usr/bin/python3}" -c \
        'import sysconfig; print(sysconfig.get_paths()["include"])')") ;; esac
      "$CLANG_TIDY" --quiet "$f" -- -x c++ -std=c++20 -I. $(pkg-config --cflags libcgraph 2>/dev/null) \
        "${extra[@]}" >"$log" 2>&1 || { cat "$log"; status=1; } ;;
    *)
      if b=$(db_for "$f"); then
        "$CLANG_TIDY" --quiet -p "$b" "$f" >"$log" 2>&1 || { cat "$log"; status=1; }
      else
        echo "lint: $f is compiled by none of $BUILD $LINT_EXTRA_BUILDS: clang-tidy skipped"
      fi ;;
  esac
done
[ $status -eq 0 ] && echo "lint: clean"
exit $status
