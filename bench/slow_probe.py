#!/usr/bin/env python3
"""A normal client beside an attack: GET URL on a new connection every 100 ms for SECONDS.
Prints one line: probes failed p50_ms p99_ms max_ms (a failure: no answer, or not 200, within 10 s)."""
import sys
import time
import urllib.request


def main() -> None:
    url, seconds = sys.argv[1], float(sys.argv[2])
    latencies, failed = [], 0
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        start = time.monotonic()
        try:
            with urllib.request.urlopen(url, timeout=10) as answer:
                answer.read()
                ok = answer.status == 200
        except Exception:  # noqa: BLE001 - any failure is counted, whatever its kind
            ok = False
        elapsed = (time.monotonic() - start) * 1000
        latencies.append(elapsed)
        failed += 0 if ok else 1
        time.sleep(max(0.0, 0.1 - elapsed / 1000))
    latencies.sort()
    pick = lambda q: latencies[min(len(latencies) - 1, int(q * len(latencies)))]
    print(len(latencies), failed, f"{pick(0.5):.1f}", f"{pick(0.99):.1f}", f"{latencies[-1]:.1f}")


if __name__ == "__main__":
    main()
