-- wrk script: POST /render with a different view on every request.
-- GLSERVE_SIZE sets the frame side (default 512); Phong, brick, no MSAA.
-- GLSERVE_PIPELINE=N sends N requests back to back before reading any answer.
-- GLSERVE_AA=default leaves msaa out: the server's default anti-aliasing, what a user gets.
local size = tonumber(os.getenv("GLSERVE_SIZE") or "512")
local depth = tonumber(os.getenv("GLSERVE_PIPELINE") or "1")
local msaa = os.getenv("GLSERVE_AA") == "default" and "" or '"msaa":0,'
local threads = {}
local counter = 0

function setup(thread)
  thread:set("id", #threads)
  table.insert(threads, thread)
end

function init(args)
  counter = (id or 0) * 1000003
end

local function one()
  counter = counter + 1
  local body = string.format(
    '{"width":%d,"height":%d,"view":{"yaw":%.1f,"pitch":%.1f},%s"texture":"brick","shading":"phong"}',
    size, size, (counter * 7.3) % 360, ((counter * 13.1) % 120) - 60, msaa)
  return wrk.format("POST", "/render", {["Content-Type"] = "application/json"}, body)
end

function request()
  if depth <= 1 then return one() end
  local batch = {}
  for i = 1, depth do batch[i] = one() end
  return table.concat(batch)
end

function done(summary, latency, requests)
  io.write(string.format(
    "GLSERVE_WRK requests=%d non2xx=%d socket_errors=%d rps=%.2f p50_ms=%.3f p90_ms=%.3f p99_ms=%.3f\n",
    summary.requests, summary.errors.status,
    summary.errors.connect + summary.errors.read + summary.errors.write + summary.errors.timeout,
    summary.requests / (summary.duration / 1e6),
    latency:percentile(50) / 1000, latency:percentile(90) / 1000, latency:percentile(99) / 1000))
end
