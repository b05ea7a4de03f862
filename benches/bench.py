"""Per-cycle cost from Python, measured in one run (see BENCHMARKS.md).

    python benches/bench.py              # the Python-side table and the NumPy / Rust ratio
    python benches/bench.py --criterion  # also the medians of the last `cargo bench --bench step`
    python benches/bench.py --dump LOG FILE  # a CARMEN log as text for `profile log` (Rust)

Scene: the paper-4.2 corridor with the robot next to obstacle 2 at (2.8, -0.2, 0 deg), arms at
45/45, goal (7, 0), one 1440-beam scan from the simulator; N = 720. Every figure is a median.
"Rust per step" is the time per cycle of `Controller.step_many` (one call for a batch of cycles,
GIL released): the Rust step without the Python call; the call overhead is the difference.

Real scans: when the CARMEN logs are found (``$FUZZYAVOID_DATA`` or ``<repo>/../shared/data``,
see ``examples/replay_carmen.py``), every scan of each log goes through ``step_scan`` once per
mode (the paper's arm robot at 45/45, goal 3 m ahead) and the percentiles of the per-call time
are printed: what a control loop sees, tail included.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import platform
import statistics
import sys
import time
from pathlib import Path

import fuzzyavoid as fa
import numpy as np
from fuzzyavoid import _core
from fuzzyavoid.io import load_carmen
from fuzzyavoid.scenario import load_builtin

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from numpy_baseline import Baseline  # noqa: E402

POSE = (2.8, -0.2, 0.0)
LOGS = ("intel-corrected.log.gz", "freiburg-079-corrected.log.gz")


def data_dir() -> Path:
    """Directory of the CARMEN logs: ``$FUZZYAVOID_DATA`` or ``<repo>/../shared/data``."""
    env = os.environ.get("FUZZYAVOID_DATA")
    return Path(env) if env else HERE.parent.parent / "shared" / "data"


def real_logs() -> None:
    """Per-call latency percentiles of ``step_scan`` over every scan of the real logs."""
    found = [data_dir() / name for name in LOGS if (data_dir() / name).is_file()]
    if not found:
        print(f"\n(real scans: no CARMEN logs in {data_dir()}; set FUZZYAVOID_DATA)")
        return
    print("\nreal scans (step_scan per call, every scan of the log, goal (3, 0)) [us]")
    print(
        f"  {'log':32s} {'mode':8s} {'scans':>6s} {'median':>8s} {'p90':>8s} {'p99':>8s} "
        f"{'max':>8s}"
    )
    for path in found:
        scans = load_carmen(path)
        # the paper's arm robot at 45/45, as in the corridor scene
        robot = load_builtin("paper-4.2").footprint()
        for mode in ("paper", "default"):
            ctrl = fa.Controller(robot, fa.Params(mode=mode))
            times = []
            for sc in scans:
                t0 = time.perf_counter_ns()
                ctrl.step_scan(
                    sc.ranges,
                    sc.angle_min,
                    sc.angle_increment,
                    (3.0, 0.0),
                    range_min=sc.range_min,
                    range_max=sc.range_max,
                    mount=sc.mount,
                )
                times.append(time.perf_counter_ns() - t0)
            q = np.percentile(np.asarray(times, dtype=np.float64) / 1000.0, [50, 90, 99, 100])
            print(
                f"  {path.name:32s} {mode:8s} {len(scans):6d} " + " ".join(f"{v:8.1f}" for v in q)
            )


def dump(log: str, out: str) -> None:
    """Write the scans of a CARMEN log as text, one per line, for ``profile log`` (Rust)."""
    with open(out, "w") as fh:
        for sc in load_carmen(log):
            head = [sc.angle_min, sc.angle_increment, *sc.mount]
            fh.write(" ".join(repr(float(v)) for v in (*head, *sc.ranges)) + "\n")


def corridor_scan():
    """(points, ranges, angle_min, increment, footprint, goal) of the bench scene."""
    sc = load_builtin("paper-4.2")
    sim = _core.Simulator(
        sc.footprint(),
        fa.Params(mode="paper"),
        [o.to_sim() for o in sc.obstacles],
        POSE,
        sc.goal,
        **sc.simulator_kwargs(),
    )
    sim.step()
    r = np.asarray(sim.scan())
    a = np.asarray(sim.scan_angles())
    ok = np.isfinite(r)
    pts = np.ascontiguousarray(np.stack([r[ok] * np.cos(a[ok]), r[ok] * np.sin(a[ok])], axis=1))
    x, y, yaw = POSE
    gx, gy = sc.goal[0] - x, sc.goal[1] - y
    goal = (math.cos(yaw) * gx + math.sin(yaw) * gy, -math.sin(yaw) * gx + math.cos(yaw) * gy)
    inc = a[1] - a[0]
    return pts, r, float(a[0]), float(inc), sc.footprint(), goal


def median_ns(fn, repeat: int, warmup: int = 20) -> float:
    """Median wall time of `fn()` [ns]."""
    for _ in range(warmup):
        fn()
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter_ns()
        fn()
        times.append(time.perf_counter_ns() - t0)
    return statistics.median(times)


def us(ns: float) -> str:
    return f"{ns / 1000:10.2f} us"


def machine() -> str:
    cpu = "?"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return (
        f"{os.cpu_count()} cores, {cpu}; Python {platform.python_version()}, NumPy {np.__version__}"
    )


def criterion_table() -> None:
    root = HERE.parent / "target" / "criterion"
    rows = {}
    for f in sorted(root.glob("**/new/estimates.json")):
        bench = json.loads((f.parent / "benchmark.json").read_text())
        rows[bench["full_id"]] = json.loads(f.read_text())["median"]["point_estimate"]
    if not rows:
        print("\n(no Criterion results: run `cargo bench --bench step` first)")
        return
    print("\nCriterion medians (last `cargo bench --bench step`):")
    for k, v in rows.items():
        if not k.startswith("scaling/"):
            print(f"  {k:40s} {us(v)}")
    print("\nscaling: step_scan on the corridor scene, median [us]")
    beams = sorted({int(k.rsplit("/", 1)[1]) for k in rows if k.startswith("scaling/")})
    for mode in ("paper", "default"):
        head = (
            "  "
            + f"{mode:8s} beams".ljust(16)
            + "".join(f"{'N=' + str(n):>10s}" for n in (360, 720, 1440))
        )
        print(head)
        for b in beams:
            cells = [rows.get(f"scaling/{mode}/N{n}/{b}") for n in (360, 720, 1440)]
            print(
                "  "
                + f"{b:>14d}  "
                + "".join(f"{c / 1000:10.1f}" if c is not None else f"{'-':>10s}" for c in cells)
            )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeat", type=int, default=2000, help="calls per measurement")
    ap.add_argument("--criterion", action="store_true", help="print the Criterion medians too")
    ap.add_argument(
        "--dump",
        nargs=2,
        metavar=("LOG", "FILE"),
        help="only write the scans of a CARMEN log as text for `profile log`",
    )
    args = ap.parse_args()
    if args.dump:
        dump(*args.dump)
        return
    rep = args.repeat
    pts, ranges, amin, inc, fp, goal = corridor_scan()
    print(f"machine: {machine()}")
    print(
        f"scene: paper-4.2 corridor at {POSE}, {len(ranges)} beams, {len(pts)} returns, N = 720\n"
    )
    rust_paper = None
    for mode in ("paper", "default"):
        params = fa.Params(mode=mode)
        ctrl = fa.Controller(fp, params)
        batch = 200
        steps, manys = [], []
        for _ in range(5):  # interleaved, so that both see the same machine load
            steps.append(median_ns(lambda c=ctrl: c.step(pts, goal), rep // 5))
            manys.append(
                median_ns(
                    lambda c=ctrl, b=batch: c.step_many([pts] * b, [goal] * b),
                    max(3, rep // (5 * batch)),
                    warmup=1,
                )
                / batch
            )
        step, many = statistics.median(steps), statistics.median(manys)
        scan = median_ns(lambda c=ctrl: c.step_scan(ranges, amin, inc, goal), rep)
        explain = median_ns(lambda c=ctrl: c.explain(pts, goal), rep)
        free = median_ns(lambda c=ctrl: c.step(np.zeros((0, 2)), goal), rep)
        print(f"mode {mode}")
        print(f"  Controller.step (points)           {us(step)}")
        print(f"  Controller.step_scan (ranges)      {us(scan)}")
        print(f"  Rust per step (step_many / batch)  {us(many)}")
        print(f"  Python call overhead               {us(step - many)}")
        print(f"  explain() (step + arrays)          {us(explain)}   (+{us(explain - step)})")
        print(f"  step on free space (no points)     {us(free)}")
        if mode == "paper":
            rust_paper = step
    tiny = fa.Controller(fa.Footprint.circles([(0.0, 0.0, 0.3)]), fa.Params(directions=8))
    none = np.zeros((0, 2))
    t_tiny = median_ns(lambda: tiny.step(none, goal), rep)
    print(f"\ncall overhead: step on N = 8, no points {us(t_tiny)}")
    ctrl = fa.Controller(fp, fa.Params())
    other = fa.Footprint.with_arms(
        0.35,
        [
            fa.Arm("left", (0.0, 0.25), 0.25, 0.25, angle_deg=90.0),
            fa.Arm("right", (0.0, -0.25), 0.25, 0.25, angle_deg=0.0),
        ],
    )
    flip = [fp, other]
    state = {"i": 0}

    def swap():
        state["i"] ^= 1
        ctrl.set_footprint(flip[state["i"]])

    print(f"Controller.set_footprint (N = 720)   {us(median_ns(swap, rep))}")
    sc = load_builtin("paper-4.2")
    # the controller in the loop (no navigation layer), then the default mode's navigation
    for mode, nav in (("paper", False), ("default", False), ("default", True)):
        kw = sc.with_mode(mode).simulator_kwargs()
        if not nav:
            kw["navigation"] = None
        kw.update(max_time=1e4, stuck_window=float("inf"))
        sim = _core.Simulator(
            sc.footprint(),
            fa.Params(mode=mode),
            [o.to_sim() for o in sc.obstacles],
            POSE,
            sc.goal,
            **kw,
        )
        t = median_ns(sim.step, 100, warmup=1)
        label = f"{mode}, navigation" if nav else mode
        print(f"Simulator.step, 1440 beams ({label:7s}) {us(t)}")
    # NumPy baseline of the paper mode, same scene, same run
    base = Baseline(circles=np.asarray(fp.circle_array()))
    ref = base.step(pts, goal)
    cmd = fa.Controller(fp, fa.Params(mode="paper")).step(pts, goal)
    same = (
        abs(math.remainder(cmd.heading - ref["heading"], 2 * math.pi)) < 1e-9
        and abs(math.remainder(cmd.turn - ref["turn"], 2 * math.pi)) < 1e-9
    )
    t_np = median_ns(lambda: base.step(pts, goal), 15, warmup=2)
    print(f"\nNumPy baseline (paper mode)          {us(t_np)}   (same heading and turn: {same})")
    print(f"NumPy / Rust (Controller.step, paper) {t_np / rust_paper:10.0f} x")
    real_logs()
    if args.criterion:
        criterion_table()


if __name__ == "__main__":
    main()
