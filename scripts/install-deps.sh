#!/usr/bin/env bash
# Installs the Debian packages silo needs to build, test and plot (the browser tests of the
# viewer need chromium, chromium-driver, python3-selenium and python3-pil; ccache speeds up rebuilds).
# Idempotent: installs only what is missing; `apt-get update` runs only if something is.
set -euo pipefail
packages=(
  g++ cmake make pkg-config git ccache
  libcgal-dev libgmp-dev libmpfr-dev libeigen3-dev libboost-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libtomlplusplus-dev nlohmann-json3-dev libcli11-dev
  libcairo2-dev libpng-dev libomp-dev
  pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib python3-nbconvert python3-ipykernel
  python3-gsd python3-venv python3-pip python3-setuptools python3-wheel python3-build
  libopenmpi-dev openmpi-bin
  chromium chromium-driver python3-selenium python3-pil
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "install-deps: installing ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
