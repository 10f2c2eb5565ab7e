#!/usr/bin/env bash
# Stops the players that ./start.sh fielded for TEAM (default nao3d), and
# nothing else: only the PIDs it recorded in logs/TEAM.pids.
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
team="${1:-nao3d}"
pids="$here/logs/$team.pids"
[ -f "$pids" ] || { echo "kill.sh: no players of team $team recorded"; exit 0; }
while read -r pid; do
  [ -n "$pid" ] && kill "$pid" 2>/dev/null
done < "$pids"
sleep 0.5
while read -r pid; do
  [ -n "$pid" ] && kill -9 "$pid" 2>/dev/null
done < "$pids"
rm -f "$pids"
echo "kill.sh: stopped team $team"
