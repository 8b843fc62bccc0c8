#!/usr/bin/env python3
"""The catalog's plan per study: runs, estimated cost and, from a store, estimated CPU-seconds.

usage: tools/plan-by-study.py PLAN.json [--store DIR --cpu SECONDS]

PLAN.json is what `gspm verify --plan --json` prints. A run that serves several studies counts
once in each study's run count and has its cost split equally between them. With `--store`
(the folder of `gspm verify --store DIR`) and `--cpu` (the user + system seconds that verify
took, e.g. from `/usr/bin/time`), that total is split between the studies in proportion to the
`outcome.wall_seconds` of each run's record, a shared run again split equally: an estimate that
spreads the time outside the runs (reports, loading) in the same proportion.

Every run key must be a SHA-256 in hex, so a crafted plan cannot name a file outside the store;
every read is bounded. Prints a markdown table. Exit code: 0 done, 2 on bad input.
"""

import collections
import json
import os
import re
import sys

MAX_PLAN_BYTES = 256 << 20
MAX_RECORD_BYTES = 64 << 20
# a run's key as the plan names it: its SHA-256, so it names a file in the store and nothing else
KEY = re.compile(r"[0-9a-f]{64}")


def fail(message):
    print(f"plan-by-study: {message}", file=sys.stderr)
    sys.exit(2)


def read_json(path, limit):
    try:
        with open(path, "rb") as f:
            data = f.read(limit + 1)
    except OSError as e:
        fail(f"cannot read {path}: {e.strerror}")
    if len(data) > limit:
        fail(f"{path} is larger than {limit} bytes")
    try:
        return json.loads(data)
    except ValueError as e:
        fail(f"{path} is not JSON: {e}")


def plan_runs(path):
    """(key, cost, studies) of every unique run of the plan."""
    plan = read_json(path, MAX_PLAN_BYTES)
    try:
        runs = [(r["key"], float(r["cost"]), list(r["studies"])) for r in plan["runs"]]
    except (KeyError, TypeError, ValueError):
        fail(f"{path} is not the output of `gspm verify --plan --json`")
    for key, _, _ in runs:
        if not isinstance(key, str) or not KEY.fullmatch(key):
            fail(f"{path}: run key {key!r} is not a SHA-256 in hex")
    return runs


def record_wall(store, key):
    """The wall seconds of the run `key` in `store`, or None when it has no record there."""
    path = os.path.join(store, key + ".json")
    if not os.path.isfile(path):
        return None
    record = read_json(path, MAX_RECORD_BYTES)
    outcome = record.get("outcome") or {}
    return float(outcome.get("wall_seconds") or 0.0)


def main(argv):
    if len(argv) not in (1, 5) or (len(argv) == 5 and (argv[1], argv[3]) != ("--store", "--cpu")):
        fail("usage: tools/plan-by-study.py PLAN.json [--store DIR --cpu SECONDS]")
    runs = plan_runs(argv[0])
    count, cost, wall = collections.Counter(), collections.Counter(), collections.Counter()
    for key, run_cost, studies in runs:
        for study in studies:
            count[study] += 1
            cost[study] += run_cost / len(studies)
    cpu = None
    if len(argv) == 5:
        store = argv[2]
        try:
            cpu = float(argv[4])
        except ValueError:
            fail(f"--cpu {argv[4]!r} is not a number of seconds")
        if not os.path.isdir(store):
            fail(f"--store {store}: not a folder")
        missing = 0
        for key, _, studies in runs:
            seconds = record_wall(store, key)
            if seconds is None:
                missing += 1
                continue
            for study in studies:
                wall[study] += seconds / len(studies)
        if missing:
            fail(f"{missing} of the plan's {len(runs)} runs have no record in {store}")
    total_wall = sum(wall.values())
    print("| study | runs | cost (particle-steps) |" + (" CPU-s (est.) |" if cpu is not None else ""))
    print("|---|---|---|" + ("---|" if cpu is not None else ""))
    order = sorted(count, key=lambda s: -(wall[s] if cpu is not None else cost[s]))
    for study in order:
        row = f"| {study} | {count[study]} | {cost[study]:.4g} |"
        if cpu is not None:
            row += f" {cpu * wall[study] / total_wall:.1f} |" if total_wall > 0 else " n/a |"
        print(row)
    row = f"| all (unique runs) | {len(runs)} | {sum(c for _, c, _ in runs):.4g} |"
    print(row + (f" {cpu:.1f} |" if cpu is not None else ""))


if __name__ == "__main__":
    main(sys.argv[1:])
