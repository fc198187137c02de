"""Campaign files: the schema, the designs (grid, Latin hypercube) and the one-line errors."""

import math
import shutil
from pathlib import Path

import pytest

from bogiesim.errors import InputError
from bogiesim.models.io import campaign as cio

ROOT = Path(__file__).resolve().parents[4]
SCENARIO = ROOT / "scenarios" / "paper_suspended_bogie.yaml"


def _write(tmp_path, text, name="campaign.yaml"):
    path = tmp_path / name
    path.write_text(text.replace("BASE", str(SCENARIO)), encoding="utf-8")
    return path


def _load(tmp_path, text):
    return cio.load_campaign(_write(tmp_path, text))


def _refused(tmp_path, text, key, *problem):
    """The campaign is refused with one line naming the file, the key and the problem."""
    path = _write(tmp_path, text)
    with pytest.raises(InputError) as err:
        cio.load_campaign(path)
    msg = str(err.value)
    assert "\n" not in msg
    assert msg.startswith(str(path)), msg
    assert key in msg, msg
    for p in problem:
        assert p in msg, msg
    return msg


SMALLEST = """\
base scenario: BASE
vary:
  yaw damper scale [-]: [0.5, 1.0, 1.5]
compute: linear critical speed
"""


# -- the smallest file and the key kinds -----------------------------------------------------------


def test_smallest_campaign(tmp_path):
    c = _load(tmp_path, SMALLEST)
    assert c.points == (
        {"yaw damper scale [-]": 0.5},
        {"yaw damper scale [-]": 1.0},
        {"yaw damper scale [-]": 1.5},
    )
    assert c.parameter_keys == ("yaw damper scale [-]",)
    assert c.parameters[0].kind == "derived"
    assert c.compute.name == "linear critical speed"
    assert c.compute.quantities[0] == "critical_speed [km/h]"
    assert c.design.kind == "grid"
    assert c.base.name == "paper_suspended_bogie"


def test_base_scenario_relative_to_the_campaign_file(tmp_path):
    (tmp_path / "scenarios").mkdir()
    shutil.copy(SCENARIO, tmp_path / "scenarios" / "s.yaml")
    sub = tmp_path / "campaigns"
    sub.mkdir()
    c = cio.load_campaign(_write(sub, SMALLEST.replace("BASE", "../scenarios/s.yaml")))
    assert Path(c.base.file).resolve() == (tmp_path / "scenarios" / "s.yaml").resolve()


def test_key_kinds(tmp_path):
    c = _load(
        tmp_path,
        """\
base scenario: BASE
vary:
  bogie.mass [kg]: [15000.0]
  primary suspension.stiffness [N/m][0]: [3.0e7]
  conicity: [0.1]
  lateral damper scale [-]: [2.0]
  initial values.y [m]: [0.001]
  creep law: [linear]
  speed [km/h]: [80.0]
compute: time run
""",
    )
    kinds = {p.key: (p.kind, p.path, p.value_type) for p in c.parameters}
    assert kinds == {
        "bogie.mass [kg]": ("parameter set", "bogie.mass [kg]", "float"),
        "primary suspension.stiffness [N/m][0]": (
            "parameter set",
            "primary suspension.stiffness [N/m][0]",
            "float",
        ),
        "conicity": ("parameter set", "wheel rail.cone slope tan(lambda) [-]", "float"),
        "lateral damper scale [-]": ("derived", "lateral damper scale [-]", "float"),
        "initial values.y [m]": ("scenario", "initial values.y [m]", "float"),
        "creep law": ("scenario", "creep law", "str"),
        "speed [km/h]": ("speed", "speed [km/h]", "float"),
    }
    assert len(c.points) == 1 and c.speed_of(c.points[0]) == 80.0


