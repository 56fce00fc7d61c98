#!/usr/bin/env bash
# Runs every test of the workspace on a fresh machine: formatting, lints, the Rust tests
# (optimised: the statistical ocean tests synthesise many seas), a smoke run of each
# criterion bench, the GPU ocean's parity test on wgpu (Mesa's software Vulkan, installed
# when apt is there and it is missing), and the Python package: its wheel built with maturin in a virtual
# environment, its type stubs checked against it (mypy.stubtest) and its pytest suite. It
# installs what it needs itself.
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

# wgpu needs an adapter: `aeolus render` (built by default) and the GPU tests run on Mesa's
# software Vulkan where there is no GPU.
step "Mesa's software Vulkan (for wgpu where there is no GPU)"
if command -v apt-get >/dev/null 2>&1 && ! ls /usr/share/vulkan/icd.d/lvp_icd*.json >/dev/null 2>&1; then
    apt-get install -y -qq mesa-vulkan-drivers libvulkan1 >/dev/null 2>&1 \
        || { apt-get update -qq && apt-get install -y -qq mesa-vulkan-drivers libvulkan1 >/dev/null; } \
        || echo "could not install mesa-vulkan-drivers and libvulkan1"
fi
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-$(mktemp -d)}
chmod 700 "$XDG_RUNTIME_DIR"
export MESA_SHADER_CACHE_DIR=$PWD/target/mesa-shader-cache
mkdir -p "$MESA_SHADER_CACHE_DIR"

step "cargo fmt --check"
cargo fmt --all -- --check

step "cargo clippy --workspace -- -D warnings (and the GPU ocean's feature)"
cargo clippy --workspace --all-targets -- -D warnings
cargo clippy -p aeolus-ocean -p aeolus-sim -p aeolus-cli -p aeolus-render --all-targets \
    --features aeolus-ocean/gpu,aeolus-sim/gpu,aeolus-sim/render,aeolus-cli/gpu,aeolus-render/gpu -- -D warnings

step "benches, one quick pass each (cargo bench -- --test)"
cargo bench --workspace --exclude aeolus-pyaeolus -- --test

# The camera's rasteriser and `aeolus render` run here: the command line's default
# feature `render` builds aeolus-render with wgpu.
step "cargo test (release)"
log=$(mktemp)
set +e
cargo test --release --workspace --exclude aeolus-pyaeolus 2>&1 | tee "$log"
status=${PIPESTATUS[0]}
set -e

step "GPU: the ocean's parity test on wgpu (Mesa's software Vulkan where there is no GPU)"
set +e
cargo test --release -p aeolus-ocean --features gpu --test gpu_matches_cpu -- --nocapture 2>&1 | tee -a "$log"
gpu_status=${PIPESTATUS[0]}
set -e
if [ "$status" -eq 0 ]; then status=$gpu_status; fi
read -r passed failed < <(awk '/^test result:/ {
    for (i = 1; i < NF; i++) { if ($(i+1) ~ /^passed/) p += $i; if ($(i+1) ~ /^failed/) f += $i }
} END { print p + 0, f + 0 }' "$log")
rm -f "$log"

step "python: a virtual environment with maturin, pytest, Gymnasium, PettingZoo, PyTorch, SB3, Ray RLlib"
venv=target/pyenv
python=${PYTHON:-python3}
if [ ! -x "$venv/bin/python" ]; then
    if ! "$python" -m venv "$venv"; then
        # Debian's python3 ships venv separately.
        if command -v apt-get >/dev/null 2>&1; then
            apt-get update -qq && apt-get install -y -qq python3-venv python3-dev
        fi
        "$python" -m venv "$venv"
    fi
fi
# PyTorch from the registry is the CUDA build (about 3 GB); it runs on the CPU.
"$venv/bin/python" -m pip install -q "maturin>=1.16,<1.17" "pytest>=7" "gymnasium>=1.0,<2" \
    "pettingzoo>=1.24" "numpy>=1.24" "torch>=2.0" "safetensors>=0.4" "tensorboard>=2.10" \
    "tqdm>=4" "stable-baselines3>=2.0" "mypy>=1.10" "mcap>=1.1" "supersuit>=3.9" "vermin>=1.6" \
    "pycocotools>=2.0" "ray[rllib]>=2.50,<3"

step "python: build the wheel (maturin) and install it"
rm -rf target/wheels
"$venv/bin/maturin" build --release -m crates/pyaeolus/Cargo.toml -i "$venv/bin/python" -o target/wheels
# The distribution was called `aeolus` before it became `aeolus-usv`: an old venv's copy
# would shadow the new one's files.
"$venv/bin/python" -m pip uninstall -q -y aeolus >/dev/null 2>&1 || true
"$venv/bin/python" -m pip install -q --force-reinstall target/wheels/aeolus_usv-*.whl

step "python: the type stubs match the extension module (mypy.stubtest)"
# From outside the source tree, so that the installed package is what is checked.
set +e
(cd target && "$OLDPWD/$venv/bin/python" -m mypy.stubtest aeolus._aeolus)
stub_status=$?
set -e

step "python: the package holds to its Python 3.11 floor (mypy --python-version 3.11, vermin)"
# The floor is 3.11 (3.10 reached its end of life in October 2026), the CPython of Debian
# bookworm, so the tests below run on it where the machine's python3 is that one (they
# say which they ran on). The wheel is abi3 (cp311-abi3): mypy checks the package against
# 3.11's standard library and typing, vermin every construct and module against 3.11, for
# the newer interpreters a machine may have instead.
set +e
(cd target && "$OLDPWD/$venv/bin/python" -m mypy --python-version 3.11 --ignore-missing-imports -p aeolus) \
    && "$venv/bin/vermin" --target=3.11- --violations --eval-annotations --no-tips crates/pyaeolus/python/aeolus
floor_status=$?
set -e

step "python: pytest on $("$venv/bin/python" -c 'import platform; print("CPython", platform.python_version())')"
log=$(mktemp)
set +e
# From outside the source tree, so that the installed package is what is imported.
# The recording tests drive the command line built by cargo test above.
export AEOLUS_BIN=$PWD/target/release/aeolus
(cd target && "$OLDPWD/$venv/bin/python" -m pytest -q -p no:cacheprovider "$OLDPWD/crates/pyaeolus/tests") 2>&1 | tee "$log"
py_status=${PIPESTATUS[0]}
set -e
# pytest's last line: "N passed, M failed, K errors in …" (any part may be missing).
read -r py_passed py_failed < <(awk '/ in [0-9.]+s/ {
    p = 0; f = 0
    for (i = 1; i < NF; i++) {
        if ($(i+1) ~ /^passed/) p = $i
        if ($(i+1) ~ /^(failed|error)/) f += $i
    }
} END { print p + 0, f + 0 }' "$log")
rm -f "$log"
printf '\nrust: %s passed, %s failed\n' "$passed" "$failed"
printf 'python: %s passed, %s failed\n' "$py_passed" "$py_failed"
if [ "$status" -ne 0 ]; then exit "$status"; fi
if [ "$stub_status" -ne 0 ]; then
    echo "the stubs of aeolus._aeolus (crates/pyaeolus/python/aeolus/_aeolus.pyi) have drifted"
    exit "$stub_status"
fi
if [ "$floor_status" -ne 0 ]; then
    echo "the Python package needs more than its floor, Python 3.11 (mypy or vermin above)"
    exit "$floor_status"
fi
exit "$py_status"
