#!/usr/bin/env bash
# Runs the paper's experiment (Table 2 and Fig. 2 on the bundled pitcher, pan and plate):
# builds graspmc in release and runs `graspmc experiment`, passing on any arguments
# (`--out DIR`, `--threads N`, `--objects plate`, ...; see `graspmc experiment --help`).
#
# On a fresh Debian machine with only the Rust toolchain it first installs what the build needs
# (a C compiler and libclang-dev, as root or through sudo).
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
# shellcheck source=scripts/system-packages.sh
source "$root/scripts/system-packages.sh"
need_command cc gcc
need_libclang
install_missing

cargo build --locked --release --package graspmc-cli --bin graspmc
out=results
args=("$@")
for ((i = 0; i < ${#args[@]}; i++)); do
  case ${args[i]} in
    --out) out=${args[i + 1]:-$out} ;;
    --out=*) out=${args[i]#--out=} ;;
  esac
done
started=$SECONDS
./target/release/graspmc experiment "$@"
echo
echo "done in $((SECONDS - started)) s. The table: $out/table.md (and table.csv); every run: $out/runs.csv;"
echo "the figures: $out/dispersion.png (Fig. 2) and $out/grasps-<object>.png, each also as .svg."
