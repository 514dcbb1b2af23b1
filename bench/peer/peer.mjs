// The peer: headless Chromium rendering the house with WebGL (three.js), each
// frame taken as a PNG through playwright-core, two ways: an element
// screenshot, and the page's own canvas.toDataURL('image/png'). With MODEL
// (a .gltf, .glb or .obj file), that model instead (model_page.html: three's
// GLTFLoader, OBJLoader + MTLLoader, Phong materials by glserve's rule, the
// same framing), its folder's files served at /model/.
// Usage: node peer.mjs GLSERVE_BINARY SIZE SECONDS [MODEL]
import { execFileSync } from "node:child_process";
import { existsSync, readFileSync, statSync, writeFileSync } from "node:fs";
import http from "node:http";
import path from "node:path";
import { fileURLToPath } from "node:url";
import { chromium } from "playwright-core";

const here = path.dirname(fileURLToPath(import.meta.url));
const [binary, sizeArg = "512", secondsArg = "10", modelPath] = process.argv.slice(2);
const size = Number(sizeArg), seconds = Number(secondsArg);
execFileSync(binary, ["texture", "brick", "--out", "/tmp/glserve-peer-brick.png"]);
const files = {
  "/": [readFileSync(path.join(here, modelPath ? "model_page.html" : "page.html")), "text/html"],
  "/three.module.js": [readFileSync(path.join(here, "node_modules/three/build/three.module.js")), "text/javascript"],
  "/house.json": [readFileSync(path.join(here, "../../assets/house.json")), "application/json"],
  "/brick.png": [readFileSync("/tmp/glserve-peer-brick.png"), "image/png"],
};
const types = { ".js": "text/javascript", ".png": "image/png", ".jpg": "image/jpeg", ".jpeg": "image/jpeg",
                ".gltf": "model/gltf+json", ".glb": "model/gltf-binary", ".bin": "application/octet-stream" };
// A file under `root` named by the rest of the URL, never outside it.
function under(root, rest) {
  const file = path.resolve(root, decodeURIComponent(rest));
  if (!file.startsWith(path.resolve(root) + path.sep) || !existsSync(file) || !statSync(file).isFile()) return undefined;
  return [readFileSync(file), types[path.extname(file).toLowerCase()] || "text/plain"];
}
const jsm = path.join(here, "node_modules/three/examples/jsm");
const server = http.createServer((req, res) => {
  const url = req.url.split("?")[0];
  const file = files[url] ||
    (url.startsWith("/jsm/") ? under(jsm, url.slice(5)) : undefined) ||
    (modelPath && url.startsWith("/model/") ? under(path.dirname(path.resolve(modelPath)), url.slice(7)) : undefined);
  if (!file) { res.writeHead(404); res.end(); return; }
  res.writeHead(200, { "Content-Type": file[1] });
  res.end(file[0]);
});
await new Promise((r) => server.listen(0, "127.0.0.1", r));
const modelName = modelPath ? path.basename(modelPath) : undefined;
const url = `http://127.0.0.1:${server.address().port}/?size=${size}` +
  (modelName ? `&model=${encodeURIComponent(modelName)}` : "");

const browser = await chromium.launch({
  executablePath: "/usr/bin/chromium",
  headless: true,
  args: ["--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--ignore-gpu-blocklist",
         "--disable-background-networking", "--disable-component-update", "--disable-sync", "--no-first-run",
         "--disable-quic"],
});
try {
  const page = await browser.newPage({ viewport: { width: size, height: size } });
  page.on("pageerror", (e) => console.error(`peer page: ${e.message}`));
  await page.goto(url);
  await page.waitForFunction(() => window.ready === true, null, { timeout: 60000 });
  const glRenderer = await page.evaluate(() => {
    const gl = document.querySelector("canvas").getContext("webgl2");
    const info = gl.getExtension("WEBGL_debug_renderer_info");
    return info ? gl.getParameter(info.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER);
  });
  const canvas = page.locator("canvas");
  const modes = {
    screenshot: async (i) => {
      await page.evaluate(([y, p]) => window.renderView(y, p), [(i * 7.3) % 360, ((i * 13.1) % 120) - 60]);
      return canvas.screenshot({ type: "png" });
    },
    todataurl: async (i) => {
      const data = await page.evaluate(([y, p]) => window.frameAsDataUrl(y, p), [(i * 7.3) % 360, ((i * 13.1) % 120) - 60]);
      return Buffer.from(data.slice(data.indexOf(",") + 1), "base64");
    },
  };
  for (const [mode, frame] of Object.entries(modes)) {
    for (let i = 0; i < 5; ++i) await frame(i);  // warm-up
    let frames = 0, bytes = 0;
    const start = performance.now();
    while (performance.now() - start < seconds * 1000) {
      const png = await frame(frames);
      if (png[1] !== 0x50) throw new Error(`${mode} did not return a PNG`);
      // GLSERVE_PEER_SAVE=DIR keeps the first frame of each mode, to compare with glserve's by eye.
      if (frames === 0 && process.env.GLSERVE_PEER_SAVE)
        writeFileSync(path.join(process.env.GLSERVE_PEER_SAVE, `${modelName ? path.parse(modelName).name : "house"}-${mode}-${size}.png`), png);
      bytes += png.length;
      frames += 1;
    }
    const elapsed = (performance.now() - start) / 1000;
    console.log(`GLSERVE_PEER${modelName ? ` model=${path.parse(modelName).name}` : ""} mode=${mode} size=${size} fps=${(frames / elapsed).toFixed(2)} frames=${frames} ` +
                `mean_kib=${(bytes / frames / 1024).toFixed(0)} renderer="${glRenderer}"`);
  }
} finally {
  await browser.close();
  server.close();
}
