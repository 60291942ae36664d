#!/usr/bin/env bash
# Runs every test of graspmc: formatting and lints, the Rust tests (with the header drift
# check), a short bounded run of each fuzz target, the C/C++ tests under ctest with
# AddressSanitizer and again under valgrind, a consumer project built against the installed
# package with find_package and pkg-config (examples-c, the DART and Bullet evaluators
# included), whose examples then run under valgrind too, and last the Python package's pytest
# suite.
#
# On a fresh Debian machine with only the Rust toolchain it first installs what is missing
# (apt-get as root, or through sudo), Bullet for the Bullet example included.
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
jobs=$(nproc 2>/dev/null || echo 2)
started=$SECONDS
step() { printf '\n==> %s (%ds)\n' "$*" $((SECONDS - started)); }
# in_parallel COMMAND...: runs each COMMAND (a shell command line) with its output in a file of
# its own, $jobs at a time, for steps whose commands each use one core; then prints every
# output in the order given, and fails if any command failed.
in_parallel() {
  local dir status=0 i
  dir=$(mktemp -d)
  for i in $(seq 0 $(($# - 1))); do
    while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n; done
    (
      set +e
      eval "${@:i+1:1}"
      echo $? >"$dir/$i.status"
    ) >"$dir/$i.log" 2>&1 &
  done
  wait
  for i in $(seq 0 $(($# - 1))); do
    printf -- '--- %s\n' "${@:i+1:1}"
    cat "$dir/$i.log"
    if [ "$(cat "$dir/$i.status")" != 0 ]; then
      echo "error: '${*:i+1:1}' failed" >&2
      status=1
    fi
  done
  rm -rf "$dir"
  return "$status"
}

step "system packages"
# shellcheck source=scripts/system-packages.sh
source "$root/scripts/system-packages.sh"
need_command cmake cmake
need_command valgrind valgrind
need_command pkg-config pkg-config
need_command c++ g++
need_libclang
# The DART example (examples-c/dart_evaluator.cpp): DART with FCL, and DART's URDF loader. They
# pull in Boost, Assimp, FCL, Bullet and Open MPI: about 160 packages, 65 MB, 80 s.
need_package libdart-dev libdart-utils-urdf-dev
# The Bullet contact evaluator example: Bullet (bullet-float64.pc).
need_package libbullet-dev
install_missing
need_rust_components

# The Python tests' packages (from PyPI: mostly downloads) install beside the Rust build; the
# Python step waits for them.
python_deps_log=$(mktemp)
bash scripts/test-python.sh deps >"$python_deps_log" 2>&1 &
python_deps=$!

step "cargo fmt --check"
cargo fmt --all -- --check

step "the C and C++ blocks of README.md and docs/design.md compile as written, without a warning"
bash scripts/check-snippets.sh

# One optimised build with debug assertions (the `ci` profile) serves every step below, each
# over the whole workspace with all its targets' dependencies: cargo resolves the features of
# the dependencies over what one command selects, so a command that selected less (the library
# package alone, say) would build the library once more. Clippy
# takes the same profile so that the build scripts and proc macros it builds serve the tests
# too (the dev profile optimises them, which made this step three times as long).
step "cargo clippy (ci profile)"
cargo clippy --locked --profile ci --workspace --all-targets -- -D warnings

step "the library's dependencies: none of the command-line program's own"
# The program's own dependencies are those cli/Cargo.toml declares other than the library and
# the dependencies shared through the workspace; `cargo tree` of the library (what the C
# library's build compiles) must name none of them.
cli_own=$(awk '/^\[/ { deps = ($0 == "[dependencies]") }
  deps && /^[A-Za-z0-9_-]+ *=/ && !/workspace *= *true/ && !/^graspmc *=/ { print $1 }' cli/Cargo.toml)
[ -n "$cli_own" ] || { echo "error: found no dependency of its own in cli/Cargo.toml" >&2; exit 1; }
library_tree=$(cargo tree --locked -e normal --package graspmc --prefix none --format '{p}' | cut -d' ' -f1 | sort -u)
for dependency in $cli_own; do
  if grep -qxF "$dependency" <<<"$library_tree"; then
    echo "error: the library depends on $dependency, a dependency of the command-line program only:" >&2
    cargo tree --locked -e normal --package graspmc --invert "$dependency" >&2
    exit 1
  fi
done
echo "the library's $(wc -l <<<"$library_tree") packages include none of: $(echo $cli_own)"

step "Rust tests: unit, integration, header drift, and the long statistical tests (ci profile)"
# cargo-nextest, where installed, runs the tests of all binaries side by side, so the long
# single-threaded ones overlap (187 against 221 s on 2 cores); cargo test otherwise.
if cargo nextest --version >/dev/null 2>&1; then
  cargo nextest run --locked --cargo-profile ci --workspace --run-ignored all --no-fail-fast
  cargo test --locked --profile ci --workspace --doc
else
  cargo test --locked --profile ci --workspace -- --include-ignored
fi

step "benchmarks and examples build (they are run by hand: cargo bench)"
cargo build --locked --profile ci --workspace --benches --examples

# Waited for here, before the steps that run jobs in parallel (their `wait` would reap it).
wait "$python_deps" || { cat "$python_deps_log"; echo "error: installing the Python tests' packages failed" >&2; exit 1; }
rm -f "$python_deps_log"

step "fuzzing: each cargo-fuzz target of fuzz/ for ${GRASPMC_FUZZ_SECONDS:=10} s from its seeds"
# cargo-fuzz builds with nightly-only flags (sanitizer coverage); RUSTC_BOOTSTRAP=1 lets the
# stable compiler take them. Here without AddressSanitizer, which makes the build half as long
# again (2.6 against 4 min on 2 cores), and at opt-level 1, which builds in 2.3 min and runs
# 80-90 % of opt-level 3's executions: a smoke run; by hand, `cargo fuzz run` has ASan and
# opt-level 3. Any crash, panic, hang (-timeout) or memory blow-up (-rss_limit_mb) fails here
# and leaves the input in fuzz/artifacts/<target>/: fix the library and commit the input under
# tests/data/fuzz-regressions/<target>/, which tests/fuzz_regressions.rs replays.
command -v cargo-fuzz >/dev/null || cargo install --locked cargo-fuzz
cargo fmt --manifest-path fuzz/Cargo.toml --all -- --check
fuzz() {
  (cd fuzz && CARGO_PROFILE_RELEASE_OPT_LEVEL=1 RUSTC_BOOTSTRAP=1 \
    cargo fuzz "$1" --sanitizer none --codegen-units 16 "${@:2}")
}
fuzz build
# fuzz_target TARGET: runs one target from its corpus and seeds; libFuzzer uses one core, so
# the targets run $jobs at a time. Its random seed is fixed (GRASPMC_FUZZ_SEED, 1), so that a
# failure here comes back on the next run; 0 lets libFuzzer pick one.
fuzz_target() {
  local log
  log=$(mktemp)
  mkdir -p "fuzz/corpus/$1"
  if ! fuzz run "$1" "corpus/$1" "seeds/$1" -- -max_total_time="$GRASPMC_FUZZ_SECONDS" \
    -seed="${GRASPMC_FUZZ_SEED:-1}" -timeout=10 -rss_limit_mb=2048 -max_len=8192 -print_final_stats=1 \
    >"$log" 2>&1; then
    tail -n 60 "$log" && rm -f "$log"
    echo "error: the fuzz target $1 failed; its input is in fuzz/artifacts/$1/" >&2
    return 1
  fi
  echo "$1: $(grep -oE '^stat::number_of_executed_units: [0-9]+' "$log" | grep -oE '[0-9]+$') runs, $(grep -cE '^#[0-9]+.*NEW ' "$log") new inputs"
  rm -f "$log"
}
mapfile -t fuzz_runs < <(cd fuzz && cargo fuzz list | sed 's/^/fuzz_target /')
in_parallel "${fuzz_runs[@]}"

# The C library is the tests' build: the same target folder, profile and selection (the library
# alone would resolve the dependencies' features without the dev-dependencies' and the
# program's, and so rebuild nalgebra, parry and the library: 95 CPU-seconds).
cmake_common=(-DGRASPMC_CARGO_TARGET_DIR="$root/target" -DGRASPMC_CARGO_PROFILE=ci
  "-DGRASPMC_CARGO_SELECTION=--workspace;--all-targets")

step "C/C++ tests with AddressSanitizer and UBSan"
cmake -S . -B build/asan -DCMAKE_BUILD_TYPE=Debug -DGRASPMC_SANITIZE=ON "${cmake_common[@]}" >/dev/null
cmake --build build/asan -j"$jobs"
ctest --test-dir build/asan --output-on-failure -j"$jobs"

step "C/C++ tests under valgrind memcheck"
cmake -S . -B build/valgrind -DCMAKE_BUILD_TYPE=Release -DGRASPMC_VALGRIND=ON "${cmake_common[@]}" >/dev/null
cmake --build build/valgrind -j"$jobs"
ctest --test-dir build/valgrind --output-on-failure -j"$jobs"

step "install, then build examples-c with find_package(GraspMC) and with pkg-config"
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
cmake --install build/valgrind --prefix "$prefix/usr" >/dev/null
test -L "$prefix/usr/lib/libgraspmc.so" && test -L "$prefix/usr/lib/libgraspmc.so.0.2"
test -f "$prefix/usr/include/graspmc.h" && test -f "$prefix/usr/include/graspmc.hpp"
cmake -S examples-c -B "$prefix/examples" -DCMAKE_PREFIX_PATH="$prefix/usr" -DCMAKE_BUILD_TYPE=Release \
  -DGRASPMC_REQUIRE_DART=ON -DGRASPMC_REQUIRE_BULLET=ON >/dev/null
cmake --build "$prefix/examples" -j"$jobs"
# check_lines EXPECTED PROGRAM...: runs PROGRAM, shows its output, fails unless every line of
# EXPECTED is one of its lines.
check_lines() {
  local expected=$1 output line
  shift
  output=$("$@")
  echo "$output"
  while IFS= read -r line; do
    grep -qxF "$line" <<<"$output" || { echo "error: '$*' did not print: $line" >&2; exit 1; }
  done <<<"$expected"
}
expected_c="grasp in world: position 0.500000 0.000000 0.900000 orientation (w x y z) 0.000000 0.707107 0.707107 0.000000"
# The C++ example: ε of the grasps of a cube a contact callback reports.
expected_cxx="centred grasp: valid, 8 contacts, epsilon 0.102062
off-centre grasp: valid, 4 contacts, epsilon 0.066177
turned grasp: no contact, 0 contacts, epsilon 0.000000"
check_lines "$expected_c" "$prefix/examples/map_grasp"
check_lines "$expected_cxx" "$prefix/examples/evaluate_grasp"
# The learner through the C API on the bundled plate, and over a quality function of the
# caller's own (which checks its own grasps and fails otherwise).
learned=$("$prefix/examples/learn_grasps" plate 300)
echo "$learned"
grep -qxF "plate: 5 demonstrations" <<<"$learned" && grep -qE "^[1-9][0-9]* distinct grasps in 300 iterations" <<<"$learned" \
  || { echo "error: learn_grasps did not learn grasps of the plate" >&2; exit 1; }
"$prefix/examples/quality_callback"
# The contact-callback evaluator on DART: it fails by itself unless the two evaluators agree on
# 90% of its seeded poses and the built-in evaluator calls 80% of the grasps learned on DART valid.
dart_run=$("$prefix/examples/dart_evaluator" 300)
echo "$dart_run"
grep -qxF "5 demonstrations (built-in evaluator)" <<<"$dart_run" \
  && grep -qE "^agreement over 300 seeded poses: " <<<"$dart_run" \
  && grep -qE "^learned grasps the built-in evaluator also calls valid: [1-9][0-9]* of " <<<"$dart_run" \
  || { echo "error: dart_evaluator did not compare the evaluators and learn grasps on DART" >&2; exit 1; }
export PKG_CONFIG_PATH="$prefix/usr/lib/pkgconfig"
# shellcheck disable=SC2046 # word splitting of the pkg-config flags is intended
cc -std=c11 -Wall -Wextra -Werror examples-c/map_grasp.c -o "$prefix/map_grasp_pc" $(pkg-config --cflags --libs graspmc)
LD_LIBRARY_PATH="$prefix/usr/lib" check_lines "$expected_c" "$prefix/map_grasp_pc"
# shellcheck disable=SC2046
c++ -std=c++17 -Wall -Wextra -Wpedantic -Werror examples-c/evaluate_grasp.cpp -o "$prefix/evaluate_grasp_pc" \
  $(pkg-config --cflags --libs graspmc)
LD_LIBRARY_PATH="$prefix/usr/lib" check_lines "$expected_cxx" "$prefix/evaluate_grasp_pc"
# shellcheck disable=SC2046
cc -std=c11 -static-libgcc examples-c/map_grasp.c -o "$prefix/map_grasp_static" \
  $(pkg-config --cflags graspmc) "$prefix/usr/lib/libgraspmc.a" $(pkg-config --libs-only-l --static graspmc | sed 's/-lgraspmc//')
check_lines "$expected_c" "$prefix/map_grasp_static"

step "the Bullet contact evaluator example and the learner on it"
bullet_run=$("$prefix/examples/bullet_evaluator")
echo "$bullet_run"
grep -qE "^learner on the Bullet evaluator: [1-5] demonstrations, [1-9][0-9]* grasps in 300 iterations" <<<"$bullet_run" \
  || { echo "error: the learner did not learn grasps on the Bullet evaluator" >&2; exit 1; }

step "every example under valgrind memcheck, and the Bullet agreement there"
# Against the installed library: any memory error or definite leak fails. The learners run 20
# iterations here (learn_grasps on the pan, whose demonstrations are found quickest; the Bullet
# one after a sketch of 100 proposals): the same calls, a fraction of the time.
# bullet_agreement runs its 1000 seeded poses only here, and exits 1 below 96 % valid/invalid
# agreement or 97 % of the both-valid poses with contacts within 1 mm of the other's patch.
# memcheck EXAMPLE ARGUMENTS...: runs an installed example under memcheck.
memcheck() {
  local example=$1
  shift
  valgrind -q --error-exitcode=1 --leak-check=full --errors-for-leak-kinds=definite,indirect \
    "$prefix/examples/$example" "$@"
}
in_parallel "memcheck bullet_agreement --show 0" "memcheck dart_evaluator 20" \
  "memcheck bullet_evaluator --iterations 20 --sketch 100" "memcheck learn_grasps pan 20" "memcheck map_grasp" \
  "memcheck evaluate_grasp" "memcheck quality_callback"

# Last: maturin builds the PyO3 crate with the extension-module setting, which the cargo builds
# above do not have, so here it is rebuilt once (the library is not).
step "the Python package: pip install . (ci profile) into a venv, then pytest"
GRASPMC_BIN="$root/target/ci/graspmc" bash scripts/test-python.sh

step "done: every step passed in $((SECONDS - started)) s"
