// The viewer page in Debian's Chromium with WebGL disabled, against the real
// glserve: the page must work without WebGL, turn, zoom and pan the house as
// the paper does (mouse, keys, touch), switch textures, send cheap frames while
// moving and exact ones at rest, size frames to its box and the pixel ratio,
// keep every delta with two requests in flight, and hand scripts the frame shown.
// Usage: node viewer.test.mjs GLSERVE_BINARY OUTPUT_DIR
import { execFileSync, spawn } from "node:child_process";
import { mkdirSync, mkdtempSync, readFileSync, rmSync } from "node:fs";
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

// A store of the test's own: the uploads below must not outlive it.
const store = mkdtempSync(path.join(outputDir, "browser-store-"));

async function startServer(port) {
  const server = spawn(binary, ["serve", "--port", String(port), "--store", store], { stdio: ["ignore", "inherit", "pipe"] });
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

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

// The page is settled when nothing is in flight, input rests, and the frame shown is the one it wants.
const settled = (page, minFrames) =>
  page.waitForFunction((n) => {
    const s = window.glserveState;
    return s && s.frames >= n && s.settled();
  }, minFrames, { timeout: 20000 });
const state = (page) => page.evaluate(() => JSON.parse(JSON.stringify({
  view: window.glserveState.base, frames: window.glserveState.frames,
  dropped: window.glserveState.dropped })));
const frameShot = (page) => page.locator("#frame").screenshot();
const cssBox = (page) => page.evaluate(() => {
  const r = document.getElementById("frame").getBoundingClientRect();
  return { width: Math.round(r.width), height: Math.round(r.height) };
});

// The page's frames: POST /render, with the model in the query too (for a balancer's hash).
const isRender = (url) => url.pathname === "/render";

// Every POST /render the page makes: its body, its answer's Content-Type, and how many overlap.
function watchRenders(page) {
  const log = { requests: [], inFlight: 0, maxInFlight: 0 };
  const done = (request) => {
    const entry = log.requests.find((e) => e.request === request);
    if (!entry || entry.done) return;
    entry.done = true;
    log.inFlight -= 1;
  };
  page.on("request", (request) => {
    if (request.method() !== "POST" || new URL(request.url()).pathname !== "/render") return;
    log.requests.push({ request, body: JSON.parse(request.postData()), contentType: null, done: false });
    log.inFlight += 1;
    log.maxInFlight = Math.max(log.maxInFlight, log.inFlight);
  });
  page.on("response", (response) => {
    const entry = log.requests.find((e) => e.request === response.request());
    if (entry) entry.contentType = response.headers()["content-type"];
  });
  page.on("requestfinished", done);
  page.on("requestfailed", done);
  return log;
}

// The X-View the server gives one request of the summed input from a starting view.
async function viewAfter(body) {
  const r = await fetch(`${url}render`, { method: "POST", body: JSON.stringify(body) });
  assert(r.ok, `reference request failed: ${r.status} ${await r.text()}`);
  return JSON.parse(r.headers.get("x-view"));
}
function assertSameView(got, want, tol, what) {
  const a = [...got.orientation, got.distance, ...got.offset];
  const b = [...want.orientation, want.distance, ...want.offset];
  const worst = Math.max(...a.map((v, i) => Math.abs(v - b[i])));
  assert(worst <= tol, `${what}: view ${JSON.stringify(got)} differs from ${JSON.stringify(want)} by ${worst}`);
}

const port = await freePort();
const { server, log } = await startServer(port);
const url = `http://127.0.0.1:${port}/`;
const browser = await chromium.launch({
  executablePath: "/usr/bin/chromium",
  headless: true,
  args: ["--no-sandbox", "--disable-gpu", "--disable-webgl", "--disable-3d-apis", "--disable-background-networking",
         "--disable-component-update", "--disable-sync", "--no-first-run", "--disable-quic"],
});
const testStart = Date.now();

try {
  const context = await browser.newContext({ viewport: { width: 1100, height: 700 }, hasTouch: true, acceptDownloads: true });
  const page = await context.newPage();
  page.on("pageerror", (e) => console.log(`page error: ${e.message}`));
  const renders = watchRenders(page);
  const lastRender = () => renders.requests[renders.requests.length - 1];

  await check("the browser has no WebGL", async () => {
    await page.goto("about:blank");
    const webgl = await page.evaluate(() => {
      const c = document.createElement("canvas");
      return Boolean(c.getContext("webgl") || c.getContext("webgl2") || c.getContext("experimental-webgl"));
    });
    assert(!webgl, "a WebGL context was created: the test would not prove the page works without one");
  });

  await page.goto(url);
  let initial = null;
  await check("the first frame is a PNG the size of the frame's box, with its X-View", async () => {
    await settled(page, 1);
    const s = await state(page);
    initial = s.view;
    assert(s.view && s.view.orientation.length === 4, `no X-View kept: ${JSON.stringify(s)}`);
    assert(near(s.view.orientation[0], 1, 1e-12), `default orientation is not identity: ${s.view.orientation}`);
    const box = await cssBox(page);
    const size = await page.evaluate(() => [document.getElementById("frame").naturalWidth, document.getElementById("frame").naturalHeight]);
    assert(box.width > 512 && box.height > 400, `the frame's box did not grow with the window: ${JSON.stringify(box)}`);
    assert(size[0] === box.width && size[1] === box.height, `frame is ${size}, its box ${JSON.stringify(box)}`);
    assert(lastRender().contentType === "image/png", `first frame is ${lastRender().contentType}`);
  });

  const box = await page.locator("#frame").boundingBox();
  const cx = box.x + box.width / 2, cy = box.y + box.height / 2;

  await check("a drag shows JPEG frames while moving, a PNG anti-aliased at rest; X-View is the summed input", async () => {
    const s0 = await state(page);
    const first = renders.requests.length;
    const before = await frameShot(page);
    await page.mouse.move(cx, cy);
    await page.mouse.down();
    for (let i = 1; i <= 24; i++) {  // 240 pixels in 24 moves, about 20 ms apart: frames overlap the input
      await page.mouse.move(cx + 10 * i, cy);
      await sleep(20);
    }
    await page.mouse.up();
    await settled(page, s0.frames + 1);
    const during = renders.requests.slice(first, -1);
    const jpegs = during.filter((e) => e.contentType === "image/jpeg");
    assert(jpegs.length >= 2, `only ${jpegs.length} JPEG frames of ${during.length} during the drag`);
    const box = await cssBox(page);
    for (const e of jpegs) {
      assert(e.body.format === "jpeg" && e.body.aa === "none" && e.body.quality === 70, `drag frame asked ${JSON.stringify(e.body)}`);
      assert(e.body.width === Math.round(box.width * 0.5), `drag frame ${e.body.width} wide, box ${box.width} (scale 0.5)`);
    }
    const rest = lastRender();
    assert(rest.contentType === "image/png" && rest.body.format === "png", `the frame at rest is ${rest.contentType}`);
    const aa = await page.locator("#aa").inputValue();
    assert(aa === "auto" && rest.body.aa === aa && rest.body.width === box.width, `rest frame ${JSON.stringify(rest.body)}`);
    const s1 = await state(page);
    const want = await viewAfter({ view: s0.view, rotate: { dx: 240, dy: 0 }, width: rest.body.width, height: rest.body.height });
    assertSameView(s1.view, want, 1e-9, "after the drag");
    const [w, , y] = s1.view.orientation;
    assert(near(w, Math.cos(12 * Math.PI / 180), 1e-9) && near(y, Math.sin(12 * Math.PI / 180), 1e-9), "not Ry(24 degrees)");
    assert(!(await frameShot(page)).equals(before), "the image did not change");
    console.log(`     ${during.length} frames while dragging (${jpegs.length} JPEG), ${s1.dropped} dropped as stale, ` +
      `at most ${renders.maxInFlight} in flight`);
  });

  await check("five quick PageUps bring the eye exactly 0.5 closer", async () => {
    const s0 = await state(page);
    for (let i = 0; i < 5; i++) await page.keyboard.press("PageUp");
    await settled(page, s0.frames + 1);
    const s1 = await state(page);
    assert(near(s1.view.distance, s0.view.distance - 0.5, 1e-9), `distance ${s0.view.distance} -> ${s1.view.distance}`);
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

  const cdp = await context.newCDPSession(page);
  const touch = (type, points) => cdp.send("Input.dispatchTouchEvent", {
    type, touchPoints: points.map(([x, y], id) => ({ x, y, id })) });

  await check("a one-finger touch drag rotates by the summed input, every third answer a 503", async () => {
    const s0 = await state(page);
    let n = 0, busy = 0;
    await page.route(isRender, (route) => {
      if (++n % 3) return route.continue();
      busy += 1;
      return route.fulfill({ status: 503, headers: { "Retry-After": "1" }, contentType: "application/json",
        body: JSON.stringify({ error: "render queue full" }) });
    });
    await touch("touchStart", [[cx, cy]]);
    for (let i = 1; i <= 10; i++) { await touch("touchMove", [[cx, cy + 8 * i]]); await sleep(15); }
    await touch("touchEnd", []);
    await settled(page, s0.frames + 1);
    await page.unroute(isRender);
    assert(busy >= 1, "no request was answered 503");
    const s1 = await state(page);
    const rest = lastRender().body;
    const want = await viewAfter({ view: s0.view, rotate: { dx: 0, dy: 80 }, width: rest.width, height: rest.height });
    assertSameView(s1.view, want, 1e-9, "after the touch drag");
  });

  await check("a two-finger pinch zooms in by the spread's ratio", async () => {
    const s0 = await state(page);
    await touch("touchStart", [[cx - 50, cy], [cx + 50, cy]]);
    for (let i = 1; i <= 10; i++) { await touch("touchMove", [[cx - 50 - 2.5 * i, cy], [cx + 50 + 2.5 * i, cy]]); await sleep(15); }
    await touch("touchEnd", []);
    await settled(page, s0.frames + 1);
    const s1 = await state(page);
    assert(near(s1.view.distance, s0.view.distance * 100 / 150, 1e-6), `distance ${s0.view.distance} -> ${s1.view.distance}`);
    assert(JSON.stringify(s1.view.orientation) === JSON.stringify(s0.view.orientation), "the pinch turned the model");
  });

  await check("switching to wood changes the image", async () => {
    const s0 = await state(page);
    const brick = await frameShot(page);
    await page.selectOption("#texture", "wood");
    await settled(page, s0.frames + 1);
    const wood = await frameShot(page);
    assert(!wood.equals(brick), "the wood frame looks like the brick one");
  });

  await check("never more than two requests in flight", async () => {
    assert(renders.maxInFlight <= 2, `${renders.maxInFlight} requests were in flight at once`);
    assert(renders.maxInFlight === 2, `the page never overlapped two requests (max ${renders.maxInFlight})`);
  });

  await check("the curl command and the download reproduce the shown PNG byte for byte", async () => {
    const [download] = await Promise.all([page.waitForEvent("download"), page.click("#download")]);
    const shown = readFileSync(await download.path());
    assert(shown.subarray(1, 4).toString() === "PNG", "the download is not a PNG");
    const command = await page.locator("#curl").inputValue();
    const body = JSON.parse(command.match(/-d '([^']*)'/)[1]);
    assert(body.view && !body.rotate && !body.pan && body.zoom === undefined, `the curl body has deltas: ${JSON.stringify(body)}`);
    assert(body.texture === "wood" && body.format === "png", `the curl body misses settings: ${JSON.stringify(body)}`);
    const dir = mkdtempSync(path.join(outputDir, "curl-"));
    execFileSync("bash", ["-c", command], { cwd: dir });
    const file = command.match(/-o (\S+)$/)[1];
    const again = readFileSync(path.join(dir, file));
    assert(again.equals(shown), `curl gave ${again.length} bytes, the page shows ${shown.length}`);
    assert(download.suggestedFilename() === file, `download named ${download.suggestedFilename()}, curl writes ${file}`);
  });

  await check("a screenshot of the page is saved", async () => {
    const file = path.join(outputDir, "viewer.png");
    await page.evaluate(() => { document.activeElement.blur(); document.getElementById("controls").scrollTop = 0; });
    await page.screenshot({ path: file });
    console.log(`     saved ${file}`);
  });

  await check("a smaller window asks for a smaller frame", async () => {
    const s0 = await state(page);
    const before = lastRender().body;
    await page.setViewportSize({ width: 900, height: 560 });
    await settled(page, s0.frames + 1);
    const after = lastRender().body;
    const box = await cssBox(page);
    assert(after.width === box.width && after.height === box.height && after.width < before.width && after.height < before.height,
      `${before.width}x${before.height} -> ${after.width}x${after.height}, box ${JSON.stringify(box)}`);
  });

  await check("reset returns to the initial view", async () => {
    const s0 = await state(page);
    await page.click("#reset");
    await settled(page, s0.frames + 1);
    const s1 = await state(page);
    assertSameView(s1.view, initial, 0, "after reset");
  });

  await check("devicePixelRatio 2 doubles the frame's pixels; a 400 on width shrinks it", async () => {
    const hi = await browser.newContext({ viewport: { width: 700, height: 500 }, deviceScaleFactor: 2 });
    const p = await hi.newPage();
    const hiRenders = watchRenders(p);
    await p.goto(url);
    await settled(p, 1);
    const box = await cssBox(p);
    const first = hiRenders.requests[hiRenders.requests.length - 1].body;
    assert(first.width === 2 * box.width && first.height === 2 * box.height, `asked ${first.width}x${first.height} for ${JSON.stringify(box)}`);
    // A server with a smaller --max-pixels: it answers 400 on width, the page asks for fewer pixels.
    const limit = 200000;
    await p.route(isRender, (route) => {
      const b = JSON.parse(route.request().postData() || "{}");
      if (b.width * b.height <= limit) return route.continue();
      return route.fulfill({ status: 400, contentType: "application/json",
        body: JSON.stringify({ error: "width*height over the limit", field: "width" }) });
    });
    const frames = await p.evaluate(() => window.glserveState.frames);
    await p.setViewportSize({ width: 720, height: 520 });
    await settled(p, frames + 1);
    const last = hiRenders.requests[hiRenders.requests.length - 1].body;
    assert(last.width * last.height <= limit, `the page settled on ${last.width}x${last.height}`);
    await hi.close();
  });

  await check("without JavaScript the page still shows a frame and a form", async () => {
    const plain = await browser.newContext({ javaScriptEnabled: false });
    const p = await plain.newPage();
    await p.goto(url);
    await p.waitForFunction(() => document.getElementById("plain-frame").complete, null, { timeout: 20000 });
    const width = await p.evaluate(() => document.getElementById("plain-frame").naturalWidth);
    assert(width === 512, `the plain frame did not load (naturalWidth ${width})`);
    assert(await p.locator("form.fallback").isVisible(), "no fallback form");
    assert(!(await p.locator("#frame").isVisible()) && !(await p.locator("#controls").isVisible()), "script-only parts show");
    await p.fill("input[name='view.yaw']", "60");
    await Promise.all([p.waitForNavigation(), p.click("form.fallback button")]);
    assert(p.url().includes("/render?") && p.url().includes("view.yaw=60"), `the form went to ${p.url()}`);
    await plain.close();
  });
  // Uploads from the page: three real files of a glTF (its .bin and image beside it) chosen with
  // "Open a model…", then a dropped OBJ, then a file the server refuses.
  const boxFolder = "/usr/share/assimp/models/glTF2/BoxTextured-glTF/";
  let uploadedId = "";
  await check("Open a model… uploads a glTF with its parts, shows it, and puts it in the address", async () => {
    const s0 = await state(page);
    const [chooser] = await Promise.all([page.waitForEvent("filechooser"), page.click("#open-model")]);
    await chooser.setFiles([`${boxFolder}BoxTextured.gltf`, `${boxFolder}BoxTextured0.bin`, `${boxFolder}CesiumLogoFlat.png`]);
    await page.waitForFunction(() => window.glserveState.uploads.length === 1 && window.glserveState.uploads[0].phase !== "uploading"
      && window.glserveState.uploads[0].phase !== "baking", null, { timeout: 30000 });
    const record = await page.evaluate(() => window.glserveState.uploads[0]);
    assert(record.phase === "done" && record.status === 201, `the upload ended ${record.phase} ${record.status}: ${record.error}`);
    assert(record.progress.length > 0, "no progress event reached the bar");
    assert(/^[0-9a-f]{64}$/.test(record.id), `no id: ${record.id}`);
    uploadedId = record.id;
    await settled(page, s0.frames + 1);
    assert(lastRender().body.model === uploadedId, `the page asks for ${lastRender().body.model}`);
    assert(lastRender().body.texture === "model", "the upload is not drawn with its own texture");
    const hash = await page.evaluate(() => location.hash);
    assert(hash.includes(`model=${uploadedId}`), `the address is ${hash}`);
    assert(await page.locator("#upload-progress").isHidden(), "the bar stayed after the upload");
    assert((await page.textContent("#upload-status")).includes("12 triangles"), await page.textContent("#upload-status"));
  });

  await check("the link with #model= opens that model for another visitor", async () => {
    const other = await browser.newContext({ viewport: { width: 800, height: 600 } });
    const p = await other.newPage();
    const otherRenders = watchRenders(p);
    await p.goto(`${url}#model=${uploadedId}`);
    await p.waitForFunction((id) => document.getElementById("model").value === id, uploadedId, { timeout: 20000 });
    await settled(p, 1);
    const last = otherRenders.requests[otherRenders.requests.length - 1].body;
    assert(last.model === uploadedId, `the linked page draws ${last.model}`);
    await other.close();
  });

  await check("a file dropped on the frame uploads and shows; a refused one shows the server's reason", async () => {
    const s0 = await state(page);
    const drop = async (name, text) => {
      const data = await page.evaluateHandle(([n, t]) => {
        const dt = new DataTransfer();
        dt.items.add(new File([t], n, { type: "application/octet-stream" }));
        return dt;
      }, [name, text]);
      await page.dispatchEvent("#frame", "dragover", { dataTransfer: data });
      await page.dispatchEvent("#frame", "drop", { dataTransfer: data });
    };
    await drop("tetra.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
    await page.waitForFunction(() => ["done", "refused", "failed"].includes(window.glserveState.uploads[1]?.phase), null, { timeout: 30000 });
    const dropped = await page.evaluate(() => window.glserveState.uploads[1]);
    assert(dropped.phase === "done", `the dropped file ended ${dropped.phase}: ${dropped.error}`);
    await settled(page, s0.frames + 1);
    assert(lastRender().body.model === dropped.id, `the page asks for ${lastRender().body.model}, not the dropped model`);
    await drop("cloud.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n1 0 0\n0 1 0\n");
    await page.waitForFunction(() => ["done", "refused", "failed"].includes(window.glserveState.uploads[2]?.phase), null, { timeout: 30000 });
    const refused = await page.evaluate(() => window.glserveState.uploads[2]);
    assert(refused.phase === "refused" && refused.status === 422, `the point cloud ended ${refused.phase} ${refused.status}`);
    const shown = await page.textContent("#message");
    assert(shown.includes("cloud.ply was refused (422)") && shown.includes("point cloud"), `the page says: ${shown}`);
  });

  // Nothing of the panel is cut off, at the window the issue named and on a phone.
  for (const [width, height, file] of [[1100, 700, "viewer-1100.png"], [390, 844, "viewer-390.png"]]) {
    await check(`at ${width}x${height} no control is cut off; a screenshot is saved`, async () => {
      await page.setViewportSize({ width, height });
      await page.evaluate(() => { document.getElementById("model").value = "house"; document.getElementById("model").dispatchEvent(new Event("change")); });
      await settled(page, 1);
      const clipped = await page.evaluate(() => {
        const panel = document.getElementById("controls").getBoundingClientRect();
        const out = [];
        for (const el of document.querySelectorAll("#controls select, #controls input, #controls button, #controls textarea")) {
          if (el.hidden || el.type === "file" || el.closest("[hidden]")) continue;
          const r = el.getBoundingClientRect();
          if (r.right > panel.right + 0.5 || r.left < panel.left - 0.5 || r.right > window.innerWidth + 0.5)
            out.push(`${el.id || el.tagName} ${Math.round(r.left)}..${Math.round(r.right)} outside ${Math.round(panel.left)}..${Math.round(panel.right)}`);
        }
        if (document.documentElement.scrollWidth > window.innerWidth) out.push(`the page scrolls sideways (${document.documentElement.scrollWidth} px)`);
        return out;
      });
      assert(clipped.length === 0, clipped.join("; "));
      const shot = path.join(outputDir, file);
      await page.evaluate(() => { document.activeElement.blur(); window.scrollTo(0, 0); document.getElementById("controls").scrollTop = 0; });
      await page.screenshot({ path: shot, fullPage: width < 500 });
      console.log(`     saved ${shot}`);
    });
  }
} finally {
  await browser.close();
  server.kill("SIGTERM");
  await new Promise((r) => server.on("exit", r));
  rmSync(store, { recursive: true, force: true });
}
console.log(`     the browser checks took ${((Date.now() - testStart) / 1000).toFixed(1)} s`);

const failed = results.filter(([, ok]) => !ok).length;
console.log(`${results.length - failed} passed, ${failed} failed`);
if (failed) console.log(log());
process.exit(failed ? 1 : 0);
