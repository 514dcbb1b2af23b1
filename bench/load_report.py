#!/usr/bin/env python3
"""Turns bench/load.sh's raw lines into bench/results/load.md, ratios computed from the same run."""
import platform
import re
import subprocess
import sys

raw_path, md_path, command = sys.argv[1], sys.argv[2], sys.argv[3]
rows, rss, ceiling, inproc, peer = [], {}, {}, {}, {}
for line in open(raw_path):
    fields = dict(re.findall(r'(\w+)=("[^"]*"|\S+)', line))
    if "GLSERVE_WRK" in line:
        rows.append(fields)
    elif line.startswith("GLSERVE_RSS"):
        rss[(fields["config"], fields["when"])] = int(fields["kib"])
    elif "GLSERVE_CEILING" in line:
        if fields.get("lp") == "0":
            inproc[fields["size"]] = fields
        else:
            ceiling[fields["size"]] = fields
    elif line.startswith("GLSERVE_PEER"):
        peer[(fields["mode"], fields["size"])] = fields

def cpu():
    for line in open("/proc/cpuinfo"):
        if line.startswith("model name"):
            return line.split(":", 1)[1].strip()
    return platform.processor()

def valid(r):  # a run answered mostly with errors measures the errors, not frames
    return int(r["non2xx"]) + int(r["socket_errors"]) <= 0.01 * int(r["requests"])

def best(config, size):
    return max((float(r["rps"]) for r in rows if r["config"] == config and r["size"] == size and valid(r)), default=0.0)

def one(config, size, conns):
    for r in rows:
        if r["config"] == config and r["size"] == size and r["connections"] == conns:
            return r
    return None

renderer = next(iter(ceiling.values()))["renderer"].strip('"') if ceiling else "?"
out = ["# Load: frames per second and latency", "",
       f"Made by `{command}` on {cpu()}, {subprocess.getoutput('nproc')} cores, {renderer}.",
       "Every figure below comes from that one run. wrk posts a different view on every request "
       "(bench/load.lua): Phong, brick texture, no MSAA, except **ours-aa**: the same requests without `msaa`, "
       "so anti-aliased as the server's default is.", "",
       "| config | size | connections | frames/s | p50 ms | p90 ms | p99 ms | non-2xx | socket errors |",
       "|---|---|---|---|---|---|---|---|---|"]
for r in rows:
    fps = f"{float(r['rps']):.1f}" if valid(r) else f"({float(r['rps']):.0f}: errors, not frames)"
    out.append(f"| {r['config']} | {r['size']} | {r['connections']} | {fps} | {float(r['p50_ms']):.1f} | "
               f"{float(r['p90_ms']):.1f} | {float(r['p99_ms']):.1f} | {r['non2xx']} | {r['socket_errors']} |")
out += ["", "Configs: **ours** = `glserve serve` defaults; **workers1** = `--workers 1`; **lp2** = `--workers 1 --llvmpipe-threads 2` (Mesa's rasterizer on two threads of its own); **w2lp1** = `--llvmpipe-threads 1` (two workers, a rasterizer thread each); **naive** = `--workers 1 "
        "--png-level 6 --png-filter all --png-engine libpng --heavy-encode-ms 600000` (libpng's defaults; the gate on "
        "expensive encodes off, or it would answer libpng's 1024 frames 503).", ""]
out += ["| peer: headless Chromium + three.js (SwiftShader WebGL) | size | frames/s | mean KiB |", "|---|---|---|---|"]
for (mode, size), p in sorted(peer.items()):
    out.append(f"| {mode} | {size} | {float(p['fps']):.1f} | {p['mean_kib']} |")
out += ["", "| in process, no HTTP | size | render + readback alone, frames/s (Mesa's default threads: the ceiling) | "
        "whole frame incl. PNG, p50 ms (the server's LP_NUM_THREADS=0) |", "|---|---|---|---|"]
for size, c in sorted(ceiling.items()):
    whole = inproc.get(size, c)
    out.append(f"| glserve-ceiling | {size} | {float(c['fps']):.1f} | {float(whole['frame_p50_ms']):.2f} |")
out += ["", "## Against the goals (512 x 512)", ""]
ours = best("ours", "512")
if ours:
    naive = best("naive", "512")
    shot = float(peer.get(("screenshot", "512"), {}).get("fps", 0) or 0)
    data = float(peer.get(("todataurl", "512"), {}).get("fps", 0) or 0)
    ceil = float(ceiling.get("512", {}).get("fps", 0) or 0)
    single = one("ours", "512", "1")
    frame_ms = float(inproc.get("512", ceiling.get("512", {})).get("frame_p50_ms", 0) or 0)
    out.append(f"- Best throughput, ours: {ours:.1f} frames/s; naive baseline: {naive:.1f} -> **{ours / naive:.1f}x** (goal 8x)." if naive else "")
    if shot: out.append(f"- Against Chromium's screenshot path ({shot:.1f} frames/s): **{ours / shot:.1f}x** (goal 10x).")
    if data: out.append(f"- Against Chromium's toDataURL path ({data:.1f} frames/s): **{ours / data:.1f}x** (goal 4x).")
    if ceil: out.append(f"- Share of the render-and-readback ceiling ({ceil:.1f} frames/s): **{100 * ours / ceil:.0f}%** (aim 50%).")
    if single and frame_ms:
        p50 = float(single["p50_ms"])
        out.append(f"- One client: p50 {p50:.2f} ms against {frame_ms:.2f} ms in process: **{p50 / frame_ms:.2f}x** (goal at most 1.2x).")
    for config, flags in (("workers1", "--workers 1"), ("lp2", "--workers 1 --llvmpipe-threads 2"), ("w2lp1", "--llvmpipe-threads 1")):
        other = best(config, "512")
        if other: out.append(f"- `{flags}` best: {other:.1f} frames/s against {ours:.1f} with the defaults: {other / ours:.2f}x.")
    eight = one("ours", "512", "8")
    if eight and ceil:
        fps8 = float(eight["rps"])
        out.append(f"- No MSAA, 8 connections, defaults: {fps8:.1f} frames/s (goal 500), {100 * fps8 / ceil:.0f}% of the ceiling (goal 75%).")
    aa8 = one("ours-aa", "512", "8")
    if aa8: out.append(f"- The default request (anti-aliased by the server's default), 8 connections: {float(aa8['rps']):.1f} frames/s (issue 12's goal 250).")
    for config in ("ours", "workers1", "lp2", "w2lp1", "naive"):
        if (config, "start") in rss:
            out.append(f"- RSS of {config}: {rss[(config, 'start')] / 1024:.0f} MiB at start, {rss[(config, 'end')] / 1024:.0f} MiB at the end.")
open(md_path, "w").write("\n".join(line for line in out if line is not None) + "\n")
