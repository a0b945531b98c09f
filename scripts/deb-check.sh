#!/usr/bin/env bash
# Builds the Debian packages (scripts/build-debs.sh), installs them with apt-get as a user would,
# builds and runs the consumer programs against /usr (CMake and pkg-config), plans with the
# packaged CLI and default model, and removes the packages again, leaving the machine as it was.
# Needs root (CI runs as root); skipped with a message otherwise.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "$(id -u)" != 0 ]; then
  echo "deb-check: skipped (installing packages needs root)"
  exit 0
fi
packages=(pushgn-tools libpushgn-dev libpushgn0)
# Left from an interrupted run (or installed by hand): removed, so that the check installs these.
for p in "${packages[@]}"; do
  if dpkg -s "$p" > /dev/null 2>&1; then
    echo "deb-check: removing the installed $p first"
    apt-get remove -y "$p" > /dev/null
  fi
done
[ -n "${PUSHGN_DEBS_BUILT:-}" ] || bash scripts/build-debs.sh build/debs
cleanup() { apt-get remove -y "${packages[@]}" > /dev/null 2>&1 || true; }
trap cleanup EXIT
apt-get install -y ./build/debs/*.deb > /dev/null
bash scripts/consumer-check.sh --installed /usr
pushgn --version
pushgn plan --weights /usr/share/pushgn/weights/pushgn-general-v3.pgnw --scene examples/two_boxes.json \
  --goal "right_of(brown_box, orange_box)" > build/debs/plan.txt || { cat build/debs/plan.txt >&2; exit 1; }
echo "deb-check: packages installed, consumers built against /usr, a plan made; removing them"
