-- wrk script for bench/replicas.sh: GET /render over four models in turn, a new view on every
-- request (no frame cache can answer), the model in the query (nginx hashes by it). Defaults:
-- 256x256, the model's defaults otherwise (aa auto, automatic LOD). GLSERVE_MODELS: comma-separated.
local size = tonumber(os.getenv("GLSERVE_SIZE") or "256")
local models = {}
for m in string.gmatch(os.getenv("GLSERVE_MODELS") or "house", "[^,]+") do table.insert(models, m) end
local run = tonumber(os.getenv("GLSERVE_RUN") or "0")  -- each phase of a script its own URLs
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
  local model = models[(counter % #models) + 1]
  -- A roll that no other request has, in this run or another: every URL is new, so nginx's
  -- frame cache answers none.
  return wrk.format("GET", string.format("/render?model=%s&width=%d&height=%d&view.yaw=%.2f&view.pitch=%.2f&view.roll=%.9f",
    model, size, size, (counter * 7.3) % 360, ((counter * 13.1) % 120) - 60, (run * 1e7 + counter) * 1e-9))
end

function done(summary, latency, requests)
  io.write(string.format(
    "GLSERVE_WRK requests=%d non2xx=%d socket_errors=%d rps=%.2f p50_ms=%.3f p99_ms=%.3f max_ms=%.3f\n",
    summary.requests, summary.errors.status,
    summary.errors.connect + summary.errors.read + summary.errors.write + summary.errors.timeout,
    summary.requests / (summary.duration / 1e6),
    latency:percentile(50) / 1000, latency:percentile(99) / 1000, latency.max / 1000))
end
