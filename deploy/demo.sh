#!/usr/bin/env bash
# The main job end to end, the README's first command: installs what is missing, builds,
# then inside a private network namespace (LCM multicast on loopback only, no real network
# touched) starts geotrajd on a fresh SQLite file, simulates a 10-minute survey flight into an
# LCM log file, replays it with lcm-logplayer, waits for the solution geotrajd computes when
# the mission closes, prints its summary and its accuracy against the simulator's truth, and
# stops geotrajd. Run as root (installing packages and `unshare -n` need it).
#
#     bash deploy/demo.sh            # files in a new /tmp/geotraj-demo.XXXXXX
#     GEOTRAJ_DEMO_DIR=DIR bash deploy/demo.sh
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
lcm_url="udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304"
mission="demo-flight"

if [ "${1:-}" != "--inside-netns" ]; then
    bash "$repo/deploy/install-deps.sh"
    cmake -S "$repo" -B "$repo/build" >/dev/null
    cmake --build "$repo/build" -j2 --target geotraj geotrajd
    work="${GEOTRAJ_DEMO_DIR:-$(mktemp -d /tmp/geotraj-demo.XXXXXX)}"
    mkdir -p "$work"
    rm -f "$work/geotraj.sqlite" "$work/geotraj.sqlite-wal" "$work/geotraj.sqlite-shm"
    # LCM 1.3.1 asks for a 4 MiB receive buffer (recv_buf_size in the URL); the kernel caps it
    # at net.core.rmem_max, which is not per network namespace.
    if [ "$(sysctl -n net.core.rmem_max)" -lt 4194304 ]; then
        sysctl -q -w net.core.rmem_max=4194304
    fi
    exec unshare -n bash "${BASH_SOURCE[0]}" --inside-netns "$work"
fi

work="$2"
ip link set lo up
ip link set lo multicast on
ip route add 224.0.0.0/4 dev lo
geotraj="$repo/build/client/commands/geotraj"
geotrajd="$repo/build/service/geotrajd"
config="$work/geotrajd.yaml"

echo "==> simulating a 10-minute survey flight (navigation-grade IMU at 200 Hz, 1 Hz DGPS)"
"$geotraj" simulate --preset navigation --duration 600 --lines 3 --seed 7 --mission "$mission" --source DEMO \
    --out "$work/flight.lcmlog" --truth "$work/truth.nav"

cat >"$config" <<YAML
database: $work/geotraj.sqlite
lcm_url: "$lcm_url"
log:
  file: $work/geotrajd.log
YAML

echo "==> starting geotrajd on a fresh database, $work/geotraj.sqlite"
"$geotrajd" --config "$config" 2>"$work/geotrajd.stderr" &
daemon=$!
trap 'kill -KILL "$daemon" 2>/dev/null || true' EXIT
"$geotraj" status --config "$config" --timeout 10 >/dev/null

echo "==> replaying the flight with lcm-logplayer at 20x (4,000 messages/s)"
lcm-logplayer -s 20 --lcm-url="$lcm_url" "$work/flight.lcmlog"
replayed_ms=$(($(date +%s%N) / 1000000))

echo "==> waiting for geotrajd to process the closed mission"
for _ in $(seq 1 600); do
    if "$geotraj" compare "$mission" --config "$config" --truth "$work/truth.nav" >"$work/accuracy.txt" \
        2>"$work/compare.err"; then
        break
    fi
    if grep -q "failed" "$work/compare.err"; then
        cat "$work/compare.err" >&2
        exit 1
    fi
    sleep 0.5
done
if [ ! -s "$work/accuracy.txt" ]; then
    echo "demo: no solution within 300 s; geotrajd's log is $work/geotrajd.log" >&2
    exit 1
fi
elapsed_ms=$(($(date +%s%N) / 1000000 - replayed_ms))
printf '    solution stored %d.%01d s after the replay ended\n' $((elapsed_ms / 1000)) $((elapsed_ms % 1000 / 100))

echo
"$geotraj" show "$mission" --config "$config"
echo
"$geotraj" missions --config "$config"
echo
echo "accuracy against the simulator's truth:"
cat "$work/accuracy.txt"

echo
kill -TERM "$daemon"
status=0
wait "$daemon" || status=$?
trap - EXIT
echo "==> geotrajd stopped (exit $status); files in $work"
exit "$status"
