// Clients of continuum-monitor --foxglove (tests/record/live_flight.sh, label viz).
//
//   live_client.mjs watch URL --agents 1,2,3 --out FILE [--garbage]
//     A Foxglove client (@foxglove/ws-protocol's FoxgloveClient on the ws
//     package) that connects as soon as the server listens, subscribes to every
//     advertised channel and stays until the server closes. It checks that
//     every channel of the team is advertised, that an AgentState of every
//     agent decodes with Foxglove's omgidl decoder against the advertised
//     schema, and that scene updates drawing every agent and the constraint
//     margins arrive within 1 s of the flight's start: of the wall time this
//     client received the MissionCommand (the flight's Sync), and drawing the
//     flight from at most 1 s of simulated time after its take-off. With --garbage, once the flight is served, other
//     connections send garbage (random binary, bad JSON, unknown ops,
//     subscriptions to channels that do not exist, raw TCP bytes, a WebSocket
//     without the subprotocol); each must get an error status or a refusal,
//     and this client must go on receiving messages afterwards.
//   live_client.mjs sleeper URL
//     Connects, subscribes to every channel and never reads again (its socket
//     paused) until the server closes the connection.
// Exit 0 when every check holds, 1 listing what failed.
import wsProtocol from "@foxglove/ws-protocol";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";
import WebSocket from "ws";
import net from "node:net";
import fs from "node:fs";
import { randomBytes } from "node:crypto";

const { FoxgloveClient } = wsProtocol;

const [mode, url, ...rest] = process.argv.slice(2);
const opt = {};
for (let i = 0; i < rest.length; ++i) {
  if (rest[i] === "--agents") opt.agents = rest[++i].split(",").map(Number);
  else if (rest[i] === "--out") opt.out = rest[++i];
  else if (rest[i] === "--garbage") opt.garbage = true;
  else if (rest[i] === "--connect-timeout") opt.connectTimeout = Number(rest[++i]);
  else {
    console.error(`live_client: unknown option ${rest[i]}`);
    process.exit(2);
  }
}
if (!url || !["watch", "sleeper"].includes(mode)) {
  console.error("usage: live_client.mjs watch|sleeper URL [--agents 1,2] [--out FILE] [--garbage]");
  process.exit(2);
}
const failures = [];
const fail = (m) => failures.push(m);
const now = () => performance.now() / 1000;

// Tries every 100 ms until the server listens (the launcher starts the monitor
// first), for at most connectTimeout s.
async function open(protocols) {
  const deadline = now() + (opt.connectTimeout ?? 120);
  for (;;) {
    const ws = new WebSocket(url, protocols);
    ws.binaryType = "arraybuffer";
    const ok = await new Promise((resolve) => {
      ws.once("open", () => resolve(true));
      ws.once("error", () => resolve(false));
    });
    if (ok) return ws;
    if (now() > deadline) throw new Error(`no server at ${url}`);
    await new Promise((r) => setTimeout(r, 100));
  }
}

function closed(ws) {
  return new Promise((resolve) => {
    if (ws.readyState === WebSocket.CLOSED) resolve();
    ws.once("close", resolve);
  });
}

