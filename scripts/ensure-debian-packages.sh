#!/usr/bin/env bash
# Install the named Debian packages when they are missing.
# Usage: scripts/ensure-debian-packages.sh pkg1 pkg2 ...
# Not root or no apt-get: print the command to run and fail.
set -euo pipefail
missing=()
for p in "$@"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
if ! command -v apt-get >/dev/null; then
  echo "[packages] ERROR: missing ${missing[*]} and no apt-get here; install them with your package manager" >&2
  exit 1
fi
if [ "$(id -u)" != 0 ]; then
  echo "[packages] ERROR: missing Debian packages: ${missing[*]}" >&2
  echo "[packages] run:  sudo apt-get update && sudo apt-get install -y ${missing[*]}" >&2
  exit 1
fi
echo "[packages] installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
stamp=/var/lib/apt/periodic/spdem-update-stamp
if [ ! -f "$stamp" ] || [ -n "$(find "$stamp" -mmin +600 2>/dev/null)" ]; then
  apt-get update -qq && mkdir -p "$(dirname "$stamp")" && touch "$stamp"
fi
apt-get install -y -qq --no-install-recommends "${missing[@]}" >/tmp/spdem-apt.log 2>&1 || {
  apt-get update -qq && apt-get install -y -qq --no-install-recommends "${missing[@]}" >/tmp/spdem-apt.log 2>&1
} || { tail -n 20 /tmp/spdem-apt.log >&2; echo "[packages] ERROR: apt-get install ${missing[*]} failed" >&2; exit 1; }
