#!/usr/bin/env bash
# Checks the Kubernetes manifests of scripts/cluster against the API schemas
# of several Kubernetes releases (strict: unknown fields are errors), with
# the kubernetes-validate package from PyPI, which ships the schemas (no
# cluster or network needed once installed). It is installed into a virtual
# environment under the build folder on first use.
# Usage: scripts/cluster/check_k8s_manifest.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build}
venv="$build/cluster-venv"
version=1.37.0
if [[ ! -x $venv/bin/kubernetes-validate ]]; then
  echo "check_k8s_manifest: installing kubernetes-validate $version into $venv"
  python3 -m venv "$venv" || { echo "check_k8s_manifest: python3 -m venv failed (python3-venv missing?)" >&2; exit 1; }
  "$venv/bin/pip" install -q "kubernetes-validate==$version" ||
    { echo "check_k8s_manifest: cannot install kubernetes-validate from PyPI" >&2; exit 1; }
fi
status=0
for manifest in scripts/cluster/*.yaml; do
  # Indexed Jobs with backoffLimitPerIndex and podFailurePolicy need 1.29 or later.
  for k8s in 1.29.0 1.33.0 1.37.0; do
    "$venv/bin/kubernetes-validate" --strict --quiet -k "$k8s" "$manifest" || status=1
  done
done
[[ $status == 0 ]] && echo "check_k8s_manifest: scripts/cluster/*.yaml valid against Kubernetes 1.29, 1.33 and 1.37 (strict)"
exit $status
