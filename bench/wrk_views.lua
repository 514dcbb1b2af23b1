-- Shared by bench/replicas.lua and bench/capacity.lua (require "bench.wrk_views", run from the
-- repository's root as their scripts do): a counter per wrk thread that never repeats across
-- threads, the view it stands for, and the summary line their scripts parse.
local M = {}
local threads = {}

-- wrk's setup(): numbers the threads, so that each counts from its own start.
function M.setup(thread)
  thread:set("id", #threads)
  table.insert(threads, thread)
end

-- The first counter of the thread `id` (wrk's init runs in the thread's own Lua state).
function M.start(id)
  return (id or 0) * 1000003
end

-- The query of the view for `counter`; `run` (0 if none) gives every phase of a script its own
-- rolls, so that no URL repeats and nginx's frame cache answers none.
function M.view(counter, run)
  return string.format("view.yaw=%.2f&view.pitch=%.2f&view.roll=%.9f", (counter * 7.3) % 360,
    ((counter * 13.1) % 120) - 60, ((run or 0) * 1e7 + counter) * 1e-9)
end

-- wrk's done(): one GLSERVE_WRK line of named fields.
function M.done(summary, latency, requests)
  io.write(string.format(
    "GLSERVE_WRK requests=%d non2xx=%d socket_errors=%d rps=%.2f p50_ms=%.3f p99_ms=%.3f max_ms=%.3f\n",
    summary.requests, summary.errors.status,
    summary.errors.connect + summary.errors.read + summary.errors.write + summary.errors.timeout,
    summary.requests / (summary.duration / 1e6),
    latency:percentile(50) / 1000, latency:percentile(99) / 1000, latency.max / 1000))
end

return M
