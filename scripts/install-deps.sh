#!/usr/bin/env bash
# Installs netsketch's build, test and benchmark dependencies from Debian packages (Debian 12).
# Idempotent: does nothing when everything is present. Never downloads anything by hand.
set -euo pipefail

packages=(
  cmake make g++ pkg-config   # toolchain
  libeigen3-dev               # the library's only dependency
  doctest-dev                 # tests
  libbenchmark-dev            # benchmarks
  libalglib-dev               # benchmark peer (ALGLIB's dense QP solvers)
  clang-14 libclang-rt-14-dev # scripts/fuzz.sh: clang++-14 and its libFuzzer/sanitizer runtimes
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]} == 0)); then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
sudo=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "install-deps: need root or sudo to install ${missing[*]}" >&2; exit 1; }
  sudo="sudo"
fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
