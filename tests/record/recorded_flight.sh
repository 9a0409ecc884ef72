#!/bin/sh
# A flight recorded by continuum-launch --record, read back by the reference
# MCAP reader (check_recording.mjs); with --layout, against the Foxglove
# layout file too; with --kill, then a recorder SIGKILLed mid-flight, whose
# file must still be readable up to its last chunk. With --generate N, CONFIG
# is a team of N agents made by continuum-team generate (into OUT_DIR), flown
# as large teams are (tests/e2e/test_scale.cpp): the setpoint interface, the
# discovery server, a short plan.
#   recorded_flight.sh BIN_DIR SOURCE_DIR OUT_DIR CONFIG [--layout] [--kill] [--generate N]
set -eu
bin=$1 src=$2 out=$3 config=$4
shift 4
layout= kill= generate=
while [ $# -gt 0 ]; do
  case $1 in
    --layout) layout=1 ;;
    --kill) kill=1 ;;
    --generate) generate=$2; shift ;;
    *) echo "recorded_flight: unknown option $1"; exit 2 ;;
  esac
  shift
done
check="node $src/tests/record/check_recording.mjs"
mkdir -p "$out"
name=$(basename "$config" .yaml)
mcap="$out/$name.mcap" csv="$out/$name.csv" summary="$out/$name.json"
rm -f "$mcap" "$csv" "$summary"
path="$src/config/$config"
set --
if [ -n "$generate" ]; then
  path="$out/$config"
  "$bin/continuum-team" generate --agents "$generate" --follower-mode global --spacing 2 -o "$path"
  set -- --discovery-server --set vehicle.interface=setpoint \
    --set "plan.waypoints=[{scale: 1.0}, {scale: 0.9, hold: 1.0}]" --set plan.segment_duration=4
fi

"$bin/continuum-launch" "$path" --json --no-monitor-live --log "$csv" \
  --record "$mcap" "$@" > "$summary" || { echo "recorded_flight: the flight failed"; cat "$summary"; exit 1; }
# The AgentState count per agent the monitor's readers received.
states=$(node -e '
  const j = JSON.parse(require("fs").readFileSync(process.argv[1], "utf8"));
  const r = j.monitor.recording;
  if (!r || r.file === undefined) { console.error("no recording section in the summary"); process.exit(1); }
  console.log(Object.entries(r.agent_states).map(([a, n]) => a + "=" + n).join(","));' "$summary")
agents=$(echo "$states" | sed 's/=[0-9]*//g')
$check "$mcap" --csv "$csv" --states "$states" --agents "$agents" \
  ${layout:+--layout "$src/config/foxglove_layout.json"}
[ -n "$kill" ] || exit 0

# SIGKILL of the recorder (the monitor) once the file holds a few chunks.
killed="$out/$name.killed.mcap"
rm -f "$killed"
"$bin/continuum-launch" "$path" --json --no-monitor-live --record "$killed" "$@" \
  > "$out/$name.killed.json" 2>&1 &
launch=$!
monitor=
for _ in $(seq 1 600); do
  [ -z "$monitor" ] && monitor=$(pgrep -P "$launch" -f /continuum-monitor || true)
  size=$(stat -c %s "$killed" 2>/dev/null || echo 0)
  [ -n "$monitor" ] && [ "$size" -gt 300000 ] && break
  sleep 0.1
done
[ -n "$monitor" ] || { echo "recorded_flight: no monitor process under the launcher"; kill "$launch"; exit 1; }
kill -KILL "$monitor"
wait "$launch" || true
$check "$killed" --truncated
