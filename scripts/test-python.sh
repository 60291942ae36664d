#!/usr/bin/env bash
# The Python package's tests: `pip install .` into a venv (target/py-venv) with the ci profile
# and the workspace's target folder, so the library the Rust tests built is not compiled
# again (maturin builds only the PyO3 crate python/), then pytest on python/tests, the local
# Ray cluster tests of graspmc.dataset included.
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
venv="$root/target/py-venv"
[ -x "$venv/bin/python" ] || python3 -m venv "$venv"
# The build backend comes from PyPI in pip's isolated build environment; the tests' own
# packages (pytest, h5py, ray) through the `test` extra.
MATURIN_PEP517_ARGS="--profile ci --locked" "$venv/bin/pip" install --quiet --disable-pip-version-check ".[test]"
# From outside the repository, so that `import graspmc` is the installed wheel.
cd "$root/python/tests"
"$venv/bin/python" -m pytest -q -p no:cacheprovider .
