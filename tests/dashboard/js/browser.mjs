// The operator's session in headless Chromium (Debian's /usr/bin/chromium, driven by
// playwright-core; no browser download). Run by talus_dashboard_system_test, which started the
// real processes and checks the bridge's output over DDS itself. Prints "RESULT key=value" lines
// and latencies; waits with generous bounds, asserts no timing.
//   env: DASH_URL, ARTIFACTS, DASH_USER, DASH_PASSWORD, CONTROLLER_PID
import { chromium } from "playwright-core";
import WebSocket from "ws";
import { mkdtempSync, writeFileSync, readFileSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";

const url = process.env.DASH_URL;
const art = process.env.ARTIFACTS;
const T = (s) => s * 1000;
const log = (...a) => console.log(new Date().toISOString().slice(11, 23), ...a);
const result = (k, v) => console.log(`RESULT ${k}=${v}`);

const profile = mkdtempSync(join(tmpdir(), "talus-chromium-"));
const ctx = await chromium.launchPersistentContext(profile, {
  executablePath: "/usr/bin/chromium",
  headless: true,
  args: ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking",
         "--disable-component-update", "--disable-sync"],
  viewport: { width: 1500, height: 1150 },
  acceptDownloads: true,
});
let page;
let step = "start";
async function shot(name) {
  await page.screenshot({ path: join(art, name), fullPage: false });
  log("screenshot", name);
}
async function state() { return page.$eval("#banner", (b) => b.dataset.state); }
async function waitState(s, secs = 30) {
  await page.waitForFunction((want) => document.getElementById("banner").dataset.state === want, s, { timeout: T(secs) });
}
async function opResult() { return (await page.textContent("#op-result")) || ""; }
async function clickArm() {
  await page.click("#arm");
  await page.waitForFunction(() => document.getElementById("confirm").open, null, { timeout: T(60) });
  await page.click("#confirm-ok");
}
async function armFromPage() {
  for (let attempt = 1; attempt <= 5; attempt++) {
    await page.evaluate(() => { document.getElementById("op-result").textContent = ""; });
    await clickArm();
    await page.waitForFunction(() => /accepted|refused|needs|no answer/.test(document.getElementById("op-result").textContent), null, { timeout: T(60) });
    const text = await opResult();
    log(`arm attempt ${attempt}: ${text}`);
    if (/accepted/.test(text)) { await waitState("ARMED", 20); return; }
    await page.waitForTimeout(1000);
  }
  throw new Error("the supervisor refused every arm: " + (await opResult()));
}

async function resetFromPage() {
  for (let attempt = 1; ; attempt++) {
    await page.evaluate(() => { document.getElementById("op-result").textContent = ""; });
    await page.click("#reset");
    await page.waitForFunction(() => /accepted|refused|no answer/.test(document.getElementById("op-result").textContent), null, { timeout: T(60) });
    if (/accepted/.test(await opResult())) break;
    log(`reset attempt ${attempt}: ${await opResult()}`);
    if (attempt >= 15) throw new Error("reset refused: " + (await opResult()));
    await page.waitForTimeout(1000);
  }
  await waitState("DISARMED", 20);
}

