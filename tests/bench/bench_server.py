#!/usr/bin/env python3
"""bench_server — graspd's server against Redis on the same machine, in the same run.

1. Small-request throughput: graspd-load (server.info) and redis-benchmark (PING_INLINE,
   PING_MBULK) at the same concurrency, alternating, --rounds times each; medians compared.
2. job.status latency while a grasp sweep keeps every worker busy: graspd-load with job.status
   only, at 1 and at --connections connections; the sweep's attempt rate is measured over the
   same window, next to its rate with no load, to show the sweep really saturated the cores.
3. DCH of a whole Kinect frame (241,407 points) through the server into a Python array, next to
   `graspd describe` writing the same descriptors to .npy (for information; no bar).

The bars of issue 4: status p99 under 10 ms during the sweep, and server.info throughput at least
half of redis-benchmark's PING at the same concurrency. Exit code 1 when a bar is missed.

    python3 tests/bench/bench_server.py --build build [--connections 32] [--seconds 5] [--rounds 3]
"""

import argparse
import json
import os
import re
import shutil
import socket
import statistics
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "../../clients/python"))
from graspd import Client  # noqa: E402


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def start_graspd(binary, data_dir, extra):
    log = open(os.path.join(data_dir, "server.log"), "w")
    proc = subprocess.Popen([binary, "serve", "--data-dir", data_dir, "--port", "0", "--log-level", "warn", *extra],
                            stdout=log, stderr=subprocess.STDOUT)
    for _ in range(6000):
        try:
            with open(os.path.join(data_dir, "server.json"), encoding="utf-8") as f:
                info = json.load(f)
            if info["pid"] == proc.pid:
                return proc, info["tcp"]
        except (OSError, ValueError):
            pass
        time.sleep(0.01)
    raise RuntimeError("graspd did not start")


def run_load(load, endpoint, connections, seconds, mix, job=None, extra=()):
    cmd = [load, "--connect", endpoint, "-c", str(connections), "-d", str(seconds), "--mix", mix, "--json", *extra]
    if job:
        cmd += ["--job", job]
    out = subprocess.run(cmd, capture_output=True, text=True, check=False)
    if out.returncode != 0:
        raise RuntimeError(f"graspd-load failed: {out.stdout} {out.stderr}")
    return json.loads(out.stdout)


def run_redis_benchmark(port, connections, requests):
    out = subprocess.run(["redis-benchmark", "-p", str(port), "-t", "ping", "-c", str(connections),
                          "-n", str(requests), "-q"], capture_output=True, text=True, check=True).stdout
    rates = {}
    for name, rate in re.findall(r"(PING_\w+): ([0-9.]+) requests per second", out.replace("\r", "\n")):
        rates[name] = float(rate)
    return rates


