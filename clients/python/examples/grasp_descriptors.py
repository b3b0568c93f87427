#!/usr/bin/env python3
"""Descriptors at grasp points: sweep an object, capture its cloud, and compute DCH at the
cloud point nearest each attempted grasp point, at the attempt's roll angle — the (descriptor,
label) pairs a grasp classifier learns from (unfeasible attempts left out, as in the paper).
Writes them as .npy (with NumPy) or CSV.

    pip install clients/python   # once
    python3 grasp_descriptors.py --data-dir /srv/graspd --object can --out can_dch
"""

import argparse
import csv

from graspd import Client

try:
    import numpy as np
except ImportError:
    np = None


def main():
    parser = argparse.ArgumentParser(description=" ".join(__doc__.split("\n\n")[0].split()))
    parser.add_argument("--connect", help="HOST:PORT or unix:PATH")
    parser.add_argument("--data-dir", help="the server's data directory (reads server.json)")
    parser.add_argument("--object", default="can", help="stock object or data-directory model")
    parser.add_argument("--points", type=int, default=3, help="grasp points per pose (default 3)")
    parser.add_argument("--out", default="grasp_dch",
                        help="output prefix: PREFIX_X.npy and PREFIX_y.npy with NumPy, else "
                             "PREFIX.csv (default grasp_dch)")
    args = parser.parse_args()

    with Client(args.connect, data_dir=args.data_dir) as c:
        obj = c.submit_object(type="model", source=args.object)
        job = c.start_sweep(objects=[{"object": obj["id"], "points_per_pose": args.points}])
        c.wait(job)
        # As in the paper, an attempt the gripper could not be placed for says nothing about the
        # grasp: unfeasible attempts are left out, successes are 1 and failures 0.
        records = [r for r in c.results(job) if r["outcome"] != "unfeasible"]
        # The sweep's support top is the Gazebo table's (z = 1.015 m); capture the object
        # upright on that table, as the sweep's single default pose has it.
        cloud = c.capture(obj["id"])
        features = []
        for r in records:
            matrix, _ = c.descriptors(cloud["object"], coordinates=[r["point"]], angles_deg=[r["roll_deg"]])
            features.append(list(matrix[0]))
        labels = [1 if r["outcome"] == "success" else 0 for r in records]
        if not records:
            raise SystemExit("every attempt was unfeasible: nothing to label")
        if np is not None:
            np.save(args.out + "_X.npy", np.array(features, dtype="f4"))
            np.save(args.out + "_y.npy", np.array(labels, dtype="i4"))
            print(f"wrote {args.out}_X.npy ({len(features)} × {len(features[0])}) and {args.out}_y.npy")
        else:
            with open(args.out + ".csv", "w", newline="", encoding="utf-8") as f:
                writer = csv.writer(f)
                for x, y in zip(features, labels):
                    writer.writerow([y] + x)
            print(f"wrote {args.out}.csv ({len(features)} rows of label + {len(features[0])} values)")


if __name__ == "__main__":
    main()
