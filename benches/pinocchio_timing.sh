#!/usr/bin/env bash
# Compiles and runs benches/pinocchio_timing.cpp against the Pinocchio shipped in the `pin`
# wheel, on the synthetic 7-DoF arm that benches/dynamics.rs times, for a side-by-side number.
# Needs: a Python with `pin` (default: target/test-venv/bin/python, made by scripts/test.sh),
# g++, and the Debian packages libeigen3-dev and liburdfdom-headers-dev (the wheel ships
# Pinocchio's headers and libraries but not Eigen's or urdfdom's headers). Installs nothing.
# Usage: bash benches/pinocchio_timing.sh
set -euo pipefail
cd "$(dirname "$0")/.."
py=${SATRISE_PYTHON:-target/test-venv/bin/python}
for f in /usr/include/eigen3/Eigen/Core /usr/include/urdf_model/model.h; do
    [ -e "$f" ] || { echo "missing $f: apt-get install libeigen3-dev liburdfdom-headers-dev" >&2; exit 1; }
done
prefix=$("$py" -c "import sysconfig; print(sysconfig.get_paths()['purelib'])")/cmeel.prefix
[ -d "$prefix/include/pinocchio" ] || { echo "no Pinocchio under $prefix: pip install pin" >&2; exit 1; }
out=target/pinocchio_timing
mkdir -p "$out"
cargo run --quiet --release --example print_synthetic_arm -- 7 > "$out/arm7.urdf"
g++ -O3 -DNDEBUG -std=c++17 \
    -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS -DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30 \
    -DBOOST_FUSION_INVOKE_MAX_ARITY=12 -DPINOCCHIO_WITH_URDFDOM -DPINOCCHIO_URDFDOM_HEADERS_MAJOR_VERSION=3 \
    -DPINOCCHIO_URDFDOM_HEADERS_MINOR_VERSION=0 -DPINOCCHIO_URDFDOM_HEADERS_PATCH_VERSION=0 \
    -I"$prefix/include" -I/usr/include/eigen3 benches/pinocchio_timing.cpp -o "$out/pinocchio_timing" \
    -L"$prefix/lib" -lpinocchio_parsers -lpinocchio_default -lurdfdom_model -Wl,-rpath,"$prefix/lib"
"$out/pinocchio_timing" "$out/arm7.urdf"