def sweep_rate(client, job, seconds):
    before = client.job_status(job)["done"]
    time.sleep(seconds)
    return (client.job_status(job)["done"] - before) / seconds


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build", default="build")
    parser.add_argument("--connections", type=int, default=32)
    parser.add_argument("--seconds", type=float, default=5.0)
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--server-arg", action="append", default=[], help="extra graspd serve flag (repeatable)")
    args = parser.parse_args()
    graspd = os.path.join(args.build, "server/graspd")
    load = os.path.join(args.build, "clients/graspd-load")
    for tool in ("redis-server", "redis-benchmark"):
        if not shutil.which(tool):
            sys.exit(f"bench_server: {tool} is missing (setup.sh installs redis-server and redis-tools)")

    data_dir = tempfile.mkdtemp(prefix="graspd-bench-")
    redis_port = free_port()
    redis = subprocess.Popen(["redis-server", "--port", str(redis_port), "--save", "", "--appendonly", "no"],
                             stdout=subprocess.DEVNULL)
    server, endpoint = start_graspd(graspd, data_dir, args.server_arg)
    try:
        time.sleep(0.5)
        c = args.connections
        graspd_rates, redis_inline, redis_mbulk = [], [], []
        for _ in range(args.rounds):
            r = run_redis_benchmark(redis_port, c, 200000)
            redis_inline.append(r["PING_INLINE"])
            redis_mbulk.append(r["PING_MBULK"])
            graspd_rates.append(run_load(load, endpoint, c, args.seconds, "server.info")["per_second"])
        g, ri, rm = (statistics.median(x) for x in (graspd_rates, redis_inline, redis_mbulk))
        print(f"small requests, {c} connections, {args.rounds} alternating rounds (medians):")
        print(f"  graspd server.info   {g:10.0f} requests/s   rounds: {', '.join(f'{x:.0f}' for x in graspd_rates)}")
        print(f"  redis PING_INLINE    {ri:10.0f} requests/s   rounds: {', '.join(f'{x:.0f}' for x in redis_inline)}")
        print(f"  redis PING_MBULK     {rm:10.0f} requests/s   rounds: {', '.join(f'{x:.0f}' for x in redis_mbulk)}")
        ratio = g / max(ri, rm)
        print(f"  graspd / best redis PING = {ratio:.2f} (bar: ≥ 0.50)")

        # A sweep big enough to outlast the measurements: 12 poses (upright and lying, six yaws
        # each) × 400 points × 4 rolls, 19,200 attempts (at ~860 attempts/s on 2 cores, 3,200
        # were done before the last measurement began).
        with Client(endpoint) as client:
            can = client.submit_object(type="model", source="can")
            poses = [[roll, 0, yaw * 0.5] for roll in (0, 1.5707963) for yaw in range(6)]
            job = client.start_sweep(objects=[{"object": can["id"], "poses": poses,
                                               "points_per_pose": 400}])
            while client.job_status(job)["total"] is None:  # planning
                time.sleep(0.05)
            time.sleep(0.5)
            idle_rate = sweep_rate(client, job, 2.0)
            print(f"\njob.status during a sweep ({client.info()['workers']} workers busy; "
                  f"sweep alone: {idle_rate:.0f} attempts/s):")
            p99s = {}
            for conns in (1, c):
                before = client.job_status(job)["done"]
                t0 = time.monotonic()
                s = run_load(load, endpoint, conns, args.seconds, "job.status", job)
                rate = (client.job_status(job)["done"] - before) / (time.monotonic() - t0)
                m = s["methods"]["job.status"]
                p99s[conns] = m["p99_ms"]
                print(f"  {conns:3d} connections: {s['per_second']:8.0f} status/s  p50 {m['p50_ms']:.3f} ms  "
                      f"p95 {m['p95_ms']:.3f} ms  p99 {m['p99_ms']:.3f} ms  max {m['max_ms']:.3f} ms; "
                      f"sweep meanwhile {rate:.0f} attempts/s")
            # A small descriptor request (8 points) needs a worker: it waits for one attempt at most.
            patch = client.capture(can["id"], width=160, height=120)["object"]
            s = run_load(load, endpoint, 1, args.seconds, "descriptor.compute", None, ["--cloud", patch])
            m = s["methods"]["descriptor.compute"]
            print(f"    1 connection, descriptor.compute at 8 points: {s['per_second']:6.0f}/s  p50 {m['p50_ms']:.2f} ms  "
                  f"p95 {m['p95_ms']:.2f} ms  p99 {m['p99_ms']:.2f} ms  max {m['max_ms']:.2f} ms")
            state = client.job_status(job)["state"]
            if state != "running":
                print(f"  warning: the sweep was {state} by the end: the latency was not measured under load")
            client.cancel(job)
        worst = max(p99s.values())
        print(f"  worst p99 = {worst:.3f} ms (bar: < 10 ms)")

        # 3. A whole Kinect frame's DCH through the server, against `graspd describe`.
        cloud_file = os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                  "../../data/clouds/milk_cartoon_all_small_clorox.pcd")
        shutil.copy(cloud_file, data_dir)
        out_npy = os.path.join(data_dir, "dch.npy")
        with Client(endpoint) as client:
            cloud = client.submit_object(type="cloud", path=os.path.basename(cloud_file))
            served, to_file, offline = [], [], []
            for _ in range(args.rounds):
                t0 = time.monotonic()
                client.call("descriptor.compute", object=cloud["id"], all_points=True, radius_m=0.01,
                            output="served.npy")
                with open(os.path.join(data_dir, "served.npy"), "rb") as f:
                    f.read()
                to_file.append(time.monotonic() - t0)
                t0 = time.monotonic()
                matrix, result = client.descriptors(cloud["id"], points="all", radius_m=0.01)
                served.append(time.monotonic() - t0)
                t0 = time.monotonic()
                subprocess.run([graspd, "describe", cloud_file, "--radius", "0.01", "--format", "npy",
                                "--out", out_npy], check=True, capture_output=True)
                offline.append(time.monotonic() - t0)
        n = cloud["points"]
        print(f"\nDCH of all {n} points of the Kinect frame (r = 0.01 m), medians of {args.rounds}:")
        print(f"  descriptor.compute through the server (to a {len(matrix)} × {result['dim']} array in Python): "
              f"{statistics.median(served):.2f} s = {n / statistics.median(served):.0f} descriptors/s")
        print(f"  descriptor.compute with output=served.npy (the file read back): "
              f"{statistics.median(to_file):.2f} s = {n / statistics.median(to_file):.0f} descriptors/s")
        print(f"  graspd describe --format npy (whole process, normals included): "
              f"{statistics.median(offline):.2f} s = {n / statistics.median(offline):.0f} descriptors/s")
        ok = ratio >= 0.5 and worst < 10.0 and state == "running"
        print("\nbars met" if ok else "\nbars NOT met")
        return 0 if ok else 1
    finally:
        server.terminate()
        server.wait(30)
        redis.terminate()
        redis.wait(10)
        shutil.rmtree(data_dir, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
