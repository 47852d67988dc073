#!/usr/bin/env bash
# Installs what pushbench needs on a fresh Debian machine. Idempotent.
# - Chipmunk2D 7.0.3 (gym_pusht's physics engine): Debian's source package `chipmunk` (the
#   upstream release plus Debian's build patches, the same code as `libchipmunk-dev`), unpacked
#   into third_party/chipmunk (git-ignored) with `apt-get source`; crates/pushbench-sim's build.rs
#   compiles it with -O2 -DNDEBUG and links it statically (Debian's binary package is a debug
#   build whose sanity checks cost ~12% of a step). deb-src is enabled for this if it is not.
# - Chromium (Debian's `chromium`, for the web app's end-to-end browser test), with apt-get.
# - MuJoCo (the arms world, crates/pushbench-arms): libmujoco.so from the PyPI wheel `mujoco`
#   of exactly the version the locked mujoco-rs crate is built for (its version's `+mj-X.Y.Z`),
#   unpacked into third_party/mujoco/lib (git-ignored). .cargo/config.toml points mujoco-rs
#   there and the arms crates add it as an rpath, so nothing needs to be set by hand.
set -euo pipefail
cd "$(dirname "$0")/.."

SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"

CHIPMUNK_VERSION="7.0.3"
CHIPMUNK_DIR="third_party/chipmunk"
# The version chipmunk.h declares, as X.Y.Z (empty if there is no header).
chipmunk_version() {
  sed -n 's/^#define CP_VERSION_\(MAJOR\|MINOR\|RELEASE\) \([0-9]*\)$/\2/p' \
    "$1/include/chipmunk/chipmunk.h" 2>/dev/null | paste -sd.
}
if [ "$(chipmunk_version "$CHIPMUNK_DIR")" != "$CHIPMUNK_VERSION" ]; then
  if ! command -v dpkg-source >/dev/null; then
    $SUDO apt-get update -qq
    $SUDO apt-get install -y -qq dpkg-dev
  fi
  SRC_LIST=/etc/apt/sources.list.d/pushbench-deb-src.sources
  if ! apt-get source --print-uris -qq chipmunk >/dev/null 2>&1; then
    # Enable the source archive of the suite the machine already uses.
    SUITE="$(. /etc/os-release && echo "$VERSION_CODENAME")"
    printf '%s\n' "Types: deb-src" "URIs: http://deb.debian.org/debian" "Suites: $SUITE" \
      "Components: main" "Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg" \
      | $SUDO tee "$SRC_LIST" >/dev/null
    $SUDO apt-get update -qq
  fi
  SRC_TMP="$(mktemp -d)"
  trap 'rm -rf "$SRC_TMP"' EXIT
  (
    cd "$SRC_TMP"
    # Download into a scratch folder, then unpack with Debian's patches applied.
    apt-get source -qq --download-only "chipmunk"
    dsc=(chipmunk_"$CHIPMUNK_VERSION"-*.dsc)
    if [ ! -e "${dsc[0]}" ]; then
      echo "install-deps: the chipmunk source package is not version $CHIPMUNK_VERSION:" >&2
      ls "$SRC_TMP" >&2
      exit 1
    fi
    dpkg-source -x "${dsc[0]}" src >/dev/null
  )
  if [ "$(chipmunk_version "$SRC_TMP/src")" != "$CHIPMUNK_VERSION" ]; then
    echo "install-deps: the unpacked Chipmunk is not $CHIPMUNK_VERSION" >&2
    exit 1
  fi
  mkdir -p third_party
  rm -rf "$CHIPMUNK_DIR"
  mv "$SRC_TMP/src" "$CHIPMUNK_DIR"
  rm -rf "$SRC_TMP"
  trap - EXIT
fi

if [ ! -x /usr/bin/chromium ]; then
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq chromium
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
