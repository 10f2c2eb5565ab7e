#!/usr/bin/env bash
# Fields the nao3d team: 11 players, one process each, on an rcssserver3d.
#   ./start.sh [HOST] [PORT] [TEAM]      (defaults: 127.0.0.1 3100 nao3d)
# Returns at once. Players join one after another, each once the previous
# one has been given its side (a pile-up of robots at the spawn point can
# stall the server). One log file per player under logs/; stop the team with
# ./kill.sh [TEAM]. Works from any directory.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
host="${1:-127.0.0.1}"
port="${2:-3100}"
team="${3:-nao3d}"
bin="${NAO3D_BIN:-$here/target/release/nao3d}"

# Robot type per unum 1..11: 5 types, at most 4 of one, at most 6 in any two
# (league limits: >= 3 types, <= 7 of one, <= 9 in any two).
types=(0 1 1 2 2 3 3 4 4 4 4)

if [ ! -x "$bin" ]; then
  echo "start.sh: building the release binary (first start only)..."
  (cd "$here" && cargo build --release --quiet)
fi

logs="$here/logs"
mkdir -p "$logs"
pids="$logs/$team.pids"
: > "$pids"

launch() {
  for unum in $(seq 1 11); do
    t="${types[$((unum - 1))]}"
    log="$logs/$team-$unum.log"
    RUST_LOG="${RUST_LOG:-info}" "$bin" player --host "$host" --port "$port" \
      --team "$team" --unum "$unum" --type "$t" --data "$here" \
      > "$log" 2>&1 &
    echo $! >> "$pids"
    # wait until this player has its unum and side (at most 10 s)
    for _ in $(seq 1 100); do
      grep -q "joined as unum" "$log" 2>/dev/null && break
      kill -0 "$!" 2>/dev/null || break
      sleep 0.1
    done
  done
}

launch > "$logs/$team-launcher.log" 2>&1 &
echo $! >> "$pids"
echo "start.sh: fielding team $team on $host:$port (logs in $logs/$team-*.log)"
