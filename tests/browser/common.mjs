// What the browser tests share: the command line (URL, output folder), failing with a message, the
// server's /api/state, and a headless Chromium page on the console with its log and status object.
import { chromium } from "playwright-core";
import { mkdirSync } from "node:fs";

// The console URL as `felis serve` prints it, the token in its fragment (`…/#token=…`).
export const url = process.argv[2] ?? "http://127.0.0.1:8480/";
export const token = (new URL(url).hash.match(/token=([^&]+)/) ?? [])[1];
export const out = process.argv[3] ?? "/tmp/felis-e2e";
mkdirSync(out, { recursive: true });

export const fail = (msg) => { console.error("FAIL: " + msg); process.exit(1); };
export const apiState = async () =>
  (await fetch(new URL("/api/state", url), { headers: token ? { Authorization: `Bearer ${token}` } : {} })).json();

// Debian's Chromium with SwiftShader WebGL2 (no GPU); a page (1600 × 1000 unless told) loading the console.
export async function openConsole(viewport = { width: 1600, height: 1000 }) {
  const browser = await chromium.launch({
    executablePath: "/usr/bin/chromium",
    args: ["--no-sandbox", "--disable-gpu", "--enable-unsafe-swiftshader", "--disable-quic", "--no-first-run",
           "--disable-background-networking", "--disable-component-update", "--disable-sync"],
  });
  const page = await browser.newPage({ viewport });
  // Software WebGL on a loaded machine draws a frame every second or so: screenshots wait longer.
  page.setDefaultTimeout(120000);
  const logs = [];
  page.on("console", (m) => logs.push(`[${m.type()}] ${m.text()}`));
  page.on("pageerror", (e) => logs.push(`[pageerror] ${e}`));
  page.on("crash", () => console.error("the page crashed (renderer process gone)"));
  browser.on("disconnected", () => console.error("the browser process ended"));
  await page.goto(url);
  // window.felis_status, written by the wasm app each frame (ui/src/web.rs).
  const status = async () => page.evaluate(() => (window.felis_status ? JSON.parse(window.felis_status) : null));
  return { browser, page, logs, status };
}
