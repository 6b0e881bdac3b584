# A Python callable as the controller: run through the engine's discrete plugin path, so that it
# gives the bits of the same law as a discrete C plugin; its exceptions stop the run and come
# back with their traceback.
import numpy as np
import pytest

import hstsim

KP, KI, KD = 4.0e5, 4.0e4, 8.0e5
PERIOD = 0.01


def pid(obs, state):
    # tests/plugins/discrete_pid.c, in its order of operations.
    z1 = obs.x - obs.xm
    ev = obs.v - obs.vm
    u = -(KP * z1 + KD * ev) + KI * state[0]
    return u / obs.motors, [state[0] - PERIOD * z1]


def test_python_pid_equals_the_discrete_c_plugin_bit_for_bit(discrete_pid):
    c = hstsim.run("paper-case2", controller="plugin:" + discrete_pid, period=PERIOD)
    py = hstsim.run("paper-case2", controller=pid, period=PERIOD, states=[0.0])
    assert c.status == py.status == "finished"
    assert list(c.trace) == list(py.trace)
    for name in c.trace:
        assert np.array_equal(c.trace[name], py.trace[name], equal_nan=True), name
    assert c.metrics["max_abs_e"] == py.metrics["max_abs_e"]


def test_a_stateless_law_sees_the_observation_every_period():
    calls = []

    def law(obs):
        calls.append((obs.t, obs.stage, obs.dt, obs.motors, obs.mode))
        return -(KP * (obs.x - obs.xm) + KD * (obs.v - obs.vm)) / obs.motors

    r = hstsim.run("paper-case2", duration=2, controller=law, period=PERIOD)
    assert r.status == "finished"
    times = [c[0] for c in calls]
    assert times[0] == 0.0
    assert len(times) == pytest.approx(2 / PERIOD + 1, abs=1)
    assert all(c[1] == 0 for c in calls)
    # Held between calls (zero-order hold): nu0 changes only on the period's grid.
    assert len(np.unique(r.trace["nu0"])) <= len(calls)


def test_compare_a_python_law_with_the_papers():
    def mine(obs):
        return -(KP * (obs.x - obs.xm) + KD * (obs.v - obs.vm)) / obs.motors

    runs = hstsim.compare("paper-case2", ["adaptive", mine], duration=5, period=PERIOD)
    assert list(runs) == ["adaptive", "mine"]
    alone = hstsim.run("paper-case2", duration=5, controller=mine, period=PERIOD)
    assert np.array_equal(runs["mine"].trace["x"], alone.trace["x"])


def test_an_exception_in_the_law_stops_the_run_with_its_traceback():
    calls = []

    def failing_law(obs):
        calls.append(obs.t)
        if obs.t >= 1.0:
            raise RuntimeError("law broke at t=%g" % obs.t)
        return 0.0

    with pytest.raises(RuntimeError, match="law broke at t=1") as info:
        hstsim.run("paper-case2", duration=10, controller=failing_law, period=PERIOD)
    assert any(entry.name == "failing_law" for entry in info.traceback)
    assert max(calls) == pytest.approx(1.0)  # stopped at the call that raised


def test_a_law_that_returns_no_number_is_a_type_error():
    with pytest.raises(TypeError, match="must return a number"):
        hstsim.run("paper-case2", duration=1, controller=lambda obs: "fast", period=PERIOD)
    with pytest.raises(TypeError, match=r"\(nu0, new_state\)"):
        hstsim.run("paper-case2", duration=1, controller=lambda obs, s: 1.0, period=PERIOD, states=[0.0])


def test_a_period_off_the_step_grid_is_refused_naming_the_field():
    with pytest.raises(ValueError, match=r"controller.period: must be a whole multiple of dt"):
        hstsim.run("paper-case2", controller=lambda obs: 0.0, period=0.0123)
    with pytest.raises(ValueError, match="controller.period: must be > 0"):
        hstsim.run("paper-case2", controller=lambda obs: 0.0, period=-1.0)
