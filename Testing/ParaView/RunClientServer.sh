#!/usr/bin/env bash
# pvserver on a port the operating system picks, then RenderWithPlugin.py in pvpython connected
# to it:
#   RunClientServer.sh PVSERVER PVPYTHON SCRIPT PLUGIN MESH ARRAY OUT.png [compare options...]
# --server-port=0 lets the kernel bind a free port, which pvserver then prints ("Accepting
# connection(s): HOST:PORT"): no port is guessed, so none can be taken by another process
# between choosing and binding it. The client starts only once the server listens (at most
# 60 s), and the server is always stopped, also when the client fails or the test is killed.
# On failure both logs are printed.
set -u
pvserver=$1 pvpython=$2 script=$3; shift 3
log=$(mktemp)
"$pvserver" --server-port=0 > "$log" 2>&1 &
server=$!
stop_server() {
  if kill -0 $server 2>/dev/null; then
    kill $server 2>/dev/null
    for _ in $(seq 1 50); do kill -0 $server 2>/dev/null || break; sleep 0.1; done
    kill -9 $server 2>/dev/null
  fi
  wait $server 2>/dev/null
  rm -f "$log"
}
trap stop_server EXIT
trap 'exit 143' TERM INT
port=""
for _ in $(seq 1 600); do
  port=$(sed -n 's/^Accepting connection(s): .*:\([0-9][0-9]*\).*$/\1/p' "$log" | head -n 1)
  [ -n "$port" ] && break
  if ! kill -0 $server 2>/dev/null; then
    echo "RunClientServer: pvserver ended before listening; its log:"; cat "$log"; exit 1
  fi
  sleep 0.1
done
if [ -z "$port" ]; then
  echo "RunClientServer: pvserver did not listen within 60 s; its log:"; cat "$log"; exit 1
fi
echo "RunClientServer: pvserver (pid $server) listens on port $port"
"$pvpython" "$script" "$@" --server "localhost:$port"
status=$?
if [ $status -ne 0 ]; then
  echo "RunClientServer: the client failed ($status); pvserver's log:"; cat "$log"
fi
exit $status
