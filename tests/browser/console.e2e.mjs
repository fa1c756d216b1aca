// End-to-end test of the Felis console (issue 7): loads the page served by `felis serve` in headless
// Chromium (Debian's /usr/bin/chromium, WebGL2 on SwiftShader: no GPU), waits until the console is
// connected and has drawn frames, clicks Stand where the console says the button is
// (window.felis_status, written by the wasm app each frame), and checks that the mode changes both
// in the page and on the server (/api/state). Usage: node console.e2e.mjs http://127.0.0.1:PORT/ OUT_DIR
import { chromium } from "playwright-core";
import { mkdirSync } from "node:fs";

const url = process.argv[2] ?? "http://127.0.0.1:8480/";
const out = process.argv[3] ?? "/tmp/felis-e2e";
mkdirSync(out, { recursive: true });

const fail = (msg) => { console.error("FAIL: " + msg); process.exit(1); };
const apiState = async () => (await fetch(new URL("/api/state", url))).json();

const browser = await chromium.launch({
  executablePath: "/usr/bin/chromium",
  args: ["--no-sandbox", "--disable-gpu", "--enable-unsafe-swiftshader", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync"],
});
const page = await browser.newPage({ viewport: { width: 1600, height: 1000 } });
const logs = [];
page.on("console", (m) => logs.push(`[${m.type()}] ${m.text()}`));
page.on("pageerror", (e) => logs.push(`[pageerror] ${e}`));
const t0 = Date.now();
await page.goto(url);

const status = async () => page.evaluate(() => (window.felis_status ? JSON.parse(window.felis_status) : null));
let s = null;
for (let i = 0; i < 240; i++) {
  s = await status();
  if (s && s.connected && s.frames > 10 && s.telemetry > 20 && s.buttons.Stand) break;
  await page.waitForTimeout(250);
}
if (!s || !s.connected) { console.error(logs.join("\n")); fail(`console never connected: ${JSON.stringify(s)}`); }
console.log(`console up in ${Date.now() - t0} ms: ${s.frames} frames drawn, ${s.telemetry} telemetry frames, frame build ${s.frame_ms} ms, mode ${s.mode}`);
await page.screenshot({ path: `${out}/console-idle.png` });
const a = await status();
await page.waitForTimeout(3000);
const z = await status();
console.log(`in the page over 3 s: ${((z.frames - a.frames) / 3).toFixed(1)} frames/s, ${((z.telemetry - a.telemetry) / 3).toFixed(1)} telemetry/s, frame build ${z.frame_ms} ms`);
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
