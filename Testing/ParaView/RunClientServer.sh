#!/usr/bin/env bash
# pvserver on a free loopback port, then RenderWithPlugin.py in pvpython connected to it:
#   RunClientServer.sh PVSERVER PVPYTHON SCRIPT PLUGIN MESH ARRAY OUT.png [compare options...]
set -u
pvserver=$1 pvpython=$2 script=$3; shift 3
port=$(( 20000 + RANDOM % 20000 ))
log=$(mktemp)
"$pvserver" --server-port=$port > "$log" 2>&1 &
server=$!
trap 'kill $server 2>/dev/null; rm -f "$log"' EXIT
for _ in $(seq 1 100); do
  grep -q "Accepting connection" "$log" && break
  kill -0 $server 2>/dev/null || { echo "pvserver ended:"; cat "$log"; exit 1; }
  sleep 0.2
done
"$pvpython" "$script" "$@" --server localhost:$port
