#!/usr/bin/env bash
# One update through the C ABI from C++ (bench_update.cpp) against the release staticlib,
# beside the Rust criterion figure of the same cases. Usage, from anywhere:
#   bash crates/satrise-ffi/cpp/bench.sh [CALLS_PER_ROUND [ROUNDS]]
# then, in the same session, the Rust side:
#   cargo bench --bench controller -- 'controller_update/f64/n=(2|6|7)/checked/derived'
set -euo pipefail
cd "$(dirname "$0")/../../.."
cargo build --release -p satrise-ffi
out=target/release/satrise-ffi-cpp
mkdir -p "$out"
"${CXX:-g++}" -std=c++17 -O2 -Wall -Wextra -Werror -ffp-contract=off \
    -I crates/satrise-ffi/include crates/satrise-ffi/cpp/bench_update.cpp \
    target/release/libsatrise_ffi.a -lpthread -ldl -lm -o "$out/bench_update"
"$out/bench_update" "$@"
