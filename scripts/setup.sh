#!/usr/bin/env bash
# heliadapt setup: installs what is missing (Debian 12 packages), builds in release mode, then
#   scripts/setup.sh run    runs the main job (writes reports, gains and a summary to out/)
#   scripts/setup.sh test   runs the whole test suite with ctest (nonzero exit on any failure)
# Safe to run again: installed packages are skipped, the build is incremental.
set -euo pipefail

mode="${1:-}"
case "$mode" in
  run|test) ;;
  *) echo "usage: $0 run|test" >&2; exit 2 ;;
esac

here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"

# Everything the build needs, by Debian package name (CMake names the package if one is missing).
packages=(
  build-essential cmake gfortran pkg-config
  libeigen3-dev libnlopt-cxx-dev libceres-dev libsuitesparse-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev
  libslicot-dev liblapack-dev libblas-dev libmatio-dev libboost-dev
  slurmctld slurmd slurm-client munge
)
missing=()
for package in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$package")
  fi
done
if ((${#missing[@]})); then
  echo "== installing: ${missing[*]}"
  sudo_cmd=()
  if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

jobs="$(nproc 2>/dev/null || echo 2)"
cmake --preset release >/dev/null
if [ "$mode" = run ]; then
  # The main job needs the command-line program only; the tests and benchmarks are built by
  # `test` (incrementally, on top of this).
  echo "== configure and build the command line (release, ${jobs} jobs)"
  cmake --build --preset release -j "$jobs" --target heliadapt
else
  echo "== configure and build everything (release, ${jobs} jobs)"
  cmake --build --preset release -j "$jobs"
fi

if [ "$mode" = test ]; then
  echo "== test suite"
  exec ctest --preset release -j "$jobs"
fi

echo "== main job"
exec "$here/scripts/main_job.sh"
