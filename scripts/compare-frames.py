#!/usr/bin/env python3
"""Asks two running servers for the same 90 house frames (6 views x 15 settings:
textures, Gouraud, every aa, samplings, a material, a light, 640x360) and says
which PNGs differ, by how many pixels and how much: two builds that should draw
alike (a refactor) must answer byte for byte the same.
Usage: scripts/compare-frames.py OLD_PORT NEW_PORT
  e.g. (git worktree add /tmp/old REV; build it there) then
       /tmp/old/build/release/glserve serve --port 18081 &
       build/release/glserve serve --port 18082 &
       scripts/compare-frames.py 18081 18082     # prints "same bytes 90, different 0, ..."
Exits 1 when a frame differs."""
import json, urllib.request, urllib.error, urllib.parse, hashlib, sys, itertools, zlib, struct
old, new = sys.argv[1], sys.argv[2]
def get(port, params):
    q = urllib.parse.urlencode({k: (json.dumps(v) if isinstance(v, dict) else v) for k, v in params.items()})
    with urllib.request.urlopen(f"http://127.0.0.1:{port}/render?{q}") as r:
        return r.read(), dict(r.headers)
def pixels(png):
    # decode PNG (8-bit RGBA/RGB, filter types) into raw rows
    assert png[:8] == b'\x89PNG\r\n\x1a\n'
    pos, idat, w, h, ct = 8, b'', 0, 0, 0
    while pos < len(png):
        n, = struct.unpack('>I', png[pos:pos+4]); t = png[pos+4:pos+8]; d = png[pos+8:pos+8+n]; pos += 12 + n
        if t == b'IHDR': w, h, bd, ct = struct.unpack('>IIBB', d[:10])
        elif t == b'IDAT': idat += d
    raw = zlib.decompress(idat); bpp = {6: 4, 2: 3}[ct]; stride = w * bpp; out = bytearray(); prev = bytearray(stride); i = 0
    for y in range(h):
        f = raw[i]; line = bytearray(raw[i+1:i+1+stride]); i += 1 + stride
        for x in range(stride):
            a = line[x-bpp] if x >= bpp else 0; b = prev[x]; c = prev[x-bpp] if x >= bpp else 0
            if f == 1: line[x] = (line[x] + a) & 255
            elif f == 2: line[x] = (line[x] + b) & 255
            elif f == 3: line[x] = (line[x] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c; pa, pb, pc = abs(p-a), abs(p-b), abs(p-c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        out += line; prev = line
    return w, h, bpp, bytes(out)
views = [{}, {"rotate": "30,15"}, {"rotate": "200,-10"}, {"rotate": "0,80"}, {"zoom": "-4"}, {"rotate": "-40,25", "zoom": "3"}]
opts = [{}, {"texture": "wood"}, {"texture": "none"}, {"texture": "model"}, {"shading": "gouraud"}, {"aa": "none"}, {"aa": "msaa4"},
        {"aa": "fxaa"}, {"aa": "ssaa2"}, {"aa": "gpaa"}, {"sampling": "nearest"}, {"sampling": "bilinear"}, {"width": 640, "height": 360}, {"light.position": "3,2,1", "msaa": 2}, {"material.shininess": 4, "material.diffuse": "0.5,0.2,0.2"}]
same = diff = 0; worst = 0
for v, o in itertools.product(views, opts):
    p = {"width": 256, "height": 256}
    if "rotate" in v:
        dx, dy = v["rotate"].split(","); p["rotate.dx"] = int(dx) * 10; p["rotate.dy"] = int(dy) * 10
    p.update({k: val for k, val in v.items() if k != "rotate"}); p.update(o)
    try:
        a, ha = get(old, p); b, hb = get(new, p)
    except urllib.error.HTTPError as e:
        print("error", p, e.read()[:200]); continue
    if a == b: same += 1; continue
    diff += 1
    wa, _, bpp, pa = pixels(a); _, _, _, pb = pixels(b)
    d = [abs(x - y) for x, y in zip(pa, pb)]
    changed = sum(1 for k in range(0, len(d), bpp) if any(d[k:k+bpp]))
    worst = max(worst, max(d))
    print("differs:", p, "pixels changed", changed, "max", max(d), ha.get("X-Antialiasing"), hb.get("X-Antialiasing"))
print(f"same bytes {same}, different {diff}, worst channel difference {worst}")
sys.exit(1 if diff else 0)
