#!/usr/bin/env python3
"""Replays a turntable against a glserve front (nginx or a replica) and prints one JSON line.

The turntable: VIEWS views (yaw 0, 360/VIEWS, ...; pitch 15), ROUNDS times over,
in order, by CONCURRENCY clients on keep-alive connections that take the next
request from one shared list. GET sends the view as a query, POST as a JSON
body (the same body bytes each round, as a page or script would resend them).
Counts nginx's X-Cache-Status (HIT, MISS, ...) per answer.

Usage: bench/turntable.py URL GET|POST [--views 36] [--rounds 10] [--concurrency 8] [--size 512]
"""
import argparse
import http.client
import json
import threading
import time
import urllib.parse


def requests_for(method, views, rounds, size):
    out = []
    for _ in range(rounds):
        for i in range(views):
            yaw = i * 360 / views
            if method == "GET":
                out.append(("GET", f"/render?width={size}&height={size}&view.yaw={yaw:g}&view.pitch=15", None))
            else:
                body = json.dumps({"width": size, "height": size, "view": {"yaw": yaw, "pitch": 15}})
                out.append(("POST", "/render", body.encode()))
    return out


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("url")
    p.add_argument("method", choices=["GET", "POST"])
    p.add_argument("--views", type=int, default=36)
    p.add_argument("--rounds", type=int, default=10)
    p.add_argument("--concurrency", type=int, default=8)
    p.add_argument("--size", type=int, default=512)
    a = p.parse_args()
    target = urllib.parse.urlsplit(a.url)
    work = requests_for(a.method, a.views, a.rounds, a.size)
    lock = threading.Lock()
    state = {"next": 0, "status": {}, "cache": {}, "bytes": 0, "latency": []}

    def client():
        conn = http.client.HTTPConnection(target.hostname, target.port, timeout=30)
        while True:
            with lock:
                if state["next"] >= len(work):
                    break
                method, path, body = work[state["next"]]
                state["next"] += 1
            start = time.perf_counter()
            headers = {"Content-Type": "application/json"} if body else {}
            try:
                conn.request(method, path, body=body, headers=headers)
                res = conn.getresponse()
                data = res.read()
                status, cache = res.status, res.getheader("X-Cache-Status") or "none"
            except (OSError, http.client.HTTPException):
                conn.close()
                conn = http.client.HTTPConnection(target.hostname, target.port, timeout=30)
                status, cache, data = "error", "none", b""
            elapsed = time.perf_counter() - start
            with lock:
                state["status"][str(status)] = state["status"].get(str(status), 0) + 1
                state["cache"][cache] = state["cache"].get(cache, 0) + 1
                state["bytes"] += len(data)
                state["latency"].append(elapsed)
        conn.close()

    started = time.perf_counter()
    threads = [threading.Thread(target=client) for _ in range(a.concurrency)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    seconds = time.perf_counter() - started
    latency = sorted(state["latency"])
    n = len(work)
    print(json.dumps({
        "method": a.method, "views": a.views, "rounds": a.rounds, "concurrency": a.concurrency, "size": a.size,
        "requests": n, "seconds": round(seconds, 3), "frames_per_s": round(n / seconds, 1),
        "status": state["status"], "cache": state["cache"],
        "hit_ratio": round(state["cache"].get("HIT", 0) / n, 4),
        "p50_ms": round(1000 * latency[n // 2], 2), "p95_ms": round(1000 * latency[min(n - 1, int(n * 0.95))], 2),
        "mean_kib": round(state["bytes"] / n / 1024, 1),
    }))


if __name__ == "__main__":
    main()
