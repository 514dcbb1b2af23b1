#!/usr/bin/env python3
"""What uploads cost and what the store keeps, measured against a real glserve on loopback
(bench/upload.sh runs it and writes bench/results/upload.md). Each part prints its numbers:

  upload   the bunny OBJ (2.4 MB): POST /models (stream, bake in its child, store) then its
           first frame, each run on an empty store; median of RUNS
  cold     a stored bunny that is not in memory: a fresh start, then its first frame
           over HTTP (Server-Timing's load: its baked file read and its GPU upload)
  start    the four samples with --models: a start that bakes them (empty store) against
           one that reads their baked files, until /healthz answers
  memory   a 64 MiB upload streamed at 16 MiB/s: the server's RSS while it streams,
           against before it began
  kills    SIGKILL at KILLS random moments while uploads stream, bake or are stored, a
           restart after each: models listed, each rendered, temporaries left after the sweep
  resident MODELS uploads cycled twice with --max-gpu-bytes room for four: the RSS against
           the budget, and every frame against the first frame of its model

Usage: bench/upload_bench.py GLSERVE [--runs N] [--kills N] [--models N] [--only PART,...]"""
import argparse
import hashlib
import http.client
import json
import os
import random
import re
import shutil
import signal
import socket
import statistics
import subprocess
import sys
import tempfile
import threading
import time

BUNNY = "/usr/share/glmark2/models/bunny.obj"
SAMPLES = [BUNNY,
           "/usr/share/assimp/models/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb",
           "/usr/share/assimp/models/glTF2/BoxTextured-glTF-Binary/BoxTextured.glb",
           "/usr/share/assimp/models/OBJ/spider.obj"]


class Server:
    def __init__(self, binary, store, flags=()):
        self.log = tempfile.NamedTemporaryFile(prefix="glserve-upload-bench-", suffix=".log", delete=False)
        self.started = time.monotonic()
        self.process = subprocess.Popen([binary, "serve", "--port", "0", "--store", store, *flags],
                                        stdout=self.log, stderr=self.log)
        self.port = None
        while time.monotonic() - self.started < 120:
            if self.process.poll() is not None:
                raise RuntimeError("glserve exited: " + open(self.log.name).read()[-2000:])
            if self.port is None:
                m = re.search(r"listening on \S+ port (\d+)\n", open(self.log.name).read())
                if m:
                    self.port = int(m.group(1))
            if self.port:
                try:
                    status, _, _ = self.request("GET", "/healthz")
                    if status == 200:
                        self.healthy = time.monotonic() - self.started
                        return
                except OSError:
                    pass
            time.sleep(0.005)
        raise RuntimeError("glserve did not become healthy")

    def request(self, method, path, body=None, headers=None):
        c = http.client.HTTPConnection("127.0.0.1", self.port, timeout=120)
        c.request(method, path, body=body, headers=headers or {})
        r = c.getresponse()
        data = r.read()
        c.close()
        return r.status, dict(r.getheaders()), data

    def rss_kib(self):
        for line in open(f"/proc/{self.process.pid}/status"):
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
        return 0

    def stop(self, kill=False):
        if self.process.poll() is None:
            self.process.send_signal(signal.SIGKILL if kill else signal.SIGTERM)
        self.process.wait()
        os.unlink(self.log.name)


def median(values):
    return statistics.median(values)


def store_dir():
    return tempfile.mkdtemp(prefix="glserve-upload-bench-store-")


def frame_path(model):
    return f"/render?model={model}&width=512&height=512&view.yaw=30&view.pitch=15"


def part_upload(binary, runs):
    bunny = open(BUNNY, "rb").read()
    post, first, total = [], [], []
    for _ in range(runs):
        store = store_dir()
        server = Server(binary, store)
        t0 = time.monotonic()
        status, _, body = server.request("POST", "/models", bunny, {"Content-Type": "model/obj"})
        t1 = time.monotonic()
        assert status == 201, body
        model = json.loads(body)["id"]
        status, _, _ = server.request("GET", frame_path(model))
        t2 = time.monotonic()
        assert status == 200
        post.append((t1 - t0) * 1000)
        first.append((t2 - t1) * 1000)
        total.append((t2 - t0) * 1000)
        server.stop()
        shutil.rmtree(store)
    print(f"upload: bunny.obj ({len(bunny) / 1e6:.1f} MB) to its first frame, {runs} runs on an empty store: "
          f"median {median(total):.0f} ms (POST with its bake {median(post):.0f} ms, first frame {median(first):.0f} ms); "
          f"max {max(total):.0f} ms (goal: at most 3000)")


def timing(headers, name):
    m = re.search(name + r";dur=([0-9.]+)", headers.get("Server-Timing", ""))
    return float(m.group(1)) if m else 0.0


