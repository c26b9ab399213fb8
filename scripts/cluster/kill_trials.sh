#!/usr/bin/env bash
# The kill trials at full count: two workers on one library, SIGKILLed at
# random moments (one of them, or both), checked for partial outputs, for a
# step running on two workers at once, and for a rerun finishing the library
# to the bytes of one uninterrupted worker. The test suite runs 4 trials.
# Usage: scripts/cluster/kill_trials.sh [TRIALS (default 25)] [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/../.."
trials=${1:-25}
build=${2:-build}
BTFTILE_BATCH_KILL_TRIALS=$trials exec "$build/bin/test_cli" \
  --gtest_filter='BatchWorkers.KillingWorkersAtRandomMomentsNeverCorruptsOrDoublesAStep'
