"""Load on the HTTP service: concurrent clients on loopback for a fixed time, then a report.

Starts ``frameplan serve`` on a free loopback port in a child process, waits for
``/v1/health``, then runs CLIENTS concurrent clients for SECONDS. Each client sends
single-clause commands to ``/v1/plan`` (or ``/v1/parse``), one after another, waiting
``--pause`` seconds between requests (default 0.5 s: a robot asks a few times a second,
not in a tight loop). It stops by itself at the deadline, or after --max-requests, then
stops the server and prints errors, latency percentiles and throughput.

Run:  .venv/bin/python bench/load.py [--clients 50] [--seconds 60] [--route plan]
"""

from __future__ import annotations

import argparse
import asyncio
import os
import signal
import socket
import statistics
import subprocess
import sys
import time
from pathlib import Path

import httpx

COMMANDS = [
    "bring me the coke", "take the beer", "go to the kitchen", "open the fridge",
    "close the fridge", "find the cup", "pick up the apple", "put the cup on the table",
    "go to the living room", "bring the book to me", "take the cup from the table",
    "find alex", "open the door", "go to the bedroom", "put the apple in the fridge",
]


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def start_server(port: int) -> subprocess.Popen:
    exe = Path(sys.executable).with_name("frameplan")
    return subprocess.Popen([str(exe), "serve", "--port", str(port)],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                            start_new_session=True)


async def wait_ready(base: str, proc: subprocess.Popen, limit: float = 120.0) -> float:
    started = time.perf_counter()
    async with httpx.AsyncClient() as client:
        while time.perf_counter() - started < limit:
            if proc.poll() is not None:
                raise SystemExit("server exited: " + proc.stderr.read().decode()[-2000:])
            try:
                if (await client.get(base + "/v1/health", timeout=2)).status_code == 200:
                    return time.perf_counter() - started
            except httpx.HTTPError:
                pass
            await asyncio.sleep(0.2)
    raise SystemExit(f"server not ready after {limit:g} s")


async def client_loop(n: int, base: str, route: str, deadline: float, pause: float,
                      budget: list[int], latencies: list[float], errors: list[str]) -> None:
    async with httpx.AsyncClient(timeout=30) as client:
        i = n
        while time.perf_counter() < deadline and budget[0] > 0:
            budget[0] -= 1
            text = COMMANDS[i % len(COMMANDS)]
            i += 1
            t = time.perf_counter()
            try:
                r = await client.post(f"{base}/v1/{route}", json={"id": i, "text": text})
                latencies.append(time.perf_counter() - t)
                if r.status_code != 200:
                    errors.append(f"{r.status_code} {r.text[:200]}")
            except httpx.HTTPError as exc:
                errors.append(f"{type(exc).__name__}: {exc}")
            await asyncio.sleep(pause)


def pct(values: list[float], q: float) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, int(q * len(ordered)))] * 1000


async def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--clients", type=int, default=50)
    ap.add_argument("--seconds", type=float, default=60.0)
    ap.add_argument("--pause", type=float, default=0.5, help="seconds between a client's requests")
    ap.add_argument("--route", choices=("plan", "parse"), default="plan")
    ap.add_argument("--max-requests", type=int, default=200_000)
    args = ap.parse_args()
    port = free_port()
    base = f"http://127.0.0.1:{port}"
    proc = start_server(port)
    try:
        ready = await wait_ready(base, proc)
        print(f"server ready in {ready:.1f} s on {base}")
        latencies: list[float] = []
        errors: list[str] = []
        budget = [args.max_requests]
        started = time.perf_counter()
        deadline = started + args.seconds
        await asyncio.gather(*(client_loop(n, base, args.route, deadline, args.pause, budget,
                                           latencies, errors) for n in range(args.clients)))
        elapsed = time.perf_counter() - started
    finally:
        os.killpg(proc.pid, signal.SIGTERM)
        proc.wait(timeout=30)
    print(f"{args.clients} clients x {elapsed:.0f} s on /v1/{args.route}: "
          f"{len(latencies)} requests, {len(errors)} errors, "
          f"{len(latencies) / elapsed:.1f} requests/s")
    if latencies:
        print(f"latency p50 {pct(latencies, 0.5):.1f} ms  p95 {pct(latencies, 0.95):.1f} ms  "
              f"p99 {pct(latencies, 0.99):.1f} ms  max {max(latencies) * 1000:.1f} ms  "
              f"mean {statistics.mean(latencies) * 1000:.1f} ms")
    for e in errors[:5]:
        print("  error:", e)


if __name__ == "__main__":
    asyncio.run(main())
