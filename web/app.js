// The viewer: shows server-rendered frames and forwards the paper's interaction
// (drag to rotate, PgUp/PgDn to zoom) plus pan. At most one request is in
// flight; input that arrives meanwhile is summed into the next request.
"use strict";

(() => {
  const frame = document.getElementById("frame");
  const controls = document.getElementById("controls");
  const timing = document.getElementById("timing");
  const $ = (id) => document.getElementById(id);
  controls.hidden = false;

  const state = {
    view: null,            // the last X-View: the server holds no session
    pending: { rotateDx: 0, rotateDy: 0, panDx: 0, panDy: 0, zoom: 0 },
    dirty: true,           // settings changed since the last frame
    inFlight: false,
    dragging: false,
    wantFull: false,       // a full-quality frame is owed once the pointer rests
    frames: 0,
    frameTimes: [],        // arrival times, for frames per second
    objectUrl: null,
    lastServerTiming: "",
  };
  window.glserveState = state;  // read by the browser test

  // A server started with --auth-token: open the page as /#token=SECRET.
  const token = new URLSearchParams(location.hash.slice(1)).get("token");
  const authHeaders = token ? { Authorization: `Bearer ${token}` } : {};

  const hexToRgb = (hex) => [1, 3, 5].map((i) => parseInt(hex.slice(i, i + 2), 16) / 255);
  const number = (id, fallback) => {
    const v = parseFloat($(id).value);
    return Number.isFinite(v) ? v : fallback;
  };

  function requestBody(cheap) {
    const p = state.pending;
    const body = {
      width: frame.width, height: frame.height,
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
      msaa: cheap ? 0 : parseInt($("msaa").value, 10),
      png: { level: 1 },
    };
    if (state.view) body.view = state.view;
    if (p.rotateDx || p.rotateDy) body.rotate = { dx: p.rotateDx, dy: p.rotateDy };
    if (p.panDx || p.panDy) body.pan = { dx: p.panDx, dy: p.panDy };
    if (p.zoom) body.zoom = Math.round(p.zoom * 1e6) / 1e6;
    return body;
  }

  const hasPending = () => {
    const p = state.pending;
    return p.rotateDx || p.rotateDy || p.panDx || p.panDy || p.zoom;
  };

  function showTiming(header, clientMs) {
    const parts = {};
    for (const item of (header || "").split(",")) {
      const m = item.trim().match(/^(\w+);dur=([\d.]+)/);
      if (m) parts[m[1]] = parseFloat(m[2]);
    }
    const now = performance.now();
    state.frameTimes.push(now);
    while (state.frameTimes.length && now - state.frameTimes[0] > 1000) state.frameTimes.shift();
    const server = ["queue", "render", "resolve", "readback", "encode"].reduce((s, k) => s + (parts[k] || 0), 0);
    timing.textContent =
      `server ${server.toFixed(1)} ms (render ${(parts.render || 0).toFixed(1)}, encode ${(parts.encode || 0).toFixed(1)})` +
      ` · round trip ${clientMs.toFixed(0)} ms · ${state.frameTimes.length} fps`;
  }

  async function send() {
    if (state.inFlight) return;
    const cheap = state.dragging;
    if (!hasPending() && !state.dirty && !(state.wantFull && !cheap)) return;
    const body = requestBody(cheap);
    state.pending = { rotateDx: 0, rotateDy: 0, panDx: 0, panDy: 0, zoom: 0 };
    state.dirty = false;
    state.wantFull = cheap;  // a cheap frame owes a full one later
    state.inFlight = true;
    const started = performance.now();
    try {
      const response = await fetch("/render", {
        method: "POST", headers: { "Content-Type": "application/json", ...authHeaders }, body: JSON.stringify(body),
      });
      if (response.ok) {
        const view = response.headers.get("X-View");
        if (view) state.view = JSON.parse(view);
        state.lastServerTiming = response.headers.get("Server-Timing") || "";
        const blob = await response.blob();
        const url = URL.createObjectURL(blob);
        await new Promise((resolve) => { frame.onload = resolve; frame.onerror = resolve; frame.src = url; });
        if (state.objectUrl) URL.revokeObjectURL(state.objectUrl);
        state.objectUrl = url;
        state.frames += 1;
        showTiming(state.lastServerTiming, performance.now() - started);
      } else if (response.status === 503) {
        // Busy: put the deltas back and try again shortly.
        addDeltas(body);
        state.dirty = true;
        await new Promise((r) => setTimeout(r, 200));
      } else {
        const error = await response.json().catch(() => ({ error: response.statusText }));
        timing.textContent = `error ${response.status}: ${error.error}` + (error.field ? ` (${error.field})` : "");
      }
    } catch (e) {
      timing.textContent = `network error: ${e.message}`;
      addDeltas(body);
      await new Promise((r) => setTimeout(r, 1000));
    } finally {
      state.inFlight = false;
    }
    send();
  }

  function addDeltas(body) {
    if (body.rotate) { state.pending.rotateDx += body.rotate.dx; state.pending.rotateDy += body.rotate.dy; }
    if (body.pan) { state.pending.panDx += body.pan.dx; state.pending.panDy += body.pan.dy; }
    if (body.zoom) state.pending.zoom += body.zoom;
  }

  // Pointer (mouse, touch, pen): drag rotates as the paper does; shift-drag pans.
  let last = null;
  frame.addEventListener("pointerdown", (e) => {
    frame.setPointerCapture(e.pointerId);
    frame.focus();
    last = { x: e.clientX, y: e.clientY };
    state.dragging = true;
    frame.classList.add("dragging");
    e.preventDefault();
  });
  frame.addEventListener("pointermove", (e) => {
    if (!last) return;
    const dx = e.clientX - last.x, dy = e.clientY - last.y;
    last = { x: e.clientX, y: e.clientY };
    if (e.shiftKey) { state.pending.panDx += dx; state.pending.panDy += dy; }
    else { state.pending.rotateDx += dx; state.pending.rotateDy += dy; }
    send();
  });
  const endDrag = () => {
    if (!last) return;
    last = null;
    state.dragging = false;
    frame.classList.remove("dragging");
    send();  // the full-quality frame, now that the pointer rests
  };
  frame.addEventListener("pointerup", endDrag);
  frame.addEventListener("pointercancel", endDrag);

  frame.addEventListener("wheel", (e) => {
    e.preventDefault();
    state.pending.zoom += Math.sign(e.deltaY) * 0.1;
    send();
  }, { passive: false });

  // PgUp/PgDn zoom by the paper's 0.1 steps; arrows pan by 10 pixels.
  document.addEventListener("keydown", (e) => {
    if (e.target instanceof HTMLInputElement || e.target instanceof HTMLSelectElement) return;
    const steps = { PageUp: ["zoom", -0.1], PageDown: ["zoom", 0.1], ArrowLeft: ["panDx", -10],
                    ArrowRight: ["panDx", 10], ArrowUp: ["panDy", -10], ArrowDown: ["panDy", 10] };
    const step = steps[e.key];
    if (!step) return;
    e.preventDefault();  // no page scroll
    state.pending[step[0]] += step[1];
    send();
  });

  controls.addEventListener("input", () => {
    $("shininess-value").textContent = $("shininess").value;
    state.dirty = true;
    send();
  });
  controls.addEventListener("submit", (e) => e.preventDefault());

  send();  // replace the plain first frame with one whose X-View we hold
})();