def test_point_scenario_applies_the_values(tmp_path):
    c = _load(
        tmp_path,
        """\
base scenario: BASE
vary:
  bogie.mass [kg]: [15000.0, 16000.0]
  primary suspension.stiffness [N/m][1]: [5.0e6]
  conicity: [0.1]
  initial values.y [m]: [0.001]
  creep law: [linear]
compute: linear critical speed
""",
    )
    s = cio.point_scenario(c.base, c.parameters, c.points[1])
    p = s.load_parameters()
    base = c.base.load_parameters()
    assert p.bogie.mass == 16000.0
    # one entry of the vector changed, the others kept (from the parameter set file)
    assert p.primary_suspension.stiffness == (
        base.primary_suspension.stiffness[0],
        5.0e6,
        base.primary_suspension.stiffness[2],
    )
    assert p.wheel_rail.cone_slope == 0.1
    assert s.initial.y == 0.001 and s.initial.psi == c.base.initial.psi
    assert s.creep_law == "linear" and c.base.creep_law == "johnson_vermeulen"
    assert s.file == c.base.file


def test_derived_keys_and_aliases_agree_with_the_sweep():
    # the lists are repeated in the io layer (imports point down): they must not drift apart
    from bogiesim.models.analysis import sweep

    assert set(cio.DERIVED_KEYS) == set(sweep.DERIVED)
    assert cio.ALIASES == sweep.ALIASES


# -- values ----------------------------------------------------------------------------------------


def test_range_text_as_the_sweep_reads_it(tmp_path):
    from bogiesim.models.io import ranges

    c = _load(tmp_path, SMALLEST.replace("[0.5, 1.0, 1.5]", '"0:2:0.25"'))
    values = [p["yaw damper scale [-]"] for p in c.points]
    assert values == [0.0, 0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0]  # by hand
    # as `bogiesim sweep --values` reads it
    assert tuple(values) == ranges.parse_values("0:2:0.25", "--values")
    # a stepped mapping gives the same values as the text
    c = _load(tmp_path, SMALLEST.replace("[0.5, 1.0, 1.5]", "{from: 0, to: 2, step: 0.25}"))
    assert [p["yaw damper scale [-]"] for p in c.points] == values


def test_range_mappings(tmp_path):
    c = _load(tmp_path, SMALLEST.replace("[0.5, 1.0, 1.5]", "{from: 0.1, to: 0.5, step: 0.1}"))
    # 0.1 steps rounded to 12 decimals: 0.30000000000000004 prints as 0.3
    assert [p["yaw damper scale [-]"] for p in c.points] == [0.1, 0.2, 0.3, 0.4, 0.5]
    c = _load(tmp_path, SMALLEST.replace("[0.5, 1.0, 1.5]", "{from: 0.5, to: 1.5, points: 5}"))
    assert [p["yaw damper scale [-]"] for p in c.points] == [0.5, 0.75, 1.0, 1.25, 1.5]


def test_grid_order_first_parameter_slowest(tmp_path):
    c = _load(
        tmp_path,
        """\
base scenario: BASE
vary:
  yaw damper scale [-]: [0.5, 1.0]
  bogie.mass [kg]: [15000, 16000, 17000]
compute: linear critical speed
""",
    )
    y, m = "yaw damper scale [-]", "bogie.mass [kg]"
    assert list(c.points) == [
        {y: 0.5, m: 15000.0},
        {y: 0.5, m: 16000.0},
        {y: 0.5, m: 17000.0},
        {y: 1.0, m: 15000.0},
        {y: 1.0, m: 16000.0},
        {y: 1.0, m: 17000.0},
    ]


def test_time_run_adds_the_scenario_speeds_as_the_last_axis(tmp_path):
    c = _load(
        tmp_path,
        SMALLEST.replace("linear critical speed", "time run").replace(
            "[0.5, 1.0, 1.5]", "[0.5, 1.0]"
        ),
    )
    assert c.parameter_keys == ("yaw damper scale [-]", "speed [km/h]")
    assert c.parameters[-1].implicit
    speeds = list(c.base.speeds)  # the scenario's 50, 100, 150, 200 km/h
    assert [p["speed [km/h]"] for p in c.points] == speeds * 2
    assert [p["yaw damper scale [-]"] for p in c.points] == [0.5] * 4 + [1.0] * 4
    # points that differ only in speed are one group (one model build)
    assert len({c.group_of(p) for p in c.points}) == 2


