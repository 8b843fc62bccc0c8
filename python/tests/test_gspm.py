"""The package against the CLI: same numbers bit for bit, and bad input refused."""

import json
import pathlib
import subprocess
import sys

import numpy as np
import pytest

import gspm
from conftest import ROOT, read_csv

FIELDS = ("x", "rho", "v", "p", "e", "m", "h")


def cli_json(cli, *args):
    return json.loads(subprocess.run([cli, *args], check=True, capture_output=True,
                                     text=True).stdout)


def cli_assess(cli, tmp_path, *args):
    out = tmp_path / "assessment"
    subprocess.run([cli, "assess", *args, "--out", str(out)], check=True, capture_output=True)
    return json.loads((out / "summary.json").read_text())


def state(sph_run):
    s = read_csv(sph_run / "final.csv")
    return {k: s[k] for k in FIELDS}


# --- exact ---------------------------------------------------------------------------

def test_exact_riemann_equals_the_cli(cli):
    x = np.array([0.1, 0.45, 0.5, 0.68, 0.9])
    py = gspm.exact.riemann((1, 0, 1), (0.125, 0, 0.1), x0=0.5, t=0.25, x=x)
    ref = cli_json(cli, "exact", "riemann", "--left", "1,0,1", "--right", "0.125,0,0.1",
                   "--x0", "0.5", "--t", "0.25", "--x", ",".join(repr(float(v)) for v in x))
    for k in ("p_star", "u_star", "rho_star_left", "rho_star_right"):
        assert py["star"][k] == ref[k]
    for i, sample in enumerate(ref["samples"]):
        assert (py["rho"][i], py["v"][i], py["p"][i]) == (sample["rho"], sample["u"],
                                                          sample["p"])
    assert np.array_equal(py["e"], py["p"] / ((1.4 - 1.0) * py["rho"]))


def test_exact_detonation_equals_the_cli(cli):
    x = np.array([0.0, 0.02, 0.05, 0.08, 0.09])
    py = gspm.exact.detonation(x, 12e-6)
    ref = cli_json(cli, "exact", "detonation", "--t", "12e-6", "--x",
                   ",".join(repr(float(v)) for v in x))
    assert py["chapman_jouguet"] == ref["chapman_jouguet"]
    for i, sample in enumerate(ref["samples"]):
        assert py["region"][i] == sample["region"]
        assert (py["rho"][i], py["v"][i], py["p"][i], py["e"][i]) == (
            sample["rho"], sample["u"], sample["p"], sample["e"])


@pytest.mark.parametrize("kwargs, word", [
    ({"left": (-1, 0, 1)}, "density"),
    ({"gamma": 1.0}, "--gamma"),
    ({"t": 0.0}, "--t"),
    ({"left": (1, 0)}, "three numbers"),
])
def test_exact_riemann_refuses_bad_input(kwargs, word):
    args = {"left": (1, 0, 1), "right": (0.125, 0, 0.1), "x0": 0.5, "t": 0.2, "x": [0.5]}
    args.update(kwargs)
    with pytest.raises(ValueError, match=word):
        gspm.exact.riemann(**args)


def test_exact_detonation_refuses_a_late_time():
    with pytest.raises(gspm.InvalidInput, match="free ends"):
        gspm.exact.detonation([0.0], 1.0)


# --- assess --------------------------------------------------------------------------

def test_assess_equals_the_cli_bit_for_bit(cli, sph_run, tmp_path):
    py = gspm.assess("shock-tube", **state(sph_run))
    ref = cli_assess(cli, tmp_path, "shock-tube", "--input", str(sph_run / "final.csv"))
    assert py.to_dict()["errors"] == ref["errors"]
    assert py.errors == ref["errors"]
    assert py.ranking == ref["ranking"] and py.ranking is not None
    assert py.regions == ref["regions"]
    assert py.l1["rho"] == ref["errors"]["rho"]["l1"]


def test_assess_of_a_run_reproduces_its_errors(sph_run):
    run_summary = json.loads((sph_run / "summary.json").read_text())
    py = gspm.assess("shock-tube", rank=False, **state(sph_run))
    for field in ("rho", "v", "p", "e"):
        assert py.errors[field] == run_summary["errors"][field]


def test_a_series_has_the_cli_orders(cli, tmp_path):
    dirs = []
    for n in (50, 100, 200):
        out = tmp_path / f"run{n}"
        subprocess.run([cli, "run", "toro-1", "--variant", "sph", "--particles", str(n),
                        "--out", str(out), "--quiet"], check=True)
        dirs.append(out)
    states = [read_csv(d / "final.csv") for d in dirs]
    py = gspm.assess("toro-1", **{k: [s[k] for s in states] for k in FIELDS})
    args = []
    for d in dirs:
        args += ["--input", str(d / "final.csv")]
    ref = cli_assess(cli, tmp_path, "toro-1", *args)
    assert py.orders == ref["orders"]
    assert [s["errors"] for s in py.states] == [s["errors"] for s in ref["states"]]


def test_a_riemann_problem_of_the_users_own(cli, sph_run, tmp_path):
    opts = dict(left=(1, 0, 1), right=(0.125, 0, 0.1), x0=0.0, t=0.2)
    py = gspm.assess("riemann", **opts, **state(sph_run))
    ref = cli_assess(cli, tmp_path, "riemann", "--left", "1,0,1", "--right", "0.125,0,0.1",
                     "--x0", "0", "--t", "0.2", "--input", str(sph_run / "final.csv"))
    assert py.errors == ref["errors"] and py.window == ref["window"]


