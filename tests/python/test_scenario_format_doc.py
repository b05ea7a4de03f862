"""docs/scenario-format.md, the reference of the scenario file format, against the parser.

Every ```toml block of the page parses with ``Scenario.from_toml`` (a block whose first line is
``# fragment`` after wrapping it into the minimal scenario); the error example is what the
command line prints; and every key the parser accepts, in every table, is a row of the table of
its section (and every row is a key the parser accepts), so the page cannot fall behind the
parser. The accepted keys are read from the parser itself: its constants where it has them, and
the "allowed keys" list of the error it raises for an unknown key in each table.
"""

from __future__ import annotations

import copy
import re
import sys
from pathlib import Path
from typing import Any, Union

import pytest
from fuzzyavoid.cli import main
from fuzzyavoid.scenario import (
    _KIND_KEYS,
    _TOP_KEYS,
    DEPARTURES,
    OBSTACLE_KINDS,
    Scenario,
    ScenarioError,
)

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python < 3.11 only
    import tomli as tomllib

DOC = Path(__file__).resolve().parents[2] / "docs" / "scenario-format.md"
TEXT = DOC.read_text(encoding="utf-8")

FRAGMENT = "# fragment"

#: The minimal scenario (only what is required), by top-level key; the page shows it joined.
MINIMAL_PARTS: dict[str, str] = {
    "obstacles": "obstacles = []\n",
    "start": "[start]\npose = [0.0, 0.0, 0.0]\n",
    "goal": "[goal]\nposition = [2.0, 0.0]\n",
}
MINIMAL = "\n".join(MINIMAL_PARTS.values())

BLOCKS: list[str] = re.findall(r"^```toml\n(.*?)^```$", TEXT, flags=re.M | re.S)
FULL_BLOCKS = [b for b in BLOCKS if not b.startswith(FRAGMENT)]
FRAGMENTS = [b for b in BLOCKS if b.startswith(FRAGMENT)]


def wrap(fragment: str) -> str:
    """The fragment inside the minimal scenario: the required parts it does not give itself."""
    given = tomllib.loads(fragment)
    head = "" if "obstacles" in given else MINIMAL_PARTS["obstacles"]
    tail = "".join("\n" + MINIMAL_PARTS[k] for k in ("start", "goal") if k not in given)
    return head + fragment + tail


def block_id(block: str) -> str:
    """A test id: the block's first line that says something."""
    lines = [ln for ln in block.splitlines() if ln.strip() and ln.strip() != FRAGMENT]
    return re.sub(r"\W+", "-", lines[0]).strip("-")[:40] if lines else "empty"


# --------------------------------------------------------------------------------------------
# The examples


def test_the_page_has_its_examples() -> None:
    assert len(BLOCKS) >= 4
    assert len(FULL_BLOCKS) >= 4, "a minimal, a corridor, a Jackal and a moving-obstacle example"
    assert MINIMAL in FULL_BLOCKS, "the minimal example is the test's minimal scenario"


@pytest.mark.parametrize("block", FULL_BLOCKS, ids=[block_id(b) for b in FULL_BLOCKS])
def test_every_complete_example_parses(block: str) -> None:
    s = Scenario.from_toml(block, source="docs/scenario-format.md")
    assert Scenario.from_toml(s.to_toml()) == s


@pytest.mark.parametrize("block", FRAGMENTS, ids=[block_id(b) for b in FRAGMENTS])
def test_every_fragment_parses_inside_the_minimal_scenario(block: str) -> None:
    s = Scenario.from_toml(wrap(block))
    assert s != Scenario.from_toml(MINIMAL), "the fragment changes nothing"


def test_the_minimal_scenario_needs_each_of_its_parts() -> None:
    for key in MINIMAL_PARTS:
        text = "\n".join(v for k, v in MINIMAL_PARTS.items() if k != key)
        with pytest.raises(ScenarioError) as info:
            Scenario.from_toml(text)
        assert info.value.key == key or info.value.key.startswith(key + ".")


