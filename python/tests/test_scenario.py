"""`wmr.Scenario`: loading, TOML round trips, item access by `[tune]` paths, refusals naming
the field, pickling; `wmr.plugins()` and `wmr.builtins()` against `wmr list`."""

import pickle
import re
import subprocess

import pytest

import wmr


def test_builtin_round_trips_through_toml_as_wmr_show_prints_it(wmr_bin):
    shown = subprocess.run(
        [str(wmr_bin), "show", "paper-asmdc"], capture_output=True, text=True, check=True
    ).stdout
    s = wmr.Scenario.builtin("paper-asmdc")
    assert s.to_toml() == shown
    assert wmr.Scenario.from_toml(shown) == s
    assert s.name == "paper-asmdc"


def test_from_file_reads_a_scenario(tmp_path):
    path = tmp_path / "s.toml"
    path.write_text(wmr.Scenario.builtin("paper-smdc").to_toml())
    assert wmr.Scenario.from_file(path) == wmr.Scenario.builtin("paper-smdc")
    with pytest.raises(OSError):
        wmr.Scenario.from_file(tmp_path / "missing.toml")


def test_item_access_reads_and_edits_by_tune_paths():
    s = wmr.Scenario.builtin("paper-asmdc")
    assert s["dynamic.rho"] == [50.0, 50.0]
    assert s["kinematic"]["k2"] == 25.0
    assert s["disturbances[0].level"] == "acceleration"
    s["dynamic.rho"] = [60.0, 60.0]
    assert s["dynamic.rho"] == [60.0, 60.0]
    s["dynamic.rho[1]"] = 70.0
    assert s["dynamic.rho"] == [60.0, 70.0]
    s["kinematic.k1"] = 12.0
    s.validate()
    assert "k1 = 12.0" in s.to_toml()
    copy = s.copy()
    copy["kinematic.k1"] = 13.0
    assert s["kinematic.k1"] == 12.0


def test_item_access_to_a_missing_field_names_what_is_there():
    s = wmr.Scenario.builtin("paper-asmdc")
    with pytest.raises(KeyError, match="no field `dynamic.nope`"):
        s["dynamic.nope"]
    with pytest.raises(KeyError, match="no field `nope`"):
        s["nope.x"] = 1.0


def test_a_refused_edit_raises_config_error_naming_the_field_on_run():
    s = wmr.Scenario.builtin("paper-asmdc")
    s["dynamic.eps"] = [0.05, -1.0]
    with pytest.raises(wmr.ConfigError) as info:
        wmr.run(s)
    assert info.value.field == "dynamic.eps[1]"
    assert isinstance(info.value, ValueError)


def test_a_wrong_type_raises_config_error_naming_the_field():
    s = wmr.Scenario.builtin("paper-asmdc")
    s["sim.t_end"] = "long"
    with pytest.raises(wmr.ConfigError) as info:
        s.validate()
    assert info.value.field == "sim.t_end"


def test_a_scalar_for_an_array_names_the_field_and_its_line():
    s = wmr.Scenario.builtin("paper-asmdc")
    s["dynamic.rho"] = 80.0  # ASMDC's rho has one value per channel
    with pytest.raises(wmr.ConfigError, match="an array of length 2") as info:
        s.validate()
    assert info.value.field == "dynamic.rho"
    assert "line " in str(info.value)


def test_from_toml_refusals_name_the_field():
    text = wmr.Scenario.builtin("paper-smdc").to_toml()
    with pytest.raises(wmr.ConfigError) as info:
        wmr.Scenario.from_toml(text.replace("t_end = 30.0", "t_end = 30.0005"))
    assert info.value.field == "sim.t_end"
    with pytest.raises(wmr.ConfigError) as info:
        wmr.Scenario.from_toml(text.replace("k1 = 10.0", "k1 = 10.0\nk9 = 1.0"))
    assert "k9" in str(info.value)


def test_an_unknown_builtin_lists_the_known_ones():
    with pytest.raises(ValueError, match="paper-asmdc"):
        wmr.Scenario.builtin("paper")


def test_a_scenario_pickles_with_its_edits():
    s = wmr.Scenario.builtin("paper-asmdc")
    s["dynamic.rho"] = 61.0
    back = pickle.loads(pickle.dumps(s))
    assert back == s
    assert back["dynamic.rho"] == 61.0


def test_plugins_and_builtins_are_what_wmr_list_shows(wmr_bin):
    listed = subprocess.run(
        [str(wmr_bin), "list"], capture_output=True, text=True, check=True
    ).stdout
    plugins = wmr.plugins()
    assert len(plugins) == len(re.findall('^  type = "', listed, re.MULTILINE))
    for p in plugins:
        assert f'type = "{p["type"]}": {p["summary"]}' in listed
        assert p["section"] in (
            "plant",
            "reference",
            "kinematic",
            "dynamic",
            "disturbances",
            "sensors",
            "estimator",
            "plant.actuator",
        )
    sections = {p["section"] for p in plugins}
    assert {"sensors", "estimator", "plant.actuator"} <= sections, sections
    smdc = next(p for p in plugins if p["type"] == "smdc")
    assert smdc["parameters"]["beta"] == 5.0
    names = list(wmr.builtins())
    assert names[:3] == ["paper-smdc", "paper-smdc-atan", "paper-asmdc"]
    for name, description in wmr.builtins().items():
        assert f"  {name}: {description}" in listed
