// The viewer page in Debian's Chromium with WebGL disabled, against the real
// glserve: the page must work without WebGL, turn, zoom and pan the house as
// the paper does, and switch textures.
// Usage: node viewer.test.mjs GLSERVE_BINARY OUTPUT_DIR
import { spawn } from "node:child_process";
import { mkdirSync } from "node:fs";
import net from "node:net";
import path from "node:path";
import { chromium } from "playwright-core";

const [binary, outputDir] = process.argv.slice(2);
if (!binary || !outputDir) {
  console.error("usage: node viewer.test.mjs GLSERVE_BINARY OUTPUT_DIR");
  process.exit(2);
}
mkdirSync(outputDir, { recursive: true });

const results = [];
async function check(name, fn) {
  try {
    await fn();
    results.push([name, true]);
    console.log(`ok   ${name}`);
  } catch (e) {
    results.push([name, false]);
    console.log(`FAIL ${name}: ${e.message}`);
  }
}
function assert(condition, message) {
  if (!condition) throw new Error(message);
}
const near = (a, b, tol) => Math.abs(a - b) <= tol;

function freePort() {
  return new Promise((resolve) => {
    const s = net.createServer();
    s.listen(0, "127.0.0.1", () => {
      const { port } = s.address();
      s.close(() => resolve(port));
    });
  });
}

async function startServer(port) {
  const server = spawn(binary, ["serve", "--port", String(port)], { stdio: ["ignore", "inherit", "pipe"] });
  let log = "";
  server.stderr.on("data", (d) => { log += d; });
  const deadline = Date.now() + 30000;
  while (Date.now() < deadline) {
    try {
      const r = await fetch(`http://127.0.0.1:${port}/healthz`);
      if (r.ok) return { server, log: () => log };
    } catch { /* not up yet */ }
    await new Promise((r) => setTimeout(r, 100));
  }
  server.kill("SIGTERM");
  throw new Error(`glserve did not start:\n${log}`);
}

// The page is settled when nothing is in flight, nothing is pending, and no full frame is owed.
const settled = (page, minFrames) =>
  page.waitForFunction((n) => {
    const s = window.glserveState;
    const p = s && s.pending;
    return s && s.frames >= n && !s.inFlight && !s.dragging && !s.wantFull &&
      !(p.rotateDx || p.rotateDy || p.panDx || p.panDy || p.zoom);
  }, minFrames, { timeout: 20000 });
const state = (page) => page.evaluate(() => JSON.parse(JSON.stringify({
  view: window.glserveState.view, frames: window.glserveState.frames })));
const frameShot = (page) => page.locator("#frame").screenshot();

const port = await freePort();
const { server, log } = await startServer(port);
const url = `http://127.0.0.1:${port}/`;
const browser = await chromium.launch({
  executablePath: "/usr/bin/chromium",
  headless: true,
  args: ["--no-sandbox", "--disable-gpu", "--disable-webgl", "--disable-3d-apis", "--disable-background-networking",
         "--disable-component-update", "--disable-sync", "--no-first-run", "--disable-quic"],
});