def test_ints_are_converted_and_strided_arrays_copied(sph_run):
    s = state(sph_run)
    base = gspm.assess("shock-tube", rank=False, **s)
    doubled = {k: np.repeat(v, 2)[::2] for k, v in s.items()}
    assert not doubled["x"].flags["C_CONTIGUOUS"]
    assert gspm.assess("shock-tube", rank=False, **doubled).errors == base.errors
    ints = dict(s, m=np.full(len(s["x"]), 1, dtype=np.int64) * 0 + s["m"].astype(np.int64))
    with pytest.raises(ValueError):  # masses of 0 after the int cast: refused, not crashed
        gspm.assess("shock-tube", rank=False, **ints)


@pytest.mark.parametrize("change, word", [
    (lambda s: dict(s, rho=s["rho"][:-1]), "unequal length"),
    (lambda s: dict(s, p=np.where(np.arange(len(s["p"])) == 3, np.nan, s["p"])), "NaN"),
    (lambda s: dict(s, e=s["e"].astype(object)), "dtype object"),
    (lambda s: dict(s, x=np.stack([s["x"], s["x"]])), "1-D"),
])
def test_assess_refuses_bad_arrays(sph_run, change, word):
    with pytest.raises(ValueError, match=word):
        gspm.assess("shock-tube", rank=False, **change(state(sph_run)))


def test_an_unknown_problem_is_named_with_the_list(sph_run):
    with pytest.raises(gspm.InvalidInput, match=r"neither riemann nor a scene \(.*toro-1"):
        gspm.assess("shock-tub", **state(sph_run))


@pytest.mark.parametrize("missing, word", [("left", "--left"), ("x0", "--x0")])
def test_riemann_needs_its_keywords(sph_run, missing, word):
    opts = dict(left=(1, 0, 1), right=(0.125, 0, 0.1), x0=0.0, t=0.2)
    del opts[missing]
    with pytest.raises(gspm.InvalidInput, match=word):
        gspm.assess("riemann", **opts, **state(sph_run))


# --- run and the registry ------------------------------------------------------------

def test_run_equals_the_cli_final_csv(sph_run):
    py = gspm.run("shock-tube", variant="sph", particles=400, snapshots=(0.1,))
    ref = read_csv(sph_run / "final.csv")
    for k in FIELDS:
        assert np.array_equal(py.final[k], ref[k]), k
    snap = read_csv(sph_run / "t_0.1.csv")
    assert all(np.array_equal(py.snapshots["0.1"][k], snap[k]) for k in FIELDS)
    assert py.files["final.csv"] == (sph_run / "final.csv").read_text()
    assert py.summary["errors"] == json.loads((sph_run / "summary.json").read_text())["errors"]


def test_a_run_that_breaks_down_raises_run_failed():
    with pytest.raises(gspm.RunFailed) as info:
        gspm.run("shock-tube", variant="gspm", particles=400, dt=0.05)
    e = info.value
    assert isinstance(e, gspm.Error) and e.cause and e.time >= 0
    assert len(e.last_good["x"]) > 0 and e.summary["outcome"]["status"] == "failed"


def test_run_refuses_unknown_variants_and_scenes():
    with pytest.raises(gspm.InvalidInput, match="sphh"):
        gspm.run("shock-tube", variant="sphh", particles=400)
    with pytest.raises(gspm.InvalidInput, match="shock-tube"):
        gspm.run("shock-tub", variant="sph", particles=400)


def test_ctrl_c_stops_a_long_run():
    code = ("import gspm, signal, threading, time\n"
            "threading.Timer(1.0, lambda: signal.raise_signal(signal.SIGINT)).start()\n"
            "t = time.time()\n"
            "try:\n"
            "    gspm.run('shock-tube', variant='sph', particles=40000)\n"
            "except KeyboardInterrupt:\n"
            "    print('interrupted', round(time.time() - t))\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=120)
    assert out.stdout.startswith("interrupted"), out.stderr
    assert int(out.stdout.split()[1]) < 10


def test_variants_and_scenes_match_the_cli(cli):
    ref = cli_json(cli, "variants", "--json")
    assert [v["name"] for v in gspm.variants()] == [v["name"] for v in ref]
    ref = cli_json(cli, "variants", "--scene", "tnt-slab", "--json")
    assert [v["name"] for v in gspm.variants("tnt-slab")] == [v["name"] for v in ref]
    assert "shock-tube" in gspm.scenes() and "tnt-slab" in gspm.scenes()
    with pytest.raises(ValueError, match="unknown scene"):
        gspm.variants("nope")


def test_help_shows_the_docstrings():
    assert "gspm assess" in gspm.assess.__doc__ and gspm.exact.riemann.__doc__
    stubs = pathlib.Path(gspm.__file__).parent
    assert (stubs / "py.typed").exists() and (stubs / "__init__.pyi").exists()


def test_the_example_runs():
    out = subprocess.run([sys.executable, str(ROOT / "examples" / "python" / "assess_pysph.py")],
                         capture_output=True, text=True, check=True)
    assert "ranking" in out.stdout and "order" in out.stdout
