#!/usr/bin/env bash
# Installs what pushbench needs on a fresh Debian machine. Idempotent.
# - Chipmunk2D (gym_pusht's physics engine, Debian's libchipmunk-dev 7.0.3), with apt-get.
# - MuJoCo (the arms world, crates/pushbench-arms): libmujoco.so from the PyPI wheel `mujoco`
#   of exactly the version the locked mujoco-rs crate is built for (its version's `+mj-X.Y.Z`),
#   unpacked into third_party/mujoco/lib (git-ignored). .cargo/config.toml points mujoco-rs
#   there and the arms crates add it as an rpath, so nothing needs to be set by hand.
set -euo pipefail
cd "$(dirname "$0")/.."

if [ ! -e /usr/lib/x86_64-linux-gnu/libchipmunk.a ] && [ ! -e /usr/include/chipmunk/chipmunk.h ]; then
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq libchipmunk-dev
fi

MUJOCO_VERSION="$(grep -A1 '^name = "mujoco-rs"$' Cargo.lock | sed -n 's/^version = ".*+mj-\(.*\)"$/\1/p')"
if [ -z "$MUJOCO_VERSION" ]; then
  echo "install-deps: no mujoco-rs in Cargo.lock" >&2
  exit 1
fi
MUJOCO_LIB_DIR="third_party/mujoco/lib"
if [ ! -e "$MUJOCO_LIB_DIR/libmujoco.so.$MUJOCO_VERSION" ]; then
  PYTHON="$(command -v python3 || command -v python)"
  WHEEL_DIR="$(mktemp -d)"
  trap 'rm -rf "$WHEEL_DIR"' EXIT
  # The shared library is the same in every CPython wheel of a release: pin one tag so the
  # download does not depend on the local interpreter.
  "$PYTHON" -m pip download --quiet --no-deps --only-binary=:all: \
    --python-version 3.11 --implementation cp --abi cp311 \
    --platform "manylinux_2_28_$(uname -m)" \
    "mujoco==$MUJOCO_VERSION" -d "$WHEEL_DIR"
  mkdir -p "$MUJOCO_LIB_DIR"
  "$PYTHON" - "$WHEEL_DIR" "$MUJOCO_LIB_DIR" "$MUJOCO_VERSION" <<'PY'
import glob, os, sys, zipfile
wheel_dir, lib_dir, version = sys.argv[1:]
(wheel,) = glob.glob(os.path.join(wheel_dir, "mujoco-*.whl"))
name = f"libmujoco.so.{version}"
with zipfile.ZipFile(wheel) as z:
    data = z.read(f"mujoco/{name}")
tmp = os.path.join(lib_dir, name + ".part")
with open(tmp, "wb") as f:
    f.write(data)
os.chmod(tmp, 0o755)
os.replace(tmp, os.path.join(lib_dir, name))
PY
  ln -sf "libmujoco.so.$MUJOCO_VERSION" "$MUJOCO_LIB_DIR/libmujoco.so"
fi
