#!/usr/bin/env bash
# Every check of the project, in the order a reviewer would run them.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo fmt --all -- --check
cargo clippy --all-targets -- -D warnings
cargo build --no-default-features
cargo test
# The C examples again, under AddressSanitizer and UBSan.
DEM2D_SANITIZE=1 cargo test --test c_examples
