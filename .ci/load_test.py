#!/usr/bin/env python3
"""Bounded load test of a running geardyn (loopback only, fixed seed, fixed duration).

Several concurrent clients mix simulations, short sweeps read fully or dropped after the
first line, small impact maps and malformed bodies, while a monitor polls /healthz. Passes
when no response is a 5xx other than 503 with Retry-After, /healthz always answers within
0.2 s, the server's peak RSS stays under 1 GiB, and a reference request gives the same bytes
(apart from elapsed_ms) before and after the load.

usage: load_test.py HOST:PORT SERVER_PID [SECONDS]
"""
import http.client
import json
import random
import sys
import threading
import time

ADDR, PID = sys.argv[1], int(sys.argv[2])
DURATION = float(sys.argv[3]) if len(sys.argv) > 3 else 30.0
HOST, PORT = ADDR.rsplit(":", 1)
CLIENTS = 8
HEALTH_BOUND_S = 0.2
RSS_BOUND_KB = 1 << 20

REFERENCE = {"model": {"omega": 0.7}, "transient_periods": 200, "record_periods": 16,
             "max_period": 8, "spectrum": True, "lyapunov": True}


def conn(timeout=60):
    return http.client.HTTPConnection(HOST, int(PORT), timeout=timeout)


def post(c, path, body, accept=None):
    data = body if isinstance(body, (bytes, str)) else json.dumps(body)
    headers = {"content-type": "application/json"}
    if accept:
        headers["accept"] = accept
    c.request("POST", path, body=data, headers=headers)
    return c.getresponse()


def without_timing(v):
    if isinstance(v, dict):
        return {k: without_timing(x) for k, x in v.items() if k != "elapsed_ms"}
    if isinstance(v, list):
        return [without_timing(x) for x in v]
    return v


def reference():
    c = conn()
    r = post(c, "/v1/simulations", REFERENCE)
    body = r.read()
    assert r.status == 200, (r.status, body[:300])
    c.close()
    return without_timing(json.loads(body))


failures = []
counts = {}
lock = threading.Lock()
stop_at = time.monotonic() + DURATION


def record(kind, status, headers):
    with lock:
        counts[(kind, status)] = counts.get((kind, status), 0) + 1
        if status >= 500 and not (status == 503 and headers.get("retry-after")):
            failures.append(f"{kind}: {status} without Retry-After")


def client(seed):
    rng = random.Random(seed)
    while time.monotonic() < stop_at:
        c = conn()
        try:
            pick = rng.random()
            if pick < 0.35:
                body = {"model": {"omega": round(rng.uniform(0.6, 1.8), 3)},
                        "transient_periods": rng.choice([50, 100, 200]),
                        "record_periods": 16, "max_period": 8,
                        "solver": {"method": rng.choice(["dopri5", "exact"])}}
                r = post(c, "/v1/simulations", body)
                r.read()
                record("simulation", r.status, r.headers)
            elif pick < 0.6:
                body = {"start": 0.7, "stop": 1.7, "points": rng.choice([20, 50, 200]),
                        "transient_periods": 50, "record_periods": 16, "max_period": 8}
                r = post(c, "/v1/sweeps", body)
                record("sweep", r.status, r.headers)
                if r.status == 200 and rng.random() < 0.5:
                    r.readline()  # drop after the first line
                    c.close()
                    continue
                r.read()
            elif pick < 0.8:
                body = {"grid": [rng.choice([5, 10]), 5], "transient_periods": 50,
                        "record_periods": 16, "max_period": 8}
                accept = rng.choice([None, "application/x-ndjson", "image/svg+xml"])
                r = post(c, "/v1/impact-maps", body, accept)
                r.read()
                record("impact-map", r.status, r.headers)
            else:
                bad = rng.choice(['{"omega": ', '{"model": {"omega": "fast"}}', "[]",
                                  '{"points": -1}', '{"unknown_field": 1}', "\x00\xff"])
                r = post(c, rng.choice(["/v1/simulations", "/v1/sweeps", "/v1/impact-maps"]), bad)
                r.read()
                record("malformed", r.status, r.headers)
                if r.status not in (400, 415, 422):
                    with lock:
                        failures.append(f"malformed body answered {r.status}")
        except Exception as e:  # a dropped connection or a timeout is a failure
            with lock:
                failures.append(f"client error: {e!r}")
        finally:
            c.close()


health_worst = [0.0]


def monitor():
    while time.monotonic() < stop_at:
        t0 = time.monotonic()
        try:
            c = conn(timeout=5)
            c.request("GET", "/healthz")
            r = c.getresponse()
            r.read()
            c.close()
            ok = r.status == 200
        except Exception as e:
            ok = False
            with lock:
                failures.append(f"/healthz: {e!r}")
        dt = time.monotonic() - t0
        health_worst[0] = max(health_worst[0], dt)
        if not ok or dt > HEALTH_BOUND_S:
            with lock:
                failures.append(f"/healthz took {dt:.3f} s (ok={ok})")
        time.sleep(0.1)


def peak_rss_kb():
    with open(f"/proc/{PID}/status") as f:
        for line in f:
            if line.startswith("VmHWM:"):
                return int(line.split()[1])
    return 0


before = reference()
stop_at = time.monotonic() + DURATION
threads = [threading.Thread(target=client, args=(20240601 + i,)) for i in range(CLIENTS)]
threads.append(threading.Thread(target=monitor))
for t in threads:
    t.start()
for t in threads:
    t.join()
after = reference()
rss = peak_rss_kb()

print(f"requests by kind and status: {dict(sorted(counts.items()))}")
print(f"/healthz worst latency: {health_worst[0] * 1e3:.1f} ms; peak RSS: {rss / 1024:.0f} MiB")
if before != after:
    failures.append("the reference request's result changed under load")
if rss > RSS_BOUND_KB:
    failures.append(f"peak RSS {rss} kB over {RSS_BOUND_KB} kB")
if sum(n for (k, s), n in counts.items() if s == 200) == 0:
    failures.append("no request succeeded")
if failures:
    print("load test FAILED:")
    for f in failures[:30]:
        print("  -", f)
    sys.exit(1)
print("load test passed")
