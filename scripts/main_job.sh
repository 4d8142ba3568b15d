#!/usr/bin/env bash
# The README's first command: set everything up, then run the main job.
# Until the calibrator lands (issue "Calibration campaigns"), the main job is
# the engine's reference scene: a 2,000-sphere settling bed, written to
# out/settling_bed (CSV time series, VTK snapshots, summary.json).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
./build/engine/soilunit run configs/settling_bed_small.json --out out/settling_bed
echo
echo "Next: open out/settling_bed/*.vtk in ParaView, or try"
echo "  ./build/engine/soilunit bench bed --particles 20000 --threads 2"
