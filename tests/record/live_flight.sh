#!/bin/sh
# Flights served live by continuum-launch --foxglove (live_client.mjs):
#   live_flight.sh BIN_DIR SOURCE_DIR OUT_DIR PORT realtime
#     The paper's team in real time, watched by a Foxglove client from its
#     start, while other connections send garbage.
#   live_flight.sh BIN_DIR SOURCE_DIR OUT_DIR PORT sleeper
#     The paper's team in lockstep with a client that never reads: the
#     flight's figures are the recorded ones (tests/e2e/recorded) and the
#     server dropped messages for that client rather than wait for it.
set -eu
bin=$1 src=$2 out=$3 port=$4 mode=$5
client="node $src/tests/record/live_client.mjs"
url=ws://127.0.0.1:$port
mkdir -p "$out"
summary="$out/live_$mode.json"
rm -f "$summary"
case $mode in
  realtime)
    $client watch "$url" --agents 1,2,3,4,5 --garbage --out "$out/live_watch.json" &
    watcher=$!
    "$bin/continuum-launch" "$src/config/five_agent.yaml" --realtime --json --no-monitor-live \
      --foxglove "$port" --timeout 150 > "$summary" || { echo "live_flight: the flight failed"; cat "$summary"; kill "$watcher"; exit 1; }
    wait "$watcher" || { echo "live_flight: the watching client failed"; exit 1; }
    ;;
  sleeper)
    $client sleeper "$url" &
    sleeper=$!
    rc=0
    "$bin/continuum-launch" "$src/config/five_agent.yaml" --json --no-monitor-live \
      --foxglove "$port" --timeout 150 > "$summary" || rc=$?
    kill -TERM "$sleeper" 2>/dev/null || true
    wait "$sleeper" || true
    [ "$rc" -eq 0 ] || { echo "live_flight: the flight failed ($rc)"; cat "$summary"; exit 1; }
    node -e '
      const fs = require("fs");
      const run = JSON.parse(fs.readFileSync(process.argv[1], "utf8"));
      const rec = JSON.parse(fs.readFileSync(process.argv[2], "utf8"));
      // The figures ../shared/baseline/compare.py compares.
      const figures = (j) => {
        const m = j.monitor ?? j;
        const out = { held: m.held, min_singular_value: m.min_singular_value, sim_time_s: j.sim_time_s };
        for (const [n, c] of Object.entries(m.constraints ?? {}).sort())
          out["constraint." + n] = [c.held, c.worst_margin_m];
        for (const [a, v] of Object.entries(j.agents ?? {}).sort())
          for (const k of ["local_deviation", "global_deviation"]) {
            const d = v[k] ?? {};
            out["agent." + a + "." + k] = [d.mean, d.std, d.max, d.samples];
          }
        return out;
      };
      // As expect_as_recorded (tests/e2e/recorded.hpp): every recorded figure, to a relative 1e-6.
      const close = (a, b) => {
        if (typeof a === "number" && typeof b === "number")
          return Math.abs(a - b) <= 1e-6 * Math.max(1, Math.abs(b));
        if (a && b && typeof a === "object" && typeof b === "object") {
          const ka = Object.keys(a), kb = Object.keys(b);
          return ka.length === kb.length && kb.every((k) => close(a[k], b[k]));
        }
        return a === b;
      };
      const now = figures(run), want = rec;  // recorded as figures already
      let bad = 0;
      for (const k of Object.keys(want))
        if (!close(now[k], want[k])) { console.error(`${k}: ${JSON.stringify(now[k])}, recorded ${JSON.stringify(want[k])}`); ++bad; }
      const f = run.monitor.foxglove;
      console.log(JSON.stringify({ foxglove: f, figures_differ: bad }));
      if (!f || f.clients_total < 1) { console.error("the sleeping client never connected"); ++bad; }
      else if (!(f.messages_dropped > 0)) { console.error("nothing was dropped for a client that never reads"); ++bad; }
      process.exit(bad ? 1 : 0);' "$summary" "$src/tests/e2e/recorded/five_agent.json"
    ;;
  *) echo "live_flight: unknown mode $mode"; exit 2 ;;
esac
