#!/usr/bin/env bash
# The programs deploy/demo.sh runs from the build tree exist there after a build: a moved
# target (as when client/ was split by role) must not leave the README's first command broken.
# Usage: demo_paths_test.sh REPO BUILD_DIR
set -euo pipefail
repo="$1"
build="$2"
paths=$(grep -oE '"\$repo/build/[^"]+"' "$repo/deploy/demo.sh" | tr -d '"' | sed "s|\$repo/build|$build|")
if [ -z "$paths" ]; then
    echo "demo_paths_test: deploy/demo.sh names no program under \$repo/build" >&2
    exit 1
fi
status=0
for p in $paths; do
    if [ -x "$p" ]; then
        echo "ok: $p"
    else
        echo "deploy/demo.sh runs $p, which the build did not make" >&2
        status=1
    fi
done
exit $status
