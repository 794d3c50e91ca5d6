#!/usr/bin/env bash
# The core `pcdist` executable links no LibTorch: none of the shared objects it loads (ldd) is Torch's
# (libtorch*, libc10*), and `pcdist version` runs. Given pcdist-upsample too (a LibTorch build), the same
# pattern must find Torch in its list, so the check is seen to recognise a Torch dependency.
#   bash tests/cli/test_links_no_torch.sh PCDIST [PCDIST_UPSAMPLE]  (ctest: cli.core_links_no_torch)
set -euo pipefail
pcdist=${1:?usage: test_links_no_torch.sh PCDIST [PCDIST_UPSAMPLE]}
torch_pattern='libtorch|libc10'
deps=$(ldd "$pcdist") || { echo "test_links_no_torch: ldd $pcdist failed" >&2; exit 1; }
if grep -E "$torch_pattern" <<<"$deps"; then
  echo "test_links_no_torch: FAIL: $pcdist loads the libraries above" >&2
  exit 1
fi
"$pcdist" version >/dev/null
if [[ -n ${2:-} ]]; then
  upsample_deps=$(ldd "$2") || { echo "test_links_no_torch: ldd $2 failed" >&2; exit 1; }
  grep -Eq "$torch_pattern" <<<"$upsample_deps" || { echo "test_links_no_torch: FAIL: no Torch library found in ldd $2" >&2; exit 1; }
fi
echo "test_links_no_torch: ok ($(wc -l <<<"$deps") shared objects, none of them Torch's)"
