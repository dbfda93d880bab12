#!/usr/bin/env bash
# Installs the Debian packages of scripts/debian-packages.txt needed for the given purposes
# (build, test, run, view). Quiet and quick when nothing is missing; uses sudo when not root.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
[ $# -gt 0 ] || set -- build
wanted=$(awk -v want="$*" '
  BEGIN { n = split(want, w, " ") }
  /^#/ || NF < 3 { next }
  { for (i = 3; i <= NF; i++) for (j = 1; j <= n; j++) if ($i == w[j]) { print $1; next } }
' "$here/debian-packages.txt")
missing=()
for package in $wanted; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$package")
  fi
done
[ ${#missing[@]} -eq 0 ] && exit 0
sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo=sudo; fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -q >/dev/null
$sudo apt-get install -y -q --no-install-recommends "${missing[@]}" >/dev/null
echo "install-deps: done"
