// The viewer page as a user gets it: Debian's Chromium (WebGL off) drags the
// house for a few seconds at each network condition, for the page as it ships
// and for its PNG-only, one-request-at-a-time mode (/#mode=png-only), all in
// one run. Measures the frames shown per second while dragging and the time
// from a pointer move to the first frame on screen that includes it.
// Usage: node page_bench.mjs URL OUT.json [DRAG_SECONDS] [ROUNDS]
// ROUNDS (default 3) repeats every condition in turn: OUT.json has each run,
// and the report takes the median (the machine is shared and noisy).
import { writeFileSync } from "node:fs";
import { chromium } from "playwright-core";

const [url, outPath, dragSecondsArg, roundsArg] = process.argv.slice(2);
if (!url || !outPath) {
  console.error("usage: node page_bench.mjs URL OUT.json [DRAG_SECONDS] [ROUNDS]");
  process.exit(2);
}
const dragSeconds = Number(dragSecondsArg || 4);
const rounds = Number(roundsArg || 3);
if (!Number.isInteger(rounds) || rounds < 1 || !(dragSeconds > 0)) {
  console.error(`page_bench: DRAG_SECONDS must be positive and ROUNDS a whole number from 1 (got ${dragSecondsArg}, ${roundsArg})`);
  process.exit(2);
}
const MOVE_EVERY_MS = 16;  // a 60 Hz pointer
const MOVE_PX = 3;

// Chrome DevTools Protocol throttling; throughput in bytes per second.
const networks = [
  { name: "loopback", latency: 0, bits: 0 },
  { name: "50 Mbit/s, 20 ms", latency: 20, bits: 50e6 },
  { name: "10 Mbit/s, 40 ms", latency: 40, bits: 10e6 },
];
const modes = [
  { name: "page (JPEG moving, 2 in flight)", hash: "" },
  { name: "PNG-only, 1 in flight", hash: "#mode=png-only" },
];

const percentile = (sorted, p) => sorted.length ? sorted[Math.min(sorted.length - 1, Math.floor(p * sorted.length))] : NaN;

// Latency of each input: until the first frame shown after it whose rotation total includes it.
function inputToFrame(trace) {
  const shown = trace.filter((e) => e.kind === "shown");
  const latencies = [];
  let missed = 0;
  for (const input of trace.filter((e) => e.kind === "input")) {
    const frame = shown.find((s) => s.t >= input.t && s.moves >= input.moves);
    if (frame) latencies.push(frame.t - input.t);
    else missed += 1;
  }
  latencies.sort((a, b) => a - b);
  return { p50: percentile(latencies, 0.5), p95: percentile(latencies, 0.95), inputs: latencies.length + missed, missed };
}

async function measure(browser, network, mode) {
  const context = await browser.newContext({ viewport: { width: 1100, height: 700 } });
  const page = await context.newPage();
  const cdp = await context.newCDPSession(page);
  // Loopback needs no emulation, and DevTools' Network domain, once enabled,
  // sends an event per request to this script: CPU a user's browser does not spend.
  if (network.latency || network.bits) {
    await cdp.send("Network.enable");
    await cdp.send("Network.emulateNetworkConditions", {
      offline: false, latency: network.latency,
      downloadThroughput: network.bits ? network.bits / 8 : -1, uploadThroughput: network.bits ? network.bits / 8 : -1,
    });
  }
  await page.goto(url + mode.hash);
  await page.waitForFunction(() => window.glserveState && window.glserveState.frames >= 1 && window.glserveState.settled(),
                             null, { timeout: 30000 });
  const box = await page.locator("#frame").boundingBox();
  const cx = box.x + box.width / 2, cy = box.y + box.height / 2;
  await page.evaluate(() => { window.glserveState.trace = []; });
  await page.mouse.move(cx, cy);
  await page.mouse.down();  // a real press: the page captures pointer 1, the mouse
  // The moves come from inside the page, on a timer: one CDP round trip per
  // move would cap the input rate (about 13 Hz measured) below the frame rate.
  const start = Date.now();
  await page.evaluate(({ seconds, every, px, x0, y }) => new Promise((resolve) => {
    const frame = document.getElementById("frame");
    let x = x0;
    const timer = setInterval(() => {
      x += px;
      frame.dispatchEvent(new PointerEvent("pointermove", {
        pointerId: 1, pointerType: "mouse", isPrimary: true, buttons: 1, clientX: x, clientY: y, bubbles: true }));
    }, every);
    setTimeout(() => { clearInterval(timer); resolve(); }, seconds * 1000);
  }), { seconds: dragSeconds, every: MOVE_EVERY_MS, px: MOVE_PX, x0: cx, y: cy });
  const elapsed = (Date.now() - start) / 1000;
  await new Promise((r) => setTimeout(r, 1000));  // frames still in flight land in the trace
  const trace = await page.evaluate(() => window.glserveState.trace);
  await page.mouse.up();
  const inputs = trace.filter((e) => e.kind === "input");
  const dragMs = inputs.length ? inputs[inputs.length - 1].t - inputs[0].t : elapsed * 1000;
  const shownInDrag = trace.filter((e) => e.kind === "shown").filter((e) => inputs.length && e.t >= inputs[0].t && e.t <= inputs[inputs.length - 1].t);
  const result = {
    network: network.name, mode: mode.name, frameCss: `${Math.round(box.width)}x${Math.round(box.height)}`,
    framesPerSecond: shownInDrag.length / (dragMs / 1000),
    ...inputToFrame(trace),
  };
  await context.close();
  return result;
}

const browser = await chromium.launch({
  executablePath: "/usr/bin/chromium",
  headless: true,
  args: ["--no-sandbox", "--disable-gpu", "--disable-webgl", "--disable-3d-apis", "--disable-background-networking",
         "--disable-component-update", "--disable-sync", "--no-first-run", "--disable-quic"],
});
const results = [];
try {
  for (let round = 1; round <= rounds; ++round) {
    for (const network of networks) {
      for (const mode of modes) {
        const r = { round, ...(await measure(browser, network, mode)) };
        console.error(`round ${round}: ${r.network} | ${r.mode}: ${r.framesPerSecond.toFixed(1)} frames/s, ` +
                      `input to frame p50 ${r.p50.toFixed(0)} ms, p95 ${r.p95.toFixed(0)} ms ` +
                      `(${r.inputs} inputs, ${r.missed} never shown)`);
        results.push(r);
      }
    }
  }
} finally {
  await browser.close();
}
writeFileSync(outPath, JSON.stringify(results, null, 2));
