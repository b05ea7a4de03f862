"""The BARN-like world generator (``fuzzyavoid.worldgen``, ``bench barn --generate``): worlds
are the same for a seed, each has a passage for the Jackal with 0.1 m to spare (checked here on
the cylinders themselves, not on the generator's cells), their fill spreads as BARN's does, and
bad arguments are named."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from fuzzyavoid import bench
from fuzzyavoid.barn import cell_to_metres
from fuzzyavoid.worldgen import CYLINDER_RADIUS, generate_world, generate_worlds, passage


def test_a_seed_gives_the_same_worlds_and_another_seed_others() -> None:
    a = generate_worlds(5, seed=7)
    assert json.dumps(a) == json.dumps(generate_worlds(5, seed=7))
    b = generate_worlds(5, seed=8)
    assert [w["cylinders"] for w in a["worlds"]] != [w["cylinders"] for w in b["worlds"]]
    assert [w["index"] for w in a["worlds"]] == [f"gen-7-{k}" for k in range(5)]
    assert a["init"] == [-2.25, 3.0, 90.0] and a["goal"] == [-2.25, 13.0]


def test_every_world_has_a_passage_with_the_clearance_asked_for() -> None:
    data = generate_worlds(40, seed=3)
    for w in data["worlds"]:
        centres = np.array(w["cylinders"])
        path = [cell_to_metres(c, r) for c, r in w["path_cells"]]
        # from the field's bottom row to its top row, in steps of at most one diagonal cell
        assert w["path_cells"][0][1] == 0 and w["path_cells"][-1][1] == 29
        steps = [math.dist(p, q) for p, q in zip(path, path[1:])]
        assert max(steps) <= 0.15 * math.sqrt(2) + 1e-9
        # a disc of radius 0.35 m at every point of the path (sampled every 1 cm) clears
        # every cylinder
        for p, q in zip(path, path[1:]):
            for f in np.linspace(0.0, 1.0, 22):
                x = p[0] + f * (q[0] - p[0])
                y = p[1] + f * (q[1] - p[1])
                d = np.hypot(centres[:, 0] - x, centres[:, 1] - y).min() - CYLINDER_RADIUS
                assert d >= 0.35 - 0.03, (w["index"], x, y, d)


def test_the_fill_spreads_like_barns() -> None:
    data = generate_worlds(100, seed=0)
    fills = []
    for w in data["worlds"]:
        c = np.array(w["cylinders"])
        col = np.round((c[:, 0] + 4.575) / 0.15)
        row = np.round((c[:, 1] - 5.075) / 0.15)
        inside = (col >= 2) & (col <= 29) & (row >= 0) & (row <= 29)
        fills.append(inside.sum() / (28 * 30))
    p10, p50, p90 = np.percentile(fills, [10, 50, 90])
    # BARN's 150 shared worlds: 5.0, 12.3, 20.7 %
    assert 0.03 <= p10 <= 0.10 and 0.08 <= p50 <= 0.16 and 0.14 <= p90 <= 0.26, (p10, p50, p90)


def test_a_closed_field_has_no_passage() -> None:
    row_15 = {(c, 15) for c in range(2, 30)}
    assert passage(row_15) is None
    # a gap of 4 free cells leaves 0.6 m between the cylinders: not enough for 0.35 m each
    # side; 5 free cells leave 0.75 m
    gap4 = {(c, 15) for c in range(2, 30) if not 12 <= c <= 15}
    gap5 = {(c, 15) for c in range(2, 30) if not 12 <= c <= 16}
    assert passage(gap4) is None
    path = passage(gap5)
    assert path is not None and (14, 15) in path


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"fill": 1.0}, "fill: must be in [0, 1)"),
        ({"fill": (0.4, 0.2)}, "fill: must be in [0, 1)"),
        ({"smoothing": -1}, "smoothing: must be whole numbers >= 0"),
        ({"smoothing": []}, "smoothing: must be whole numbers >= 0"),
        ({"clearance": float("nan")}, "clearance: must be finite and > 0"),
        ({"fill": 0.95, "smoothing": 0}, "fill: no world with a passage"),
    ],
)
def test_bad_generator_arguments_are_named(kwargs: dict[str, object], message: str) -> None:
    with pytest.raises(ValueError) as info:
        generate_world(np.random.default_rng(0), **kwargs)  # type: ignore[arg-type]
    assert str(info.value).startswith(message), str(info.value)


@pytest.mark.parametrize(
    ("count", "seed", "message"),
    [
        (0, 0, "count: must be a whole number >= 1"),
        (2.5, 0, "count: must be a whole number >= 1"),
        (2, -1, "seed: must be a whole number >= 0"),
        (2, True, "seed: must be a whole number >= 0"),
    ],
)
def test_bad_counts_and_seeds_are_named(count: object, seed: object, message: str) -> None:
    with pytest.raises(ValueError) as info:
        generate_worlds(count, seed)  # type: ignore[arg-type]
    assert str(info.value).startswith(message)


def test_the_bench_runs_generated_worlds_and_names_bad_flags(
    capsys: pytest.CaptureFixture[str],
) -> None:
    argv = ["barn", "--generate", "2", "--seed", "5", "--quiet", "--jobs", "1"]
    assert bench.main(argv) == 0
    lines = [json.loads(x) for x in capsys.readouterr().out.splitlines()]
    rows = [r for r in lines if "world" in r]
    assert [r["world"] for r in rows] == ["gen-5-0", "gen-5-1"]
    assert all(not r["collided"] for r in rows)
    assert lines[-1]["summary"] and lines[-1]["episodes"] == 2
    for bad, message in [
        (["--generate", "0"], "error: --generate: must be a whole number >= 1"),
        (["--generate", "2", "--seed", "-3"], "error: --seed: must be a whole number >= 0"),
        (["--seed", "2"], "error: --seed needs --generate"),
        (["--generate", "2", "--worlds-file", "w.json"], "error: --generate and --worlds-file"),
    ]:
        assert bench.main(["barn", *bad]) == 2, bad
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and err[0].startswith(message), err
