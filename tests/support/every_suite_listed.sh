#!/usr/bin/env bash
# Exit 0 when every test suite of a GoogleTest executable is one of the given names (the suites that
# tests/CMakeLists.txt runs as one ctest test each), else name the missing ones and exit 1.
#   bash tests/support/every_suite_listed.sh EXECUTABLE SUITE...
set -euo pipefail
exe=${1:?usage: every_suite_listed.sh EXECUTABLE SUITE...}
shift
listed=$("$exe" --gtest_list_tests) || { echo "every_suite_listed: $exe --gtest_list_tests failed" >&2; exit 1; }
missing=()
while read -r suite; do
  found=0
  for name in "$@"; do [[ $name == "$suite" ]] && found=1; done
  ((found)) || missing+=("$suite")
done < <(grep -E '^[A-Za-z0-9_/]+\.$' <<<"$listed" | sed 's/\.$//')
if ((${#missing[@]})); then
  echo "every_suite_listed: FAIL: suites of $exe that no ctest test runs: ${missing[*]}" >&2
  exit 1
fi
echo "every_suite_listed: ok ($# suites)"
