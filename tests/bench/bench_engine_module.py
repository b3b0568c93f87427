#!/usr/bin/env python3
"""bench_engine_module.py — graspd_engine (in process) against the server path for the same
descriptors: the cloud sent to a live graspd (object.submit with base64 points) and
descriptor.compute's base64 matrix read back, over its Unix socket. Both sides compute DCH
(schulz2017-grasp) at every STRIDE-th point of the Kinect scene bench_descriptors uses, at
four roll angles, on every core. Runs alternate (module, server, module, …) so that a noisy
machine affects both alike; the medians and their ratio are printed, and the two matrices are
checked to be bit-identical. Real work, no assertions on time.

--client DIR imports the Python client from DIR (a copy of an older version, say) instead of
the source tree's. --without-huge-pages also times a second server started with GLIBC_TUNABLES=
glibc.malloc.hugetlb=0 (graspd serve otherwise restarts itself with the tunable on), in turn
with the first: what transparent huge pages buy the server path.

    PYTHONPATH=build/core/python python3 tests/bench/bench_engine_module.py --repeats 5
"""

import argparse
import os
import statistics
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.join(HERE, "../..")
sys.path.insert(0, os.path.join(SOURCE, "build/core/python"))
# --client DIR: import the Python client from DIR instead (an older copy, to compare).
CLIENT = sys.argv[sys.argv.index("--client") + 1] if "--client" in sys.argv else \
    os.path.join(SOURCE, "clients/python")
sys.path.insert(0, os.path.join(SOURCE, "clients/python/tests"))
sys.path.insert(0, CLIENT)
import numpy as np  # noqa: E402
import graspd_engine as engine  # noqa: E402
from graspd import Client  # noqa: E402
from live_server import LiveServer  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--cloud", default=os.path.join(SOURCE, "data/clouds/milk_cartoon_all_small_clorox.pcd"))
    parser.add_argument("--stride", type=int, default=10, help="describe every STRIDE-th point")
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--client", help="import the Python client (graspd) from this folder")
    parser.add_argument("--without-huge-pages", action="store_true",
                        help="also time a server whose malloc does not use huge pages")
    args = parser.parse_args()

    points, _ = engine.read_cloud(args.cloud)
    normals = engine.estimate_normals(points)
    indices = list(range(0, len(points), args.stride))
    angles = [0, 45, 90, 135]
    print("%s: %d points, %d queries (every %d-th point × %d angles), DCH schulz2017-grasp"
          % (os.path.basename(args.cloud), len(points), len(indices) * len(angles), args.stride,
             len(angles)))
    servers = [LiveServer()]
    if args.without_huge_pages:
        servers.append(LiveServer(env={"GLIBC_TUNABLES": "glibc.malloc.hugetlb=0"}))
    module_s, server_s, submit_s, plain_s = [], [], [], []

    def server_path(client):
        start = time.perf_counter()
        object_id = client.submit_cloud(points, normals)["id"]
        submitted = time.perf_counter()
        matrix, _ = client.descriptors(object_id, points=indices, angles_deg=angles)
        took = time.perf_counter() - start
        client.call("object.delete", object=object_id)
        return matrix, took, submitted - start

    try:
        clients = [Client(data_dir=s.dir, timeout=600.0) for s in servers]
        for repeat in range(args.repeats):
            start = time.perf_counter()
            ours, _ = engine.descriptors(points, normals, indices=indices, angles_deg=angles)
            module_s.append(time.perf_counter() - start)
            # With two servers, which goes first alternates from one repeat to the next.
            order = range(len(clients))
            for which in (order if repeat % 2 == 0 else reversed(order)):
                matrix, took, submit = server_path(clients[which])
                if which == 0:
                    theirs = matrix
                    server_s.append(took)
                    submit_s.append(submit)
                else:
                    plain = matrix
                    plain_s.append(took)
            if len(clients) > 1 and plain.tobytes() != theirs.tobytes():
                print("the two servers' matrices differ")
                return 1
        for client in clients:
            client.close()
    finally:
        for s in servers:
            s.stop()
    same = ours.tobytes() == np.ascontiguousarray(theirs, dtype="<f4").tobytes()
    m, s, u = (statistics.median(v) for v in (module_s, server_s, submit_s))
    print("in process (graspd_engine)   median %.3f s  (runs: %s)" % (m, " ".join("%.3f" % v for v in module_s)))
    print("server path (submit+compute) median %.3f s  (runs: %s), of it object.submit %.3f s"
          % (s, " ".join("%.3f" % v for v in server_s), u))
    print("ratio server/in-process %.2f×; matrices bit-identical: %s" % (s / m, "yes" if same else "NO"))
    if plain_s:
        p = statistics.median(plain_s)
        print("server without huge pages    median %.3f s  (runs: %s): %.2f× the time with them"
              % (p, " ".join("%.3f" % v for v in plain_s), p / s))
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
