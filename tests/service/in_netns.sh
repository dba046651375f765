#!/bin/bash
# Runs a test binary in its own network namespace with multicast on loopback only, so LCM
# over UDP multicast never touches a real network interface.
exec unshare -n bash -c 'ip link set lo up && ip link set lo multicast on && ip route add 224.0.0.0/4 dev lo && exec "$@"' _ "$@"
