# hstsim.batch: the campaign of `hstsim batch` from the same options; results.csv's columns as
# numpy arrays and summary.json as a dict, equal to the files the binary writes.
import json
import math
import subprocess

import numpy as np
import pytest

import hstsim
from test_run import read_csv

VARY = ["faults[0].from=uniform(5,25)", "faults[0].motor=int(1,16)"]


def assert_results_equal_csv(results, path):
    header, rows = read_csv(path)
    assert list(results.keys()) == header
    for k, name in enumerate(header):
        column = results[name]
        assert len(column) == len(rows), name
        for i, row in enumerate(rows):
            if column.dtype.kind == "U":
                assert column[i] == row[k], (name, i)
            else:
                c = float(row[k]) if row[k] != "" else math.nan
                a = float(column[i])
                assert (math.isnan(a) and math.isnan(c)) or a == c, (name, i, a, row[k])


def run_cli(hstsim_bin, out, args):
    done = subprocess.run([hstsim_bin, "batch", *args, "--quiet", "--jobs", "2", "--out", str(out)],
                          capture_output=True, text=True)
    assert done.returncode in (0, 1), done.stderr  # 1: no renderer here, no plots
    return out


def test_batch_equals_the_binarys_results_and_summary(tmp_path, hstsim_bin, sliding_mode):
    args = ["--scenario", "paper-case2", "--duration", "30", "--samples", "3", "--seed", "7",
            "--compare", "adaptive,plugin:" + sliding_mode]
    for v in VARY:
        args += ["--vary", v]
    cli = run_cli(hstsim_bin, tmp_path / "cli", args)
    r = hstsim.batch("paper-case2", vary=VARY, duration=30, samples=3, seed=7,
                     compare=["adaptive", "plugin:" + sliding_mode], jobs=2)
    assert_results_equal_csv(r.results, cli / "results.csv")
    assert r.summary == json.loads((cli / "summary.json").read_text())
    assert list(r.results["controller"]) == ["adaptive", "sliding_mode"] * 3
    assert r.results["sample"].dtype == np.float64 and list(r.results["sample"]) == [0, 0, 1, 1, 2, 2]
    assert r.directory == "" and r.runs_not_finished == 0
    assert r.warnings == ["no plots: hstsim.batch draws none (hstsim batch does)"]


def test_batch_writes_the_directory_of_hstsim_batch_but_the_plots(tmp_path, hstsim_bin):
    spec = tmp_path / "campaign.json"
    spec.write_text(json.dumps({"scenario": "paper-case2", "samples": 2, "seed": 3, "duration": 20,
                                "vary": [{"path": "faults[0].from", "dist": "uniform(5, 15)", "name": "start"}],
                                "worst": 1, "formats": ["csv", "mat"]}))
    cli = run_cli(hstsim_bin, tmp_path / "cli", ["--spec", str(spec)])
    r = hstsim.batch(spec=str(spec), controller="pid", jobs=1, out=str(tmp_path / "py"))
    assert r.directory == str(tmp_path / "py")
    assert list(r.results["controller"]) == ["pid", "pid"]
    cli_pid = run_cli(hstsim_bin, tmp_path / "cli_pid", ["--spec", str(spec), "--controller", "pid"])
    def files(d):
        return sorted(str(f.relative_to(d)) for f in d.rglob("*") if f.is_file())
    py = tmp_path / "py"
    assert files(py) == [f for f in files(cli_pid) if not f.startswith("plots/")]
    for name in files(py):  # campaign.json, results.csv and .mat, summary.json, worst/pid/*.json
        assert (py / name).read_bytes() == (cli_pid / name).read_bytes(), name
    assert not (tmp_path / "py" / "plots").exists()
    assert (cli / "summary.json").read_bytes() != (cli_pid / "summary.json").read_bytes()


def test_batch_refuses_every_mistake_naming_its_flag():
    with pytest.raises(ValueError) as e:
        hstsim.batch("paper-case2", vary=["faults[0].from=uniform(5)", "train.nope=uniform(1,2)"], samples=2)
    text = str(e.value)
    assert "--vary" in text and "train.nope" in text
    with pytest.raises(ValueError, match="--scenario"):
        hstsim.batch(samples=2)
