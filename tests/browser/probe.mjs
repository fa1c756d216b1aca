// Diagnostic (issue 7), not a test: what a console on `/ws?ack` that acknowledges only every PERIOD
// ms (a slow page) is handed, by message kind, and in what order (H hello, T telemetry, C cloud,
// S scene, s stats, R reply, P replay status ...), read from each frame's tag byte ("FL", version, tag).
// Shows whether latest-value frames crowd the telemetry out of the flow-control window.
// Usage: node probe.mjs http://127.0.0.1:PORT/ [PERIOD_MS, default 1000]
import { chromium } from "playwright-core";
const browser = await chromium.launch({ executablePath: "/usr/bin/chromium", args: ["--no-sandbox"] });
const page = await browser.newPage();
await page.goto(new URL("/api/health", process.argv[2]).href);
const period = Number(process.argv[3] ?? 1000);
const r = await page.evaluate(async (period) => {
  const names = ["Hello","Telemetry","Cloud","Scene","Traces","Stats","Reply","Pong","Error","Replay"];
  const counts = {}; let received = 0; const log = [];
  const ws = new WebSocket(`ws://${location.host}/ws?ack`); ws.binaryType = "arraybuffer";
  const varint = (n) => { const out = []; while (n >= 0x80) { out.push((n & 0x7f) | 0x80); n = Math.floor(n / 128); } out.push(n); return out; };
  const ack = () => { const b = [0x46, 0x4c, 4, 2, ...varint(received)]; ws.send(b.map(x => x.toString(16).padStart(2, "0")).join("")); };
  ws.onmessage = (e) => { const u = new Uint8Array(e.data); const name = names[u[3]] ?? u[3]; counts[name] = (counts[name] ?? 0) + 1; received++; log.push(name === "Stats" ? "s" : name === "Replay" ? "P" : String(name)[0]); };
  await new Promise((res) => ws.onopen = res);
  ack();
  const t0 = performance.now();
  while (performance.now() - t0 < 15000) { await new Promise(r => setTimeout(r, period)); ack(); }
  ws.close();
  return { counts, seq: log.join("") };
}, period);
console.log(JSON.stringify(r.counts), r.seq.slice(0, 200));
await browser.close();
