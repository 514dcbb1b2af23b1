#!/usr/bin/env python3
"""bench/defaults.sh's report: each sample's frames/s at its defaults, without anti-aliasing and at full
detail, with the error of the first two against the full-detail MSAA 4 frame, beside the three.js peer."""
import math
import re
import statistics
import sys

NAMES = ["house", "bunny", "2CylinderEngine", "BoxTextured", "spider"]
MODES = ["defaults", "noaa", "full"]
COLOURS = {"defaults": "#1f77b4", "noaa": "#ff7f0e", "full": "#2ca02c"}


def fields(line):
    return {k: v.strip('"') for k, v in re.findall(r'(\w+)=("[^"]*"|\S+)', line)}


def main():
    raw_path, md_path, svg_path, command = sys.argv[1:5]
    served, errors, peer = {}, {}, {}
    for line in open(raw_path):
        f = fields(line)
        if line.startswith("GLSERVE_ERROR "):
            errors.setdefault((f["model"], f["mode"]), []).append(f)
        elif line.startswith("model=") and "GLSERVE_WRK" in line:
            served[(f["model"], f["mode"])] = f
        elif line.startswith("GLSERVE_PEER ") and f.get("mode") == "todataurl":
            peer[f["model"]] = f
    cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "unknown CPU")
    cores = sum(1 for l in open("/proc/cpuinfo") if l.startswith("processor"))

    def psnr(values):
        finite = [float(v) for v in values if v != "inf"]
        return (min(finite) if finite else math.inf), (statistics.median(float(v) for v in values))

    out = ["# Speed against error at the defaults", "",
           f"Made by `{command.strip()}` in one run on {cpu} ({cores} cores; compare within this run), llvmpipe.", "",
           "- *frames/s*: `glserve serve --models FILE...`, wrk with 8 connections posting `bench/models.lua` at 512x512, "
           "a different view each request, PNG. *defaults*: the model and the view alone (aa `auto`, the automatic "
           "level of detail); *noaa*: the same with `aa: none`; *full*: full detail, no MSAA.",
           "- *PSNR*: of the defaults and noaa frames against the full-detail MSAA 4 frame of the same view, at 8 "
           "views (yaw 0, 45, ... 315, pitch 15): the lowest and the median. *auto drew*: what `X-Antialiasing` said "
           "at those views; *triangles*: `X-LOD`'s, median.",
           "- *peer*: headless Chromium (SwiftShader WebGL) with three.js 0.170.0, full detail, no anti-aliasing, "
           "`canvas.toDataURL` (bench/peer/peer.mjs).", "",
           "| model | defaults frames/s | noaa frames/s | full frames/s | defaults PSNR min / median | noaa PSNR min / median "
           "| auto drew | triangles (defaults) | peer frames/s | defaults / peer |",
           "|---|---|---|---|---|---|---|---|---|---|"]
    points = []
    for n in NAMES:
        rps = {m: float(served[(n, m)]["rps"]) if (n, m) in served else math.nan for m in MODES}
        bad = [f"{m}: {served[(n, m)]['non2xx']} non-2xx" for m in MODES
               if (n, m) in served and int(served[(n, m)]["non2xx"])]
        d, a = errors.get((n, "defaults"), []), errors.get((n, "noaa"), [])
        dmin, dmed = psnr([e["psnr"] for e in d]) if d else (math.nan, math.nan)
        amin, amed = psnr([e["psnr"] for e in a]) if a else (math.nan, math.nan)
        drew = ", ".join(f"{k} {sum(1 for e in d if e['aa'] == k)}" for k in sorted({e["aa"] for e in d}))
        tris = statistics.median(int(e["triangles"]) for e in d) if d else 0
        p = float(peer[n]["fps"]) if n in peer else math.nan
        out.append(f"| {n} | {rps['defaults']:.1f} | {rps['noaa']:.1f} | {rps['full']:.1f} | {dmin:.1f} / {dmed:.1f} | "
                   f"{amin:.1f} / {amed:.1f} | {drew} | {tris:,.0f} | {p:.2f} | {rps['defaults'] / p:.1f}x |"
                   + (f" ({'; '.join(bad)})" if bad else ""))
        points += [(n, "defaults", rps["defaults"], dmed), (n, "noaa", rps["noaa"], amed), (n, "full", rps["full"], None)]
    out += ["", "## Goals (issue 25)", ""]
    for n in NAMES:
        fps = float(served[(n, "defaults")]["rps"]) if (n, "defaults") in served else math.nan
        d = errors.get((n, "defaults"), [])
        low = min((float(e["psnr"]) for e in d if e["psnr"] != "inf"), default=math.inf)
        out.append(f"- {n} at its defaults: {fps:.1f} frames/s (goal 150: {'met' if fps >= 150 else 'missed'}), "
                   f"lowest PSNR {low:.1f} dB (goal 38: {'met' if low >= 38 else 'missed'})")
    e, p = served.get(("2CylinderEngine", "defaults")), peer.get("2CylinderEngine")
    if e and p:
        ratio = float(e["rps"]) / float(p["fps"])
        out.append(f"- the engine at its defaults against the peer at full detail: **{ratio:.1f}x** "
                   f"(goal 10x: {'met' if ratio >= 10 else 'missed'})")
    out += ["", "![frames/s against PSNR](defaults.svg)", ""]
    open(md_path, "w").write("\n".join(out))
    write_svg(svg_path, points)