async function sleeper() {
  const ws = await open([FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
  let subscribed = 0;
  ws.on("message", (data, isBinary) => {
    if (isBinary) return;
    const m = JSON.parse(data.toString());
    if (m.op !== "advertise") return;
    const subs = m.channels.map((c) => ({ id: c.id, channelId: c.id }));
    ws.send(JSON.stringify({ op: "subscribe", subscriptions: subs }));
    subscribed += subs.length;
    // Reads nothing more: the server's frames pile up in the kernel, then in
    // its queue for this client.
    ws._socket.pause();
    console.log(JSON.stringify({ sleeper: { subscribed } }));
  });
  // A paused socket does not see the server close it, nor does it keep Node
  // running: this timer does, until the test ends this process (SIGTERM).
  setInterval(() => {}, 1000);
  await new Promise((resolve) => process.once("SIGTERM", resolve));
  ws.terminate();
}

// Garbage on other connections while `watch` is served; resolves with a list
// of what went wrong.
async function garbage() {
  const problems = [];
  // 1. A Foxglove connection that sends nothing but garbage.
  const ws = await open(["foxglove.websocket.v1"]);
  const statuses = [];
  ws.on("message", (data, isBinary) => {
    if (isBinary) return;
    const m = JSON.parse(data.toString());
    if (m.op === "status") statuses.push(m);
  });
  const frames = [
    ["text", "{not json"],
    ["text", "[]"],
    ["text", JSON.stringify({ op: "explode" })],
    ["text", JSON.stringify({ op: "subscribe", subscriptions: [{ id: 1, channelId: 65000 }] })],
    ["text", JSON.stringify({ op: "subscribe", subscriptions: "all" })],
    ["text", JSON.stringify({ op: "unsubscribe", subscriptionIds: [12345] })],
    ["text", JSON.stringify({ op: "setParameters", parameters: [] })],
    ["binary", randomBytes(64)],
    ["binary", Buffer.from([0x01, 0xff, 0xff])],
    ["binary", randomBytes(4096)],
  ];
  for (const [kind, f] of frames) ws.send(f, { binary: kind === "binary" });
  const deadline = now() + 10;
  while (statuses.length < frames.length && now() < deadline)
    await new Promise((r) => setTimeout(r, 50));
  if (statuses.length !== frames.length)
    problems.push(`garbage: ${statuses.length} status answers to ${frames.length} bad frames`);
  for (const s of statuses)
    if (s.level !== 2) problems.push(`garbage: status level ${s.level} (expected 2): ${s.message}`);
  ws.close();
  // 2. Raw TCP bytes, not a WebSocket handshake.
  const u = new URL(url);
  await new Promise((resolve) => {
    const s = net.connect(Number(u.port), u.hostname, () => s.end(randomBytes(2048)));
    s.on("error", resolve);
    s.on("close", resolve);
    s.resume();
  });
  // 3. A WebSocket that offers no Foxglove subprotocol: refused.
  const refused = await new Promise((resolve) => {
    const w = new WebSocket(url, ["chat"]);
    w.once("open", () => {
      w.close();
      resolve(false);
    });
    w.once("error", () => resolve(true));
    w.once("unexpected-response", (_req, res) => resolve(res.statusCode === 400));
  });
  if (!refused) problems.push("a WebSocket without a Foxglove subprotocol was accepted");
  return problems;
}

async function watch() {
  if (!opt.agents?.length) {
    console.error("live_client: watch needs --agents");
    process.exit(2);
  }
  // Once the server listens, connect again and hand the socket to the client
  // before it opens: the server sends serverInfo and advertise at once, and
  // `ws` may emit them in the same tick as "open", before a client made after
  // the open could listen.
  (await open([FoxgloveClient.SUPPORTED_SUBPROTOCOL])).close();
  const ws = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
  ws.binaryType = "arraybuffer";
  const client = new FoxgloveClient({ ws });
  const channels = new Map(); // channel id -> channel
  const subs = new Map(); // subscription id -> channel
  const readers = new Map(); // schema name -> MessageReader
  const reader = (c) => {
    let r = readers.get(c.schemaName);
    if (!r) {
      r = new MessageReader(c.schemaName, parseIDL(c.schema));
      readers.set(c.schemaName, r);
    }
    return r;
  };
  let serverInfo = null;
  // The flight's start: the MissionCommand (the paper's Sync), as this client
  // received it, and its take-off time.
  let mission = null;
  let first = null; // {log_s, wall_s} of the flight's first message received
  const firstScene = new Map(); // agent -> {log_s, wall_s}
  let firstMargins = null;
  const decoded = new Map(); // agent -> an AgentState decoded
  let messages = 0;
  let afterGarbage = 0;
  let garbageDone = false;
  let garbageRun = null;

  client.on("serverInfo", (i) => (serverInfo = i));
  // An error status: this client did something wrong. A warning: it read
  // too slowly and lost messages (counted).
  let warnings = 0;
  client.on("status", (s) => {
    if (s.level >= 2) fail(`error status sent to the watching client: ${JSON.stringify(s)}`);
    else ++warnings;
  });
  client.on("advertise", (list) => {
    for (const c of list) {
      channels.set(c.id, c);
      subs.set(client.subscribe(c.id), c);
    }
  });
  client.on("message", ({ subscriptionId, timestamp, data }) => {
    const wall_s = now();
    const log_s = Number(timestamp) * 1e-9;
    const c = subs.get(subscriptionId);
    if (!c) return fail(`a message for subscription ${subscriptionId}, never made`);
    ++messages;
    if (garbageDone) ++afterGarbage;
    if (!first || log_s < first.log_s) first = first ? { ...first, log_s } : { log_s, wall_s };
    const bytes = new Uint8Array(data.buffer, data.byteOffset, data.byteLength);
    if (c.topic === "/scene") {
      const scene = JSON.parse(Buffer.from(bytes).toString("utf8"));
      for (const e of scene.entities ?? []) {
        const m = /^vehicle\/(\d+)$/.exec(e.id);
        if (m && !firstScene.has(Number(m[1]))) firstScene.set(Number(m[1]), { log_s, wall_s });
      }
    } else if (c.topic === "/monitor/margins") {
      if (!firstMargins) {
        const j = JSON.parse(Buffer.from(bytes).toString("utf8"));
        if (!("containment_m" in j && "collision_m" in j)) fail(`margins without constraints: ${JSON.stringify(j)}`);
        firstMargins = { log_s, wall_s };
      }
    } else if (c.topic === "continuum/mission" && !mission) {
      mission = { wall_s, takeoff_s: reader(c).readMessage(bytes).takeoff_time_s };
    } else if (/^continuum\/agent\/\d+\/state$/.test(c.topic)) {
      const id = Number(c.topic.split("/")[2]);
      if (!decoded.has(id)) decoded.set(id, reader(c).readMessage(bytes));
    }
    // Garbage once the flight is being served, so that the messages after it
    // show the server went on.
    if (opt.garbage && !garbageRun && messages === 200)
      garbageRun = garbage().then((p) => {
        p.forEach(fail);
        garbageDone = true;
      });
  });
  client.on("error", (e) => fail(`client error: ${e.message ?? e}`));
  await closed(ws);
  if (garbageRun) await garbageRun;

  // What was served.
  if (!serverInfo) fail("no serverInfo");
  const topics = new Set([...channels.values()].map((c) => c.topic));
  const want = ["/tf", "/scene", "/monitor/margins", "/monitor/log", "continuum/sim/ground_truth",
    "continuum/mission"];
  for (const a of opt.agents) want.push(`/monitor/agent/${a}`, `continuum/agent/${a}/state`);
  for (const t of want) if (!topics.has(t)) fail(`channel ${t} not advertised`);
  for (const c of channels.values())
    if (c.encoding === "cdr" && c.schemaEncoding !== "omgidl") fail(`${c.topic}: schemaEncoding ${c.schemaEncoding}`);
  for (const a of opt.agents) {
    const s = decoded.get(a);
    if (!s) fail(`no AgentState of agent ${a} received`);
    else if (s.id !== a) fail(`agent ${a}'s state decodes with id ${s.id}`);
  }
  // Within 1 s of the flight's start: received within 1 s of wall time of the
  // MissionCommand, drawing the flight from before its take-off + 1 s of
  // simulated time. (The monitor holds the samples before the MissionCommand,
  // which gives them their plan time, and releases them all at once.)
  const late = (x) => !x || x.log_s > mission.takeoff_s + 1.0 || x.wall_s - mission.wall_s > 1.0;
  const lag = {};
  if (!first) fail("no message received");
  else if (!mission) fail("no MissionCommand received");
  else {
    for (const a of opt.agents) {
      const s = firstScene.get(a);
      if (late(s)) fail(`agent ${a}'s first scene: ${JSON.stringify(s)}, mission ${JSON.stringify(mission)}`);
      if (s) lag[a] = { log_s: s.log_s, wall_s: s.wall_s - mission.wall_s };
    }
    if (late(firstMargins)) fail(`first margins: ${JSON.stringify(firstMargins)}, mission ${JSON.stringify(mission)}`);
  }
  if (opt.garbage && !garbageDone) fail("the garbage clients never ran (fewer than 200 messages)");
  if (opt.garbage && afterGarbage === 0) fail("no message received after the garbage");
  const result = {
    messages, warnings, channels: channels.size, after_garbage: afterGarbage, first_scene: lag,
    mission,
    first_margins: firstMargins && mission
      ? { log_s: firstMargins.log_s, wall_s: firstMargins.wall_s - mission.wall_s } : null,
    failures,
  };
  if (opt.out) fs.writeFileSync(opt.out, JSON.stringify(result, null, 2));
  console.log(JSON.stringify(result));
}

try {
  await (mode === "watch" ? watch() : sleeper());
} catch (e) {
  fail(String(e?.stack ?? e));
}
for (const f of failures) console.error(`live_client: ${f}`);
process.exit(failures.length ? 1 : 0);
