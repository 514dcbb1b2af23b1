#!/usr/bin/env python3
"""What a quality switch costs (issue 12): the page's full frame at rest (the
default request: PNG, 512x512, the default anti-aliasing) rendered warm, in a
row, against the same frame when each one follows a cheap drag frame (JPEG
quality 70, no anti-aliasing, half the size), as dragging and resting
alternate. The cost is the server's render + resolve (Server-Timing), median
over the frames; the goal: each full frame within 1.3 times its warm time.
Runs for each full-frame kind in turn: the default (auto: gpaa for the house) and msaa4.
Starts its own glserve on a free port; prints a table and writes
bench/results/switch.md.

Usage: bench/switch.py [--frames 40] [--binary build/release/glserve] [--out bench/results/switch.md]
"""
import argparse
import http.client
import json
import os
import re
import socket
import statistics
import subprocess
import sys
import time


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def server_ms(response):
    """render + resolve from Server-Timing, ms."""
    timing = response.getheader("Server-Timing") or ""
    parts = dict((m.group(1), float(m.group(2))) for m in re.finditer(r"(\w+);dur=([0-9.]+)", timing))
    if "render" not in parts:
        raise RuntimeError(f"no render in Server-Timing: {timing!r}")
    return parts["render"] + parts.get("resolve", 0.0)


def post(conn, body):
    conn.request("POST", "/render", json.dumps(body), {"Content-Type": "application/json"})
    response = conn.getresponse()
    data = response.read()
    if response.status != 200:
        raise RuntimeError(f"{response.status}: {data[:200]!r} for {body}")
    return server_ms(response)


def full_frame(kind, yaw):
    body = {"width": 512, "height": 512, "view": {"yaw": yaw, "pitch": 15}}
    if kind != "default":
        body["aa"] = kind
    return body


def cheap_frame(yaw):
    return {"width": 256, "height": 256, "view": {"yaw": yaw, "pitch": 15}, "format": "jpeg", "quality": 70, "aa": "none"}


def measure(conn, kind, frames):
    # Warm: full frames in a row, each another view (as a turntable at rest would ask).
    warm = [post(conn, full_frame(kind, 3 * i)) for i in range(frames)]
    switched = []
    for i in range(frames):
        post(conn, cheap_frame(3 * i + 1))
        switched.append(post(conn, full_frame(kind, 3 * i + 2)))
    return statistics.median(warm), statistics.median(switched), max(switched)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--frames", type=int, default=40)
    parser.add_argument("--binary", default="build/release/glserve")
    parser.add_argument("--out", default="bench/results/switch.md")
    args = parser.parse_args()
    if args.frames < 3:
        sys.exit("--frames must be at least 3")
    port = free_port()
    server = subprocess.Popen([args.binary, "serve", "--port", str(port)], stderr=subprocess.DEVNULL)
    try:
        for _ in range(100):
            try:
                socket.create_connection(("127.0.0.1", port), timeout=0.2).close()
                break
            except OSError:
                time.sleep(0.1)
        else:
            sys.exit("glserve did not start")
        conn = http.client.HTTPConnection("127.0.0.1", port, timeout=30)
        rows = [(kind, *measure(conn, kind, args.frames)) for kind in ("default", "msaa4")]
    finally:
        server.terminate()
        server.wait()
    lines = [
        "# Quality switches: the full frame after a drag frame against the full frame warm",
        "",
        f"Made by `bench/switch.py --frames {args.frames}` "
        f"on {os.cpu_count()} cores, llvmpipe. Full frame: PNG 512x512, pitch 15, another yaw each; drag frame: "
        "JPEG quality 70, no anti-aliasing, 256x256 (the page's). ms: render + resolve from Server-Timing, "
        "medians of the frames; goal (issue 12): the full frame within 1.3 times its warm time.",
        "",
        "| full frame | warm ms | after a drag frame ms | ratio | worst after a drag frame ms |",
        "|---|---|---|---|---|",
    ]
    for kind, warm, switched, worst in rows:
        name = "default (auto: gpaa)" if kind == "default" else kind
        lines.append(f"| {name} | {warm:.2f} | {switched:.2f} | **{switched / warm:.2f}x** | {worst:.2f} |")
    text = "\n".join(lines) + "\n"
    print(text)
    with open(args.out, "w") as f:
        f.write(text)


if __name__ == "__main__":
    main()