def write_svg(path, points):
    """Frames/s (log) against PSNR (the full-detail frames, whose error against MSAA 4 is not measured, left out)."""
    shown = [p for p in points if p[3] is not None and math.isfinite(p[2]) and math.isfinite(p[3]) and p[2] > 0]
    w, h, left, bottom = 640, 400, 60, 40
    lo_db, hi_db = 30.0, 60.0
    lo_f, hi_f = 10.0, 2000.0
    x = lambda db: left + (min(max(db, lo_db), hi_db) - lo_db) / (hi_db - lo_db) * (w - left - 20)
    y = lambda fps: h - bottom - (math.log10(fps) - math.log10(lo_f)) / (math.log10(hi_f) - math.log10(lo_f)) * (h - bottom - 20)
    parts = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" font-family="sans-serif" font-size="11">',
             f'<rect width="{w}" height="{h}" fill="white"/>',
             f'<line x1="{left}" y1="{h - bottom}" x2="{w - 20}" y2="{h - bottom}" stroke="black"/>',
             f'<line x1="{left}" y1="20" x2="{left}" y2="{h - bottom}" stroke="black"/>',
             f'<text x="{w / 2}" y="{h - 8}" text-anchor="middle">median PSNR against full-detail MSAA 4 (dB)</text>',
             f'<text x="14" y="{h / 2}" transform="rotate(-90 14 {h / 2})" text-anchor="middle">frames/s, 8 connections (log)</text>']
    for db in range(30, 61, 5):
        parts.append(f'<text x="{x(db)}" y="{h - bottom + 14}" text-anchor="middle">{db}</text>')
    for fps in (10, 30, 100, 300, 1000):
        parts.append(f'<text x="{left - 6}" y="{y(fps) + 4}" text-anchor="end">{fps}</text>')
    parts.append(f'<line x1="{left}" y1="{y(150)}" x2="{w - 20}" y2="{y(150)}" stroke="#999" stroke-dasharray="4 3"/>')
    parts.append(f'<text x="{w - 22}" y="{y(150) - 4}" text-anchor="end" fill="#666">150 frames/s</text>')
    for name, mode, fps, db in shown:
        parts.append(f'<circle cx="{x(db):.1f}" cy="{y(fps):.1f}" r="4" fill="{COLOURS[mode]}"/>')
        parts.append(f'<text x="{x(db) + 6:.1f}" y="{y(fps) + 4:.1f}">{name}</text>')
    for i, mode in enumerate(["defaults", "noaa"]):
        parts.append(f'<circle cx="{left + 20}" cy="{30 + 16 * i}" r="4" fill="{COLOURS[mode]}"/>')
        parts.append(f'<text x="{left + 30}" y="{34 + 16 * i}">{mode}</text>')
    parts.append("</svg>")
    open(path, "w").write("\n".join(parts))


if __name__ == "__main__":
    main()
