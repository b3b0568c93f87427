#!/usr/bin/env python3
"""Scripted batch: the paper's experiment under several seeds (grasp points, noise, folds and
bootstrap all follow the seed), run as server jobs, then DCH's AUC per experiment and seed
beside the best baseline, and the spread over seeds.

    python3 seed_study.py --data-dir /srv/graspd --seeds 1 2 3 --rows dch spin fpfh shot

Jobs are submitted with a client key, so re-running the script after an interruption picks up
the same jobs (and a finished job's stored results) instead of starting them again.
"""

import argparse
import os
import statistics

from graspd import Client


def report_page(data_dir, report_dir):
    """The report's page as a path to open: in the data directory when the script was given it,
    else where it lies inside the server's data directory."""
    if data_dir:
        return os.path.join(os.path.abspath(data_dir), report_dir, "report.html")
    return f"{report_dir}/report.html in the server's data directory"


def main():
    parser = argparse.ArgumentParser(description=" ".join(__doc__.split("\n\n")[0].split()))
    parser.add_argument("--connect", help="HOST:PORT or unix:PATH")
    parser.add_argument("--data-dir", help="the server's data directory (reads server.json)")
    parser.add_argument("--seeds", type=int, nargs="+", default=[1, 2],
                        help="the experiment's seeds, one job each (default 1 2)")
    parser.add_argument("--rows", nargs="+", default=["dch", "shot", "spin", "fpfh"],
                        help="feature rows (default dch shot spin fpfh)")
    parser.add_argument("--scaled", action="store_true", help="the scaled configuration")
    parser.add_argument("--bootstrap", type=int, default=2000,
                        help="resamples of each AUC's interval (default 2000)")
    args = parser.parse_args()

    with Client(args.connect, data_dir=args.data_dir, timeout=600) as c:
        jobs = {seed: c.start_experiment(seed=seed, rows=args.rows, scaled=args.scaled,
                                         bootstrap=args.bootstrap,
                                         report=f"seed-study-{'scaled' if args.scaled else 'paper'}-{seed}",
                                         client_key=f"seed-study-{args.scaled}-{args.rows}-{seed}")
                for seed in args.seeds}
        aucs = {}  # (experiment, row) -> [auc per seed]
        print(f"{'seed':>5} {'experiment':>10} " + " ".join(f"{r:>9}" for r in args.rows))
        for seed, job in jobs.items():
            status = c.wait(job)
            if status["state"] != "succeeded":
                print(f"{seed:>5} {job} {status['state']}: {status.get('error', '')}")
                continue
            outcome = c.experiment_results(job)
            for e in outcome["results"]["experiments"]:
                row_aucs = [e["descriptors"][r]["auc"] for r in args.rows]
                for r, auc in zip(args.rows, row_aucs):
                    aucs.setdefault((e["name"], r), []).append(auc)
                print(f"{seed:>5} {e['name']:>10} " + " ".join(f"{a:9.3f}" for a in row_aucs))
            print(f"      report: {report_page(args.data_dir, outcome['report_dir'])}")
        if len(args.seeds) > 1:
            print("\nmean ± sd over seeds")
            for name in sorted({k[0] for k in aucs}):
                cells = []
                for r in args.rows:
                    v = aucs.get((name, r), [])
                    sd = statistics.stdev(v) if len(v) > 1 else 0.0
                    cells.append(f"{statistics.mean(v):.3f}±{sd:.3f}" if v else "-")
                print(f"{name:>16} " + " ".join(f"{x:>12}" for x in cells))


if __name__ == "__main__":
    main()
