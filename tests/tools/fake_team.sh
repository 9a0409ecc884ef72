#!/bin/sh
# Stand-in for continuum-sim, -agent, -monitor and -plot (symlinked under those
# names) so the launcher's tests run without DDS peers. It records its pid,
# arguments, DDS profile variable and the signals it gets in $FAKE_DIR, and
# behaves as the process contract says the real program does. Knobs (env):
#   FAKE_MONITOR_AFTER  s before the monitor ends the flight (default 0.1;
#                       "never": only when $FAKE_DIR/release appears)
#   FAKE_MONITOR_EXIT   the monitor's exit status (default 0)
#   FAKE_FAIL           tag of a process that exits 1 after 0.1 s (e.g. agent-2)
#   FAKE_SEGV           tag of a process that kills itself with SIGSEGV
#   FAKE_STUBBORN       tag of a process that ignores SIGTERM
#   FAKE_TEAM           tags the monitor waits to be ready before its countdown
#   FAKE_UNMATCHED      tag of an agent that never writes its --matched-file
name=$(basename "$0")
name=${name#continuum-}
tag=$name
out=""
ready=""
matched=""
prev=""
for a in "$@"; do
  case "$prev" in
    --id) tag="$name-$a" ;;
    --stats-file | --json-file) out="$a" ;;
    --ready-file) ready="$a" ;;
    --matched-file) matched="$a" ;;
  esac
  prev="$a"
done
d="$FAKE_DIR"
printf '%s\n' "$@" >"$d/$tag.args"
echo "FASTRTPS_DEFAULT_PROFILES_FILE=$FASTRTPS_DEFAULT_PROFILES_FILE" >"$d/$tag.env"
echo $$ >"$d/$tag.pid"

if [ "$name" = plot ]; then
  # continuum-plot LOG -o DIR
  mkdir -p "$3" && echo "plotted $1" >"$3/figure.txt"
  exit 0
fi

note() { echo "$1" >>"$d/$tag.signals"; }
case "$name" in
  sim)
    trap 'note INT; exit 0' INT
    trap 'note TERM; echo "{\"sim_time_s\": 12.5, \"wall_time_s\": 2.5, \"real_time_factor\": 5.0, \"ticks\": 5000, \"late_commands\": 0, \"contacts\": 0, \"crashes\": [], \"mocap_lost\": {}}" >"$out"; echo "stats written"; exit 0' TERM
    ;;
  agent)
    trap 'note INT; exit 0' INT
    trap 'note TERM; exit 0' TERM
    ;;
  monitor)
    trap 'note INT; echo "{\"held\": true, \"incomplete\": true}" >"$out"; exit 3' INT
    trap 'note TERM; echo "{\"held\": true, \"incomplete\": true}" >"$out"; exit 3' TERM
    ;;
esac
if [ "$FAKE_STUBBORN" = "$tag" ]; then trap 'note TERM' TERM; fi
echo "$tag up"
touch "$d/$tag.ready"
# Like the real agent: "matched" at once (it has no real in-neighbours).
if [ -n "$matched" ] && [ "$FAKE_UNMATCHED" != "$tag" ]; then echo '{}' >"$matched"; fi

if [ "$FAKE_FAIL" = "$tag" ]; then
  # Fail once the monitor has set its traps (bounded: 5 s), so a loaded
  # machine cannot turn its TERM handling into a kill.
  n=0
  while [ ! -e "$d/monitor.ready" ] && [ $n -lt 500 ]; do sleep 0.01; n=$((n + 1)); done
  # An agent fails during the flight: once the launcher's startup is over
  # (every agent of FAKE_TEAM matched, the monitor ready; bounded: 5 s).
  if [ -n "$matched" ]; then
    run=$(dirname "$matched")
    for t in $FAKE_TEAM; do
      case "$t" in agent-*) f="$run/agent${t#agent-}.matched" ;; *) continue ;; esac
      while [ ! -e "$f" ] && [ $n -lt 500 ]; do sleep 0.01; n=$((n + 1)); done
    done
    while [ ! -e "$run/monitor.ready" ] && [ $n -lt 500 ]; do sleep 0.01; n=$((n + 1)); done
  fi
  sleep 0.1
  echo "$tag failing" >&2
  exit 1
fi
if [ "$FAKE_SEGV" = "$tag" ]; then
  sleep 0.1
  kill -SEGV $$
fi

if [ "$name" = monitor ]; then
  # Like the real monitor: say "matched" at once, through --ready-file.
  [ -n "$ready" ] && echo ready >"$ready"
  # The flight "starts" once the others are up (their traps set), however slow
  # the machine.
  for t in $FAKE_TEAM; do
    while [ ! -e "$d/$t.ready" ]; do sleep 0.01; done
  done
  after=${FAKE_MONITOR_AFTER:-0.1}
  if [ "$after" = never ]; then
    while [ ! -e "$d/release" ]; do sleep 0.02; done
  else
    sleep "$after"
  fi
  echo "{\"held\": true, \"agents\": {\"1\": {\"local_deviation\": {\"mean\": 0.01, \"std\": 0.002, \"max\": 0.03}}}}" >"$out"
  echo "monitor summary"
  exit "${FAKE_MONITOR_EXIT:-0}"
fi
while :; do sleep 0.02; done
