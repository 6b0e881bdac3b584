# hstsim.run / compare: the trace as numpy arrays, the values of the binary's trace.csv bit for
# bit; the metrics as metrics.json's; mistakes refused as ValueError with the CLI's words.
import csv
import json
import math
import os
import pathlib
import subprocess

import numpy as np
import pytest

import hstsim


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def assert_trace_equals_csv(trace, path):
    header, rows = read_csv(path)
    assert list(trace.keys()) == header
    assert all(len(a) == len(rows) for a in trace.values())
    for k, name in enumerate(header):
        column = trace[name]
        for i, row in enumerate(rows):
            a = float(column[i])
            if name == "t":  # the CSV's time has 12 significant digits (trace_csv.hpp)
                a = float(format(a, ".12g"))
            c = float(row[k])
            assert (math.isnan(a) and math.isnan(c)) or a == c, (name, i, a, row[k])


@pytest.mark.parametrize("controller", [None, "pid"])
def test_arrays_equal_the_binarys_trace_csv(tmp_path, hstsim_bin, controller):
    args = [hstsim_bin, "run", "--scenario", "paper-case2", "--duration", "30", "--out", str(tmp_path)]
    if controller:
        args += ["--controller", controller]
    subprocess.run(args, check=True, capture_output=True)
    r = hstsim.run("paper-case2", duration=30, controller=controller)
    assert r.status == "finished"
    assert isinstance(r.trace["x"], np.ndarray) and r.trace["x"].dtype == np.float64
    assert_trace_equals_csv(r.trace, tmp_path / "trace.csv")
    with open(tmp_path / "metrics.json") as f:
        written = json.load(f)
    for key in ("max_abs_e", "rms_e", "max_abs_F", "status"):
        assert r.metrics[key] == written[key]


def test_a_dict_and_a_path_run_as_the_file(tmp_path, hstsim_bin):
    path = os.path.join(os.path.dirname(__file__), "..", "..", "assets", "scenarios", "paper-case2.json")
    subprocess.run([hstsim_bin, "run", "--scenario", path, "--duration", "10", "--every-steps", "10", "--out", str(tmp_path)],
                   check=True, capture_output=True)
    with open(path) as f:
        scenario = json.load(f)
    assert_trace_equals_csv(hstsim.run(scenario, duration=10, every_steps=10).trace, tmp_path / "trace.csv")
    assert_trace_equals_csv(hstsim.run(pathlib.Path(path), duration=10, every_steps=10).trace, tmp_path / "trace.csv")


def test_compare_runs_each_as_alone():
    both = hstsim.compare("paper-case2", ["adaptive", "pid"], duration=20)
    assert list(both.keys()) == ["adaptive", "pid"]
    alone = hstsim.run("paper-case2", duration=20, controller="pid")
    assert np.array_equal(both["pid"].trace["x"], alone.trace["x"])
    assert both["pid"].name == "pid"


def test_bad_input_is_a_value_error_naming_the_field():
    with pytest.raises(ValueError, match="scenario"):
        hstsim.run("no-such-preset-or-file")
    with pytest.raises(ValueError, match="--duration"):
        hstsim.run("paper-case2", duration=-1)
    with pytest.raises(ValueError, match="--controller"):
        hstsim.run("paper-case2", controller="nonsense")
    with pytest.raises(ValueError, match="controller.plugin.library"):
        hstsim.run("paper-case2", controller="plugin:/no/such/law.so")
