"""`benches/bench.py --dump` writes a CARMEN log as the text `profile log` (benches/profile.rs)
reads: one scan per line, `angle_min angle_increment mount_x mount_y mount_yaw ranges...`."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
from fuzzyavoid.io import load_carmen

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benches"))
import bench  # noqa: E402

LOG = [
    "PARAM robot_frontlaser_offset 0.1 nohost 0\n",
    "FLASER 4 1.0 2.0 81.5 0.5 1 2 0.5 1 2 0.5 1.25 testhost 1.25\n",
    "ODOM 0 0 0 0 0 0 0.5 testhost 0.5\n",
    "FLASER 5 3.0 80.0 79.99 4.0 5.0 -1 0 -3 -1 0 -3 2.5 testhost 2.5\n",
]


def test_dump_round_trips_every_scan(tmp_path: Path) -> None:
    log = tmp_path / "s.log"
    log.write_text("".join(LOG))
    out = tmp_path / "s.txt"
    bench.dump(str(log), str(out))
    lines = out.read_text().splitlines()
    scans = load_carmen(log)
    assert len(lines) == len(scans) == 2
    no_return = 0
    for line, sc in zip(lines, scans):
        v = [float(x) for x in line.split(" ")]
        assert v[:2] == [sc.angle_min, sc.angle_increment]
        assert tuple(v[2:5]) == sc.mount == (0.1, 0.0, 0.0)
        got = np.array(v[5:])
        # no-return beams stay +inf (written "inf", which profile.rs parses and drops)
        assert np.array_equal(got, sc.ranges)
        no_return += sum(math.isinf(r) for r in got)
    assert no_return == 2
