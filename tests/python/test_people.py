"""``fuzzyavoid bench people``: the people families, their scenarios and the table."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
from fuzzyavoid.people import FAMILIES, FOOTPRINTS, people_scenario_dict, run_people, table
from fuzzyavoid.scenario import Scenario


def test_every_family_and_footprint_is_a_valid_scenario_drawn_from_its_seed() -> None:
    for family in FAMILIES:
        for fp in FOOTPRINTS:
            a = people_scenario_dict(family, fp, 3)
            Scenario.from_dict(a)
            assert a == people_scenario_dict(family, fp, 3)
            assert a["controller"]["predict"] is False
            assert people_scenario_dict(family, fp, 3, predict=True)["controller"]["predict"]
            assert a != people_scenario_dict(family, fp, 4), f"{family}: seeds 3 and 4 agree"


def test_a_crossing_person_arrives_about_when_the_robot_does() -> None:
    for speed in (0.5, 1.0, 1.5):
        for side, sign in (("left", 1.0), ("right", -1.0)):
            d = people_scenario_dict(f"crossing-{speed}-{side}", "jackal", 0)
            (p,) = [o for o in d["obstacles"] if o["name"] == "person"]
            assert p["center"][0] == 4.0 and p["center"][1] * sign > 0
            arrival = abs(p["center"][1] / p["velocity"][1])
            assert 4.0 <= arrival <= 6.0


def test_rows_and_table() -> None:
    rows = list(run_people([0], families=("crossing-0.5-left",), footprints=("jackal",)))
    assert [(r["predict"], r["seed"]) for r in rows] == [(False, 0), (True, 0)]
    for r in rows:
        assert r["outcome"] in ("reached", "collided", "stuck", "timeout")
        assert (r["hit"] is None) == (r["outcome"] != "collided")
    t = table(rows)
    assert "crossing-0.5-left | jackal" in t and "(n 1)" in t


def test_social_families_walk_social_people() -> None:
    for family in ("head-on-social", "overtaken-social"):
        (p,) = [o for o in people_scenario_dict(family, "arm", 0)["obstacles"] if "behavior" in o]
        assert p["behavior"] == "social" and len(p["waypoints"]) == 2
    crowd = people_scenario_dict("crowd-10", "jackal", 5)
    assert crowd["crowd"]["count"] == 10 and crowd["crowd"]["seed"] == 5
    assert len(Scenario.from_dict(crowd).crowd_walkers()) == 10


def test_unknown_names_are_errors() -> None:
    with pytest.raises(ValueError, match="family: unknown"):
        people_scenario_dict("nope", "arm", 0)
    with pytest.raises(ValueError, match="footprint: unknown"):
        people_scenario_dict("head-on", "tricycle", 0)


def test_cli_writes_rows_and_exits_2_on_bad_input(tmp_path: Path) -> None:
    out = tmp_path / "p.jsonl"
    cmd = [sys.executable, "-m", "fuzzyavoid", "bench", "people", "--seeds", "1"]
    r = subprocess.run(
        [*cmd, "--families", "overtaken", "--footprints", "arm", "--jobs", "1", "--out", str(out)],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stderr
    rows = [json.loads(line) for line in out.read_text().splitlines()]
    assert len(rows) == 2 and {r["family"] for r in rows} == {"overtaken"}
    assert "| overtaken | arm |" in r.stderr
    for bad, msg in (
        (["--families", "nope"], "family: unknown"),
        (["--footprints", "tricycle"], "footprint: unknown"),
        (["--seeds", "3..1"], "seeds"),
        (["--jobs", "0"], "--jobs"),
    ):
        r = subprocess.run([*cmd, *bad], capture_output=True, text=True)
        assert r.returncode == 2 and msg in r.stderr, (bad, r.stderr)
        assert len(r.stderr.strip().splitlines()) == 1
