#!/usr/bin/env bash
# Regenerates include/graspmc.h from the Rust sources with the pinned cbindgen (a dev-dependency).
set -euo pipefail
cd "$(dirname "$0")/.."
GRASPMC_BLESS_HEADER=1 cargo test --quiet --profile ci --test header_drift
echo "include/graspmc.h regenerated"
