// The viewer: shows server-rendered frames and forwards the paper's interaction
// (drag to rotate, PgUp/PgDn to zoom) plus pan, by mouse, keys and touch.
//
// Frames: while the user moves the model the page asks for cheap frames (JPEG,
// no anti-aliasing, optionally fewer pixels that the browser scales up); once
// input has rested REST_MS it asks for the exact frame (PNG, full size, the
// anti-aliasing set: the server's automatic choice unless chosen otherwise).
//
// Deltas, with up to two requests in flight and no session on the server:
// every input is added to `totals`, a sum that only grows. The page holds a
// `base` view (the X-View of the newest frame shown) and `baseTotals`, the
// totals that base already includes. A request carries `view: base` and the
// deltas `totals - baseTotals`: everything since that base, so a second request
// sent while the first is in flight includes the first's deltas too, and
// whichever answer arrives its X-View holds all input up to its own send. An
// answer is adopted (shown, and its X-View and totals become the base) only if
// it is newer (by sequence number) than the frame shown; older ones are dropped.
// A failed request (503, network) changes neither base nor totals, so its
// deltas stay owed and go out with the next request: never lost, never applied
// twice. The one approximation: several drags summed into one request turn by
// Ry(sum dx / 10) * Rx(sum dy / 10) instead of the product of the single turns
// (rotations do not commute); the older one-in-flight page summed the same way.
"use strict";

