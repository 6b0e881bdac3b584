# A Python law at a 10 ms period on paper-case2: the real-time factor (simulated s per wall s)
# of hstsim.run with a callable controller, beside the same PID as a discrete C plugin and the
# paper's built-in adaptive law. Figures go to tests/bench/RESULTS.md.
#
#   PYTHONPATH=build/release/python /usr/bin/python3 tests/bench/python_law_bench.py \
#       build/release/tests/plugins/libtest_discrete_pid.so [repeats=5]
import statistics
import sys
import time

import hstsim

KP, KI, KD, PERIOD = 4.0e5, 4.0e4, 8.0e5, 0.01


def pid(obs, state):
    z1 = obs.x - obs.xm
    ev = obs.v - obs.vm
    u = -(KP * z1 + KD * ev) + KI * state[0]
    return u / obs.motors, [state[0] - PERIOD * z1]


def pd(obs):
    return -(KP * (obs.x - obs.xm) + KD * (obs.v - obs.vm)) / obs.motors


def factor(repeats, **kwargs):
    factors = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        r = hstsim.run("paper-case2", **kwargs)
        wall = time.perf_counter() - t0
        factors.append(r.trace["t"][-1] / wall)
    return statistics.median(factors), min(factors), max(factors)


def main():
    plugin = sys.argv[1]
    repeats = int(sys.argv[2]) if len(sys.argv) > 2 else 5
    cases = [
        ("python pid (states), 10 ms", dict(controller=pid, period=PERIOD, states=[0.0])),
        ("python pd (stateless), 10 ms", dict(controller=pd, period=PERIOD)),
        ("C discrete pid plugin, 10 ms", dict(controller="plugin:" + plugin, period=PERIOD)),
        ("built-in adaptive", dict()),
    ]
    print("real-time factor on paper-case2 (median, min, max of %d runs, hstsim.run wall time)" % repeats)
    for name, kwargs in cases:
        med, lo, hi = factor(repeats, **kwargs)
        print("%-32s %10.0fx  (%.0f .. %.0f)" % (name, med, lo, hi))


if __name__ == "__main__":
    main()
