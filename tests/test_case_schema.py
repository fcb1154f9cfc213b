"""The case schema: valid cases load, every kind of mistake is rejected naming its dotted key."""

import ast
import copy
import json
import math
import tomllib
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st
from throughflow.case import Case, CaseError, case_from_dict, case_keys, load_case
from throughflow.runner import output_times, physics_settings
from throughflow.setups import SETUPS

ROOT = Path(__file__).resolve().parents[1]
CASE_FILES = sorted((ROOT / "cases").glob("*.toml"))

MINIMAL = {
    "case": {"name": "tiny", "dimension": 1, "units": "nondimensional"},
    "time": {"end": 0.2, "output_interval": 0.05},
    "setup": {"kind": "shock_tube", "left": {"rho": 1.0, "p": 1.0},
              "right": {"rho": 0.125, "p": 0.1}},
}


def minimal(**changes: dict) -> dict:
    """MINIMAL with some tables updated (a value of None deletes the key)."""
    data = copy.deepcopy(MINIMAL)
    for table, values in changes.items():
        for key, value in values.items():
            if value is None:
                data[table].pop(key, None)
            else:
                data.setdefault(table, {})[key] = value
    return data


def rejected(data: dict, overrides: tuple[str, ...] = ()) -> CaseError:
    with pytest.raises(CaseError) as info:
        case_from_dict(data, overrides)
    message = str(info.value)
    assert "\n" not in message, "the message must be one paragraph"
    return info.value


# --- valid cases -------------------------------------------------------------------------

@pytest.mark.parametrize("path", CASE_FILES, ids=[p.stem for p in CASE_FILES])
def test_every_case_file_validates(path: Path) -> None:
    case = load_case(path)
    assert case.case.units  # stated in every case file
    assert case.setup.kind in SETUPS


def test_case_files_exist_for_each_setup() -> None:
    kinds = {load_case(path).setup.kind for path in CASE_FILES}
    assert kinds == set(SETUPS)


def test_defaults_are_filled_in() -> None:
    case = case_from_dict(MINIMAL)
    assert case.gas.gamma == 1.4 and case.gas.gas_constant == 1.0
    assert case.physics.kernel_correction == "none"
    assert case.physics.artificial_viscosity is None  # absent table: term off
    assert case.time_step.cfl == 0.25 and math.isinf(case.time_step.dt_max)
    assert case.setup.n_left == 400 and case.setup.smoothing_ratio == 1.5
    assert case.output.snapshots and case.output.paraview and case.output.plots
    assert case.run.threads == 0
    assert case.time.progress_every_steps == 50


def test_sod_case_is_the_issue_s_sod() -> None:
    case = load_case(ROOT / "cases" / "sod.toml")
    assert case.gas.gamma == 1.4 and case.time.end == 0.2
    assert (case.setup.left.rho, case.setup.left.p) == (1.0, 1.0)
    assert (case.setup.right.rho, case.setup.right.p) == (0.125, 0.1)
    assert case.physics.artificial_viscosity.alpha == 1.0
    assert case.physics.artificial_viscosity.beta == 2.0
    assert case.physics.kernel_correction == "none"


def test_resolved_case_round_trips_through_json() -> None:
    case = load_case(ROOT / "cases" / "sod.toml")
    again = Case.model_validate(json.loads(json.dumps(case.to_dict())))
    assert again == case


# --- rejected cases ----------------------------------------------------------------------

def test_a_run_folders_case_json_loads_back_with_its_overrides(tmp_path) -> None:
    case = load_case(ROOT / "cases" / "sod.toml", ["time.end=0.1", "physics.repulsion.zeta=0.05"])
    path = tmp_path / "case.json"
    path.write_text(json.dumps(case.to_dict()))
    assert load_case(path).to_dict() == case.to_dict()
    path.write_text("[case]\nname = 'a TOML file named .json'\n")
    with pytest.raises(CaseError, match="not valid JSON.*give the TOML"):
        load_case(path)
    path.write_text("[1, 2]")
    with pytest.raises(CaseError, match="holds no tables"):
        load_case(path)


def test_unknown_key_suggests_the_close_match() -> None:
    error = rejected(minimal(physics={"alfa": 1.0}))
    assert error.keys == ["physics.alfa"]
    assert "did you mean 'physics.artificial_viscosity.alpha'" in str(error)


def test_unknown_key_in_setup_is_named_without_the_union_tag() -> None:
    error = rejected(minimal(setup={"nleft": 100}))
    assert error.keys == ["setup.nleft"]
    assert "did you mean 'setup.n_left'" in str(error)


