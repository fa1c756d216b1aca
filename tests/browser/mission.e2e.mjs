// End-to-end mission through the browser console (issue 7): an operator at a browser starts a
// mission and gives its three confirmations with the console's buttons, as the wireless
// controller's would be given on the robot (paper V): Start mission → Start (arm navigation) →
// Pedipulate → Push, then waits for the mission to end. Every click is a mouse click on the button
// the page reports in `window.felis_status`, and only once the server says the mission awaits it
// (`/api/state`: mission.awaiting) and the page shows the button enabled.
// Passes when the mission reaches Done through the pushing phase; prints the phases with their
// times, the peak FR-foot force and the rock's displacement (a push that misses the rock still
// passes: that is the policy's figure, measured by `felis experiment`, not the console's).
// Usage: node mission.e2e.mjs URL OUT_DIR (run.sh starts the server).
import { apiState, fail, openConsole, out } from "./common.mjs";

const { browser, page, logs, status } = await openConsole();

// Clicks the button `name` once the page shows it enabled; false if it never does within `ms`.
const click = async (name, ms = 60000) => {
  for (let t = 0; t < ms; t += 250) {
    const s = await status();
    const b = s?.buttons?.[name];
    if (b && b.enabled) {
      // Click where the button still is a moment later (the page draws one to three frames a second).
      await page.waitForTimeout(300);
      const c = (await status())?.buttons?.[name];
      if (!c || !c.enabled || c.x !== b.x || c.y !== b.y) continue;
      await page.mouse.click(c.x + c.w / 2, c.y + c.h / 2);
      return true;
    }
    await page.waitForTimeout(250);
  }
  return false;
};

let s = null;
for (let i = 0; i < 240; i++) {
  s = await status();
  if (s && s.connected && s.telemetry > 20 && s.buttons.MissionStart) break;
  await page.waitForTimeout(250);
}
if (!s || !s.connected) { console.error(logs.join("\n")); fail(`console never connected: ${JSON.stringify(s)}`); }
if (!(await click("MissionStart"))) fail("Start mission never enabled");
const t0 = Date.now();
const phases = [];
const clicked = new Set();
let api = null;
let shotPushing = false;
while (Date.now() - t0 < 300000) {
  api = await apiState();
  const phase = api.mission_phase;
  if (phases.length === 0 || phases[phases.length - 1].phase !== phase) {
    phases.push({ phase, t_s: (Date.now() - t0) / 1000 });
    console.log(`${((Date.now() - t0) / 1000).toFixed(1)} s: ${phase}${api.mission.awaiting ? ` (awaits ${api.mission.awaiting})` : ""}, mode ${api.mode}`);
  }
  if (["done", "failed"].includes(phase)) break;
  const want = api.mission.awaiting;
  if (want && !clicked.has(`${want}@${phase}`)) {
    if (!(await click(want, 30000))) fail(`the mission awaits ${want} but the page never enabled it`);
    clicked.add(`${want}@${phase}`);
    console.log(`  clicked ${want}`);
  }
  if (phase === "push" && !shotPushing) {
    shotPushing = true;
    await page.screenshot({ path: `${out}/mission-pushing.png` });
  }
  await page.waitForTimeout(300);
}
await page.waitForTimeout(1500);
await page.screenshot({ path: `${out}/mission-end.png` });
await browser.close();
const m = api.mission;
console.log(`mission: ${api.mission_phase} after ${((Date.now() - t0) / 1000).toFixed(0)} s; peak FR-foot force ${m.peak_fr_force_n.toFixed(1)} N, rock moved ${(m.rock_displacement_m ?? 0).toFixed(3)} m${m.failure ? `, failure: ${m.failure}` : ""}`);
if (api.mission_phase !== "done") fail(`the mission ended ${api.mission_phase}: ${m.failure ?? "no reason given"}`);
if (!phases.some((p) => p.phase === "push")) fail("the mission never pushed");
for (const b of ["Start", "Pedipulate", "Push"]) if (![...clicked].some((c) => c.startsWith(b + "@"))) fail(`${b} was never clicked`);
console.log(`PASS: mission done through the console's buttons (screenshots in ${out})`);
