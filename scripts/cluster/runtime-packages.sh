#!/usr/bin/env bash
# Prints the Debian packages that hold the shared libraries a binary loads
# (one per line, sorted), so a runtime image installs exactly those.
# Usage: scripts/cluster/runtime-packages.sh build/bin/btftile
set -euo pipefail
binary=${1:?usage: runtime-packages.sh BINARY}
owner() {  # dpkg knows a merged-/usr file under one of its two names
  local path=$1 alt
  for alt in "$path" "$(readlink -f "$path")" "${path#/usr}" "/usr$path"; do
    dpkg -S "$alt" 2>/dev/null | head -n1 | cut -d: -f1 | grep . && return 0
  done
  echo "runtime-packages: no Debian package holds $path" >&2
  return 1
}
libraries=$(ldd "$binary")
if grep -q "not found" <<<"$libraries"; then
  echo "runtime-packages: $binary needs libraries that are not installed:" >&2
  grep "not found" <<<"$libraries" >&2
  exit 1
fi
packages=()
failed=0
while read -r lib; do
  if package=$(owner "$lib"); then packages+=("$package"); else failed=1; fi
done < <(awk '/=> \// {print $3}' <<<"$libraries")
printf '%s\n' "${packages[@]}" | sort -u
exit $failed
