-- wrk script for bench/models.sh: POST /render of one model with a different view on every request.
-- GLSERVE_MODEL names it (a name of GET /models), GLSERVE_SIZE the frame side (default 512);
-- Phong, no MSAA, the model's own textures, framed by its bounding sphere (no view.distance),
-- full detail ("lod": {"level": 0}; bench/lod_load.sh measures the automatic levels).
-- GLSERVE_MODE (bench/defaults.sh): "full" (that, the default), "defaults" (the model and the view
-- alone: every other field at the server's default, aa auto and the automatic level of detail),
-- "noaa" (the defaults with "aa": "none").
local size = tonumber(os.getenv("GLSERVE_SIZE") or "512")
local model = os.getenv("GLSERVE_MODEL") or "house"
local mode = os.getenv("GLSERVE_MODE") or "full"
local fields = ({full = ',"msaa":0,"shading":"phong","lod":{"level":0}', defaults = '', noaa = ',"aa":"none"'})[mode]
assert(fields, "GLSERVE_MODE is full, defaults or noaa")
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
  local body = string.format(
    '{"model":"%s","width":%d,"height":%d,"view":{"yaw":%.1f,"pitch":%.1f}%s}',
    model, size, size, (counter * 7.3) % 360, ((counter * 13.1) % 120) - 60, fields)
  return wrk.format("POST", "/render", {["Content-Type"] = "application/json"}, body)
end

function done(summary, latency, requests)
  io.write(string.format(
    "GLSERVE_WRK requests=%d non2xx=%d socket_errors=%d rps=%.2f p50_ms=%.3f p90_ms=%.3f p99_ms=%.3f\n",
    summary.requests, summary.errors.status,
    summary.errors.connect + summary.errors.read + summary.errors.write + summary.errors.timeout,
    summary.requests / (summary.duration / 1e6),
    latency:percentile(50) / 1000, latency:percentile(90) / 1000, latency:percentile(99) / 1000))
end
