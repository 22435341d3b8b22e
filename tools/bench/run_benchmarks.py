#!/usr/bin/env python3
"""Runs the cases of handeye_bench, each in its own process (so peak_rss_MB is that case's), one
after the other; writes the CSV and regenerates the tables of docs/benchmarks.md from it.

    tools/bench/run_benchmarks.py [--build build] [--filter REGEX] [--csv docs/bench/results.csv]
                                  [--docs docs/benchmarks.md]

--filter (Python regex, searched in the case name "<method>/<n>") runs some cases only; their rows
replace the rows of the same name in the CSV and the others are kept, so the tables always show
every case measured. Every row records when it ran and the load average at its start.
"""
import argparse
import csv
import datetime
import json
import os
import re
import subprocess
import sys

FIELDS = ["name", "method", "n", "trials", "failures", "cpu_time_ms", "real_time_ms",
          "rot_rms_deg", "trans_rms_mm", "rot_rms_first3_deg", "trans_rms_first3_mm", "peak_rss_MB", "rss_before_MB", "started_utc", "load_avg"]
SIZES = [20, 100, 1000, 10000, 100000]
# The rows of the check: ours (defaults), against OpenCV's Tsai for time, OpenCV's Park for error.
OURS = ["tsai", "park", "robot-world"]
BEGIN, END = "<!-- bench-tables:begin -->", "<!-- bench-tables:end -->"


def run_case(binary, name):
    started = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M")
    load = os.getloadavg()[0]
    out = subprocess.run([binary, "--benchmark_filter=^" + name + "$",
                          "--benchmark_format=json"], capture_output=True, text=True, check=True)
    bench = json.loads(out.stdout)["benchmarks"][0]
    method, n = name.split("/")[:2]
    row = {"name": f"{method}/{n}", "method": method, "n": n, "started_utc": started, "load_avg": f"{load:.1f}",
           "cpu_time_ms": f"{bench['cpu_time']:.6g}", "real_time_ms": f"{bench['real_time']:.6g}"}
    if bench.get("error_occurred"):
        row.update({"trials": 0, "failures": bench.get("iterations", 0)})
        return row
    for key in ["trials", "failures"]:
        row[key] = int(bench[key])
    for key in ["rot_rms_deg", "trans_rms_mm", "rot_rms_first3_deg", "trans_rms_first3_mm",
                "peak_rss_MB", "rss_before_MB"]:
        row[key] = f"{bench[key]:.6g}"
    return row


def read_rows(path):
    if not os.path.exists(path):
        return []
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return [r for r in rows if "rot_rms_deg" in r]


def write_rows(path, rows):
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=FIELDS)
        w.writeheader()
        for r in rows:
            w.writerow({k: r.get(k, "") for k in FIELDS})


def num(row, key):
    try:
        return float(row[key])
    except (KeyError, ValueError, TypeError):
        return None


def fmt(x, digits=3):
    return "-" if x is None else f"{x:.{digits}g}"