def part_cold(binary, runs):
    store = store_dir()
    server = Server(binary, store)
    status, _, body = server.request("POST", "/models", open(BUNNY, "rb").read(), {"Content-Type": "model/obj"})
    assert status == 201, body
    model = json.loads(body)["id"]
    server.stop()
    total, load, upload, warm = [], [], [], []
    for _ in range(runs):
        server = Server(binary, store)
        t0 = time.monotonic()
        status, headers, _ = server.request("GET", frame_path(model))
        total.append((time.monotonic() - t0) * 1000)
        assert status == 200
        load.append(timing(headers, "load"))
        upload.append(timing(headers, "upload"))
        for i in range(6):  # both workers have it after a few
            server.request("GET", frame_path(model))
        t0 = time.monotonic()
        server.request("GET", frame_path(model))
        warm.append((time.monotonic() - t0) * 1000)
        server.stop()
    shutil.rmtree(store)
    print(f"cold: a stored bunny not in memory, its first frame after a start, {runs} runs: median {median(total):.0f} ms "
          f"(Server-Timing: load {median(load):.0f} ms, its baked file read; upload {median(upload):.0f} ms, to the worker's GPU), "
          f"max {max(total):.0f} ms; a warm frame of it {median(warm):.0f} ms (goals: at most 150 ms, the load at most 100)")


def part_start(binary, runs):
    flags = [x for f in SAMPLES for x in ("--models", f)]
    baking, cached = [], []
    for _ in range(runs):
        store = store_dir()
        server = Server(binary, store, flags)
        baking.append(server.healthy)
        server.stop()
        server = Server(binary, store, flags)
        cached.append(server.healthy)
        assert server.request("GET", frame_path("bunny"))[0] == 200
        server.stop()
        shutil.rmtree(store)
    print(f"start: the four samples, until /healthz answers, {runs} runs: baking them (empty store) median "
          f"{median(baking):.2f} s; reading their baked files median {median(cached):.2f} s (max {max(cached):.2f}); "
          f"{median(baking) / median(cached):.1f}x (goal: at most 1 s)")


def part_memory(binary):
    store = store_dir()
    server = Server(binary, store, ["--max-upload-bytes", str(80 << 20)])
    time.sleep(0.5)
    before = server.rss_kib()
    size = 64 << 20
    peak = before
    sock = socket.create_connection(("127.0.0.1", server.port))
    sock.sendall(f"POST /models?filename=big.stl HTTP/1.1\r\nHost: x\r\nContent-Type: application/octet-stream\r\n"
                 f"Content-Length: {size}\r\n\r\n".encode())
    chunk = bytes(1 << 20)
    start = time.monotonic()
    for i in range(64):
        sock.sendall(chunk)
        peak = max(peak, server.rss_kib())
        delay = start + (i + 1) / 16 - time.monotonic()  # 16 MiB/s
        if delay > 0:
            time.sleep(delay)
    peak = max(peak, server.rss_kib())
    sock.close()
    server.stop()
    shutil.rmtree(store)
    print(f"memory: a 64 MiB upload streaming at 16 MiB/s: the server's RSS {before / 1024:.1f} MiB before, at most "
          f"{peak / 1024:.1f} MiB while it streamed: {(peak - before) / 1024:.1f} MiB held for it (goal: at most 8 MiB)")


def part_kills(binary, kills):
    store = store_dir()
    bunny = open(BUNNY, "rb").read()
    rng = random.Random(2026)
    listed_total, rendered, leftovers, swept_lines = 0, 0, 0, 0
    acknowledged = []  # ids answered 201 before the kill: each must be there after
    for k in range(kills):
        server = Server(binary, store)
        leftovers += len(os.listdir(os.path.join(store, "tmp")))
        swept_lines += "swept" in open(server.log.name).read()
        models = [m for m in json.loads(server.request("GET", "/models")[2])["models"] if "id" in m]
        for m in models:
            rendered += server.request("GET", frame_path(m["id"]))[0] == 200
        listed_total = len(models)
        body = bunny + f"# upload {k}\n".encode()
        sock = socket.create_connection(("127.0.0.1", server.port))
        answer = []

        def send():
            try:
                sock.sendall(f"POST /models HTTP/1.1\r\nHost: x\r\nContent-Type: model/obj\r\nContent-Length: {len(body)}\r\n\r\n".encode())
                for at in range(0, len(body), 256 << 10):
                    sock.sendall(body[at:at + (256 << 10)])
                    time.sleep(0.02)
                reply = sock.recv(4096).decode(errors="replace")
                if reply.startswith("HTTP/1.1 201"):
                    answer.append(re.search(r'"id":"([0-9a-f]{64})"', reply).group(1))
            except (OSError, AttributeError):
                pass

        sender = threading.Thread(target=send)
        sender.start()
        time.sleep(rng.uniform(0, 2.5))  # streaming, baking (about 1.3 s), storing, or already stored
        server.stop(kill=True)
        sender.join()
        sock.close()
        acknowledged.extend(answer)
    server = Server(binary, store)
    leftovers += len(os.listdir(os.path.join(store, "tmp")))
    models = [m for m in json.loads(server.request("GET", "/models")[2])["models"] if "id" in m]
    final_ok = sum(server.request("GET", frame_path(m["id"]))[0] == 200 for m in models)
    stored = len(os.listdir(os.path.join(store, "models")))
    listed = {m["id"] for m in models}
    lost = sum(a not in listed for a in acknowledged)
    server.stop()
    shutil.rmtree(store)
    print(f"kills: {kills} SIGKILLs while uploads streamed, baked or were stored: {len(models)} whole models stored "
          f"({stored} folders; {len(acknowledged)} answered 201 before their kill, {lost} of them missing), {final_ok} of "
          f"{len(models)} render after the last start; {leftovers} temporaries left after the starts' sweeps; "
          f"{swept_lines} starts swept leftovers; half-stored or missing: "
          f"{len(models) - final_ok + (stored - len(models)) + lost} (goal: 0)")


