#!/usr/bin/env bash
# Installs every build and test dependency of rockcreep from Debian's packages.
# Debian 12 (bookworm); run as root or with sudo available.
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libbox2d-dev       # Box2D 2.4.1: rigid fragments and contacts
  libeigen3-dev      # sparse LDLT for the bond solve
  libgsl-dev         # random numbers and least-squares fits
  libfmt-dev
  libtomlplusplus-dev # scenario files
  libcli11-dev       # command line
  nlohmann-json3-dev # manifests
  libgtest-dev googletest
  python3-matplotlib # figures
)

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${packages[@]}"
