-- wrk script for bench/capacity.sh: GET /render of one model (GLSERVE_MODEL), a new view every
-- request. GLSERVE_MODE "rest": what the page asks at rest with the defaults (512x512 PNG, aa auto,
-- automatic LOD); "drag": what it asks while the user drags (half of a 799x563 frame box, JPEG 70,
-- no anti-aliasing, lod.max_pixel_error 2).
local views = require("bench.wrk_views")
local model = os.getenv("GLSERVE_MODEL") or "house"
local mode = os.getenv("GLSERVE_MODE") or "rest"
local counter = 0

setup = views.setup
done = views.done

function init(args)
  counter = views.start(id)
end

function request()
  counter = counter + 1
  local path
  if mode == "drag" then
    path = string.format("/render?model=%s&width=400&height=282&format=jpeg&quality=70&aa=none&lod.max_pixel_error=2&%s", model,
      views.view(counter))
  else
    path = string.format("/render?model=%s&width=512&height=512&%s", model, views.view(counter))
  end
  return wrk.format("GET", path)
end
