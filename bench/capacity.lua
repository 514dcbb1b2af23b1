-- wrk script for bench/capacity.sh: GET /render of one model (GLSERVE_MODEL), a new view every
-- request. GLSERVE_MODE "rest": what the page asks at rest with the defaults (512x512 PNG, aa auto,
-- automatic LOD); "drag": what it asks while the user drags (half of a 799x563 frame box, JPEG 70,
-- no anti-aliasing, lod.max_pixel_error 2).
local model = os.getenv("GLSERVE_MODEL") or "house"
local mode = os.getenv("GLSERVE_MODE") or "rest"
local threads = {}
local counter = 0

function setup(thread)
  thread:set("id", #threads)
  table.insert(threads, thread)
end

function init(args)
  counter = (id or 0) * 1000003
end

function request()
  counter = counter + 1
  local view = string.format("view.yaw=%.2f&view.pitch=%.2f&view.roll=%.9f", (counter * 7.3) % 360,
    ((counter * 13.1) % 120) - 60, counter * 1e-9)
  local path
  if mode == "drag" then
    path = string.format("/render?model=%s&width=400&height=282&format=jpeg&quality=70&aa=none&lod.max_pixel_error=2&%s", model, view)
  else
    path = string.format("/render?model=%s&width=512&height=512&%s", model, view)
  end
  return wrk.format("GET", path)
end

function done(summary, latency, requests)
  io.write(string.format("GLSERVE_WRK requests=%d non2xx=%d rps=%.2f p50_ms=%.3f p99_ms=%.3f\n",
    summary.requests, summary.errors.status, summary.requests / (summary.duration / 1e6),
    latency:percentile(50) / 1000, latency:percentile(99) / 1000))
end