def test_unknown_table_is_rejected() -> None:
    error = rejected({**MINIMAL, "outputs": {"plots": False}})
    assert error.keys == ["outputs"]
    assert "did you mean 'output'" in str(error)


@pytest.mark.parametrize("table, key", [("case", "units"), ("case", "name"), ("time", "end"),
                                        ("time", "output_interval"), ("setup", "left")])
def test_missing_key_is_named(table: str, key: str) -> None:
    error = rejected(minimal(**{table: {key: None}}))
    assert f"{table}.{key}" in error.keys
    assert f"{table}.{key}" in str(error)


def test_missing_table_is_named() -> None:
    data = copy.deepcopy(MINIMAL)
    del data["time"]
    error = rejected(data)
    assert error.keys == ["time"] and "[time]" in str(error)


def test_out_of_range_message_says_the_fix() -> None:
    error = rejected(minimal(time={"end": -1}))
    assert error.keys == ["time.end"]
    assert str(error).endswith(
        "time.end = -1 must be > 0: set time.end to the simulated end time, e.g. 0.2.")


@pytest.mark.parametrize("table, key, value", [
    ("gas", "gamma", 1.0),
    ("time_step", "cfl", 1.5),
    ("time_step", "cfl", 0.0),
    ("physics", "kernel_correction", "bonet-lok"),
    ("physics", "kernel", "wendland"),
    ("run", "threads", -1),
    ("output", "snapshot_every", 0),
    ("setup", "n_left", 2),
    ("case", "dimension", 4),
])
def test_out_of_range_values_are_rejected(table: str, key: str, value: object) -> None:
    error = rejected(minimal(**{table: {key: value}}))
    assert error.keys == [f"{table}.{key}"]
    assert "set " in str(error)  # every message ends with the fix


@pytest.mark.parametrize("table, key, value", [
    ("time", "end", "0.2"),
    ("setup", "n_left", 50.0),
    ("output", "plots", 1),
    ("case", "name", 3),
])
def test_wrong_types_are_rejected(table: str, key: str, value: object) -> None:
    error = rejected(minimal(**{table: {key: value}}))
    assert error.keys == [f"{table}.{key}"]
    assert "must be" in str(error)


def test_nested_table_keys_are_dotted() -> None:
    error = rejected(minimal(setup={"left": {"rho": -1.0, "p": 1.0}}))
    assert error.keys == ["setup.left.rho"]


def test_optional_table_needs_its_required_keys() -> None:
    error = rejected(minimal(physics={"repulsion": {"exponent": 2.0}}))
    assert error.keys == ["physics.repulsion.zeta"]


def test_unknown_setup_kind_lists_the_kinds() -> None:
    error = rejected(minimal(setup={"kind": "shocktube"}))
    assert error.keys == ["setup.kind"]
    assert 'did you mean "shock_tube"' in str(error)


def test_several_problems_are_reported_together() -> None:
    error = rejected(minimal(time={"end": -1.0}, gas={"gamma": 0.5}))
    assert set(error.keys) == {"time.end", "gas.gamma"}


@pytest.mark.parametrize("changes, key", [
    ({"time": {"output_interval": 0.5}}, "time.output_interval"),
    ({"case": {"dimension": 2}}, "case.dimension"),
    ({"time_step": {"dt_min": 1.0, "dt_max": 0.1}}, "time_step.dt_min"),
    ({"setup": {"left_lo": -2.0}}, "setup.left_lo"),
    ({"physics": {"wall_density": "fluid_shepard"}}, "physics.wall_density"),
    ({"physics": {"wall_density": "fluid_linear"}}, "physics.wall_density"),
    ({"physics": {"wall_proximity": 0.2}}, "physics.wall_proximity"),
    ({"physics": {"wall_normal_velocity": "kept"}}, "physics.wall_normal_velocity"),
])
def test_cross_table_checks(changes: dict, key: str) -> None:
    error = rejected(minimal(**changes))
    assert error.keys == [key]


@pytest.mark.parametrize("wall_density", ["fluid_shepard", "fluid_linear"])
def test_the_fluid_density_walls_with_the_contact_force_are_accepted(wall_density) -> None:
    data = minimal(physics={"wall_density": wall_density,
                            "wall_contact": {"strength": 4.0, "range": 0.9}})
    assert case_from_dict(data, ()).physics.wall_density == wall_density


def test_the_proximity_weight_goes_with_the_shepard_wall() -> None:
    data = minimal(physics={"wall_density": "fluid_shepard", "wall_proximity": 0.2,
                            "wall_contact": {"strength": 4.0, "range": 0.9}})
    assert case_from_dict(data, ()).physics.wall_proximity == 0.2
    error = rejected(minimal(physics={"wall_density": "fluid_shepard", "wall_proximity": 1.5,
                                      "wall_contact": {"strength": 4.0, "range": 0.9}}))
    assert error.keys == ["physics.wall_proximity"]


