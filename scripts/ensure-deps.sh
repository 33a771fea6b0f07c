#!/usr/bin/env bash
# Installs the Debian packages the project needs, if any is missing, then configures and
# builds into build/. Sourced by main-job.sh and test.sh; safe to run again.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
packages=(cmake g++ make pkg-config libeigen3-dev libhdf5-dev hdf5-tools libboost-program-options-dev
          libfftw3-dev libssl-dev nlohmann-json3-dev libgtest-dev libgmock-dev python3-h5py python3-numpy
          python3-matplotlib python3-ase universal-ctags lammps libplfit-dev plfit snakemake slurm-wlm munge)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "ensure-deps: installing ${missing[*]}" >&2
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
fi
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release >&2
cmake --build "$root/build" -j"$(nproc)" >&2
