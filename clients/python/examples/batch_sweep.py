#!/usr/bin/env python3
"""Batch experiment: the same grasp sweep under several seeds (grasp-point samples), run as
server jobs, then a table of outcomes per seed and a CSV of every attempt.

    python3 batch_sweep.py --data-dir /srv/graspd --object can --seeds 1 2 3 --out attempts.csv

Jobs are submitted with a client key, so re-running the script after an interruption does not
start them twice: it picks up the same jobs and their stored results.
"""

import argparse
import csv

from graspd import Client


def main():
    parser = argparse.ArgumentParser(description=" ".join(__doc__.split("\n\n")[0].split()))
    parser.add_argument("--connect", help="HOST:PORT or unix:PATH")
    parser.add_argument("--data-dir", help="the server's data directory (reads server.json)")
    parser.add_argument("--object", default="can", help="stock object or data-directory model")
    parser.add_argument("--seeds", type=int, nargs="+", default=[1, 2],
                        help="the sweep's seeds, one job each (default 1 2)")
    parser.add_argument("--points", type=int, default=4, help="grasp points per pose")
    parser.add_argument("--out", default="attempts.csv",
                        help="the CSV of every attempt (default attempts.csv)")
    args = parser.parse_args()

    with Client(args.connect, data_dir=args.data_dir) as c:
        obj = c.submit_object(type="model", source=args.object)
        poses = [[0, 0, 0], [1.5707963, 0, 0]]
        jobs = {}
        for seed in args.seeds:
            jobs[seed] = c.start_sweep(
                objects=[{"object": obj["id"], "poses": poses, "points_per_pose": args.points}],
                seed=seed, name=f"{args.object}-seed{seed}",
                client_key=f"batch-{args.object}-{args.points}-{seed}")
        print(f"{'seed':>5} {'job':>8} {'success':>8} {'failed':>7} {'unfeasible':>11}")
        with open(args.out, "w", newline="", encoding="utf-8") as f:
            writer = csv.writer(f)
            writer.writerow(["seed", "attempt", "pose_index", "roll_deg", "outcome", "reason"])
            for seed, job in jobs.items():
                status = c.wait(job)
                o = status["outcomes"]
                print(f"{seed:>5} {job:>8} {o['success']:>8} {o['failed']:>7} {o['unfeasible']:>11}")
                for r in c.results(job):
                    writer.writerow([seed, r["attempt"], r["pose_index"], r["roll_deg"], r["outcome"], r["reason"]])
        print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