def test_shear_wave_requires_physical_viscosity() -> None:
    data = tomllib.loads((ROOT / "cases" / "shear_wave.toml").read_text())
    del data["physics"]["physical_viscosity"]
    error = rejected(data)
    assert error.keys == ["physics.physical_viscosity"]


def test_viscous_form_is_the_paper_s_unless_morris_is_asked_for() -> None:
    data = tomllib.loads((ROOT / "cases" / "shear_wave.toml").read_text())
    assert case_from_dict(data, ()).physics.physical_viscosity.form == "paper"
    morris = case_from_dict(data, ("physics.physical_viscosity.form=morris",))
    assert morris.physics.physical_viscosity.form == "morris"
    error = rejected(data, ("physics.physical_viscosity.form=monaghan",))
    assert error.keys == ["physics.physical_viscosity.form"]
    assert "'paper'" in str(error) and "'morris'" in str(error)


def test_acoustic_wave_output_interval_must_resolve_the_phase() -> None:
    error = rejected(tomllib.loads((ROOT / "cases" / "acoustic_wave.toml").read_text()),
                     ("time.output_interval=0.5",))
    assert error.keys == ["time.output_interval"]


def test_bad_toml_is_a_case_error(tmp_path: Path) -> None:
    path = tmp_path / "bad.toml"
    path.write_text("[case\nname = 'x'\n")
    with pytest.raises(CaseError, match="not valid TOML"):
        load_case(path)


def test_missing_file_is_a_case_error(tmp_path: Path) -> None:
    with pytest.raises(CaseError, match="cannot read"):
        load_case(tmp_path / "absent.toml")


# --- overrides -----------------------------------------------------------------------------

def test_overrides_are_parsed_as_toml_literals() -> None:
    case = case_from_dict(MINIMAL, ["time.end=0.1", 'physics.kernel_correction="bonet_lok"',
                                    "output.plots=false", "setup.n_left=50"])
    assert case.time.end == 0.1 and case.physics.kernel_correction == "bonet_lok"
    assert case.output.plots is False and case.setup.n_left == 50


def test_override_string_without_quotes_is_a_string() -> None:
    case = case_from_dict(MINIMAL, ["physics.kernel_correction=bonet_lok"])
    assert case.physics.kernel_correction == "bonet_lok"


def test_override_can_switch_a_term_on() -> None:
    case = case_from_dict(MINIMAL, ["physics.repulsion.zeta=0.2"])
    assert case.physics.repulsion.zeta == 0.2 and case.physics.repulsion.exponent == 1.0


@pytest.mark.parametrize("override, key", [
    ("physics.alfa=1", "physics.alfa"),
    ("time.ned=0.1", "time.ned"),
    ("nosuch.table=1", "nosuch.table"),
])
def test_override_to_unknown_key_is_an_error(override: str, key: str) -> None:
    error = rejected(MINIMAL, (override,))
    assert error.keys == [key]


def test_override_through_a_value_is_an_error() -> None:
    error = rejected(MINIMAL, ("time.end.x=1",))
    assert error.keys == ["time.end.x"]


def test_override_without_equals_is_an_error() -> None:
    error = rejected(MINIMAL, ("time.end",))
    assert "key=value" in str(error)


def test_override_goes_through_the_same_checks() -> None:
    error = rejected(MINIMAL, ("time.end=-0.5",))
    assert error.keys == ["time.end"] and "(from --set)" in str(error)


@given(end=st.floats(min_value=1e-6, max_value=1e6), fraction=st.floats(0.01, 1.0))
def test_any_positive_end_with_a_shorter_interval_loads(end: float, fraction: float) -> None:
    case = case_from_dict(minimal(time={"end": end, "output_interval": end * fraction}))
    times = output_times(case.time.end, case.time.output_interval)
    assert times[-1] == end and all(b > a for a, b in zip(times, times[1:], strict=False))


@given(end=st.one_of(st.floats(max_value=0.0, allow_nan=False), st.just(float("nan"))))
def test_any_non_positive_end_is_rejected(end: float) -> None:
    error = rejected(minimal(time={"end": end}))
    assert "time.end" in error.keys


# --- documentation and the contract with the core -----------------------------------------

def test_every_key_is_documented() -> None:
    docs = (ROOT / "docs" / "cases.md").read_text()
    for kind in SETUPS:
        for key in case_keys(kind):
            documented = f"`{key}`" in docs or f"`[{key}]`" in docs  # tables as `[case]`
            assert documented, f"docs/cases.md does not document `{key}`"