(() => {
  // `/#mode=png-only`: the page before interactive frames (PNG always, one
  // request at a time), kept so that bench/page can measure what they bought.
  const hashParams = new URLSearchParams(location.hash.slice(1));
  const PNG_ONLY = hashParams.get("mode") === "png-only";
  const REST_MS = 150;             // input quiet this long: the exact frame
  const MAX_IN_FLIGHT = PNG_ONLY ? 1 : 2;  // two overlap a round trip with a render
  const DRAG_JPEG_QUALITY = 70;    // about what remote viewers use while moving
  const DRAG_LOD_PIXELS = 2;       // a model's coarser levels while moving (lod.max_pixel_error; the rest frame: 1)
  const RESIZE_DEBOUNCE_MS = 120;  // a window being resized asks once it stops
  const RETRY_MS = 250;            // after a 503 or a network error
  const TIMING_EVERY_MS = 250;     // the timing line while frames stream

  const $ = (id) => document.getElementById(id);
  const frame = $("frame");
  const controls = $("controls");
  const timing = $("timing");
  const message = $("message");
  const curlText = $("curl");
  const download = $("download");

  document.documentElement.classList.add("js");
  frame.hidden = false;
  controls.hidden = false;

  // The server's defaults; /healthz may say otherwise, a 400 on width shrinks them.
  const limits = { maxSide: 4096, maxPixels: 4194304 };

  // `moves` counts inputs (no request field): which inputs a frame holds, for bench/page.
  const zeroDeltas = () => ({ rotateDx: 0, rotateDy: 0, panX: 0, panY: 0, zoom: 0, moves: 0 });
  const state = {
    totals: zeroDeltas(),     // every input since the page loaded; panX/panY in frame heights
    base: null,               // X-View of the newest frame shown (null: the server's default view)
    baseTotals: zeroDeltas(), // the totals that `base` includes
    epoch: 0,                 // bumped by a reset: answers sent before it are dropped
    firstLiveSeq: 1,          // answers with a smaller seq belong to an older epoch
    nextSeq: 1,
    shownSeq: 0,
    inFlight: 0,
    decoding: 0,              // frames set on the image and not yet decoded
    lastSentKey: null,        // what the newest request asked for (null: ask again)
    lastSentSeq: 0,
    retryAt: 0,
    lastInputAt: -Infinity,
    cssSize: { width: 512, height: 512 },
    shown: null,              // { body, blob, contentType, seq }: the frame on screen
    objectUrl: null,
    frames: 0,
    dropped: 0,
    timingShownAt: -Infinity,
    toolsStale: false,        // the curl command and the download wait for the frame at rest
    frameTimes: [],
    // bench/page sets this to an empty array: each input and each frame shown
    // is logged there (time, the rotation total it holds) to time input to frame.
    trace: null,
  };
  window.glserveState = state;  // read by the browser test
  // Settled: nothing in flight, input at rest, and the frame shown is the one wanted now.
  state.settled = () => state.inFlight === 0 && state.decoding === 0 && !interacting() && !resizeTimer &&
    state.shownSeq === state.lastSentSeq && wantedFrame().key === state.lastSentKey;

  // A server started with --auth-token: open the page as /#token=SECRET.
  const token = hashParams.get("token");
  const authHeaders = token ? { Authorization: `Bearer ${token}` } : {};

  const hexToRgb = (hex) => [1, 3, 5].map((i) => parseInt(hex.slice(i, i + 2), 16) / 255);
  function number(id, fallback) {
    const v = parseFloat($(id).value);
    return Number.isFinite(v) ? v : fallback;
  }

  function interacting() {
    return performance.now() - state.lastInputAt < REST_MS;
  }

  // Device pixels for the frame's CSS box, scaled, then capped by the server's limits.
  function frameSize(scale) {
    const dpr = window.devicePixelRatio || 1;
    let width = Math.max(1, Math.round(state.cssSize.width * dpr * scale));
    let height = Math.max(1, Math.round(state.cssSize.height * dpr * scale));
    const fit = Math.min(1, limits.maxSide / width, limits.maxSide / height,
                         Math.sqrt(limits.maxPixels / (width * height)));
    if (fit < 1) {
      width = Math.max(1, Math.floor(width * fit));
      height = Math.max(1, Math.floor(height * fit));
    }
    return { width, height };
  }

  // Everything that decides the frame except the view and the deltas: what the curl command repeats.
  function settings(cheap) {
    const size = frameSize(cheap && !PNG_ONLY ? number("interactive-scale", 0.5) : 1);
    const body = {
      width: size.width, height: size.height,
      light: {
        position: [number("light-x", 0), number("light-y", 0), number("light-z", 2)],
        ambient: hexToRgb($("light-ambient").value),
        diffuse: hexToRgb($("light-diffuse").value),
        specular: hexToRgb($("light-specular").value),
      },
      material: {
        ambient: hexToRgb($("material-ambient").value),
        diffuse: hexToRgb($("material-diffuse").value),
        specular: hexToRgb($("material-specular").value),
        shininess: number("shininess", 32),
      },
      texture: $("texture").value,
      shading: $("shading").value,
      aa: cheap ? "none" : $("aa").value,
    };
    // A model keeps its own materials unless asked; the house's request stays as it always was.
    const model = $("model").value;
    if (model !== "house") {
      body.model = model;
      if (!$("material-override").checked) delete body.material;
      if (cheap && !PNG_ONLY) body.lod = { max_pixel_error: DRAG_LOD_PIXELS };
    }
    if (cheap && PNG_ONLY) Object.assign(body, { format: "png", png: { level: 1 } });
    else if (cheap) Object.assign(body, { format: "jpeg", quality: DRAG_JPEG_QUALITY, subsampling: "420" });
    else Object.assign(body, { format: "png", png: { level: 1 } });
    return body;
  }

  // The frame the page wants now; its key changes exactly when a new request is owed.
  function wantedFrame() {
    const body = settings(interacting());
    const totals = { ...state.totals };
    return { body, totals, key: JSON.stringify([body, { ...totals, moves: undefined }, state.epoch]) };
  }

  // The deltas since the base, in the request's units (pan in pixels of this frame's height).
  function addDeltas(body, totals) {
    const b = state.baseTotals;
    const d = { rotateDx: totals.rotateDx - b.rotateDx, rotateDy: totals.rotateDy - b.rotateDy,
                panX: totals.panX - b.panX, panY: totals.panY - b.panY, zoom: totals.zoom - b.zoom };
    if (d.rotateDx || d.rotateDy) body.rotate = { dx: d.rotateDx, dy: d.rotateDy };
    if (d.panX || d.panY) body.pan = { dx: d.panX * body.height, dy: d.panY * body.height };
    if (d.zoom) body.zoom = d.zoom;  // unrounded: the base's distance must be exactly base + delta
  }

  let retryTimer = 0;
  // Sends what is wanted if a slot is free and it was not asked for already.
  function pump() {
    if (state.inFlight + state.decoding >= MAX_IN_FLIGHT) return;
    const wait = state.retryAt - performance.now();
    if (wait > 0) {  // backing off after a 503: one timer, not one per input event
      if (!retryTimer) retryTimer = setTimeout(() => { retryTimer = 0; pump(); }, wait + 1);
      return;
    }
    const want = wantedFrame();
    if (want.key === state.lastSentKey) return;
    sendFrame(want);
  }

  async function sendFrame(want) {
    const seq = state.nextSeq++;
    const body = { ...want.body };
    if (state.base) body.view = state.base;
    addDeltas(body, want.totals);
    state.lastSentKey = want.key;
    state.lastSentSeq = seq;
    state.inFlight += 1;
    const started = performance.now();
    try {
      // The model in the query too: a load balancer in front (nginx's hash on it) routes by it without the body.
      const response = await fetch(`/render?model=${encodeURIComponent(body.model || "house")}`, {
        method: "POST", headers: { "Content-Type": "application/json", ...authHeaders }, body: JSON.stringify(body),
      });
      if (response.ok) {
        const blob = await response.blob();
        accept(seq, want, response, blob, performance.now() - started);
      } else {
        await refused(seq, response, body);
      }
    } catch (e) {
      showMessage(`network error: ${e.message}`);
      askAgain(seq);
    } finally {
      state.inFlight -= 1;
      pump();
    }
  }

  // An answer: shown and adopted as the base only if nothing newer is on screen.
  function accept(seq, want, response, blob, roundTripMs) {
    if (seq <= state.shownSeq || seq < state.firstLiveSeq) {
      state.dropped += 1;
      return;
    }
    const view = JSON.parse(response.headers.get("X-View"));
    state.base = view;
    state.baseTotals = want.totals;
    state.shownSeq = seq;
    const contentType = response.headers.get("Content-Type") || blob.type;
    state.shown = { seq, blob, contentType, body: { ...want.body, view } };
    const url = URL.createObjectURL(blob);
    const previous = state.objectUrl;
    state.objectUrl = url;
    frame.src = url;  // the old image stays painted until this one is decoded
    if (previous) URL.revokeObjectURL(previous);
    // A frame being decoded holds its slot: an answer that lands meanwhile
    // would replace it unseen, its decode wasted on a busy main thread.
    state.decoding += 1;
    const held = want.totals.moves;
    frame.decode().then(() => {
      if (state.trace) state.trace.push({ kind: "shown", t: performance.now(), moves: held });
    }, () => {}).finally(() => {
      state.decoding -= 1;
      pump();
    });
    state.frames += 1;
    showMessage("");
    // While the model moves, the page's own work per frame is what limits the
    // frame rate (the round trip is mostly waiting for its main thread): the
    // script tools and the timing line are brought up to date at rest, and
    // the timing line at most every TIMING_EVERY_MS in between.
    const cheap = want.body.format === "jpeg" || want.body.aa === "none";
    if (!cheap || !interacting()) showScriptTools(url);
    else hideScriptTools();
    const now = performance.now();
    if (!cheap || now - state.timingShownAt >= TIMING_EVERY_MS) {
      state.timingShownAt = now;
      showTiming(response.headers.get("Server-Timing"), roundTripMs);
    }
  }

  async function refused(seq, response, body) {
    const error = await response.json().catch(() => ({ error: response.statusText }));
    if (response.status === 503) {
      // Busy: base and totals are untouched, so these deltas are still owed.
      askAgain(seq);
    } else if (response.status === 400 && (error.field === "width" || error.field === "height")) {
      // The server's pixel limit is below what we assumed: shrink and ask again.
      limits.maxPixels = Math.min(limits.maxPixels, Math.floor(body.width * body.height / 2));
      limits.maxSide = Math.min(limits.maxSide, Math.max(body.width, body.height));
      if (seq === state.lastSentSeq) state.lastSentKey = null;
      showMessage(`the server refused ${body.width}×${body.height}; asking for fewer pixels`);
    } else {
      // Not retried (it would fail again); the next input sends its deltas with it.
      showMessage(`error ${response.status}: ${error.error}` + (error.field ? ` (${error.field})` : ""));
    }
  }

  // A newer request already carries these deltas; only the newest must be asked again.
  function askAgain(seq) {
    if (seq === state.lastSentSeq) state.lastSentKey = null;
    state.retryAt = performance.now() + RETRY_MS;
  }

  function showMessage(text) {
    if (message.textContent !== text) message.textContent = text;
  }

  const STAGES = ["queue", "render", "resolve", "readback", "encode"];

  function parseServerTiming(header) {
    const parts = new Map();
    for (const item of (header || "").split(",")) {
      const m = item.trim().match(/^([\w-]+)(?:;.*?dur=([\d.]+))?/);
      if (m && m[2] !== undefined) parts.set(m[1], parseFloat(m[2]));
    }
    return parts;
  }

  function showTiming(header, roundTripMs) {
    const parts = parseServerTiming(header);
    const now = performance.now();
    state.frameTimes.push(now);
    while (state.frameTimes.length && now - state.frameTimes[0] > 1000) state.frameTimes.shift();
    const names = [...STAGES.filter((s) => parts.has(s)), ...[...parts.keys()].filter((s) => !STAGES.includes(s))];
    const stages = names.map((s) => `${s} ${parts.get(s).toFixed(1)}`).join(", ");
    const s = state.shown;
    const kind = s.body.format === "jpeg" ? `JPEG q${s.body.quality}` : `PNG, aa ${s.body.aa}`;
    timing.textContent =
      `${kind} ${s.body.width}×${s.body.height}, ${(s.blob.size / 1024).toFixed(0)} KiB · ` +
      `${state.frameTimes.length} frames/s · round trip ${roundTripMs.toFixed(0)} ms\n` +
      `server: ${stages || "no Server-Timing"} ms`;
  }

  // The curl command and the download repeat the frame on screen exactly: its
  // view is the X-View it came with, its settings those it was asked with, no deltas.
  function curlCommand(body) {
    const quote = (s) => `'${s.replace(/'/g, "'\\''")}'`;
    const endpoint = new URL(`/render?model=${encodeURIComponent(body.model || "house")}`, location.href).href;
    const auth = token ? ` -H "Authorization: Bearer $GLSERVE_TOKEN"` : "";
    return `curl -s -X POST ${quote(endpoint)} -H 'Content-Type: application/json'${auth} ` +
      `-d ${quote(JSON.stringify(body))} -o ${fileName(body)}`;
  }

  const fileName = (body) => `glserve-${body.width}x${body.height}.${body.format === "jpeg" ? "jpg" : "png"}`;

  // The frame shown is about to change again: no download of an object URL
  // that the next frame revokes; once at rest the tools show that frame.
  function hideScriptTools() {
    if (state.toolsStale) return;
    state.toolsStale = true;
    download.removeAttribute("href");
    download.textContent = "Download: once the view rests";
  }

  function showScriptTools(url) {
    state.toolsStale = false;
    const body = state.shown.body;
    curlText.value = curlCommand(body);
    download.href = url;
    download.download = fileName(body);
    download.textContent = `Download this frame (${fileName(body)})`;
  }

  async function copyCurl() {
    try {
      await navigator.clipboard.writeText(curlText.value);
      showMessage("curl command copied" + (token ? " (it reads the token from $GLSERVE_TOKEN)" : ""));
    } catch {
      curlText.select();  // no clipboard permission: leave it selected for Ctrl+C
      showMessage("select and copy the command above (no clipboard access)");
    }
  }

  // Back to the server's default view; answers sent before this are dropped.
  function resetView() {
    state.base = null;
    state.baseTotals = { ...state.totals };
    state.epoch += 1;
    state.firstLiveSeq = state.nextSeq;
    pump();
  }

  // Input: add to the totals and remember when, so frames stay cheap until it rests.
  let restTimer = 0;
  function input(kind, dx, dy) {
    const t = state.totals;
    const h = Math.max(state.cssSize.height, 1);
    if (kind === "rotate") { t.rotateDx += dx; t.rotateDy += dy; }
    else if (kind === "pan") { t.panX += dx / h; t.panY += dy / h; }  // in frame heights: any resolution
    else if (kind === "zoom") t.zoom += dx;
    t.moves += 1;
    state.lastInputAt = performance.now();
    if (state.trace && state.trace.length < 100000) state.trace.push({ kind: "input", t: state.lastInputAt, moves: t.moves });
    clearTimeout(restTimer);
    restTimer = setTimeout(pump, REST_MS + 5);  // the exact frame once input rests
    pump();
  }

  // The distance the page believes in now, for a pinch that scales it.
  function currentDistance() {
    const d = state.base ? state.base.distance : 8;
    return d + state.totals.zoom - state.baseTotals.zoom;
  }

  // Pointers (mouse, pen, touch): one drags (rotate; shift: pan), two pinch (zoom) and pan.
  const pointers = new Map();
  let pair = null;  // the two-finger gesture's last centroid and spread

  function pairGeometry() {
    const [a, b] = [...pointers.values()];
    return { x: (a.x + b.x) / 2, y: (a.y + b.y) / 2, spread: Math.hypot(a.x - b.x, a.y - b.y) };
  }

  function onPointerDown(e) {
    if (e.pointerType === "mouse" && e.button !== 0) return;
    frame.setPointerCapture(e.pointerId);
    frame.focus();
    pointers.set(e.pointerId, { x: e.clientX, y: e.clientY });
    pair = pointers.size === 2 ? pairGeometry() : null;
    frame.classList.add("dragging");
    e.preventDefault();
  }

  function onPointerMove(e) {
    const p = pointers.get(e.pointerId);
    if (!p) return;
    const dx = e.clientX - p.x, dy = e.clientY - p.y;
    p.x = e.clientX; p.y = e.clientY;
    if (!dx && !dy) return;
    if (pointers.size === 1) {
      input(e.shiftKey ? "pan" : "rotate", dx, dy);
    } else if (pointers.size === 2 && pair) {
      const now = pairGeometry();
      if (now.spread > 0 && pair.spread > 0 && now.spread !== pair.spread)
        input("zoom", currentDistance() * (pair.spread / now.spread - 1));  // spread apart: closer
      if (now.x !== pair.x || now.y !== pair.y) input("pan", now.x - pair.x, now.y - pair.y);
      pair = now;
    }
  }

  function onPointerUp(e) {
    if (!pointers.delete(e.pointerId)) return;
    pair = pointers.size === 2 ? pairGeometry() : null;  // a third finger lifted: a fresh pair
    if (!pointers.size) frame.classList.remove("dragging");
  }

  frame.addEventListener("pointerdown", onPointerDown);
  frame.addEventListener("pointermove", onPointerMove);
  frame.addEventListener("pointerup", onPointerUp);
  frame.addEventListener("pointercancel", onPointerUp);

  frame.addEventListener("wheel", (e) => {
    e.preventDefault();
    input("zoom", zoomStep(Math.sign(e.deltaY)));
  }, { passive: false });

  // The paper's 0.1 on the house (seen from 8); a model steps by the same share
  // of its distance, so that one step means as much on the bunny as on an
  // engine 800 units across. The server stops the eye at the model's surface.
  function zoomStep(direction) {
    return direction * ($("model").value === "house" ? 0.1 : currentDistance() * 0.1 / 8);
  }

  // PgUp/PgDn zoom by the paper's 0.1 steps; arrows pan by 10 pixels; Home resets.
  const KEYS = { PageUp: ["zoom", -1, 0], PageDown: ["zoom", 1, 0], ArrowLeft: ["pan", -10, 0],
                 ArrowRight: ["pan", 10, 0], ArrowUp: ["pan", 0, -10], ArrowDown: ["pan", 0, 10] };
  document.addEventListener("keydown", (e) => {
    const t = e.target;
    if (t instanceof HTMLInputElement || t instanceof HTMLSelectElement || t instanceof HTMLTextAreaElement) return;
    if (e.key === "Home") { e.preventDefault(); resetView(); return; }
    const step = KEYS[e.key];
    if (!step) return;
    e.preventDefault();  // no page scroll
    if (step[0] === "zoom") input("zoom", zoomStep(step[1]));
    else input(...step);
  });

  controls.addEventListener("input", (e) => {
    if (e.target.id === "model") return;  // its change handler resets the view first, then asks
    $("shininess-value").textContent = $("shininess").value;
    if (e.target.type === "range") state.lastInputAt = performance.now();  // a slider moves: cheap frames
    clearTimeout(restTimer);
    restTimer = setTimeout(pump, REST_MS + 5);
    pump();
  });
  controls.addEventListener("submit", (e) => e.preventDefault());
  $("copy-curl").addEventListener("click", copyCurl);
  $("reset").addEventListener("click", resetView);
  // Another model: its own textures, and the server's framing of it (the old view's distance was the old model's).
  // The address names it (#model=...), so that the link opens it for anyone with access.
  $("model").addEventListener("change", () => {
    const isHouse = $("model").value === "house";
    $("texture").value = isHouse ? "brick" : "model";
    $("material-override-label").hidden = isHouse;
    const params = new URLSearchParams(location.hash.slice(1));
    if (isHouse) params.delete("model");
    else params.set("model", $("model").value);
    history.replaceState(null, "", params.toString() ? `#${params}` : location.pathname);
    resetView();
  });

  // The picker's entry for a model of GET /models: an upload by its id, the rest by name.
  function modelOption(m) {
    const value = m.id || m.name;
    let option = [...$("model").options].find((o) => o.value === value);
    if (!option) {
      option = document.createElement("option");
      option.value = value;
      $("model").append(option);
    }
    option.textContent = `${m.name} (${m.triangles} triangles${m.id ? ", uploaded" : ""})`;
    return option;
  }
  function chooseModel(value) {
    $("model").value = value;
    $("model").dispatchEvent(new Event("change"));
  }

  // Uploads: "Open a model…" or files dropped on the frame, sent as one multipart
  // POST /models (a .gltf with its .bin and images, an .obj with its .mtl); a bar
  // while the bytes go and while the server bakes, then the model shows.
  const MODEL_FILE = /\.(gltf|glb|obj|stl|ply|3ds)$/i;
  state.uploads = [];  // each upload's progress events and outcome, for the browser test
  function uploadModel(fileList) {
    const files = [...fileList];
    if (!files.length) return;
    const models = files.filter((f) => MODEL_FILE.test(f.name));
    const names = files.map((f) => f.name).join(", ");
    if (models.length !== 1) {
      showMessage(models.length ? `several model files (${models.map((f) => f.name).join(", ")}): open one model at a time`
        : `no model file among ${names}: choose a .gltf, .glb, .obj, .stl, .ply or .3ds, with the files it names`);
      return;
    }
    const name = models[0].name;
    const form = new FormData();
    for (const f of files) form.append("file", f, f.name);
    const record = { name, progress: [], status: 0, phase: "uploading" };
    state.uploads.push(record);
    const bar = $("upload-progress");
    const status = $("upload-status");
    bar.hidden = false;
    bar.max = 1;
    bar.value = 0;
    status.textContent = `uploading ${name}…`;
    const xhr = new XMLHttpRequest();
    xhr.open("POST", "/models");
    for (const [k, v] of Object.entries(authHeaders)) xhr.setRequestHeader(k, v);
    xhr.upload.onprogress = (e) => {
      if (!e.lengthComputable) return;
      bar.max = e.total;
      bar.value = e.loaded;
      record.progress.push([e.loaded, e.total]);
    };
    xhr.upload.onload = () => {
      record.phase = "baking";
      bar.removeAttribute("value");  // indeterminate: the server parses, checks and bakes it
      status.textContent = `baking ${name}… (its levels of detail and normal maps)`;
    };
    xhr.onload = () => {
      bar.hidden = true;
      record.status = xhr.status;
      let body = {};
      try { body = JSON.parse(xhr.responseText || "{}"); } catch { /* not JSON: said below */ }
      if (xhr.status === 200 || xhr.status === 201) {
        record.phase = "done";
        record.id = body.id;
        status.textContent = `${name}: ${body.triangles} triangles, ${xhr.status === 201 ? "stored" : "stored before"}`;
        chooseModel(modelOption(body).value);
      } else {
        record.phase = "refused";
        record.error = body.error || xhr.statusText;
        status.textContent = "";
        showMessage(`${name} was refused (${xhr.status}): ${record.error}`);
      }
    };
    xhr.onerror = () => {
      bar.hidden = true;
      record.phase = "failed";
      status.textContent = "";
      showMessage(`${name} could not be sent (the connection failed)`);
    };
    xhr.send(form);
  }
  $("open-model").addEventListener("click", () => $("model-files").click());
  $("model-files").addEventListener("change", (e) => {
    uploadModel(e.target.files);
    e.target.value = "";  // the same files again are a new choice
  });
  const viewport = $("viewport");
  viewport.addEventListener("dragover", (e) => {
    if (![...e.dataTransfer.types].includes("Files")) return;
    e.preventDefault();
    viewport.classList.add("dropping");
  });
  viewport.addEventListener("dragleave", () => viewport.classList.remove("dropping"));
  viewport.addEventListener("drop", (e) => {
    e.preventDefault();
    viewport.classList.remove("dropping");
    uploadModel(e.dataTransfer.files);
  });

  // The catalog (GET /models): the house is always there; the rest fill the picker.
  // A failure is said, not swallowed: the picker would silently hold the house alone.
  fetch("/models", { headers: authHeaders }).then(async (r) => {
    const catalog = await r.json().catch(() => ({ error: r.statusText }));
    if (!r.ok) throw new Error(`${r.status}: ${catalog.error || r.statusText}`);
    for (const m of catalog.models || []) if (m.name !== "house" || m.id) modelOption(m);
    // A link with #model=...: that model, once the list says it is here.
    const wanted = hashParams.get("model");
    if (wanted && wanted !== "house") {
      if ([...$("model").options].some((o) => o.value === wanted)) chooseModel(wanted);
      else showMessage(`model ${wanted.slice(0, 16)}… is not on this server (deleted, or another server's); showing the house`);
    }
  }).catch((e) => showMessage(`the model list could not be loaded (error ${e.message}); the house is still here`));

  // The frame follows its CSS box and the screen's pixel ratio, asked anew once a resize stops.
  let resizeTimer = 0;
  function measure() {
    const r = frame.getBoundingClientRect();
    state.cssSize = { width: Math.max(1, Math.round(r.width)), height: Math.max(1, Math.round(r.height)) };
  }
  new ResizeObserver(() => {
    clearTimeout(resizeTimer);
    resizeTimer = setTimeout(() => { resizeTimer = 0; measure(); pump(); }, RESIZE_DEBOUNCE_MS);
  }).observe(frame);
  // devicePixelRatio changes (browser zoom, another screen) without a resize of the CSS box.
  function watchPixelRatio() {
    matchMedia(`(resolution: ${window.devicePixelRatio}dppx)`).addEventListener("change", () => {
      watchPixelRatio();
      pump();
    }, { once: true });
  }
  watchPixelRatio();

  // Limits, if this server's /healthz says them (it need not: the defaults stand).
  fetch("/healthz").then((r) => r.json()).then((h) => {
    const l = h.limits || h;
    if (Number.isInteger(l.max_pixels)) limits.maxPixels = l.max_pixels;
    if (Number.isInteger(l.max_side)) limits.maxSide = l.max_side;
  }).catch(() => {});

  measure();
  pump();  // the first frame, whose X-View we then hold
})();