def test_latin_hypercube_is_stratified_and_reproducible(tmp_path):
    text = """\
base scenario: BASE
vary:
  yaw damper scale [-]: {from: 0.5, to: 2.0}
  bogie.mass [kg]: {from: 14000, to: 18000}
  lateral damper scale [-]: [0.5, 1.0, 2.0]
design:
  latin hypercube: {points: 40, seed: 7}
compute: linear critical speed
"""
    c = _load(tmp_path, text)
    assert len(c.points) == 40
    n = 40
    for key, lo, hi in (("yaw damper scale [-]", 0.5, 2.0), ("bogie.mass [kg]", 14000, 18000)):
        x = [p[key] for p in c.points]
        assert all(lo <= v < hi for v in x)
        # the defining property (McKay et al. 1979): exactly one point in each of the n slices
        assert sorted(math.floor((v - lo) / (hi - lo) * n) for v in x) == list(range(n))
    counts = [sum(p["lateral damper scale [-]"] == v for p in c.points) for v in (0.5, 1.0, 2.0)]
    # levels get n/3 = 13.3 points each, give or take one (a slice can straddle two levels)
    assert all(abs(k - n / 3) <= 1 for k in counts), counts
    again = _load(tmp_path, text)
    assert again.points == c.points and again.sha256 == c.sha256
    other = _load(tmp_path, text.replace("seed: 7", "seed: 8"))
    assert other.points != c.points and other.sha256 != c.sha256


def test_identity_follows_the_file_content(tmp_path):
    a = _load(tmp_path, SMALLEST)
    b = cio.load_campaign(_write(tmp_path, SMALLEST, "copy.yaml"))
    assert a.sha256 == b.sha256  # the same content elsewhere: the same campaign
    c = _load(tmp_path, SMALLEST + "# a comment\n")
    assert c.sha256 != a.sha256  # any edit: another campaign (its journal is refused)


def test_compute_options(tmp_path):
    c = _load(
        tmp_path,
        SMALLEST.replace(
            "compute: linear critical speed",
            """\
compute:
  linear critical speed:
    model: reduced
    creep law: johnson_vermeulen
    speeds [km/h]: "100:500:10"
""",
        ),
    )
    assert c.compute.model == "reduced" and c.compute.creep_law == "johnson_vermeulen"
    assert c.compute.speeds_kmh[:3] == (100.0, 110.0, 120.0) and len(c.compute.speeds_kmh) == 41
    c = _load(
        tmp_path,
        SMALLEST.replace(
            "compute: linear critical speed",
            """\
compute:
  time run:
    quantities: ["max_wheelset_lateral [m]", stable]
""",
        ),
    )
    # the chosen quantities in the schema's order
    assert c.compute.quantities == ("stable", "max_wheelset_lateral [m]")


# -- bad files -------------------------------------------------------------------------------------


def test_unknown_parameter_suggests(tmp_path):
    _refused(
        tmp_path,
        SMALLEST.replace("yaw damper scale [-]", "yaw damper scal [-]"),
        "vary.yaw damper scal [-]",
        "unknown parameter",
        "Best matches are",
        "'yaw damper scale [-]'",
    )
    _refused(
        tmp_path,
        SMALLEST.replace("yaw damper scale [-]", "bogie.mas [kg]"),
        "vary.bogie.mas [kg]",
        "Best matches are",
        "'bogie.mass [kg]'",
    )


def test_a_vector_needs_an_entry(tmp_path):
    _refused(
        tmp_path,
        SMALLEST.replace("yaw damper scale [-]", "primary suspension.stiffness [N/m]"),
        "vary.primary suspension.stiffness [N/m]",
        "vector of 3 numbers",
        "primary suspension.stiffness [N/m][0]",
    )


def test_speeds_list_is_not_a_parameter(tmp_path):
    _refused(
        tmp_path,
        SMALLEST.replace("yaw damper scale [-]", "speeds [km/h]").replace(
            "linear critical speed", "time run"
        ),
        "vary.speeds [km/h]",
        "'speed [km/h]'",
    )


