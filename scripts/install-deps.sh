#!/usr/bin/env bash
# Installs the Debian 12 packages softgpu needs, only those that are missing (so repeated runs
# are fast and need no network). With arguments, those packages instead (scripts/fuzz.sh).
set -euo pipefail
packages=(cmake g++ make libgtest-dev libgmock-dev libbenchmark-dev libtinyobjloader-dev libtinygltf-dev libstb-dev
          libcli11-dev libosmesa6-dev libopenexr-dev libpng-dev libjpeg62-turbo-dev)
(($#)) && packages=("$@")
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "installing missing packages: ${missing[*]}"
  sudo=""; [[ $(id -u) -ne 0 ]] && sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}"
fi