def test_the_error_example_is_what_the_command_line_prints(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    m = re.search(
        r"^```console\n\$ cat (\S+)\n(.*?)^\$ fuzzyavoid run \1\n(error: [^\n]*)\n"
        r"\$ echo \$\?\n(\d+)\n```$",
        TEXT,
        flags=re.M | re.S,
    )
    assert m, "the error example (cat FILE, fuzzyavoid run FILE, echo $?) is on the page"
    name, body, line, status = m.group(1), m.group(2), m.group(3), int(m.group(4))
    (tmp_path / name).write_text(body, encoding="utf-8")
    monkeypatch.chdir(tmp_path)
    assert main(["run", name]) == status == 2
    assert capsys.readouterr().err == line + "\n"
    # the page names the error the next run reports, once the first one is fixed
    nxt = re.search(r"the next run reports as `([^`]+)`", TEXT)
    assert nxt
    fixed = body.replace("radius = -0.3", "radius = 0.3")
    assert fixed != body
    with pytest.raises(ScenarioError) as info:
        Scenario.from_toml(fixed)
    assert str(info.value) == nxt.group(1)


# --------------------------------------------------------------------------------------------
# Every accepted key is documented

PROBE = "zz_not_a_key"

#: A scenario with every optional table and sub-table present, one obstacle of each kind.
OBSTACLES: dict[str, dict[str, Any]] = {
    "circle": {"center": [3.0, 3.0], "radius": 0.3, "velocity": [0.0, 0.1]},
    "box": {"center": [3.0, -3.0], "size": [0.4, 0.6], "angle_deg": 10.0},
    "polygon": {"points": [[5.0, 5.0], [6.0, 5.0], [6.0, 6.0]]},
    "segment": {"points": [[-3.0, -3.0], [-2.0, -3.0]]},
    "polyline": {"points": [[-3.0, 3.0], [-2.0, 3.0], [-2.0, 4.0]]},
}
FULL: dict[str, Any] = {
    "name": "full",
    "description": "every table",
    "robot": {"body_radius": 0.35, "arms": [{"side": "left"}, {"side": "right"}]},
    "controller": {"mode": "default", "departures": {"commit": False}},
    "motion": {"dt": 0.1},
    "sensor": {"blackout": [1.0, 2.0]},
    "safety": {"margin": 0.01},
    "navigation": {"planner": "grid"},
    "obstacles": [{"name": k, "kind": k, **v} for k, v in OBSTACLES.items()],
    "crowd": {"count": 2, "area": [-8.0, -8.0, -5.0, -5.0], "speed": [0.5, 1.0]},
    "start": {"position": [0.0, 0.0], "yaw_deg": 0.0},
    "goal": {"position": [2.0, 0.0]},
    "run": {"max_time": 10.0},
}
CIRCLES = {**FULL, "robot": {"circles": [{"center": [0.0, 0.0], "radius": 0.3}]}}

Path_ = tuple[Union[str, int], ...]


def key_path(path: Path_) -> str:
    """``("robot", "arms", 0, "side")`` -> ``robot.arms[0].side``."""
    out = ""
    for p in path:
        out += f"[{p}]" if isinstance(p, int) else (f".{p}" if out else p)
    return out


def allowed_keys(path: Path_, base: dict[str, Any] = FULL) -> set[str]:
    """The keys the parser accepts in the table at ``path`` of ``base``: put an unknown key
    there and read the "allowed keys" list of the error."""
    d = copy.deepcopy(base)
    table: Any = d
    for p in path:
        table = table[p]
    table[PROBE] = 1
    with pytest.raises(ScenarioError) as info:
        Scenario.from_dict(d)
    assert info.value.key == key_path((*path, PROBE))
    m = re.search(r"; allowed keys: (.*)$", info.value.problem)
    assert m, info.value.problem
    return set(m.group(1).split(", "))


#: (section heading on the page, what, table path, base scenario)
TABLES: list[tuple[str, str, Path_, dict[str, Any]]] = [
    ("Top level", "top level", (), FULL),
    ("`[robot]`", "robot", ("robot",), FULL),
    ("`[robot]`", "robot.arms[]", ("robot", "arms", 0), FULL),
    ("`[robot]`", "robot.circles[]", ("robot", "circles", 0), CIRCLES),
    ("`[controller]`", "controller", ("controller",), FULL),
    ("`[controller]`", "controller.departures", ("controller", "departures"), FULL),
    ("`[motion]`", "motion", ("motion",), FULL),
    ("`[sensor]`", "sensor", ("sensor",), FULL),
    ("`[safety]`", "safety", ("safety",), FULL),
    ("`[navigation]`", "navigation", ("navigation",), FULL),
    *(
        ("`[[obstacles]]`", f"obstacles, kind {k}", ("obstacles", i), FULL)
        for i, k in enumerate(OBSTACLES)
    ),
    ("`[crowd]`", "crowd", ("crowd",), FULL),
    ("`[start]`", "start", ("start",), FULL),
    ("`[goal]`", "goal", ("goal",), FULL),
    ("`[run]`", "run", ("run",), FULL),
]


def sections() -> dict[str, str]:
    """The page's ``## `` sections: heading -> text."""
    parts = re.split(r"^## ", TEXT, flags=re.M)[1:]
    return {p.split("\n", 1)[0].strip(): p for p in parts}


def documented_keys(section: str) -> set[str]:
    """The keys in the first column of the section's tables (`` `fov_deg` / `fov` `` is two)."""
    keys: set[str] = set()
    for line in section.splitlines():
        if line.startswith("| `"):
            keys.update(re.findall(r"`([^`]+)`", line.split("|")[1]))
    return keys


def test_the_probe_reads_the_parsers_own_key_lists() -> None:
    assert allowed_keys(()) == set(_TOP_KEYS)
    assert allowed_keys(("controller", "departures")) == set(DEPARTURES)
    assert len(DEPARTURES) == 12
    assert tuple(OBSTACLES) == tuple(_KIND_KEYS) and set(OBSTACLES) == set(OBSTACLE_KINDS)
    for i, kind in enumerate(OBSTACLES):
        assert allowed_keys(("obstacles", i)) == {"name", "kind", *_KIND_KEYS[kind]}


def with_a_section(keys: set[str]) -> set[str]:
    """The keys that have a section of their own (`` `[robot]` ``, `` `[[obstacles]]` ``)."""
    heads = sections()
    return {k for k in keys if f"`[{k}]`" in heads or f"`[[{k}]]`" in heads}


def test_every_table_has_its_section() -> None:
    headings = list(sections())
    wanted = list(dict.fromkeys(t[0] for t in TABLES))
    found = [h for h in headings if h in wanted]
    assert found == wanted, "one section per table, in file order"
    tables = with_a_section(set(_TOP_KEYS))
    assert tables == set(_TOP_KEYS) - {"name", "description"}
    in_order = [h.strip("`[]") for h in headings if h.strip("`[]") in tables]
    assert in_order == [k for k in _TOP_KEYS if k in tables], "sections in the parser's order"


@pytest.mark.parametrize(
    ("heading", "path", "base"), [(t[0], t[2], t[3]) for t in TABLES], ids=[t[1] for t in TABLES]
)
def test_every_accepted_key_is_a_row_of_its_section(
    heading: str, path: Path_, base: dict[str, Any]
) -> None:
    keys = allowed_keys(path, base)
    if not path:  # a table at the top level is documented by its own section
        keys -= with_a_section(keys)
    missing = keys - documented_keys(sections()[heading])
    assert not missing, f"keys the parser accepts but section {heading} does not list"


def test_every_documented_key_is_accepted() -> None:
    accepted: dict[str, set[str]] = {}
    for heading, _, path, base in TABLES:
        accepted.setdefault(heading, set()).update(allowed_keys(path, base))
    for heading, keys in accepted.items():
        extra = documented_keys(sections()[heading]) - keys
        assert not extra, f"section {heading} lists keys the parser rejects"


def test_every_angle_key_has_a_radian_twin() -> None:
    for _, what, path, base in TABLES:
        keys = allowed_keys(path, base)
        for k in keys:
            if k.endswith("_deg"):
                assert k[: -len("_deg")] in keys, f"{what}: {k} without its radian twin"


def test_every_obstacle_kind_is_named_in_its_section() -> None:
    text = sections()["`[[obstacles]]`"]
    for kind in OBSTACLE_KINDS:
        assert f"`{kind}`" in text


def test_what_to_dict_writes_is_accepted_and_documented() -> None:
    arms = allowed_keys(("robot", "arms", 0))
    circles = allowed_keys(("robot", "circles", 0), CIRCLES)
    for base in (FULL, CIRCLES):
        d = Scenario.from_dict(base).to_dict()
        assert set(d) == set(_TOP_KEYS)
        tables = ("robot", "controller", "motion", "sensor", "safety", "crowd", "start", "goal")
        for table in (*tables, "run"):
            assert set(d[table]) <= allowed_keys((table,), base), table
        for a in d["robot"].get("arms", []):
            assert set(a) <= arms
        for c in d["robot"].get("circles", []):
            assert set(c) <= circles
        assert set(d["controller"].get("departures", {})) <= set(DEPARTURES)
        for i, o in enumerate(d["obstacles"]):
            assert set(o) <= allowed_keys(("obstacles", i), base), o["kind"]
