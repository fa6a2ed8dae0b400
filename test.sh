#!/usr/bin/env bash
# Every test of wmr, as CI runs them: the Rust workspace (unit, integration, property and
# doc tests; the C example through the C ABI), the no_std build of the controllers, and a
# build of the benches. Run from anywhere: ./test.sh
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
echo "all tests passed"
