#!/usr/bin/env bash
# Sets up and builds (scripts/setup.sh), then runs the whole CTest suite:
# the default (unit) tests and the `validation` label.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
ctest --test-dir build --output-on-failure -j "${SOILUNIT_TEST_JOBS:-2}" "$@"
