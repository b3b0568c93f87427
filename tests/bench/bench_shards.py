#!/usr/bin/env python3
"""bench_shards.py — what a sharded run costs, measured here, and the README's scale table.

Measures on this machine, for the paper's and the scaled data set (seed 1):
  - planning and attempt time of one shard of 8 with 2 threads (a 2-CPU Slurm task):
    every shard plans the whole sweep, then runs its eighth of the attempts;
  - the merge of the paper set's 4 shards, per record (it reads, checks and writes each once);
  - with --learning, the learning stage on the whole run's records as 8 grid shards of 2
    threads (`graspd experiment --records R --grid-shard i/8`) and their combination
    (`--grid-results`), each timed; a grid shard of 100000 gives the fixed cost every grid
    shard pays (planning again and the features). The scaled set's takes about 10 minutes.
Then prints, for 2, 64 and 1024 cores in 2-CPU shards (no more shards than attempts or
trainings), the wall time and core-hours of the data stage, the merge and the learning stage,
for the paper set, the scaled set and a 100k-attempt set. The learning stage's wall time is the
fixed cost, the trainings split evenly over the grid shards, and the combination. The 100k set
is modelled as the scaled set's objects and poses repeated (so planning grows with it: every
shard plans every pose); its learning costs are an extrapolation (the fixed cost linear, the
trainings and the combination's final models n^2 in the training set, libsvm's usual growth),
not a measurement, and are marked so. Slurm's own scheduling delay (seconds per job) is not included.

    python3 tests/bench/bench_shards.py --build build [--learning]
"""
import argparse
import math
import os
import re
import subprocess
import tempfile
import time

SUMMARY = re.compile(r"(\d+) attempts in ([\d.]+) s \(planning ([\d.]+) s, attempts ([\d.]+) s")
STAGES = re.compile(r"data ([\d.]+) s, learning ([\d.]+) s")


def graspd(binary, args):
    done = subprocess.run([binary] + args, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                          text=True)
    if done.returncode != 0:
        raise SystemExit(f"graspd {' '.join(args)} failed:\n{done.stderr}")
    return done.stderr


def shard_costs(binary, data_set, cache, work):
    """(planning s, seconds per attempt, attempts) of shard 0/8 on 2 threads."""
    err = graspd(binary, ["sweep", f"--{data_set}", "--threads", "2", "--cache-dir", cache,
                          "--shard", "0/8", "--out", os.path.join(work, f"{data_set}-0.jsonl")])
    ran, _, planning, attempts_s = SUMMARY.search(err).groups()
    total = int(re.search(r"shard 0/8: \d+ of (\d+) attempts", err).group(1))
    return float(planning), float(attempts_s) / int(ran), total


def timed(binary, args):
    start = time.perf_counter()
    err = graspd(binary, args)
    return time.perf_counter() - start, err


def learning_costs(binary, data_set, cache, work, records):
    """(fixed s, trainings s in all, combine s, slowest shard / mean shard, trainings) of the
    learning stage as 8 grid shards of 2 threads."""
    base = ["experiment", f"--{data_set}", "--cache-dir", cache, "--threads", "2",
            "--records", records]
    fixed, err = timed(binary, base + ["--grid-shard", "0/100000", "--out-grid",
                                       os.path.join(work, f"{data_set}-fixed.grid.json")])
    count = int(re.search(r"grid shard 0/100000: \d+ of (\d+) trainings", err).group(1))
    folder = os.path.join(work, f"{data_set}-grid")
    os.makedirs(folder)
    walls = [timed(binary, base + ["--grid-shard", f"{i}/8", "--out-grid",
                                   os.path.join(folder, f"{i}.grid.json")])[0] for i in range(8)]
    combine, _ = timed(binary, base + ["--grid-results", folder])
    trainings = [max(0.0, w - fixed) for w in walls]
    spread = max(trainings) / (sum(trainings) / len(trainings)) if sum(trainings) > 0 else 1.0
    return fixed, sum(trainings), combine, spread, count


def hours(seconds):
    return seconds / 3600.0