def test_speed_with_a_critical_speed(tmp_path):
    _refused(
        tmp_path,
        SMALLEST.replace("yaw damper scale [-]: [0.5, 1.0, 1.5]", "speed [km/h]: [50, 100]"),
        "vary.speed [km/h]",
        "searches the speed itself",
        "'speeds [km/h]'",
    )


@pytest.mark.parametrize(
    "values, problem",
    [
        ("[]", "empty list"),
        ('"2:0:0.25"', "needs TO > FROM and STEP > 0"),
        ('"0:2:-0.25"', "needs TO > FROM and STEP > 0"),
        ("{from: 2, to: 1, step: 0.5}", "empty range"),
        ("{from: 1, to: 1, points: 3}", "empty range"),
    ],
)
def test_empty_ranges(tmp_path, values, problem):
    _refused(
        tmp_path, SMALLEST.replace("[0.5, 1.0, 1.5]", values), "vary.yaw damper scale [-]", problem
    )


def test_zero_points(tmp_path):
    _refused(
        tmp_path,
        SMALLEST.replace("  yaw damper scale [-]: [0.5, 1.0, 1.5]\n", "").replace(
            "vary:", "vary: {}"
        ),
        "vary",
        "zero points",
    )
    _refused(
        tmp_path,
        SMALLEST + "design:\n  latin hypercube: {points: 0, seed: 1}\n",
        "design.latin hypercube.points",
        "0 points",
    )


def test_parameter_varied_twice(tmp_path):
    # an alias and its key path
    _refused(
        tmp_path,
        SMALLEST.replace(
            "vary:\n", "vary:\n  conicity: [0.05]\n  wheel rail.cone slope tan(lambda) [-]: [0.1]\n"
        ),
        "vary.wheel rail.cone slope tan(lambda) [-]",
        "varied twice",
        "'conicity'",
    )
    # the same path written with other blanks
    _refused(
        tmp_path,
        SMALLEST.replace(
            "vary:\n", "vary:\n  bogie.mass [kg]: [15000]\n  bogie . mass [kg]: [16000]\n"
        ),
        "vary.bogie . mass [kg]",
        "varied twice",
    )
    # the very same key twice: refused by the YAML reader
    _refused(
        tmp_path,
        SMALLEST.replace("vary:\n", "vary:\n  yaw damper scale [-]: [2.0]\n"),
        "duplicate key 'yaw damper scale [-]'",
    )


def test_unknown_compute(tmp_path):
    _refused(
        tmp_path,
        SMALLEST.replace("linear critical speed", "linear critcal speed"),
        "compute",
        "unknown computation",
        "Best matches are 'linear critical speed'",
    )
    _refused(
        tmp_path,
        SMALLEST.replace(
            "compute: linear critical speed", "compute:\n  time run:\n    modle: reduced\n"
        ),
        "compute.time run.modle",
        "unknown option",
        "'model'",
    )
    _refused(
        tmp_path,
        SMALLEST.replace(
            "compute: linear critical speed", "compute:\n  time run:\n    quantities: [stabel]\n"
        ),
        "compute.time run.quantities",
        "Best matches are 'stable'",
    )


def test_other_bad_files(tmp_path):
    _refused(tmp_path, SMALLEST + "desing: grid\n", "desing", "Best matches are 'design'")
    _refused(
        tmp_path, SMALLEST.replace("base scenario: BASE\n", ""), "base scenario", "missing key"
    )
    _refused(tmp_path, SMALLEST.replace("BASE", "no_such.yaml"), "base scenario", "no such file")
    _refused(
        tmp_path,
        SMALLEST + "design: latin hypercub\n",
        "design",
        "Best matches are 'latin hypercube'",
    )
    _refused(
        tmp_path,
        SMALLEST + "design:\n  latin hypercube: {points: 10}\n",
        "design.latin hypercube.seed",
        "missing key",
    )
    _refused(
        tmp_path,
        SMALLEST.replace("[0.5, 1.0, 1.5]", "{from: 0.5, to: 1.5}"),
        "vary.yaw damper scale [-]",
        "needs design: {latin hypercube",
    )
    _refused(
        tmp_path,
        SMALLEST.replace("[0.5, 1.0, 1.5]", "1.0"),
        "vary.yaw damper scale [-]",
        "single value belongs in the base scenario",
    )
    _refused(
        tmp_path,
        SMALLEST.replace("[0.5, 1.0, 1.5]", "[0.5, 0.5]"),
        "vary.yaw damper scale [-]",
        "must not repeat",
    )
    _refused(
        tmp_path,
        SMALLEST.replace("[0.5, 1.0, 1.5]", "[0.5, fast]"),
        "vary.yaw damper scale [-][1]",
        "finite number",
    )
    _refused(
        tmp_path,
        SMALLEST.replace("[0.5, 1.0, 1.5]", "[-1.0]"),
        "vary.yaw damper scale [-]",
        "non-negative",
    )


