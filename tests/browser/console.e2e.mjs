// End-to-end test of the Felis console (issue 7): loads the page served by `felis serve` in headless
// Chromium (Debian's /usr/bin/chromium, WebGL2 on SwiftShader: no GPU), waits until the console is
// connected and has drawn frames, clicks Stand where the console says the button is
// (window.felis_status, written by the wasm app each frame), and checks that the mode changes both
// in the page and on the server (/api/state). The 3D view must be drawn by the wgpu renderer (its
// paint callback ran) and the screenshot must show it: the lit ground plane over most of the view
// and the robot's grey-blue body at its centre (the camera follows the robot). The state shown must
// keep up: at most 12 s behind the server's even at this page's one to three frames a second.
// Usage: node console.e2e.mjs http://127.0.0.1:PORT/ OUT_DIR
import { inflateSync } from "node:zlib";
import { apiState, fail, openConsole, out } from "./common.mjs";

// A PNG's pixels (8-bit RGB or RGBA, as Chromium writes them): { width, height, channels, data }.
function decodePng(buf) {
  let off = 8, width = 0, height = 0, channels = 0;
  const idat = [];
  while (off < buf.length) {
    const len = buf.readUInt32BE(off);
    const type = buf.toString("ascii", off + 4, off + 8);
    const body = buf.subarray(off + 8, off + 8 + len);
    if (type === "IHDR") {
      width = body.readUInt32BE(0); height = body.readUInt32BE(4);
      if (body[8] !== 8 || body[12] !== 0) throw new Error("unsupported PNG (bit depth / interlace)");
      channels = { 2: 3, 6: 4 }[body[9]];
      if (!channels) throw new Error(`unsupported PNG colour type ${body[9]}`);
    } else if (type === "IDAT") idat.push(body);
    off += 12 + len;
  }
  const raw = inflateSync(Buffer.concat(idat));
  const stride = width * channels, data = Buffer.alloc(stride * height);
  for (let y = 0; y < height; y++) {
    const f = raw[y * (stride + 1)], line = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    for (let x = 0; x < stride; x++) {
      const a = x >= channels ? data[y * stride + x - channels] : 0;
      const b = y > 0 ? data[(y - 1) * stride + x] : 0;
      const c = x >= channels && y > 0 ? data[(y - 1) * stride + x - channels] : 0;
      let v = line[x];
      if (f === 1) v += a; else if (f === 2) v += b; else if (f === 3) v += (a + b) >> 1;
      else if (f === 4) { const p = a + b - c, pa = Math.abs(p - a), pb = Math.abs(p - b), pc = Math.abs(p - c); v += pa <= pb && pa <= pc ? a : pb <= pc ? b : c; }
      data[y * stride + x] = v & 255;
    }
  }
  return { width, height, channels, data };
}

// Counts, in the rectangle [x0, x1) × [y0, y1), pixels of the lit ground checker and of the robot.
function viewPixels(png, x0, y0, x1, y1) {
  let ground = 0, robot = 0, total = 0;
  const near = (r, g, b, c) => Math.abs(r - c[0]) <= 8 && Math.abs(g - c[1]) <= 8 && Math.abs(b - c[2]) <= 8;
  for (let y = y0; y < y1; y++) for (let x = x0; x < x1; x++) {
    const i = (y * png.width + x) * png.channels, [r, g, b] = [png.data[i], png.data[i + 1], png.data[i + 2]];
    total++;
    // scene3d::GROUND (44,50,58) and (52,59,68), lit at about 0.93.
    if (near(r, g, b, [41, 46, 54]) || near(r, g, b, [48, 55, 63])) ground++;
    // scene3d::role_rgba Robot (184,194,214) and Leg (107,117,138), lit 0.35–1: grey-blue.
    if (b >= r && b >= g && b - r <= 50 && r >= 35 && b >= 60 && !near(r, g, b, [48, 55, 63]) && !near(r, g, b, [41, 46, 54])) robot++;
  }
  return { ground: ground / total, robot };
}

