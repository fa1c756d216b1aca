// Benchmark (issue 7), not a test: how old the state on the console's screen is, against how fast the
// page draws. Headless Chromium here has no GPU (WebGL2 on SwiftShader), so every frame is rasterised
// in software and takes time in proportion to the canvas' pixels; the same bundle is loaded at
// several page sizes, so that staleness can be read against frame interval. A console whose
// staleness is a few frame intervals at every size is held back by its drawing, not by the stream
// (the server sends the newest state as acknowledgements come back, protocol::ACK_WINDOW_FRAMES),
// and a GPU browser drawing at 60 frames/s sees that many of its own, shorter, intervals.
// Staleness = server sim time (/api/state) − sim time of the newest telemetry the page has applied.
// Usage: node staleness.bench.mjs http://127.0.0.1:PORT/ [SECONDS per size, default 12]
import { apiState, openConsole } from "./common.mjs";

const seconds = Number(process.argv[4] ?? process.argv[3] ?? 12) || 12;
const sizes = [[1600, 1000], [800, 500], [400, 250], [200, 125]];
const q = (xs, p) => xs[Math.min(xs.length - 1, Math.floor(p * xs.length))];
console.log(`console staleness in headless Chromium (SwiftShader), ${seconds} s per page size`);
console.log("page size      frames/s  frame interval  telemetry/s  staleness p50  p90     worst   p50 / interval");
for (const [width, height] of sizes) {
  const { browser, status } = await openConsole({ width, height });
  let s = null;
  for (let i = 0; i < 240 && !(s && s.connected && s.telemetry > 20); i++) { await new Promise((r) => setTimeout(r, 250)); s = await status(); }
  if (!(s && s.connected)) { console.log(`${width}×${height}: the console did not connect`); await browser.close(); continue; }
  await new Promise((r) => setTimeout(r, 3000)); // past the first frames' shader compilation
  const a = await status(), ta = Date.now();
  const lags = [];
  while (Date.now() - ta < seconds * 1000) {
    const [st, api] = [await status(), await apiState()];
    lags.push(api.time_s - st.telemetry_time_s);
    await new Promise((r) => setTimeout(r, 200));
  }
  const z = await status(), dt = (Date.now() - ta) / 1000;
  const fps = (z.frames - a.frames) / dt, tps = (z.telemetry - a.telemetry) / dt;
  lags.sort((x, y) => x - y);
  const interval = 1 / Math.max(fps, 1e-9);
  console.log(`${`${width}×${height}`.padEnd(14)} ${fps.toFixed(1).padStart(8)}  ${(interval * 1000).toFixed(0).padStart(11)} ms  ${tps.toFixed(1).padStart(11)}  ${q(lags, 0.5).toFixed(2).padStart(11)} s  ${q(lags, 0.9).toFixed(2).padStart(5)} s  ${lags[lags.length - 1].toFixed(2).padStart(5)} s  ${(q(lags, 0.5) / interval).toFixed(1).padStart(8)}`);
  await browser.close();
}
