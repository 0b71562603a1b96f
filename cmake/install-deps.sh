#!/usr/bin/env bash
# Installs every Debian 12 package that umbra's build and tests need. Idempotent: it only
# calls apt-get when something is missing, so running it again costs a dpkg query.
set -euo pipefail

packages=(
  # toolchain
  g++ cmake ninja-build pkg-config
  # libraries of the core
  nlohmann-json3-dev libcli11-dev libstb-dev libglm-dev
  # tests, and the micro-benchmarks and Embree comparison of the bench preset
  libgtest-dev libbenchmark-dev libembree-dev
  # Vulkan: loader, headers (Vulkan-Hpp), lavapipe, validation layer, run-time GLSL compiler
  libvulkan-dev vulkan-validationlayers mesa-vulkan-drivers vulkan-tools
  glslang-dev glslang-tools spirv-tools
  # meshes: glTF and texture decoding
  libtinygltf-dev libpng-dev libjpeg62-turbo-dev
  # the start-up cache's hashes (XXH3)
  libxxhash-dev
  # the fuzz preset (tests/fuzz): clang with its sanitizer runtimes and libFuzzer
  clang-14 libclang-rt-14-dev libfuzzer-14-dev
  # tests/slurm: a one-node Slurm cluster (controller, node daemon, sbatch/squeue), its munge
  # authentication, and jq for the parity sweep's summary
  slurmctld slurmd slurm-client munge jq
)

missing=()
for package in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$package")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

if [ "$(id -u)" -ne 0 ]; then
  echo "install-deps: missing packages: ${missing[*]} (run as root to install them)" >&2
  exit 1
fi

echo "install-deps: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