const t0 = Date.now();
const { browser, page, logs, status } = await openConsole();
let s = null;
for (let i = 0; i < 240; i++) {
  s = await status();
  // The console takes control once authenticated with the URL's token (nobody else holds it).
  if (s && s.connected && s.control === "holder" && s.frames > 10 && s.telemetry > 20 && s.buttons.Stand) break;
  await page.waitForTimeout(250);
}
if (!s || !s.connected) { console.error(logs.join("\n")); fail(`console never connected: ${JSON.stringify(s)}`); }
console.log(`console up in ${Date.now() - t0} ms: ${s.frames} frames drawn, ${s.telemetry} telemetry frames, frame build ${s.frame_ms} ms, mode ${s.mode}`);
const shot = decodePng(await page.screenshot({ path: `${out}/console-idle.png` }));
if (s.renderer !== "wgpu") fail(`the 3D view is drawn by ${s.renderer}, not the wgpu renderer`);
if (!(s.gpu_frames > 5)) fail(`the wgpu paint callback ran ${s.gpu_frames} times`);
// The view is the left part of the window below the top bar, above the plots: its middle third.
const px = viewPixels(shot, 300, 250, 800, 600);
// The robot: at the view's centre (about x 550, y 380 in a 1600 × 1000 page) when following it.
px.robot = viewPixels(shot, 470, 320, 630, 440).robot;
console.log(`3D view: ${(100 * px.ground).toFixed(0)} % ground pixels, ${px.robot} robot pixels (renderer ${s.renderer}, ${s.gpu_frames} GPU frames)`);
if (px.ground < 0.25) fail(`the ground plane covers only ${(100 * px.ground).toFixed(1)} % of the view's middle`);
if (px.robot < 300) fail(`only ${px.robot} robot-coloured pixels at the view's centre`);
const a = await status();
await page.waitForTimeout(3000);
const z = await status();
console.log(`in the page over 3 s: ${((z.frames - a.frames) / 3).toFixed(1)} frames/s, ${((z.telemetry - a.telemetry) / 3).toFixed(1)} telemetry/s, frame build ${z.frame_ms} ms`);
// How old the state on the screen is: the server's sim time against the newest telemetry the
// console shows. The console acknowledges what it applied and the server keeps at most 4 frames
// unacknowledged (protocol::ACK_WINDOW_FRAMES); without that this software-rendered page (1-3
// drawn frames a second) fell 12-29 s behind and kept falling; with it 4-9 s, not growing. What
// remains is the page taking seconds to be handed each message (about one telemetry frame a
// second arrives however few are in flight), not a queue.
const lags = [];
for (let i = 0; i < 6; i++) {
  const [st, api] = [await status(), await apiState()];
  lags.push(api.time_s - st.telemetry_time_s);
  await page.waitForTimeout(800);
}
lags.sort((x, y) => x - y);
console.log(`console staleness: median ${lags[3].toFixed(2)} s, worst ${lags[5].toFixed(2)} s (server sim time − newest telemetry shown)`);
if (lags[5] > 12.0) fail(`the console shows state ${lags[5].toFixed(1)} s old`);
if (s.mode !== "IDLE") fail(`expected IDLE at start, got ${s.mode}`);
s = z;
const b = s.buttons.Stand;
if (!b.enabled) fail("Stand is disabled in Idle");
await page.mouse.click(b.x + b.w / 2, b.y + b.h / 2);
let mode = null;
for (let i = 0; i < 80; i++) {
  await page.waitForTimeout(250);
  mode = (await status()).mode;
  if (mode === "STANDING") break;
}
const server = await apiState();
await page.waitForTimeout(2000);
await page.screenshot({ path: `${out}/console-standing.png` });
await browser.close();
if (mode !== "STANDING" || server.mode !== "Standing") fail(`after clicking Stand: page ${mode}, server ${server.mode}`);
console.log(`PASS: Stand clicked, page and server both report Standing (screenshots in ${out})`);