def _typed_dict_keys(stub: ast.Module, name: str) -> set[str]:
    for node in stub.body:
        if isinstance(node, ast.ClassDef) and node.name == name:
            return {item.target.id for item in node.body if isinstance(item, ast.AnnAssign)}
    raise AssertionError(f"{name} not in _core.pyi")


def test_physics_settings_match_the_core_stub() -> None:
    stub = ast.parse((ROOT / "python" / "throughflow" / "_core.pyi").read_text())
    case = case_from_dict(MINIMAL, ["physics.artificial_viscosity.alpha=1",
                                    "physics.artificial_viscosity.beta=2",
                                    "physics.physical_viscosity.mu=0.1",
                                    "physics.repulsion.zeta=0.1"])
    settings = physics_settings(case)
    assert set(settings) == _typed_dict_keys(stub, "PhysicsSettings")
    assert set(settings["time_step"]) == _typed_dict_keys(stub, "TimeStepSettings")
    for name, typed in [("artificial_viscosity", "ArtificialViscositySettings"),
                        ("physical_viscosity", "PhysicalViscositySettings"),
                        ("repulsion", "RepulsionSettings")]:
        assert set(settings[name]) == _typed_dict_keys(stub, typed)
    assert math.isfinite(settings["time_step"]["dt_max"])  # inf becomes a large float


def test_absent_terms_are_none_in_the_settings() -> None:
    settings = physics_settings(case_from_dict(MINIMAL))
    assert settings["artificial_viscosity"] is None
    assert settings["physical_viscosity"] is None and settings["repulsion"] is None


def test_heat_conduction_takes_its_conductivity_from_the_viscosity() -> None:
    # K = k / c_v = gamma mu / Pr (physics/heat_conduction.rs); the stub names the key.
    stub = ast.parse((ROOT / "python" / "throughflow" / "_core.pyi").read_text())
    case = case_from_dict(MINIMAL, ["physics.physical_viscosity.mu=0.025",
                                    "physics.heat_conduction.prandtl=0.71"])
    settings = physics_settings(case)
    assert set(settings["heat_conduction"]) == _typed_dict_keys(stub, "HeatConductionSettings")
    assert settings["heat_conduction"]["conductivity"] == pytest.approx(
        case.gas.gamma * 0.025 / 0.71, rel=1e-15)
    assert physics_settings(case_from_dict(MINIMAL))["heat_conduction"] is None


def test_heat_conduction_without_a_viscosity_says_the_fix() -> None:
    error = rejected(minimal(physics={"heat_conduction": {"prandtl": 0.71}}))
    assert error.keys == ["physics.heat_conduction"]
    assert "[physics.physical_viscosity]" in str(error)


def test_density_diffusion_form_is_molteni_colagrossi_s_unless_asked_for() -> None:
    data = tomllib.loads((ROOT / "cases" / "cylinder_re40_nonreflecting.toml").read_text())
    case = case_from_dict(data, ())
    assert case.physics.density_diffusion.form == "density"
    assert physics_settings(case)["density_diffusion"]["form"] == "density"
    changed = case_from_dict(data, ("physics.density_diffusion.form=pressure_isentropic",))
    assert physics_settings(changed)["density_diffusion"]["form"] == "pressure_isentropic"
    error = rejected(data, ("physics.density_diffusion.form=entropy",))
    assert error.keys == ["physics.density_diffusion.form"]


def test_the_pressure_form_of_the_diffusion_is_refused_in_a_duct() -> None:
    from throughflow.runner import new_simulation

    case = load_case(ROOT / "cases" / "nozzle_subsonic.toml",
                     ["physics.density_diffusion.delta=0.1",
                      "physics.density_diffusion.form=pressure_isentropic"])
    with pytest.raises(ValueError, match="pressure_isentropic.*duct"):
        new_simulation(case, case.setup_spec.make_initial(case), 1)
    allowed = load_case(ROOT / "cases" / "nozzle_subsonic.toml",
                        ["physics.density_diffusion.delta=0.1",
                         "physics.density_diffusion.form=density"])
    new_simulation(allowed, allowed.setup_spec.make_initial(allowed), 1)


def test_the_kept_normal_velocity_goes_with_the_mirror_points() -> None:
    path = ROOT / "cases" / "cylinder_re40_fine_wendland.toml"
    kept = 'physics.wall_normal_velocity="kept"'
    case = load_case(path, ['setup.wall_velocity="mirror"', kept])
    assert case.physics.wall_normal_velocity == "kept"
    with pytest.raises(CaseError) as info:
        load_case(path, [kept])
    assert info.value.keys == ["physics.wall_normal_velocity"]
    assert 'setup.wall_velocity = "mirror"' in str(info.value)