def sphere(triangles, k):
    """A UV sphere OBJ whose radius tells one model from the next."""
    import math
    n = max(3, round(math.sqrt(triangles / 4)))
    slices, r = 2 * n, 1.0 + k * 1e-3
    out = [f"# sphere {k}"]
    out.append(f"v 0 {r} 0")
    for i in range(1, n):
        t = math.pi * i / n
        for j in range(slices):
            p = 2 * math.pi * j / slices
            out.append(f"v {r * math.sin(t) * math.cos(p):.6f} {r * math.cos(t):.6f} {-r * math.sin(t) * math.sin(p):.6f}")
    out.append(f"v 0 {-r} 0")
    south = 2 + (n - 1) * slices

    def ring(i, j):
        return 2 + (i - 1) * slices + j % slices

    for j in range(slices):
        out.append(f"f 1 {ring(1, j)} {ring(1, j + 1)}")
        out.append(f"f {south} {ring(n - 1, j + 1)} {ring(n - 1, j)}")
    for i in range(1, n - 1):
        for j in range(slices):
            out.append(f"f {ring(i, j)} {ring(i + 1, j)} {ring(i + 1, j + 1)}")
            out.append(f"f {ring(i, j)} {ring(i + 1, j + 1)} {ring(i, j + 1)}")
    return ("\n".join(out) + "\n").encode()


def part_resident(binary, count):
    store = store_dir()
    probe = Server(binary, store)
    status, _, body = probe.request("POST", "/models", sphere(20000, 0), {"Content-Type": "model/obj"})
    assert status == 201, body
    model_bytes = json.loads(body)["gpu_bytes"]
    probe.stop()
    shutil.rmtree(store)
    store = store_dir()
    budget = 4 * model_bytes + 1000 + model_bytes // 2  # four, the house, and less than a fifth
    server = Server(binary, store, ["--max-gpu-bytes", str(budget)])
    time.sleep(0.5)
    base = server.rss_kib()
    ids = []
    for k in range(count):
        status, _, body = server.request("POST", "/models", sphere(20000, k), {"Content-Type": "model/obj"})
        assert status == 201, body
        ids.append(json.loads(body)["id"])
    first, peak, mismatches, cold = {}, server.rss_kib(), 0, []
    for rnd in range(2):
        for model in ids:
            status, headers, data = server.request("GET", frame_path(model))
            assert status == 200
            cold.append(timing(headers, "load") + timing(headers, "upload"))
            peak = max(peak, server.rss_kib())
            if rnd == 0:
                first[model] = hashlib.sha256(data).hexdigest()
            elif first[model] != hashlib.sha256(data).hexdigest():
                mismatches += 1
    server.stop()
    shutil.rmtree(store)
    print(f"resident: {count} uploads of {model_bytes / 2**20:.2f} MiB GPU bytes each, cycled twice through --max-gpu-bytes "
          f"{budget / 2**20:.2f} MiB (room for four): RSS {base / 1024:.0f} MiB at the start, at most {peak / 1024:.0f} MiB: "
          f"{(peak - base) / 1024:.0f} MiB over the start = {(peak - base) * 1024 / budget:.1f} x the budget "
          f"(the registry's copies and each of 2 workers' resident copies: 3 x at most); "
          f"frames unlike their first: {mismatches} of {count}; load and upload per frame median {median(cold):.0f} ms")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("glserve")
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--kills", type=int, default=30)
    parser.add_argument("--models", type=int, default=200)
    parser.add_argument("--only", default="upload,cold,start,memory,kills,resident")
    args = parser.parse_args()
    parts = args.only.split(",")
    if "upload" in parts:
        part_upload(args.glserve, args.runs)
    if "cold" in parts:
        part_cold(args.glserve, args.runs)
    if "start" in parts:
        part_start(args.glserve, args.runs)
    if "memory" in parts:
        part_memory(args.glserve)
    if "kills" in parts:
        part_kills(args.glserve, args.kills)
    if "resident" in parts:
        part_resident(args.glserve, args.models)


if __name__ == "__main__":
    sys.exit(main())
