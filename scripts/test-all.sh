#!/usr/bin/env bash
# Runs every test of graspmc: formatting and lints, the Rust tests (with the header drift
# check), the C/C++ tests under ctest with AddressSanitizer and again under valgrind, and a
# consumer project built against the installed package with find_package and pkg-config.
#
# On a fresh Debian machine with only the Rust toolchain it first installs what is missing
# (apt-get as root, or through sudo), Bullet for the Bullet example included.
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
jobs=$(nproc 2>/dev/null || echo 2)
started=$SECONDS
step() { printf '\n==> %s (%ds)\n' "$*" $((SECONDS - started)); }

step "system packages"
missing=()
command -v cmake >/dev/null || missing+=(cmake)
command -v valgrind >/dev/null || missing+=(valgrind)
command -v pkg-config >/dev/null || missing+=(pkg-config)
command -v c++ >/dev/null || missing+=(g++)
# bindgen (used by the qhull crate) needs libclang.
if command -v dpkg-query >/dev/null; then
  dpkg-query -W -f='${Status}' libclang-dev 2>/dev/null | grep -q 'ok installed' || missing+=(libclang-dev)
else
  ldconfig -p 2>/dev/null | grep -q 'libclang-[0-9.]*\.so' || missing+=(libclang-dev)
fi
# The Bullet contact evaluator example: Bullet (bullet-float64.pc).
for package in libbullet-dev; do
  if command -v dpkg-query >/dev/null; then
    dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q 'ok installed' || missing+=("$package")
  fi
done
if ((${#missing[@]})); then
  echo "installing: ${missing[*]}"
  if [[ $(id -u) -eq 0 ]]; then sudo=(); elif command -v sudo >/dev/null; then sudo=(sudo); else
    echo "error: missing ${missing[*]}, and neither root nor sudo is available to install them" >&2
    exit 1
  fi
  "${sudo[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
for component in rustfmt clippy; do
  cargo "${component/rustfmt/fmt}" --version >/dev/null 2>&1 || rustup component add "$component"
done

step "cargo fmt --check"
cargo fmt --all -- --check

step "cargo clippy"
cargo clippy --locked --all-targets -- -D warnings

step "cargo test (unit, integration, header drift)"
cargo test --locked

step "long tests in release: GWS fast path vs Qhull on 10,000 sets, sampler statistics, demonstrations"
cargo test --locked --release --test gws_random -- --ignored
cargo test --locked --release --test sampler_statistics -- --include-ignored
cargo test --locked --release --test demonstrations -- --include-ignored

step "benchmarks and examples build (they are run by hand: cargo bench)"
cargo build --locked --release --benches --examples

cmake_common=(-DGRASPMC_CARGO_TARGET_DIR="$root/target")

step "C/C++ tests with AddressSanitizer and UBSan"
cmake -S . -B build/asan -DCMAKE_BUILD_TYPE=Debug -DGRASPMC_SANITIZE=ON "${cmake_common[@]}" >/dev/null
cmake --build build/asan -j"$jobs"
ctest --test-dir build/asan --output-on-failure

step "C/C++ tests under valgrind memcheck"
cmake -S . -B build/valgrind -DCMAKE_BUILD_TYPE=Release -DGRASPMC_VALGRIND=ON "${cmake_common[@]}" >/dev/null
cmake --build build/valgrind -j"$jobs"
ctest --test-dir build/valgrind --output-on-failure

step "install, then build examples-c with find_package(GraspMC) and with pkg-config"
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
cmake --install build/valgrind --prefix "$prefix/usr" >/dev/null
test -L "$prefix/usr/lib/libgraspmc.so" && test -L "$prefix/usr/lib/libgraspmc.so.0.1"
cmake -S examples-c -B "$prefix/examples" -DCMAKE_PREFIX_PATH="$prefix/usr" -DCMAKE_BUILD_TYPE=Release \
  -DGRASPMC_REQUIRE_BULLET=ON >/dev/null
cmake --build "$prefix/examples" -j"$jobs"
expected="grasp in world: position 0.500000 0.000000 0.900000 orientation (w x y z) 0.000000 0.707107 0.707107 0.000000"
check_output() {
  local output
  output=$("$@")
  echo "$output"
  grep -qxF "$expected" <<<"$output" || { echo "error: '$*' did not print: $expected" >&2; exit 1; }
}
check_output "$prefix/examples/map_grasp"
export PKG_CONFIG_PATH="$prefix/usr/lib/pkgconfig"
# shellcheck disable=SC2046 # word splitting of the pkg-config flags is intended
cc -std=c11 -Wall -Wextra -Werror examples-c/map_grasp.c -o "$prefix/map_grasp_pc" $(pkg-config --cflags --libs graspmc)
LD_LIBRARY_PATH="$prefix/usr/lib" check_output "$prefix/map_grasp_pc"
# shellcheck disable=SC2046
cc -std=c11 -static-libgcc examples-c/map_grasp.c -o "$prefix/map_grasp_static" \
  $(pkg-config --cflags graspmc) "$prefix/usr/lib/libgraspmc.a" $(pkg-config --libs-only-l --static graspmc | sed 's/-lgraspmc//')
check_output "$prefix/map_grasp_static"

step "Bullet contact evaluator: example, and agreement with the built-in evaluator on 1000 poses"
"$prefix/examples/bullet_evaluator"
"$prefix/examples/bullet_agreement"

step "done: every step passed in $((SECONDS - started)) s"
