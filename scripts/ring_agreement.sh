#!/usr/bin/env bash
# Ring agreement on the eight KITTI sample scans: firing-order rings vs calibrated elevation binning,
# both matched to the HDL-64E table. Writes results/lidar/ring_agreement.{json,md}.
set -euo pipefail
cd "$(dirname "$0")/.."
pcdist=${PCDIST_BUILD_DIR:-build}/cli/pcdist
kitti=${PCDIST_KITTI_DIR:-../shared/data/kitti}
mkdir -p results/lidar
"$pcdist" info "$kitti"/00000[0-7].bin --beams hdl64 --format json > results/lidar/ring_agreement.json
/usr/bin/python3 - <<'PY'
import json, os
d = json.load(open("results/lidar/ring_agreement.json"))
rows = ["Made by `bash scripts/ring_agreement.sh` (`pcdist info KITTI/00000[0-7].bin --beams hdl64 --format json`).", "",
        "| scan | points | rings (firing order) | rings (elevation) | same beam, both methods | naive elevation binning |",
        "|---|---|---|---|---|---|"]
for f in d["files"]:
    a = f["beams"]["agreement"]
    rows.append(f"| {os.path.basename(f['path'])} | {f['points']} | {f['rings']} | {f['beams']['elevation_rings']} | "
                f"{a['beam_fraction']:.5f} | {a['naive_beam_fraction']:.3f} |")
t = d["total"]
rows.append(f"| all | {t['points']} | | | {t['beam_fraction']:.5f} ({t['same_beam']} of {t['points']}) | |")
open("results/lidar/ring_agreement.md", "w").write("\n".join(rows) + "\n")
PY
echo "wrote results/lidar/ring_agreement.{json,md}"
