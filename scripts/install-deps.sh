#!/usr/bin/env bash
# Installs the system packages pushbench needs on a fresh Debian machine: Chipmunk2D
# (gym_pusht's physics engine, Debian's libchipmunk-dev 7.0.3) and Chromium (Debian's
# `chromium`, for the web app's end-to-end browser test). Idempotent.
set -euo pipefail
missing=()
if [ ! -e /usr/lib/x86_64-linux-gnu/libchipmunk.a ] && [ ! -e /usr/include/chipmunk/chipmunk.h ]; then
  missing+=(libchipmunk-dev)
fi
if [ ! -x /usr/bin/chromium ]; then
  missing+=(chromium)
fi
if [ "${#missing[@]}" -gt 0 ]; then
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}"
fi
