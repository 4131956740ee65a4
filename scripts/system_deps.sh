#!/usr/bin/env bash
# Installs the Debian packages the build needs, only those missing:
# libclang-dev (fmi-sys generates its FMI 2.0 bindings with bindgen), zip (packs
# the FMU), python3-venv (where Python's venv/ensurepip are missing).
set -euo pipefail

need=()
if command -v dpkg >/dev/null 2>&1; then
    dpkg -s libclang-dev >/dev/null 2>&1 || need+=(libclang-dev)
fi
command -v zip >/dev/null 2>&1 || need+=(zip)
python3 -c "import venv, ensurepip" >/dev/null 2>&1 || need+=(python3-venv)

if [ ${#need[@]} -gt 0 ]; then
    if ! command -v apt-get >/dev/null 2>&1; then
        echo "missing: ${need[*]} (and no apt-get to install them)" >&2
        exit 1
    fi
    SUDO=""
    if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
    echo "installing ${need[*]}"
    $SUDO apt-get update
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y "${need[@]}"
fi