try {
  page = ctx.pages()[0] ?? (await ctx.newPage());
  // Generous for a starved host: Playwright's actionability checks (visible, stable) of an
  // element on a page that gets little CPU can take many seconds.
  page.setDefaultTimeout(T(60));
  page.on("console", (m) => { if (m.type() === "error") log("page console error:", m.text()); });
  page.on("pageerror", (e) => log("page error:", e.message));

  step = "live data";
  await page.goto(url, { timeout: T(30) });
  await waitState("DISARMED", 60);
  await page.waitForFunction(() => document.querySelectorAll("#plots .plot").length >= 4 && window.talus.stats.draws > 3, null, { timeout: T(30) });
  // The health table is re-rendered at 10 Hz: ask the DOM (waitForSelector's visibility
  // checks race with the re-rendering on a starved host).
  const healthRow = (role, alive) => page.waitForFunction(([r, a]) => !!document.querySelector(`#health tr[data-role="${r}"][data-alive="${a}"]`),
    [role, alive], { timeout: T(60) });
  for (const role of ["bridge", "controller", "supervisor"]) await healthRow(role, "true");
  const drawsAt = () => page.evaluate(() => [window.talus.stats.draws, performance.now()]);
  const [d0, t0] = await drawsAt();
  await page.waitForTimeout(2500);
  const [d1, t1] = await drawsAt();
  const fps = await page.evaluate(() => window.talus.stats.lastFps);
  result("plot_fps", fps.toFixed(1));
  result("plot_draws_per_s", ((d1 - d0) / ((t1 - t0) / 1000)).toFixed(1));
  log(`live: DISARMED, plots drawing, ${fps.toFixed(1)} plot frames/s from the server, ${d1 - d0} redraws in ${(t1 - t0).toFixed(0)} ms`);
  // The page redraws at most every 50 ms (main.ts), however often frames arrive.
  if (d1 - d0 > (t1 - t0) / 50 + 1) throw new Error(`${d1 - d0} redraws in ${(t1 - t0).toFixed(0)} ms: more than 20 per second`);
  await shot("01-live-disarmed.png");

  step = "arm without login";
  await clickArm();
  await page.waitForFunction(() => /needs an operator login/.test(document.getElementById("op-result").textContent), null, { timeout: T(10) });
  await page.waitForTimeout(1500);
  if ((await state()) !== "DISARMED") throw new Error("an arm without login changed the state to " + (await state()));
  log("arm without login refused:", await opResult());
  result("arm_without_login", "refused");

  step = "login";
  await page.fill("#login-user", process.env.DASH_USER);
  await page.fill("#login-password", "wrong-password");
  await page.click("#login");
  await page.waitForFunction(() => /wrong operator name or password/.test(document.getElementById("op-result").textContent), null, { timeout: T(60) });
  await page.fill("#login-password", process.env.DASH_PASSWORD);
  await page.click("#login");
  await page.waitForSelector("#session:not([hidden])", { timeout: T(60) });
  log("logged in:", await opResult());

  step = "arm and e-stop";
  // Armed and the bridge applying current at the click. If the supervisor trips on its own
  // meanwhile (a stale sample on a loaded host), reset, re-arm and try again.
  let clickMs = 0;
  for (let attempt = 1; ; attempt++) {
    if ((await state()) !== "ARMED") await armFromPage();
    await page.waitForFunction(() => window.talus.applied && window.talus.applied.left !== 0, null, { timeout: T(15) }).catch(() => {});
    await page.waitForTimeout(2500);  // the plots show the motion
    if (attempt === 1) await shot("02-armed.png");
    // The bridge's gate OPEN: it applies the controller's current (which may pass through 0 A).
    const ready = await page.evaluate(() => document.getElementById("banner").dataset.state === "ARMED" && window.talus.status.devices.left.gate === "OPEN");
    if (ready) {
      step = "e-stop";
      await page.click("#estop");
      const at = await page.evaluate(() => window.talus.lastEstop);
      if (at.state_at_click === "ARMED" && at.gate_at_click === "OPEN") { clickMs = at.t_click_ms; break; }
      log(`attempt ${attempt}: the click found ${at.state_at_click} (gate ${at.gate_at_click})`);
    } else {
      log(`attempt ${attempt}: not armed and driving before the e-stop (${await state()}: ${await page.textContent("#latched")})`);
    }
    if (attempt >= 4) throw new Error("the system never stayed armed long enough to be e-stopped");
    if ((await state()) !== "ARMED") await resetFromPage();
  }
  result("estop_click_ms", clickMs.toFixed(3));
  await page.waitForFunction(() => window.talus.lastEstop.ack, null, { timeout: T(10) });
  const ack = await page.evaluate(() => window.talus.lastEstop.ack);
  log(`e-stop acknowledged on the page after ${ack.page_ms.toFixed(1)} ms (supervisor answer seen by the dashboard ${ack.latency_ms?.toFixed(1)} ms after sending): ${ack.text}`);
  result("estop_ack_page_ms", ack.page_ms.toFixed(1));
  result("estop_ack_server_ms", ack.latency_ms?.toFixed(1));
  if (!ack.ok) throw new Error("e-stop not acknowledged: " + ack.text);
  await waitState("ESTOPPED", 10);
  const bannerMs = Date.now() - clickMs;
  log(`banner ESTOPPED (within ${bannerMs.toFixed(0)} ms of the click, upper bound)`);
  await page.waitForFunction(() => window.talus.applied && window.talus.applied.left === 0, null, { timeout: T(10) });
  await shot("03-estopped.png");

  step = "reset and re-arm";
  await resetFromPage();
  await page.waitForFunction(() => window.talus.status && window.talus.status.prearm_ok, null, { timeout: T(30) });
  await armFromPage();
  await page.waitForFunction(() => window.talus.applied && window.talus.applied.left !== 0, null, { timeout: T(15) });
  result("rearmed", "1");
  log("reset and re-armed from the page");

  step = "controller killed";
  if ((await state()) !== "ARMED") {  // tripped on its own meanwhile (loaded host)
    log(`not armed before the kill (${await state()}): reset and re-arm`);
    await resetFromPage();
    await armFromPage();
  }
  const pid = Number(process.env.CONTROLLER_PID);
  // The server's own view too (a plain WebSocket client here, not the busy browser page).
  const watcher = new WebSocket(url.replace(/^http/, "ws") + "ws");
  let serverRedMs = null, serverTripMs = null, killAt = Infinity;
  await new Promise((r) => watcher.once("open", r));
  watcher.on("message", (d) => {
    const m = JSON.parse(d.toString());
    if (m.t === "health" && killAt !== Infinity && serverRedMs === null && m.rows.some((row) => row.role === "controller" && !row.alive)) serverRedMs = Date.now() - killAt;
    if (m.t === "status" && killAt !== Infinity && serverTripMs === null && m.state === "TRIPPED") serverTripMs = Date.now() - killAt;
  });
  await page.waitForTimeout(500);
  killAt = Date.now();
  process.kill(pid, "SIGKILL");
  await healthRow("controller", "false");
  const redMs = Date.now() - killAt;
  await waitState("TRIPPED", 20);
  const trippedMs = Date.now() - killAt;
  const latched = await page.textContent("#latched");
  log(`controller killed: health red after ${redMs} ms, banner TRIPPED after ${trippedMs} ms; latched: ${latched}`);
  await page.waitForTimeout(300);
  watcher.close();
  log(`the dashboard's own frames: controller not alive after ${serverRedMs} ms, TRIPPED after ${serverTripMs} ms`);
  result("controller_red_server_ms", serverRedMs);
  result("controller_red_ms", redMs);
  result("controller_tripped_ms", trippedMs);
  if (!/STALE|LOST|HEARTBEAT|COMMAND/.test(latched)) throw new Error("the latched reason does not name the lost controller: " + latched);
  await page.waitForTimeout(500);
  await shot("04-controller-killed.png");

  step = "keyboard e-stop";
  await page.keyboard.press("Escape");
  await waitState("ESTOPPED", 10);
  log("Esc e-stopped the tripped system");

  step = "review";
  await page.click('#tabs button[data-tab="review"]');
  await page.waitForFunction(() => [...document.querySelectorAll("#trial-list option")].some((o) => o.value.endsWith("rig.mcap")), null, { timeout: T(20) });
  await page.selectOption("#trial-list", { value: "sim-rig/rig.mcap" });
  await page.click("#trial-open");
  await page.waitForFunction(() => window.talus.review && window.talus.review.series > 3, null, { timeout: T(60) });
  await page.selectOption("#span", "2");
  await page.fill("#scrub", "500");
  await page.dispatchEvent("#scrub", "input");
  await page.waitForTimeout(1500);
  const review = await page.evaluate(() => window.talus.review);
  log(`review: ${review.columns} columns over ${(review.t1 - review.t0).toFixed(2)} s, ${review.series} series`);
  await shot("05-review.png");
  const [download] = await Promise.all([page.waitForEvent("download", { timeout: T(20) }), page.click('button.png[data-png="left-tracking"]')]);
  const pngPath = join(art, "exported-" + download.suggestedFilename());
  await download.saveAs(pngPath);
  const png = readFileSync(pngPath);
  if (png.length < 2000 || png.readUInt32BE(0) !== 0x89504e47) throw new Error(`exported PNG ${pngPath} is not a PNG (${png.length} bytes)`);
  log(`exported PNG ${pngPath} (${png.length} bytes)`);
  result("png_bytes", png.length);
  const csvHref = await page.getAttribute("#csv", "href");
  const csv = await page.evaluate((h) => fetch(h).then((r) => r.text()), csvHref);
  const lines = csv.trim().split("\n");
  if (!lines[0].startsWith("time_s,device,reference,measured") || lines.length < 1000) throw new Error("CSV of the selection: " + lines[0] + ` (${lines.length} lines)`);
  writeFileSync(join(art, "selection.csv"), csv);
  log(`CSV of the 2 s selection: ${lines.length - 1} rows`);
  result("csv_rows", lines.length - 1);
  result("ok", "1");
} catch (e) {
  console.log(`FAILED at step '${step}': ${e.stack || e}`);
  try { await shot("failure.png"); } catch {}
  process.exitCode = 1;
} finally {
  await ctx.close();
  rmSync(profile, { recursive: true, force: true });
}