def test_values_the_parameter_set_or_scenario_reject(tmp_path):
    _refused(
        tmp_path,
        SMALLEST.replace("yaw damper scale [-]: [0.5, 1.0, 1.5]", "bogie.mass [kg]: [15000, -1]"),
        "vary.bogie.mass [kg]",
        "value -1.0",
        "must be positive",
    )
    _refused(
        tmp_path,
        SMALLEST.replace("yaw damper scale [-]: [0.5, 1.0, 1.5]", "model: [reduced, redcued]"),
        "vary.model",
        "value 'redcued'",
        "Best matches are 'reduced'",
    )
    _refused(
        tmp_path,
        SMALLEST.replace(
            "yaw damper scale [-]: [0.5, 1.0, 1.5]", "initial values.y [m]: [0.001, 0.02]"
        ),
        "vary.initial values.y [m]",
        "flange clearance",
    )
    _refused(
        tmp_path,
        SMALLEST.replace("yaw damper scale [-]: [0.5, 1.0, 1.5]", 'creep law: "0:1:0.5"'),
        "vary.creep law",
        "must be a list",
    )


# -- a campaign without a file (bogiesim sweep) ------------------------------------------------------


def test_one_parameter_campaign_matches_the_file_with_one_list(tmp_path):
    from bogiesim.models.io.scenario import load_scenario

    text = SMALLEST.replace("yaw damper scale [-]", "conicity").replace(
        "0.5, 1.0, 1.5", "0.05, 0.1, 0.15"
    )
    from_file = _load(tmp_path, text)
    sweep = cio.one_parameter_campaign(
        load_scenario(SCENARIO), "conicity", [0.05, 0.1, 0.15], from_file.compute
    )
    assert sweep.parameters == from_file.parameters  # the alias resolved the same way
    assert sweep.parameters[0].path == "wheel rail.cone slope tan(lambda) [-]"
    assert sweep.points == from_file.points and sweep.file == str(SCENARIO)
    again = cio.one_parameter_campaign(
        load_scenario(SCENARIO), "conicity", [0.05, 0.1, 0.15], from_file.compute
    )
    assert again.sha256 == sweep.sha256  # an identity that follows the inputs
    other = cio.one_parameter_campaign(
        load_scenario(SCENARIO), "conicity", [0.05, 0.1], from_file.compute
    )
    assert other.sha256 != sweep.sha256
    with pytest.raises(InputError, match="Best matches are 'conicity'"):
        cio.one_parameter_campaign(load_scenario(SCENARIO), "conicty", [0.05], from_file.compute)
    with pytest.raises(InputError, match="zero points"):
        cio.one_parameter_campaign(load_scenario(SCENARIO), "conicity", [], from_file.compute)


def test_a_traction_base_scenario_takes_time_runs_only(tmp_path):
    # the critical speeds work about pure rolling (docs/creep.md, "Traction and braking")
    traction = ROOT / "scenarios" / "traction_wet_rail.yaml"
    text = SMALLEST.replace("BASE", str(traction))
    _refused(tmp_path, text, "compute", "'linear critical speed'", "traction: block", "time run")
    c = _load(tmp_path, text.replace("compute: linear critical speed", "compute: time run"))
    assert c.compute.name == "time run"
