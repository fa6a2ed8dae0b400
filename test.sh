#!/usr/bin/env bash
# Every test of wmr, as CI runs them: the Rust workspace (unit, integration, property and
# doc tests; the C example through the C ABI), the no_std build of the controllers, a build
# of the benches, and the Python package's tests (pytest, in a virtual environment under
# target/venv). Run from anywhere: ./test.sh
set -euo pipefail
cd "$(dirname "$0")"

echo "== cargo test (workspace, release)"
cargo test --workspace --release

echo "== the controllers without std (no_std, libm)"
cargo build -p wmr-controllers --no-default-features --release
if cargo tree -p wmr-controllers --no-default-features -e features | grep -q 'feature "std"'; then
    echo "error: a dependency of wmr-controllers enables std without the std feature" >&2
    exit 1
fi

echo "== the benches build"
cargo bench --workspace --no-run
echo "== the Python package (pip install ./python, pytest)"
# One virtual environment, reused; the pinned dependencies of python/requirements-dev.txt.
# The extension builds into the workspace's target folder, reusing what cargo test compiled.
venv=target/venv
[ -x "$venv/bin/python" ] || python3 -m venv "$venv"
"$venv/bin/python" -m pip install --quiet --disable-pip-version-check -r python/requirements-dev.txt
# The extension's crates fetched first (retried: the registry is the one network this needs).
CARGO_NET_RETRY=10 cargo fetch --manifest-path python/Cargo.toml
# The build's whole output goes to target/python-build.log; on a failure its end is printed
# (pip's own summary cuts cargo's error off), with the disk space left.
log=target/python-build.log
if ! PATH="$PWD/$venv/bin:$PATH" CARGO_TARGET_DIR="$PWD/target" "$venv/bin/python" -m pip install -v --disable-pip-version-check \
    --no-build-isolation --force-reinstall --no-deps ./python >"$log" 2>&1; then
    echo "error: building the Python extension failed; the end of $log:" >&2
    tail -n 60 "$log" >&2
    df -h . >&2
    exit 1
fi
WMR_BIN="$PWD/target/release/wmr" "$venv/bin/python" -m pytest -q python/tests
echo "all tests passed"
