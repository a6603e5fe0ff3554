#!/usr/bin/env bash
# Installs netsketch's build, test and benchmark dependencies from Debian packages (Debian 12).
# Idempotent: does nothing when everything is present. Never downloads anything by hand.
#   scripts/install-deps.sh           the library, tests, benchmarks, fuzzing
#   scripts/install-deps.sh --video   also dlib (with its 68-point shape predictor) and OpenCV,
#                                     which the video front end netsketch-track needs (CMake
#                                     builds it only when they are installed)
set -euo pipefail

video=0
for arg in "$@"; do
  case "$arg" in
    --video) video=1 ;;
    -h|--help) sed -n '2,7p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "install-deps: unknown option '$arg' (expected --video)" >&2; exit 1 ;;
  esac
done

packages=(
  cmake make g++ pkg-config   # toolchain
  libeigen3-dev               # the library's only dependency
  doctest-dev                 # tests
  libbenchmark-dev            # benchmarks
  libalglib-dev               # benchmark peer (ALGLIB's dense QP solvers)
  clang-14 libclang-rt-14-dev # scripts/fuzz.sh: clang++-14 and its libFuzzer/sanitizer runtimes
  python3                     # the C interface's ctypes test (tests/c_api/), netsketch-live's test
  libcpp-httplib-dev          # netsketch-live's page (HTTP and server-sent events)
  chromium                    # netsketch-live's test opens its page headless
)
if ((video)); then
  # netsketch-track: dlib's HOG face detector and shape predictor (libdlib-data installs
  # /usr/share/dlib/shape_predictor_68_face_landmarks.dat), OpenCV's video reading (FFmpeg).
  packages+=(libdlib-dev libdlib-data libopencv-dev)
fi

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