def size_table(rows, n):
    lines = [f"### n = {n}", "",
             "| method | CPU ms / solve | wall ms | rotation RMS deg | translation RMS mm | "
             "peak MB | peak - before MB | trials |",
             "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for r in rows:
        if int(r["n"]) != n:
            continue
        if int(r["trials"] or 0) == 0:
            lines.append(f"| `{r['method']}` | - | - | - | - | - | - | no usable result |")
            continue
        added = num(r, "peak_rss_MB") - num(r, "rss_before_MB")
        fails = int(r["failures"] or 0)
        trials = str(r["trials"]) + (f" ({fails} failed)" if fails else "")
        lines.append(f"| `{r['method']}` | {fmt(num(r, 'cpu_time_ms'))} | {fmt(num(r, 'real_time_ms'))} | "
                     f"{fmt(num(r, 'rot_rms_deg'))} | {fmt(num(r, 'trans_rms_mm'))} | "
                     f"{fmt(num(r, 'peak_rss_MB'))} | {fmt(added, 2)} | {trials} |")
    return lines + [""]


def check_table(rows):
    by = {(r["method"], int(r["n"])): r for r in rows if int(r["trials"] or 0) > 0}
    lines = ["| n | method | CPU ms | x faster than `opencv-tsai` | rotation / translation RMS "
             "against the reference (same 3 trials) | reference | target met |",
             "| --- | --- | --- | --- | --- | --- | --- |"]
    for n in [1000, 10000]:
        tsai = by.get(("opencv-tsai", n))
        ref_name = "opencv-park" if ("opencv-park", n) in by else "park-all-pairs"
        ref = by.get((ref_name, n))
        for m in OURS:
            r = by.get((m, n))
            if r is None:
                continue
            speed = num(tsai, "cpu_time_ms") / num(r, "cpu_time_ms") if tsai else None
            ratios = None
            if ref and num(r, "rot_rms_first3_deg") and num(ref, "rot_rms_first3_deg"):
                # Paired: both over the same first 3 trials (seeds 1-3), the same data.
                ratios = (num(r, "rot_rms_first3_deg") / num(ref, "rot_rms_first3_deg"),
                          num(r, "trans_rms_first3_mm") / num(ref, "trans_rms_first3_mm"))
            met = "not measured" if speed is None or ratios is None else (
                "yes" if speed >= 1000 and max(ratios) <= 1.0 else "no")
            if speed is None and ratios is not None:
                met = "accuracy " + ("yes" if max(ratios) <= 1.0 else "no") + "; speed not measured"
            lines.append(f"| {n} | `{m}` | {fmt(num(r, 'cpu_time_ms'))} | "
                         f"{'-' if speed is None else f'{speed:.0f}'} | "
                         f"{'-' if ratios is None else f'{ratios[0]:.3f} / {ratios[1]:.3f}'} | "
                         f"`{ref_name}` | {met} |")
    for m in OURS:
        r = by.get((m, 100000))
        if r is None:
            continue
        ok = num(r, "cpu_time_ms") < 1000 and num(r, "peak_rss_MB") < 1024
        lines.append(f"| 100000 | `{m}` | {fmt(num(r, 'cpu_time_ms'))} | - | peak "
                     f"{fmt(num(r, 'peak_rss_MB'))} MB | under 1 s and 1 GB | {'yes' if ok else 'no'} |")
    return lines + [""]


def update_docs(path, rows):
    rows = sorted(rows, key=lambda r: (int(r["n"]), r["method"]))
    generated = ["<!-- generated by tools/bench/run_benchmarks.py from docs/bench/results.csv -->", "",
                 "## The targets (generated)", ""] + check_table(rows)
    generated += ["## Time, memory and accuracy per n (generated)", ""]
    for n in SIZES:
        generated += size_table(rows, n)
    with open(path) as f:
        text = f.read()
    if BEGIN not in text or END not in text:
        sys.exit(f"{path}: the markers {BEGIN} and {END} are missing")
    head, rest = text.split(BEGIN, 1)
    tail = rest.split(END, 1)[1]
    with open(path, "w") as f:
        f.write(head + BEGIN + "\n" + "\n".join(generated) + END + tail)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--build", default="build")
    p.add_argument("--filter", default="")
    p.add_argument("--csv", default="docs/bench/results.csv")
    p.add_argument("--docs", default="docs/benchmarks.md")
    a = p.parse_args()
    binary = os.path.join(a.build, "tools/bench/handeye_bench")
    names = subprocess.run([binary, "--benchmark_list_tests"], capture_output=True, text=True,
                           check=True).stdout.split()
    # Small n first: a run stopped early has measured every method at the sizes it reached.
    # Registered names are "<method>/<n>/iterations:<trials>"; the filter sees "<method>/<n>".
    names = [x for x in names if re.search(a.filter, "/".join(x.split("/")[:2]))]
    names.sort(key=lambda x: int(x.split("/")[1]))
    rows = {r["name"]: r for r in read_rows(a.csv)}
    for name in names:
        print(name, file=sys.stderr, flush=True)
        row = run_case(binary, name)
        rows[row["name"]] = row
        # After every case: a long run keeps what it measured.
        write_rows(a.csv, list(rows.values()))
        update_docs(a.docs, list(rows.values()))
    update_docs(a.docs, list(rows.values()))  # also with no case run: the tables from the CSV


if __name__ == "__main__":
    main()
