"""Map.plan and Map.plan_many against the skyplan tool and each other; SearchParams."""
import json

import numpy as np
import pytest

import skyplan


def random_free_queries(m, n, seed):
    rng = np.random.default_rng(seed)
    free = np.argwhere(m.classes == 0)
    pick = free[rng.integers(0, len(free), size=(n, 2))]
    centre = lambda ijk: np.asarray(m.origin) + (ijk + 0.5) * m.resolution  # noqa: E731
    return centre(pick[:, 0]), centre(pick[:, 1])


@pytest.mark.parametrize("preset", ["fast", "paper", "precise"])
def test_plan_equals_skyplan_plan_json(city25, tool, city25_cfg, preset):
    r = city25.plan(city25.start, city25.goal, preset=preset)
    out = tool("plan", "--config", city25_cfg, "--preset", preset, "--json")
    assert out.returncode == 0, out.stderr
    j = json.loads(out.stdout)
    assert r.status == j["status"] == "solved" and r.solved and r.message == ""
    assert r.waypoints.dtype == np.float64 and r.waypoints.shape == (j["path_nodes"], 3)
    assert r.waypoints.tolist() == j["waypoints"]  # exactly: the same doubles
    assert r.length == j["length"] and r.flight_cost == j["flight_cost"]
    assert r.safety_cost == j["safety_cost"] and r.expansions == j["expansions"]
    assert r.los_checks == j["los_checks"] and r.turns == j["turns"]
    assert r.min_clearance == j["min_clearance"]
    assert r.planning_seconds > 0


def test_plan_traditional_equals_skyplan_plan_astar(city25, tool, city25_cfg):
    r = city25.plan(city25.start, city25.goal, preset="traditional")
    j = json.loads(tool("plan", "--config", city25_cfg, "--planner", "astar", "--json").stdout)
    assert r.waypoints.tolist() == j["waypoints"] and r.flight_cost == j["flight_cost"]


def test_params_override_preset(city25, tool, city25_cfg):
    p = skyplan.SearchParams.fast()
    p.gamma = 3.0
    p.line_of_sight = "eager"
    r = city25.plan(city25.start, city25.goal, params=p)
    j = json.loads(tool("plan", "--config", city25_cfg, "--gamma", "3", "--los", "eager",
                        "--json").stdout)
    assert r.waypoints.tolist() == j["waypoints"] and r.flight_cost == j["flight_cost"]


def test_search_params():
    assert skyplan.SearchParams() == skyplan.SearchParams.paper()
    assert skyplan.SearchParams.preset("fast") == skyplan.SearchParams.fast()
    f = skyplan.SearchParams.fast()
    assert (f.alpha_max, f.beta0, f.beta_min, f.refine, f.stride) == (1.0, 1.2, 1.2, True, 2)
    t = skyplan.SearchParams.traditional()
    assert (t.adaptive_weights, t.line_of_sight, t.shortcut) == (False, "off", False)
    p = skyplan.SearchParams(gamma=2.0, heuristic="octile", stride=2)
    assert p.gamma == 2.0 and p.heuristic == "octile" and p.alpha0 == 1.5
    assert p.copy() == p and p.copy() is not p
    assert set(p.to_dict()) >= {"alpha0", "gamma", "line_of_sight", "stride"}
    assert "gamma=2.0" in repr(p)
    with pytest.raises(TypeError, match="did you mean 'gamma'"):
        skyplan.SearchParams(gama=2.0)
    with pytest.raises(ValueError, match="line_of_sight must be lazy, eager or off"):
        p.line_of_sight = "sometimes"
    with pytest.raises(ValueError, match="did you mean 'paper'"):
        skyplan.SearchParams.preset("papr")
    bad = skyplan.SearchParams(gamma=-1.0)
    with pytest.raises(ValueError, match="gamma"):
        bad.validate()
    assert set(skyplan.PRESETS) == {"fast", "paper", "precise", "traditional"}


def test_plan_bad_arguments_and_bad_queries(city25):
    with pytest.raises(ValueError, match="preset must be fast, paper, precise or traditional"):
        city25.plan(city25.start, city25.goal, preset="quick")
    with pytest.raises(ValueError, match="gamma"):
        city25.plan(city25.start, city25.goal, params=skyplan.SearchParams(gamma=-1))
    with pytest.raises(ValueError, match="time_limit must be a finite number of seconds > 0"):
        city25.plan(city25.start, city25.goal, time_limit=0)
    with pytest.raises(ValueError, match="start must be three numbers"):
        city25.plan((1, 2), city25.goal)
    with pytest.raises(ValueError, match="goal must be finite"):
        city25.plan(city25.start, (1, 2, float("nan")))
    # a bad query is a result, as in skyplan plan
    r = city25.plan((-5, 5, 1), city25.goal)
    assert r.status == "invalid_start" and not r.solved and not r and r.message
    assert r.waypoints.shape == (0, 3)
    ob = np.argwhere(city25.classes == 2)[0] + 0.5
    r = city25.plan(city25.start, ob)
    assert r.status == "invalid_goal"
    r = city25.plan(city25.start, city25.goal, preset="paper", time_limit=1e-6)
    assert r.status == "timeout" and r.message.startswith("time limit of 1e-06 s reached after")
    r = city25.plan(city25.start, city25.goal, time_limit=None)
    assert r.solved


def test_plan_many_equals_plan_and_any_thread_count(city25):
    starts, goals = random_free_queries(city25, 40, 7)
    starts[3] = (-1, -1, -1)  # an invalid query keeps its place
    one = city25.plan_many(starts, goals, threads=1)
    two = city25.plan_many(starts, goals, threads=2)
    assert len(one) == len(two) == 40
    assert one[3].status == "invalid_start"
    for i, (a, b) in enumerate(zip(one, two)):
        single = city25.plan(starts[i], goals[i])
        for r in (b, single):
            assert r.status == a.status and r.expansions == a.expansions
            np.testing.assert_array_equal(r.waypoints, a.waypoints)
            assert r.flight_cost == a.flight_cost
    assert sum(r.solved for r in one) >= 30
    with pytest.raises(ValueError, match="as many rows"):
        city25.plan_many(starts, goals[:5])
    with pytest.raises(ValueError, match=r"\(n, 3\)"):
        city25.plan_many(np.zeros((4, 2)), np.zeros((4, 2)))
    assert city25.plan_many(np.zeros((0, 3)), np.zeros((0, 3))) == []


def test_waypoints_array_owns_its_memory_safely(city25):
    r = city25.plan(city25.start, city25.goal)
    w = r.waypoints
    del r
    assert w.shape[1] == 3 and w[0].tolist() == [5.5, 5.5, 1.5] and w[-1].tolist() == [89.5, 89.5, 1.5]


def test_clearance_off_changes_only_the_clearance(city25):
    a = city25.plan(city25.start, city25.goal)
    b = city25.plan(city25.start, city25.goal, clearance=False)
    np.testing.assert_array_equal(a.waypoints, b.waypoints)
    assert a.flight_cost == b.flight_cost and a.expansions == b.expansions
    assert 0 < a.min_clearance < float("inf") and b.min_clearance == float("inf")
    rs = city25.plan_many([city25.start], [city25.goal], clearance=False)
    assert rs[0].min_clearance == float("inf")
    np.testing.assert_array_equal(rs[0].waypoints, a.waypoints)
