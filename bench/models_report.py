#!/usr/bin/env python3
"""Turns bench/models.sh's raw lines into bench/results/models.md and models.svg.
Usage: models_report.py RAW MODELS_JSON OUT_MD OUT_SVG COMMAND"""
import json
import math
import re
import sys


def fields(line):
    return {k: v.strip('"') for k, v in re.findall(r'(\w+)=("[^"]*"|\S+)', line)}


def main():
    raw_path, models_json, md_path, svg_path, command = sys.argv[1:6]
    inproc, served, peer = {}, {}, {}
    renderer = ""
    for line in open(raw_path):
        if line.startswith("GLSERVE_MODEL "):
            f = fields(line)
            inproc[(f["name"], int(f["size"]))] = f
            renderer = f.get("renderer", renderer)
        elif line.startswith("model=") and "GLSERVE_WRK" in line:
            f = fields(line)
            served[(f["model"], int(f["size"]))] = f
        elif line.startswith("GLSERVE_PEER "):
            f = fields(line)
            peer[(f["model"], f["mode"], int(f["size"]))] = f
    try:  # GET /models as the server listed them; without it, the in-process figure (the same Model::gpuBytes)
        catalog = {m["name"]: m for m in json.load(open(models_json)).get("models", [])}
    except OSError:
        catalog = {}
    cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "unknown CPU")
    cores = sum(1 for l in open("/proc/cpuinfo") if l.startswith("processor"))

    names = ["house", "bunny", "2CylinderEngine", "BoxTextured", "spider"]
    out = ["# Speed on models", "",
           f"Made by `{command.strip()}` in one run on {cpu} ({cores} cores, shared with other builds and benchmarks: "
           f"compare within this run), {renderer}.", "",
           "- *render ms*: in process (`build/release/bench/glserve-models`, `LP_NUM_THREADS=0` as the server "
           "runs), draw + readback, Phong, no MSAA, full detail (`lod.level` 0: every triangle; back faces of closed "
           "surfaces culled), the model's own textures, framed by its bounding sphere; "
           "median of 15 warm renders over the views wrk asks for.",
           "- *glserve frames/s*: `glserve serve --models FILE...` with its defaults, wrk with 8 connections "
           "posting `bench/models.lua` (a different view each request, `msaa: 0`, full detail, PNG); the automatic "
           "level of detail: bench/results/lod_load.md.",
           "- *peer*: headless Chromium (SwiftShader WebGL) with three.js 0.170.0 (`bench/peer/model_page.html`: "
           "GLTFLoader, OBJLoader + MTLLoader, MeshPhongMaterial by glserve's material rule, the same framing, "
           "light and background, no anti-aliasing), one frame at a time through playwright-core: "
           "`canvas.toDataURL('image/png')` and an element screenshot.",
           "- *GPU bytes*: what `GET /models` lists (vertices 32 bytes, indices 4, float mip chains 16 a texel).", ""]
    for size in (512, 1024):
        out += [f"## {size} x {size}", "",
                "| model | triangles | GPU bytes | render ms | glserve frames/s (8 conn.) | p50 ms | peer toDataURL frames/s | "
                "peer screenshot frames/s | glserve / toDataURL |",
                "|---|---|---|---|---|---|---|---|---|"]
        for n in names:
            i = inproc.get((n, size), {})
            s = served.get((n, size), {})
            pt = peer.get((n, "todataurl", size), {})
            ps = peer.get((n, "screenshot", size), {})
            fps = float(s["rps"]) if s else float("nan")
            tdu = float(pt["fps"]) if pt else float("nan")
            gpu = catalog.get(n, {}).get("gpu_bytes", i.get("gpu_bytes", ""))
            errors = ""
            if s and (int(s["non2xx"]) or int(s["socket_errors"])):
                errors = f" ({s['non2xx']} non-2xx, {s['socket_errors']} socket errors)"
            out.append(f"| {n} | {int(i.get('triangles', 0)):,} | {int(gpu or 0):,} | {float(i.get('render_ms', 'nan')):.2f} | "
                       f"{fps:.1f}{errors} | {float(s.get('p50_ms', 'nan')):.1f} | {tdu:.2f} | "
                       f"{float(ps.get('fps', 'nan')):.2f} | {fps / tdu:.1f}x |")
        out.append("")
    b, pt = served.get(("bunny", 512)), peer.get(("bunny", "todataurl", 512))
    if b and pt:
        ratio = float(b["rps"]) / float(pt["fps"])
        out += [f"**Goal** (issue 10): the bunny at full detail at 512x512 at least 3x the peer's toDataURL frames/s: "
                f"{float(b['rps']):.1f} against {float(pt['fps']):.2f}, **{ratio:.1f}x** "
                f"({'met' if ratio >= 3 else 'missed'}).", ""]

    # Render time against triangles.
    ladder = sorted({(int(f["triangles"]), f["name"]) for (n, s), f in inproc.items()})
    out += ["## Render time against triangles", "",
            "In process, as above; the spheres are UV spheres written by `bench/sphere_obj.py` at bench time.", "",
            "| model | triangles | 512 ms | 1024 ms | ns a triangle at 512 |", "|---|---|---|---|---|"]
    for t, n in ladder:
        a, c = inproc.get((n, 512)), inproc.get((n, 1024))
        ms512 = float(a["render_ms"]) if a else float("nan")
        ms1024 = float(c["render_ms"]) if c else float("nan")
        per = f"{ms512 * 1e6 / t:.0f}" if t >= 1000 else "(fixed costs)"
        out.append(f"| {n} | {t:,} | {ms512:.2f} | {ms1024:.2f} | {per} |")
    out += ["", "![render ms against triangles](models.svg)", ""]
    open(md_path, "w").write("\n".join(out))
    write_svg(svg_path, inproc, ladder, f"{cpu}, {cores} cores; {renderer}")


