#!/usr/bin/env bash
# Installs every Debian package skyplan needs to build, test and draw, and (pip) the Python readers
# of the mission export test. Idempotent: packages that are already installed are skipped, so a
# second run does nothing and needs no network.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libompl-dev ompl-demos
  libfcl-dev liboctomap-dev libdynamicedt3d-dev libeigen3-dev
  libboost-serialization-dev libboost-filesystem-dev libboost-system-dev
  libboost-program-options-dev
  libgtest-dev nlohmann-json3-dev
  libproj-dev
  python3 python3-pip python3-matplotlib python3-numpy sqlite3
  python3-dev pybind11-dev python3-pytest python3-dask python3-distributed
  clang libclang-rt-14-dev
)

# Python readers for the mission export test (test/io/test_mission_readers.py), pinned, installed
# with pip for the python3 on PATH (the interpreter that test looks for first); skipped when they
# import already. A Debian python3 refuses pip installs (PEP 668) unless told to.
pip_packages=(pymavlink==2.4.50 geojson==3.3.0 fastkml==1.4.0)
install_python_readers() {
  if python3 -c "import pymavlink.mavwp, geojson, fastkml" 2>/dev/null; then
    echo "install-deps: python readers (${pip_packages[*]}) present"
    return
  fi
  echo "install-deps: pip install ${pip_packages[*]}"
  python3 -m pip install -q "${pip_packages[@]}" ||
    python3 -m pip install -q --break-system-packages "${pip_packages[@]}"
}

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  install_python_readers
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
install_python_readers
