#!/usr/bin/env bash
# Runs every test of the workspace on a fresh machine: formatting, lints, the Rust tests
# (optimised: the statistical ocean tests synthesise many seas) and a smoke run of each
# criterion bench. It installs what it needs itself.
set -euo pipefail
cd "$(dirname "$0")/.."

step() { printf '\n==> %s\n' "$*"; }

if ! command -v cargo >/dev/null 2>&1; then
    step "installing the Rust toolchain (rustup)"
    curl --proto '=https' --tlsv1.2 -sSf https://sh.rustup.rs | sh -s -- -y --profile minimal
    # shellcheck disable=SC1091
    . "$HOME/.cargo/env"
fi
for component in rustfmt clippy; do
    if ! cargo "${component/rustfmt/fmt}" --version >/dev/null 2>&1; then
        step "adding rustup component $component"
        rustup component add "$component"
    fi
done

step "cargo fmt --check"
cargo fmt --all -- --check

step "cargo clippy --workspace -- -D warnings"
cargo clippy --workspace --all-targets -- -D warnings

step "benches, one quick pass each (cargo bench -- --test)"
cargo bench --workspace --exclude aeolus-pyaeolus -- --test

step "cargo test (release)"
log=$(mktemp)
set +e
cargo test --release --workspace --exclude aeolus-pyaeolus 2>&1 | tee "$log"
status=${PIPESTATUS[0]}
set -e
read -r passed failed < <(awk '/^test result:/ {
    for (i = 1; i < NF; i++) { if ($(i+1) ~ /^passed/) p += $i; if ($(i+1) ~ /^failed/) f += $i }
} END { print p + 0, f + 0 }' "$log")
rm -f "$log"
printf '\nrust: %s passed, %s failed\n' "$passed" "$failed"
exit "$status"
