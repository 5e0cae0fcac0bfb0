#!/usr/bin/env bash
# Installs the dependencies, builds, and runs the whole ctest suite (the README's test command).
# Then builds micro/, coupling/ and the apps' run drivers alone, without deal.II
# (COSMIC_WITH_DEALII=OFF, into build-nodealii/), and runs their tests: the layering (no deal.II
# below the FE2 adapter) is enforced by the build, not only by convention.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
(cd build && ctest --output-on-failure --timeout 900 -j 2)

gen=()
if command -v ninja >/dev/null 2>&1; then gen=(-G Ninja); fi
if [ ! -f build-nodealii/CMakeCache.txt ]; then
  cmake -S . -B build-nodealii "${gen[@]}" -DCMAKE_BUILD_TYPE=Release -DCOSMIC_WITH_DEALII=OFF \
    -DCOSMIC_BUILD_BENCHMARKS=OFF
fi
cmake --build build-nodealii --parallel "$(nproc)"
(cd build-nodealii && ctest --output-on-failure --timeout 900 -j 2)
