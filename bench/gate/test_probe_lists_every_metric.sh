#!/usr/bin/env bash
# Every metric of metric_specs() (as `pcdist metrics --format json` lists them) has a value probe and a
# gradient probe in the instruction-count gate.
#   test_probe_lists_every_metric.sh PROBE PCDIST
set -euo pipefail
probe=$1 pcdist=$2
listed=$("$probe" --list)
names=$("$pcdist" metrics --format json | /usr/bin/python3 -c 'import json, sys; print("\n".join(m["name"] for m in json.load(sys.stdin)))')
[[ -n $names ]] || { echo "no metrics listed by $pcdist" >&2; exit 1; }
status=0
for name in $names; do
  for probe_name in "$name" "${name}_gradient"; do
    grep -qx "$probe_name" <<<"$listed" || { echo "gate probe missing: $probe_name" >&2; status=1; }
  done
done
exit $status
