-- wrk script: POST /render of the bunny with a different view on every request (bench/lod_load.sh).
-- GLSERVE_LOD: "auto" (the default lod.max_pixel_error of 1) or a level to force ("0": full detail).
local lod = os.getenv("GLSERVE_LOD") or "auto"
local counter = 0
local threads = {}

function setup(thread)
  thread:set("id", #threads)
  table.insert(threads, thread)
end

function init(args)
  counter = (id or 0) * 1000003
end

function request()
  counter = counter + 1
  local extra = lod == "auto" and "" or string.format(',"lod":{"level":%s}', lod)
  local body = string.format(
    '{"model":"bunny","width":512,"height":512,"view":{"yaw":%.1f,"pitch":%.1f},"msaa":0%s}',
    (counter * 7.3) % 360, ((counter * 13.1) % 120) - 60, extra)
  return wrk.format("POST", "/render", {["Content-Type"] = "application/json"}, body)
end

function done(summary, latency, requests)
  io.write(string.format(
    "GLSERVE_WRK requests=%d non2xx=%d socket_errors=%d rps=%.2f p50_ms=%.3f p99_ms=%.3f\n",
    summary.requests, summary.errors.status,
    summary.errors.connect + summary.errors.read + summary.errors.write + summary.errors.timeout,
    summary.requests / (summary.duration / 1e6), latency:percentile(50) / 1000, latency:percentile(99) / 1000))
end
