# hstsim.Simulation: a run stepped from Python, with the server's fault and gain commands,
# refused with the server's words; the GIL released while it steps.
import threading

import pytest

import hstsim


def test_step_and_state_follow_the_run_of_hstsim_run():
    sim = hstsim.Simulation("paper-case2", duration=5)
    assert sim.state["t"] == 0.0 and sim.state["status"] == "ok"
    taken = sim.step(100)
    assert taken == 100 and sim.state["steps"] == 100
    while not sim.done:
        sim.step(10000)
    whole = hstsim.run("paper-case2", duration=5, every_steps=1)
    assert sim.state["x"] == whole.trace["x"][-1]
    assert sim.state["status"] == "finished"


def test_inject_fault_and_set_gains_as_the_server_does():
    sim = hstsim.Simulation("paper-case2", duration=20)
    sim.step(1000)
    fid = sim.inject_fault(motor=2, effectiveness=0.5)
    assert fid >= 1
    sim.set_gains(r1=1.5)
    assert sim.gains["r1"] == 1.5
    sim.step(1000)
    sim.repair_fault(fid)
    with pytest.raises(ValueError, match="bogus"):
        sim.inject_fault(motor=3, bogus=3)
    with pytest.raises(ValueError, match="no gain given"):
        sim.set_gains()
    with pytest.raises(ValueError, match="r1"):
        sim.set_gains(r1=-1.0)
    # What the run's state forbids, with the words of the server's answer.
    with pytest.raises(ValueError, match=r"motor: motor 1 already has fault 1 on \[600, 1000\); repair it first"):
        sim.inject_fault(motor=1)
    with pytest.raises(ValueError):
        sim.repair_fault(999)


def test_the_gil_is_released_while_stepping():
    sim = hstsim.Simulation("paper-case2")
    started = threading.Event()
    stop = threading.Event()
    count = [0]

    def spin():
        started.set()
        while not stop.is_set():
            count[0] += 1

    t = threading.Thread(target=spin)
    t.start()
    started.wait()
    before = count[0]
    sim.step(200000)  # one call into C++: without releasing the GIL no Python thread could run
    during = count[0] - before
    stop.set()
    t.join()
    assert during > 0


def test_the_gil_is_released_between_calls_of_a_python_law():
    done = threading.Event()
    count = [0]

    def spin():
        while not done.is_set():
            count[0] += 1

    t = threading.Thread(target=spin)
    t.start()
    # The law waits for the GIL the spinning thread holds (up to the switch interval per call).
    r = hstsim.run("paper-case2", controller=lambda obs: 0.0, period=0.01, duration=1)
    done.set()
    t.join()
    assert r.status == "finished" and count[0] > 0