try {
  const context = await browser.newContext({ viewport: { width: 1100, height: 700 } });
  const page = await context.newPage();
  page.on("pageerror", (e) => console.log(`page error: ${e.message}`));

  await check("the browser has no WebGL", async () => {
    await page.goto("about:blank");
    const webgl = await page.evaluate(() => {
      const c = document.createElement("canvas");
      return Boolean(c.getContext("webgl") || c.getContext("webgl2") || c.getContext("experimental-webgl"));
    });
    assert(!webgl, "a WebGL context was created: the test would not prove the page works without one");
  });

  await page.goto(url);
  let before = null;
  await check("the first frame arrives with its X-View", async () => {
    await settled(page, 1);
    const s = await state(page);
    assert(s.view && s.view.orientation.length === 4, `no X-View kept: ${JSON.stringify(s)}`);
    assert(near(s.view.orientation[0], 1, 1e-12), `default orientation is not identity: ${s.view.orientation}`);
    const size = await page.evaluate(() => [document.getElementById("frame").naturalWidth, document.getElementById("frame").naturalHeight]);
    assert(size[0] === 512 && size[1] === 512, `frame is ${size}`);
  });

  const box = await page.locator("#frame").boundingBox();
  const cx = box.x + box.width / 2, cy = box.y + box.height / 2;

  await check("a 120-pixel drag turns the house 12 degrees about Y", async () => {
    before = await frameShot(page);
    const s0 = await state(page);
    await page.mouse.move(cx, cy);
    await page.mouse.down();
    await page.mouse.move(cx + 120, cy, { steps: 12 });
    await page.mouse.up();
    await settled(page, s0.frames + 1);
    const s1 = await state(page);
    const [w, x, y, z] = s1.view.orientation;
    const half = (12 / 2) * Math.PI / 180;  // from identity, Ry(12 degrees)
    assert(near(w, Math.cos(half), 1e-9) && near(y, Math.sin(half), 1e-9) && near(x, 0, 1e-12) && near(z, 0, 1e-12),
      `orientation ${s1.view.orientation}, expected [${Math.cos(half)}, 0, ${Math.sin(half)}, 0]`);
    const after = await frameShot(page);
    assert(!after.equals(before), "the image did not change");
  });

  await check("PageUp brings the eye 0.1 closer", async () => {
    const s0 = await state(page);
    await page.keyboard.press("PageUp");
    await settled(page, s0.frames + 1);
    const s1 = await state(page);
    assert(near(s1.view.distance, s0.view.distance - 0.1, 1e-9), `distance ${s0.view.distance} -> ${s1.view.distance}`);
    const scrolled = await page.evaluate(() => window.scrollY);
    assert(scrolled === 0, `the page scrolled to ${scrolled}`);
  });

  await check("shift-drag pans without turning", async () => {
    const s0 = await state(page);
    await page.keyboard.down("Shift");
    await page.mouse.move(cx, cy);
    await page.mouse.down();
    await page.mouse.move(cx + 40, cy + 30, { steps: 5 });
    await page.mouse.up();
    await page.keyboard.up("Shift");
    await settled(page, s0.frames + 1);
    const s1 = await state(page);
    assert(s1.view.offset[0] > s0.view.offset[0] && s1.view.offset[1] < s0.view.offset[1],
      `offset ${s0.view.offset} -> ${s1.view.offset} (right and down on screen is +x, -y in eye space)`);
    assert(JSON.stringify(s1.view.orientation) === JSON.stringify(s0.view.orientation),
      `orientation changed: ${s0.view.orientation} -> ${s1.view.orientation}`);
  });

  await check("switching to wood changes the image", async () => {
    const s0 = await state(page);
    const brick = await frameShot(page);
    await page.selectOption("#texture", "wood");
    await settled(page, s0.frames + 1);
    const wood = await frameShot(page);
    assert(!wood.equals(brick), "the wood frame looks like the brick one");
  });

  await check("a screenshot of the page is saved", async () => {
    const file = path.join(outputDir, "viewer.png");
    await page.screenshot({ path: file });
    console.log(`     saved ${file}`);
  });

  await check("without JavaScript the page still shows a frame and a form", async () => {
    const plain = await browser.newContext({ javaScriptEnabled: false });
    const p = await plain.newPage();
    await p.goto(url);
    await p.waitForFunction(() => document.getElementById("frame").complete, null, { timeout: 20000 });
    const width = await p.evaluate(() => document.getElementById("frame").naturalWidth);
    assert(width === 512, `the plain frame did not load (naturalWidth ${width})`);
    assert(await p.locator("form.fallback").isVisible(), "no fallback form");
    await p.fill("input[name='view.yaw']", "60");
    await Promise.all([p.waitForNavigation(), p.click("form.fallback button")]);
    assert(p.url().includes("/render?") && p.url().includes("view.yaw=60"), `the form went to ${p.url()}`);
    await plain.close();
  });
} finally {
  await browser.close();
  server.kill("SIGTERM");
  await new Promise((r) => server.on("exit", r));
}

const failed = results.filter(([, ok]) => !ok).length;
console.log(`${results.length - failed} passed, ${failed} failed`);
if (failed) console.log(log());
process.exit(failed ? 1 : 0);
