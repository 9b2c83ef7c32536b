#!/usr/bin/env bash
# Installs the Debian 12 packages that are missing (apt-get update only when something is
# missing), then configures and builds everything in Release into build/. Idempotent: a second
# run installs nothing and rebuilds only what changed. Run as root on a fresh machine.
# Also builds the sanitized copies (ASan + UBSan, clang) of the unit tests and of inflate and the
# libFuzzer targets into build/sanitized (README "Fuzzing and sanitizers"); INFLATE_SANITIZERS=0
# leaves them out (the ctest entries asan_* and fuzz_* then do not exist).
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake ccache pkg-config
  libeigen3-dev libgsl-dev libsundials-dev libdeal.ii-dev libopenmpi-dev openmpi-bin libgmsh-dev gmsh
  libboost-test-dev nlohmann-json3-dev libcli11-dev libdxflib-dev libcgal-dev libbenchmark-dev
  python3 python3-numpy python3-matplotlib python3-meshio python3-ezdxf
)
sanitizers="${INFLATE_SANITIZERS:-1}"
if [ "$sanitizers" != 0 ]; then packages+=(clang-14 libclang-rt-14-dev libomp-14-dev); fi
missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  if [ "$(id -u)" -ne 0 ]; then
    echo "setup: packages are missing and this is not root; run as root (or install: ${missing[*]})" >&2
    exit 1
  fi
  apt-get update -q
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DINFLATE_SANITIZERS="$([ "$sanitizers" != 0 ] && echo ON || echo OFF)" >/dev/null
cmake --build build -j"$(nproc)"
