#!/usr/bin/env bash
# The Python package's tests, in a venv (target/py-venv):
#   scripts/test-python.sh deps   creates the venv and installs python/requirements-test.txt
#                                 (mostly downloads: test-all.sh runs it beside the Rust build)
#   scripts/test-python.sh        then `pip install .` with the ci profile and the workspace's
#                                 target folder, so that maturin builds only the PyO3 crate
#                                 python/ over the library the Rust tests built, and pytest on
#                                 python/tests (the local Ray cluster tests and the
#                                 command line's `graspmc dataset` included)
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
venv="$root/target/py-venv"
pip=("$venv/bin/pip" --quiet --disable-pip-version-check)
if [ ! -x "$venv/bin/python" ] || [ "${1:-}" = deps ]; then
  [ -x "$venv/bin/python" ] || python3 -m venv "$venv"
  "${pip[@]}" install -r python/requirements-test.txt
fi
[ "${1:-}" = deps ] && exit 0
# The build backend (maturin) comes from PyPI in pip's isolated build environment, as for
# `pip install .` on a fresh machine.
MATURIN_PEP517_ARGS="--profile ci --locked" "${pip[@]}" install --no-deps --force-reinstall .
# `graspmc dataset` of the command line runs the package: its test needs the binary.
# test-all.sh names the one its Rust tests built (GRASPMC_BIN); run alone, this builds it
# (selecting the CLI package alone resolves other features, so test-all.sh must not).
if [ -z "${GRASPMC_BIN:-}" ]; then
  cargo build --locked --profile ci --package graspmc-cli --bin graspmc
  export GRASPMC_BIN="$root/target/ci/graspmc"
fi
# From the tests' folder, so that `import graspmc` is the installed package.
cd "$root/python/tests"
"$venv/bin/python" -m pytest -q -p no:cacheprovider .
