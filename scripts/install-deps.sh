#!/usr/bin/env bash
# Installs the Debian packages comand needs on Debian 12, idempotently: only
# missing packages are installed (as root; a clear message otherwise). The
# word vectors need the built converter, so they come later: `make vectors`
# (scripts/fetch-word-vectors.sh). Usage: scripts/install-deps.sh
set -euo pipefail


packages=(
  build-essential cmake ccache pkg-config clang-format clang-tidy
  libtorch-dev libceres-dev libflann-dev liblz4-dev libhdf5-dev hdf5-tools
  libeigen3-dev libgtest-dev libgmock-dev libgoogle-glog-dev libgflags-dev
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev zlib1g-dev
  libopenblas0-openmp libopenblas-openmp-dev libcairo2-dev
  python3-torch python3-numpy python3-scipy python3-sklearn python3-h5py python3-matplotlib
  clang-14 libclang-rt-14-dev
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
# The pthread OpenBLAS keeps its own pool and oversubscribes the cores when
# libtorch runs several threads; the OpenMP variant shares libgomp's pool.
pthread_blas=0
dpkg-query -W -f='${Status}' libopenblas0-pthread 2>/dev/null | grep -q "install ok installed" && pthread_blas=1

if ((${#missing[@]} > 0 || pthread_blas)); then
  if [[ $(id -u) -ne 0 ]]; then
    echo "install-deps: missing Debian packages: ${missing[*]}" >&2
    echo "install-deps: run as root (sudo make run / sudo scripts/install-deps.sh) to install them" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  echo "install-deps: installing ${#missing[@]} Debian packages: ${missing[*]}"
  apt-get update -qq
  if ((${#missing[@]} > 0)); then
    apt-get install -y -qq --no-install-recommends "${missing[@]}"
  fi
  if dpkg-query -W -f='${Status}' libopenblas0-pthread 2>/dev/null | grep -q "install ok installed"; then
    apt-get remove -y -qq libopenblas0-pthread libopenblas-pthread-dev || true
  fi
else
  echo "install-deps: all Debian packages present"
fi

# Make the OpenMP OpenBLAS the active BLAS/LAPACK alternative.
if [[ $(id -u) -eq 0 ]]; then
  arch="$(dpkg-architecture -qDEB_HOST_MULTIARCH 2>/dev/null || echo x86_64-linux-gnu)"
  for alt in libblas.so.3 liblapack.so.3; do
    cand="/usr/lib/${arch}/openblas-openmp/${alt}"
    if [[ -e "$cand" ]]; then
      update-alternatives --set "${alt}-${arch}" "$cand" >/dev/null 2>&1 || true
    fi
  done
fi

# Node and npm only where npm is missing: the image's Node conflicts with
# Debian's npm package.
if ! command -v npm >/dev/null 2>&1; then
  if [[ $(id -u) -ne 0 ]]; then
    echo "install-deps: npm is missing; run as root to install it" >&2
    exit 1
  fi
  apt-get install -y -qq --no-install-recommends nodejs npm
fi
echo "install-deps: done"
