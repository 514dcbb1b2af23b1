#!/usr/bin/env bash
# Renders the README's frames with the CLI into docs/ (run after a build).
set -euo pipefail
cd "$(dirname "$0")/.."
bin=build/release/glserve
render() {  # name, JSON request
  echo "$2" | "$bin" render --request - --out "docs/$1.png" 2>/dev/null
}
common='"width": 384, "height": 384, "view": {"yaw": 35, "pitch": 20}, "light": {"position": [2, 3, 2]}'
render brick   "{$common, \"texture\": \"brick\"}"
render wood    "{$common, \"texture\": \"wood\"}"
# The paper's figure 3 comparison: the light close to the front face, untextured.
close='"width": 384, "height": 384, "texture": "none", "material": {"diffuse": [0.5, 0.5, 0.5]}, "light": {"position": [0.5, 0, -3]}, "msaa": 4'
render phong   "{$close, \"shading\": \"phong\"}"
render gouraud "{$close, \"shading\": \"gouraud\"}"
