#!/usr/bin/env bash
# Installs every system package Spall needs from Debian's archive.
# Safe to run twice: packages already present are skipped, and apt is only
# called when something is missing.
set -euo pipefail

packages=(
  build-essential cmake ccache pkg-config
  libdeal.ii-dev            # deal.II 9.4 with Trilinos, p4est, PETSc, gmsh, Boost, TBB, MPI
  gmsh libgmsh-dev          # mesher and its C++ API
  openmpi-bin               # mpirun, for the FE runs on several ranks (and their test)
  libeigen3-dev
  libsuitesparse-dev        # CHOLMOD, for the velocity constraints
  libopenblas0-serial       # an optimised BLAS for CHOLMOD (5x the reference one);
                            # serial: the threads are TBB's
  libtbb-dev
  numdiff
  python3-matplotlib python3-numpy
  libgtest-dev              # the test suite (GoogleTest)
  procps                    # pkill/pgrep: the checkpoint tests kill runs
  clang-format
)
if [ "${SPALL_WITH_LAMMPS:-0}" = 1 ]; then
  packages+=(lammps)        # only for the peer benchmark in benchmarks/
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-dependencies: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-dependencies: installing ${missing[*]}"
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
