#!/usr/bin/env bash
# Installs the Debian 12 packages teapour needs, only those that are missing (idempotent).
# Runs apt-get as root directly, or through sudo when not root.
set -euo pipefail

kPackages=(
  build-essential cmake pkg-config
  libtbb-dev libxsimd-dev nlohmann-json3-dev libcli11-dev
  libgtest-dev libbenchmark-dev
  libglfw3-dev python3-glad libegl-dev libgl-dev libstb-dev libglm-dev libimgui-dev
  xvfb xauth libgl1-mesa-dri libegl-mesa0 libglx-mesa0 ffmpeg gnuplot-nox
  clang-14 libclang-rt-14-dev python3
)

missing=()
for pkg in "${kPackages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$pkg")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#kPackages[@]} packages present"
  exit 0
fi

echo "setup: installing ${missing[*]}"
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
