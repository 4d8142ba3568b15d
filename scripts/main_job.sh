#!/usr/bin/env bash
# The README's first command: set everything up, then run the main job, a
# small calibration campaign (targets/quickstart.json: 400 spheres, packing
# friction against D_rel, sliding friction against phi_peak, verified on
# three fresh seeds) into the embedded SQLite library ./soilunit.db. It prints
# the stored soil unit and the commands to try next. Running it again finds
# the finished campaign in the library and only reports it.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
./build/soilunit calibrate targets/quickstart.json --db soilunit.db --threads "${SOILUNIT_THREADS:-$(nproc)}"
