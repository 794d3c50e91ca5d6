#!/usr/bin/env bash
# README command 1: set up, build, and run the main job on the built-in default data.
# Writes results/distance_example.json and prints the table.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
pcdist=${PCDIST_BUILD_DIR:-build}/cli/pcdist

echo "== pcdist distance on the built-in example pair (synthetic lidar patch vs its 2 cm jittered copy)"
"$pcdist" distance --example
"$pcdist" distance --example --format json > results/distance_example.json
echo "== wrote results/distance_example.json"