def duration(seconds):
    if seconds < 10:
        return f"{seconds:.1f} s"
    if seconds < 120:
        return f"{seconds:.0f} s"
    if seconds < 7200:
        return f"{seconds / 60:.0f} min"
    if seconds < 2 * 86400:
        return f"{seconds / 3600:.1f} h"
    return f"{seconds / 86400:.0f} d"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build", default="build")
    parser.add_argument("--learning", action="store_true", help="also time the learning stages")
    options = parser.parse_args()
    binary = os.path.join(options.build, "server", "graspd")
    work = tempfile.mkdtemp(prefix="graspd_bench_shards_")
    cache = os.path.join(work, "hulls")
    graspd(binary, ["sweep", "--paper", "--cache-dir", cache, "--out", os.path.join(work, "warm")])

    costs = {s: shard_costs(binary, s, cache, work) for s in ("paper", "scaled")}
    for data_set, (planning, per_attempt, total) in costs.items():
        print(f"{data_set}: {total} attempts; a 2-thread shard plans in {planning:.1f} s and runs "
              f"an attempt in {per_attempt * 1000:.1f} ms")

    shards = []
    for i in range(4):
        out = os.path.join(work, f"merge-{i}.jsonl")
        graspd(binary, ["sweep", "--paper", "--cache-dir", cache, "--shard", f"{i}/4", "--out", out])
        shards.append(out)
    start = time.perf_counter()
    graspd(binary, ["merge"] + shards + ["--out", os.path.join(work, "merged.jsonl")])
    merge_per_record = (time.perf_counter() - start) / costs["paper"][2]
    print(f"merge: {merge_per_record * 1e6:.0f} µs per record (4 shards of the paper set)")

    learning = {}
    if options.learning:
        for data_set in ("paper", "scaled"):
            records = os.path.join(work, f"{data_set}-whole.jsonl")
            graspd(binary, ["sweep", f"--{data_set}", "--cache-dir", cache, "--out", records])
            learning[data_set] = learning_costs(binary, data_set, cache, work, records)
            fixed, trainings, combine, spread, count = learning[data_set]
            print(f"{data_set}: learning stage as 8 grid shards: fixed {fixed:.1f} s per shard, "
                  f"{count} trainings, {trainings:.0f} s in all (slowest shard {spread:.2f} x "
                  f"the mean), combination {combine:.1f} s")

    scale = 100000 / costs["scaled"][2]
    extrapolated = None
    if "scaled" in learning:
        fixed, trainings, combine, spread, count = learning["scaled"]
        # The combination is the fixed cost again plus the final models (n^2).
        extrapolated = (fixed * scale, trainings * scale ** 2,
                        fixed * scale + max(0.0, combine - fixed) * scale ** 2, spread, count)
    sets = [("paper", *costs["paper"], learning.get("paper"), False),
            ("scaled", *costs["scaled"], learning.get("scaled"), False),
            ("100k", costs["scaled"][0] * scale, costs["scaled"][1], 100000, extrapolated, True)]
    print("\n| set | attempts | cores | shards | data stage wall | data core-hours | merge | "
          "learning wall | learning core-hours | planning share of the data stage |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for name, planning, per_attempt, total, learn, modelled in sets:
        for cores in (2, 64, 1024):
            count = min(max(1, cores // 2), total)  # no shard without attempts
            wall = planning + math.ceil(total / count) * per_attempt
            core_hours = hours(wall * 2 * count)
            learn_wall = learn_hours = "—"
            if learn is not None:
                fixed, trainings, combine, _, trainings_count = learn
                grid = min(max(1, cores // 2), trainings_count)
                seconds = fixed + trainings / grid + combine
                mark = " (extrapolated)" if modelled else ""
                learn_wall = duration(seconds) + mark
                learn_hours = f"{hours(2 * (grid * fixed + trainings + combine)):.3g}{mark}"
            print(f"| {name} | {total} | {cores} | {count} | {duration(wall)} | {core_hours:.3g} | "
                  f"{duration(total * merge_per_record)} | {learn_wall} | {learn_hours} | "
                  f"{100 * planning / wall:.0f}% |")


if __name__ == "__main__":
    main()