def write_svg(path, inproc, ladder, machine):
    W, H, L, R, T, B = 760, 480, 70, 150, 40, 60
    xs = [t for t, _ in ladder if t > 0]
    ys = [float(f["render_ms"]) for f in inproc.values()]
    x0, x1 = math.floor(math.log10(min(xs))), math.ceil(math.log10(max(xs)))
    y0, y1 = math.floor(math.log10(min(ys))), math.ceil(math.log10(max(ys)))
    px = lambda x: L + (math.log10(x) - x0) / (x1 - x0) * (W - L - R)
    py = lambda y: H - B - (math.log10(y) - y0) / (y1 - y0) * (H - T - B)
    s = [f"<svg xmlns='http://www.w3.org/2000/svg' width='{W}' height='{H}' font-family='sans-serif' font-size='12'>",
         "<rect width='100%' height='100%' fill='white'/>",
         f"<text x='{L}' y='22' font-size='14'>glserve: render ms against triangles (in process, Phong, no MSAA)</text>",
         f"<text x='{L}' y='{H - 8}' font-size='10' fill='#555'>{machine[:110]}</text>"]
    for e in range(x0, x1 + 1):
        x = px(10 ** e)
        s.append(f"<line x1='{x:.1f}' y1='{py(10 ** y0):.1f}' x2='{x:.1f}' y2='{py(10 ** y1):.1f}' stroke='#ddd'/>"
                 f"<text x='{x:.1f}' y='{H - B + 16}' text-anchor='middle'>1e{e}</text>")
    for e in range(y0, y1 + 1):
        y = py(10 ** e)
        s.append(f"<line x1='{px(10 ** x0):.1f}' y1='{y:.1f}' x2='{px(10 ** x1):.1f}' y2='{y:.1f}' stroke='#ddd'/>"
                 f"<text x='{L - 6}' y='{y + 4:.1f}' text-anchor='end'>{10 ** e:g}</text>")
    s.append(f"<text x='{(L + W - R) / 2}' y='{H - B + 34}' text-anchor='middle'>triangles (log)</text>")
    s.append(f"<text x='18' y='{(T + H - B) / 2}' transform='rotate(-90 18 {(T + H - B) / 2})' text-anchor='middle'>"
             "render + readback, median ms (log)</text>")
    for size, color in ((512, "#1f77b4"), (1024, "#d62728")):
        pts = [(t, float(inproc[(n, size)]["render_ms"]), n) for t, n in ladder if (n, size) in inproc]
        spheres = [(t, y) for t, y, n in pts if n.startswith("sphere")]
        if spheres:
            d = " ".join(f"{'M' if i == 0 else 'L'}{px(t):.1f},{py(y):.1f}" for i, (t, y) in enumerate(spheres))
            s.append(f"<path d='{d}' fill='none' stroke='{color}' stroke-dasharray='4 3'/>")
        for t, y, n in pts:
            shape = (f"<circle cx='{px(t):.1f}' cy='{py(y):.1f}' r='4' fill='{color}'/>" if n.startswith("sphere") else
                     f"<rect x='{px(t) - 4:.1f}' y='{py(y) - 4:.1f}' width='8' height='8' fill='{color}'/>")
            s.append(shape)
            if size == 512 and not n.startswith("sphere"):
                s.append(f"<text x='{px(t) + 7:.1f}' y='{py(y) - 6:.1f}' font-size='10'>{n}</text>")
        ly = T + 20 + (0 if size == 512 else 20)
        s.append(f"<circle cx='{W - R + 20}' cy='{ly}' r='4' fill='{color}'/><text x='{W - R + 30}' y='{ly + 4}'>{size}x{size}</text>")
    s.append(f"<text x='{W - R + 14}' y='{T + 70}' font-size='10'>circles, dashed: spheres</text>")
    s.append(f"<text x='{W - R + 14}' y='{T + 84}' font-size='10'>squares: models</text>")
    s.append("</svg>")
    open(path, "w").write("\n".join(s) + "\n")


if __name__ == "__main__":
    main()
