#!/usr/bin/env bash
# Installs every Debian package geotraj's build, tests and tools need. Idempotent:
# packages already present are left alone, missing ones are installed with apt-get.
# Nothing is downloaded from anywhere but Debian's archive, nothing is vendored.
set -euo pipefail

packages=(
    # build
    build-essential cmake pkg-config
    # libraries
    liblcm-dev liblcm-bin libglib2.0-dev libeigen3-dev libsqlite3-dev sqlite3
    libspdlog-dev libfmt-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
    # map frames: PROJ and its data (proj.db, the EGM96 geoid grid egm96_15.gtx)
    libproj-dev proj-data
    # tests and benchmarks
    libgtest-dev libgmock-dev libbenchmark-dev libgeographiclib-dev
    # LCM tests run in their own network namespace
    iproute2 util-linux procps
    # report test: headless Chromium loads `geotraj report`'s HTML (run with --no-sandbox
    # --disable-gpu, so neither chromium-sandbox nor the GPU drivers it recommends are needed;
    # chromium pulls in a font through fontconfig, DejaVu is named so the text is readable)
    chromium fonts-dejavu-core
)

missing=()
for p in "${packages[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
        missing+=("$p")
    fi
done

if [ ${#missing[@]} -eq 0 ]; then
    echo "install-deps: all ${#packages[@]} packages present"
    exit 0
fi

echo "install-deps: installing ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
    echo "install-deps: must run as root to install packages" >&2
    exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install-deps: done"
