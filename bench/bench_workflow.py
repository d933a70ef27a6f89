"""End-to-end Snakemake workflow timing: cold run, no-op rerun, Snakemake's share of the wall time.

    python bench/bench_workflow.py [--configfile CONFIG] [--cores N] [--repeats R]
                                   [--cohort-scale 1,10] [--cohort-base N]

Each run happens in a fresh copy of the workflow (Snakefile, workflow/, config/, data/real) in a
temporary directory, so the repository's results/ and .snakemake/ are never touched.

Measured (wall clock, median of --repeats):
  cold       first run, nothing built yet
  no-op      the same command again: Snakemake must find nothing to do (target < 5 s)
  jobs       the union of the jobs' [start, end] intervals from Snakemake's own metadata
             (.snakemake/metadata: start = incomplete marker written, end = output mtime)
  overhead   cold - jobs: parsing, DAG, scheduling, job start-up and bookkeeping outside any
             job, as a share of the cold wall time; plus the sum of job times (CPU-side work,
             > wall when jobs overlap)
  start-up   `python -m stabmargin --help` and the numeric imports: what each shell job pays

--cohort-scale 1,10 also runs the main config (simulated cohort) with cohort-base x each scale
participants and prints wall(scale k) / wall(scale 1). It needs the simulated cohort generator
(`python -m stabmargin cohort ...`, called by the workflow's simulate_cohort rule); without it
the part is reported as unavailable and skipped.

Writes everything printed to bench/results/workflow.txt as well.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml
from helpers.sandbox import copy_workflow, workflow_env  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
BIN = Path(sys.executable).parent
# jobs run this checkout's code (SLURM jobs inherit the environment: sbatch --export=ALL)
ENV = workflow_env(ROOT)
RESULTS = ROOT / "bench" / "results" / "workflow.txt"
NOOP_TARGET_S = 5.0


def snakemake(cwd: Path, config: str, cores: int) -> tuple[float, float, float, str]:
    """Wall seconds, epoch start and end (the metadata's time base), output."""
    e0, t0 = time.time(), time.perf_counter()
    # --show-failed-logs: the copy is deleted afterwards, so a failing job's log must be printed.
    r = subprocess.run([str(BIN / "snakemake"), "--cores", str(cores), "--configfile", config,
                        "--show-failed-logs"],
                       cwd=cwd, env=ENV, capture_output=True, text=True)
    wall, e1 = time.perf_counter() - t0, time.time()
    if r.returncode != 0:
        sys.exit(f"snakemake failed in {cwd}:\n{r.stdout}\n{r.stderr}")
    return wall, e0, e1, r.stdout + r.stderr


def job_intervals(workdir: Path) -> dict[str, list[tuple[float, float]]]:
    """(start, end) of each job from Snakemake's metadata, per rule; one record per output file,
    so records are merged per job hash."""
    jobs: dict[tuple[str, int], list[float]] = {}
    for path in (workdir / ".snakemake" / "metadata").rglob("*"):
        if not path.is_file():
            continue
        rec = json.loads(path.read_text())
        if rec.get("starttime") is None or rec.get("endtime") is None:
            continue
        key = (rec["rule"], rec.get("job_hash"))
        s, e = jobs.get(key, [rec["starttime"], rec["endtime"]])
        jobs[key] = [min(s, rec["starttime"]), max(e, rec["endtime"])]
    by_rule: dict[str, list[tuple[float, float]]] = {}
    for (rule, _), (s, e) in jobs.items():
        by_rule.setdefault(rule, []).append((s, e))
    return by_rule


def union_length(intervals: list[tuple[float, float]]) -> float:
    total, end = 0.0, float("-inf")
    for s, e in sorted(intervals):
        if e <= end:
            continue
        total += e - max(s, end)
        end = e
    return total


def one_cold_run(config: str, cores: int, config_text: str | None = None) -> dict:
    """A cold run and a no-op rerun in a fresh copy; config_text, if given, is written to
    `config` inside the copy first (a derived config never lands in the repository)."""
    with tempfile.TemporaryDirectory(prefix="bench-workflow-") as tmp:
        wd = copy_workflow(Path(tmp), ROOT)
        if config_text is not None:
            (wd / config).write_text(config_text)
        cold, e0, e1, _ = snakemake(wd, config, cores)
        noop, _, _, out2 = snakemake(wd, config, cores)
        if "Nothing to be done" not in out2:
            sys.exit(f"the rerun was not a no-op:\n{out2}")
        by_rule = job_intervals(wd)
    intervals = [iv for ivs in by_rule.values() for iv in ivs]
    return {
        "cold": cold,
        "noop": noop,
        "jobs_union": union_length(intervals),
        "jobs_sum": sum(e - s for s, e in intervals),
        "n_jobs": len(intervals),
        # Where the time outside jobs goes: start-up (parse, DAG) before the first job starts,
        # and shutdown after the last one ends; the rest of the overhead is between jobs.
        "lead": min(s for s, _ in intervals) - e0,
        "tail": e1 - max(e for _, e in intervals),
        "per_rule": {r: (len(v), sum(e - s for s, e in v)) for r, v in sorted(by_rule.items())},
    }


def median_runs(config: str, cores: int, repeats: int, config_text: str | None = None) -> dict:
    """The run with the median cold wall time, all of its numbers (so they add up), and the
    cold-wall range over the repeats."""
    runs = sorted((one_cold_run(config, cores, config_text) for _ in range(repeats)),
                  key=lambda r: r["cold"])
    med = dict(runs[len(runs) // 2])
    med.update(repeats=repeats, cold_min=runs[0]["cold"], cold_max=runs[-1]["cold"],
               noop_max=max(r["noop"] for r in runs))
    return med


def python_startup(argv: list[str], repeats: int = 3) -> float:
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        subprocess.run([sys.executable, *argv], env=ENV, capture_output=True, check=True)
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def cohort_cli_available() -> tuple[bool, str]:
    """Does the jobs' `python -m stabmargin` have the `cohort` subcommand the workflow's
    simulate_cohort rule calls? (Its exact arguments are the rule's business; the bench only
    changes cohort.n_participants in the config.)"""
    r = subprocess.run([sys.executable, "-m", "stabmargin", "cohort", "--help"], env=ENV,
                       capture_output=True, text=True)
    if r.returncode == 0:
        return True, ""
    return False, (r.stderr.strip().splitlines() or ["(no message)"])[-1]


def machine() -> list[str]:
    cpu = "unknown"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    mem_gib = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") / 2**30
    smk = subprocess.run([str(BIN / "snakemake"), "--version"], capture_output=True, text=True).stdout.strip()
    return [
        f"date        {time.strftime('%Y-%m-%d %H:%M:%S %Z')}",
        f"host        {platform.node()} ({platform.system()} {platform.release()})",
        f"cpu         {cpu}; nproc {os.cpu_count()} (usable {len(os.sched_getaffinity(0))})",
        f"memory      {mem_gib:.1f} GiB",
        # Other work on the machine skews wall times; the load says how much there was.
        f"load avg    {' '.join(f'{x:.2f}' for x in os.getloadavg())} (1, 5, 15 min, at start)",
        f"python      {platform.python_version()} ({sys.executable})",
        f"snakemake   {smk}",
    ]


def report_run(name: str, m: dict, lines: list[str]) -> None:
    overhead = m["cold"] - m["jobs_union"]
    start = len(lines)
    lines += [
        f"[{name}] run with the median cold wall of {m['repeats']}, {m['n_jobs']} jobs",
        f"  cold run wall          {m['cold']:8.2f} s   (range {m['cold_min']:.2f}-{m['cold_max']:.2f})",
        f"  no-op rerun wall       {m['noop']:8.2f} s   (slowest {m['noop_max']:.2f}; target < "
        f"{NOOP_TARGET_S:.0f} s: {'met' if m['noop_max'] < NOOP_TARGET_S else 'NOT met'})",
        f"  time inside jobs       {m['jobs_union']:8.2f} s   (union of job intervals)",
        f"  sum of job times       {m['jobs_sum']:8.2f} s   (parallelism {m['jobs_sum'] / m['cold']:.2f})",
        f"  Snakemake overhead     {overhead:8.2f} s   = {overhead / m['cold']:.1%} of the wall time",
        f"    before first job     {m['lead']:8.2f} s   (start-up, parsing, DAG)",
        f"    between jobs         {overhead - m['lead'] - m['tail']:8.2f} s",
        f"    after last job       {m['tail']:8.2f} s   (shutdown)",
        "  per rule (jobs, summed seconds):",
    ]
    lines += [f"    {rule:24s} {n:4d} {t:8.2f}" for rule, (n, t) in m["per_rule"].items()]
    # Printed as soon as measured, so a later failure (e.g. at a larger cohort) keeps it.
    print("\n".join(lines[start:]), flush=True)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--configfile", default="config/config.plugin_gait.yaml",
                    help="workflow config, relative to the repository (default: the small PiG example)")
    ap.add_argument("--cores", type=int, default=2)
    ap.add_argument("--repeats", type=int, default=3, help="cold runs per measurement (median)")
    ap.add_argument("--cohort-scale", default="",
                    help="comma-separated cohort size multipliers, e.g. 1,10 (simulated cohort)")
    ap.add_argument("--cohort-base", type=int, default=10,
                    help="participants at scale 1 (default 10, the main config's cohort)")
    ap.add_argument("--cohort-config", default="config/config.yaml",
                    help="config with dataset.simulated: true used for the cohort scaling")
    args = ap.parse_args(argv)

    lines = ["stabmargin workflow benchmark", *machine(), f"cores       {args.cores}", ""]
    # What every shell job pays before doing work: the CLI (imports lazily) and the numeric
    # stack a `process` job then imports.
    cli = python_startup(["-m", "stabmargin", "--help"])
    stack = python_startup(["-c", "import numpy, scipy.signal, pandas, pyarrow.parquet, ezc3d"])
    lines.append(f"python -m stabmargin --help: {cli:.2f} s; import numpy/scipy/pandas/pyarrow/ezc3d: "
                 f"{stack:.2f} s (per-job start-up)")
    lines.append("")

    m = median_runs(args.configfile, args.cores, args.repeats)
    report_run(args.configfile, m, lines)

    if args.cohort_scale:
        scales = [int(s) for s in args.cohort_scale.split(",") if s.strip()]
        lines += ["", f"[cohort scaling] {args.cohort_config}, base {args.cohort_base} participants"]
        ok, why = cohort_cli_available()
        if not ok:
            lines.append(f"  UNAVAILABLE: no `python -m stabmargin cohort` in this checkout ({why}); "
                         "cohort scaling skipped")
        else:
            cfg = yaml.safe_load((ROOT / args.cohort_config).read_text())
            walls = {}
            for k in scales:
                n = args.cohort_base * k
                cfg.setdefault("cohort", {})["n_participants"] = n
                # Scale 1 is repeated like the main measurement; larger scales run once (long).
                m_k = median_runs(f"config/bench_cohort_{n}.yaml", args.cores,
                                  args.repeats if k == 1 else 1, yaml.safe_dump(cfg, sort_keys=False))
                walls[k] = m_k["cold"]
                report_run(f"cohort x{k} ({n} participants)", m_k, lines)
            if 1 in walls:
                for k in scales:
                    if k != 1:
                        lines.append(f"  wall(x{k}) / wall(x1) = {walls[k] / walls[1]:.2f}  (linear: {k})")

    text = "\n".join(lines)
    print("\n--- summary ---\n" + text)
    RESULTS.parent.mkdir(parents=True, exist_ok=True)
    RESULTS.write_text(text + "\n")
    print(f"\nwritten to {RESULTS.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
