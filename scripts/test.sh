#!/usr/bin/env bash
# The test suite: builds (installing dependencies if missing), runs the cpu,
# gpu (lavapipe, validation layers on), window (Xvfb) and cluster (Slurm) tests, then the cpu
# tests again under AddressSanitizer + UndefinedBehaviorSanitizer.
# Usage: scripts/test.sh [--no-sanitize] [-R REGEX]
set -euo pipefail
cd "$(dirname "$0")/.."

sanitize=1
ctest_args=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --no-sanitize) sanitize=0 ;;
    -R) ctest_args+=(-R "$2"); shift ;;
    *) echo "test.sh: unknown option $1" >&2; exit 2 ;;
  esac
  shift
done

export VK_DRIVER_FILES=${VK_DRIVER_FILES:-/usr/share/vulkan/icd.d/lvp_icd.x86_64.json}
export BTFTILE_VALIDATION=1
jobs=$(nproc)

scripts/bootstrap.sh
status=0
(cd build && ctest --output-on-failure -j"$jobs" -L 'cpu|gpu' ${ctest_args[@]+"${ctest_args[@]}"}) || status=1
if (cd build && ctest -N -L window | grep -q "Total Tests: [1-9]"); then
  (cd build && xvfb-run -a ctest --output-on-failure -L window ${ctest_args[@]+"${ctest_args[@]}"}) || status=1
fi
# A single-node Slurm cluster (started and stopped by the test) and the
# Kubernetes manifests' schema check.
echo "== cluster tests"
(cd build && ctest --output-on-failure -L cluster ${ctest_args[@]+"${ctest_args[@]}"}) || status=1

if [[ $sanitize == 1 ]]; then
  echo "== cpu tests under AddressSanitizer + UndefinedBehaviorSanitizer"
  # Only the cpu test executables are built in the sanitizer tree.
  mapfile -t targets < <(find tests -mindepth 1 -maxdepth 1 -type d ! -name gpu ! -name window -printf 'test_%f\n' | sort)
  present=()
  for t in "${targets[@]}"; do
    compgen -G "tests/${t#test_}/*.cpp" >/dev/null && present+=(--target "$t")
  done
  scripts/bootstrap.sh --sanitize "${present[@]}"
  (cd build-asan && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
     ctest --output-on-failure -j"$jobs" -L cpu ${ctest_args[@]+"${ctest_args[@]}"}) || status=1
fi
exit $status
