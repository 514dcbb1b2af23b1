-- wrk script for bench/replicas.sh: GET /render over four models in turn, a new URL on every
-- request (no frame cache can answer), the model in the query (nginx hashes by it). Defaults:
-- 256x256, the model's defaults otherwise (aa auto, automatic LOD). GLSERVE_MODELS: comma-separated;
-- GLSERVE_RUN: the phase, each its own URLs.
local views = require("bench.wrk_views")
local size = tonumber(os.getenv("GLSERVE_SIZE") or "256")
local run = tonumber(os.getenv("GLSERVE_RUN") or "0")
local models = {}
for m in string.gmatch(os.getenv("GLSERVE_MODELS") or "house", "[^,]+") do table.insert(models, m) end
local counter = 0

setup = views.setup
done = views.done

function init(args)
  counter = views.start(id)
end

function request()
  counter = counter + 1
  local model = models[(counter % #models) + 1]
  return wrk.format("GET", string.format("/render?model=%s&width=%d&height=%d&%s", model, size, size, views.view(counter, run)))
end
