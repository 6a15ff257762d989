#!/usr/bin/env bash
# Installs every build and run-time dependency of tangle from Debian 12 packages (run as root).
set -euo pipefail
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
# ompl-demos (ompl_benchmark_statistics) and python3-matplotlib (box plots): tangle-bench.
# slurm-wlm + munge: the single-node Slurm of ctest -L cluster (scripts/slurm-local.sh).
apt-get install -y --no-install-recommends \
  build-essential cmake pkg-config git \
  libmujoco-dev libqhull-dev \
  libompl-dev libboost-serialization-dev libboost-filesystem-dev libboost-system-dev libode-dev \
  liburdfdom-dev libtinyxml-dev libeigen3-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev \
  libosmesa6-dev libpng-dev ffmpeg \
  libgtest-dev libgmock-dev libbenchmark-dev \
  ompl-demos python3-matplotlib \
  slurm-wlm munge \
  clang-14 libclang-rt-14-dev  # libFuzzer + sanitizer runtimes for scripts/fuzz.sh
