#!/usr/bin/env bash
# Every check of the project, in the order a reviewer would run them.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo fmt --all -- --check
cargo clippy --workspace --all-targets -- -D warnings
cargo build --no-default-features
# Includes tests/install.rs (make install into a temporary prefix, a C
# program built with pkg-config alone) and tests/python.rs (the Python
# package's pytest suite against the Rust results, bit for bit).
cargo test --workspace
# The C examples again, under AddressSanitizer and UBSan.
DEM2D_SANITIZE=1 cargo test --test c_examples
# A short randomized campaign over the C entry points, under the same
# sanitizers (fixed seeds; DEM2D_FUZZ_SEEDS and DEM2D_FUZZ_ROUNDS make it
# longer).
DEM2D_SANITIZE=1 cargo test --test c_fuzz
