#!/usr/bin/env bash
# Installs every system and Python dependency of the project on Debian 12.
# Idempotent and quick when everything is already there: apt runs only for
# missing packages, pip only when requirements.txt or pyproject.toml changed
# or the venv's tools are not this checkout's.
set -euo pipefail
cd "$(dirname "$0")/.."

APT_PACKAGES=(
  build-essential pkg-config zip unzip
  libode-dev libccd-dev liblcm-dev liblcm-bin libglib2.0-dev
  libcriterion-dev libexpat1-dev libzip-dev zlib1g-dev libyaml-dev libjansson-dev
  gcc-arm-none-eabi libnewlib-arm-none-eabi
  clang libclang-rt-14-dev valgrind
  python3-venv libpython3.11
  openjdk-17-jdk-headless maven
  libtbb12
  xvfb xauth
  chromium ffmpeg
)

missing=()
for p in "${APT_PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "deps: installing Debian packages: ${missing[*]}"
  if [ "$(id -u)" -ne 0 ]; then
    echo "deps: error: need root to install ${missing[*]} (run 'sudo make deps')" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

VENV=${VENV:-.venv}
stamp="$VENV/.requirements.stamp"
if [ ! -x "$VENV/bin/python" ]; then
  echo "deps: creating Python venv in $VENV"
  python3 -m venv "$VENV"
fi
if [ ! -f "$stamp" ] || ! cmp -s requirements.txt "$stamp"; then
  echo "deps: installing Python packages from requirements.txt"
  "$VENV/bin/pip" install -q --disable-pip-version-check -r requirements.txt
  cp requirements.txt "$stamp"
fi
# The project's tools as an editable package of the venv (pyproject.toml), so
# `python -m sweep` and `dask worker` find them with no PYTHONPATH. The venv
# holds this checkout's path (the package is its tools/ folder); nothing the
# tools write does.
pkg_stamp="$VENV/.pyproject.stamp"
if ! cmp -s pyproject.toml "$pkg_stamp" || ! "$VENV/bin/python" -I -c 'import os, sys, sweep
sys.exit(os.path.realpath(sweep.__file__) != os.path.realpath(sys.argv[1]))' tools/sweep/__init__.py 2>/dev/null; then
  echo "deps: installing the project's tools into $VENV (pip install -e .)"
  "$VENV/bin/pip" install -q --disable-pip-version-check -e .
  cp pyproject.toml "$pkg_stamp"
fi
echo "deps: ok"
