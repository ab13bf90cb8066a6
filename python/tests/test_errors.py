"""The C++ errors as Python exceptions with the same messages as the tools print."""
import os
import pickle

import pytest

import skyplan

def tool_error(tool, cfg, command="plan"):
    """The message `skyplan plan` (or another command) prints for a config it cannot use."""
    r = tool(command, "--config", cfg)
    assert r.returncode == 1
    prefix = "skyplan %s: error: " % command
    line = [l for l in r.stderr.splitlines() if l.startswith(prefix)]
    assert line, r.stderr
    return line[0][len(prefix):]


def test_missing_config(tool, tmp_path):
    cfg = str(tmp_path / "missing.cfg")
    with pytest.raises(skyplan.ConfigError) as e:
        skyplan.Map.from_config(cfg)
    assert str(e.value) == tool_error(tool, cfg)
    assert e.value.file == cfg and isinstance(e.value, skyplan.SkyplanError)
    # an error raised on a Dask worker comes back pickled: class, message and fields survive
    back = pickle.loads(pickle.dumps(e.value))
    assert type(back) is skyplan.ConfigError and str(back) == str(e.value)
    assert (back.file, back.line, back.message) == (e.value.file, e.value.line, e.value.message)


def test_bad_value_names_file_and_line(tool, tmp_path):
    cfg = tmp_path / "bad.cfg"
    cfg.write_text("[problem]\nstart.x = 1\n[map]\nsource = generate\nsize = 10 abc 5\n")
    with pytest.raises(skyplan.ConfigError) as e:
        skyplan.Map.from_config(str(cfg))
    assert str(e.value) == tool_error(tool, str(cfg))
    assert e.value.line == 5 and e.value.file == str(cfg)
    assert str(e.value) == "%s:%d: %s" % (cfg, 5, e.value.message)


def test_unknown_key_is_a_warning_as_in_the_tools(tool, tmp_path):
    cfg = tmp_path / "typo.cfg"
    cfg.write_text("[map]\nsource = generate\nsize = 30 30 5\ndensity = 0\ndensty = 0.1\n")
    m = skyplan.Map.from_config(str(cfg))
    r = tool("map", "--config", str(cfg))
    warnings = [l[len("skyplan map: warning: "):] for l in r.stderr.splitlines()
                if l.startswith("skyplan map: warning: ")]
    assert m.warnings == warnings and any("did you mean" in w for w in m.warnings)


def test_missing_map_file_is_a_map_error(tool, tmp_path):
    cfg = tmp_path / "scan.cfg"
    cfg.write_text("[problem]\nstart.x = 1\nstart.y = 1\nstart.z = 1\ngoal.x = 2\ngoal.y = 2\n"
                   "goal.z = 2\n[map]\nsource = nowhere.bt\n")
    with pytest.raises(skyplan.MapError) as e:
        skyplan.Map.from_config(str(cfg))
    assert str(e.value) == tool_error(tool, str(cfg))
    assert os.path.join(str(tmp_path), "nowhere.bt") in str(e.value)


def test_query_file_errors(city25, tmp_path):
    with pytest.raises(skyplan.QueryFileError, match="q.txt"):
        skyplan.read_query_file(str(tmp_path / "q.txt"))
    bad = tmp_path / "q.csv"
    bad.write_text("id,start_x\n1,2\n")
    with pytest.raises(skyplan.QueryFileError, match="q.csv"):
        city25.read_queries(str(bad))


def test_uav_radius_config_is_refused_for_planning(tmp_path):
    cfg = tmp_path / "uav.cfg"
    cfg.write_text("[map]\nsource = generate\nsize = 30 30 5\ndensity = 0\n[vehicle]\nuav_radius = 0.5\n")
    m = skyplan.Map.from_config(str(cfg))
    with pytest.raises(ValueError, match="uav_radius 0.5 m: Map.plan plans for a point UAV"):
        m.plan((0.5, 0.5, 0.5), (28.5, 28.5, 0.5))
