import json

import numpy as np
import pytest

import regensus
from conftest import assert_bad_input
from regensus.cli import main


def test_harmonic_json_keys(run_cli):
    status, out, err = run_cli("harmonic", "--frequency", 1, "--cs", 400, "--json")
    assert status == 0, err
    d = json.loads(out)
    for key in ("eta", "p_cs", "p_ct", "p_out", "p_load", "p_in", "c_t", "c_eq", "body_acc_peak",
                "body_acc_rms", "tire_load_peak", "tire_load_rms", "stroke_peak", "stroke_rms"):
        assert key in d
    ref = regensus.harmonic(regensus.preset().replace(c_s=400.0), 1.0, amplitude=0.015)
    assert d["eta"] == ref.eta and d["tire_load_rms"] == ref.tire_load_rms
    assert d["model"] == "quarter" and d["method"] == "closed form"


def test_harmonic_table_and_set(capsys):
    assert main(["harmonic", "--frequency", "10", "--set", "R_L=5", "--amplitude", "0.005"]) == 0
    out = capsys.readouterr().out
    assert "p_load" in out and "[W]" in out and "(paper, R_L=5; closed form)" in out


def test_extrapolation_warns_on_one_line(run_cli):
    status, out, err = run_cli("harmonic", "--frequency", 0.2)
    assert status == 0
    assert err.strip().startswith("regensus: warning: tire damping law extrapolated to 0.2 Hz")


@pytest.mark.parametrize("args, fragments", [
    (["harmonic", "--frequency", "-1"], ["--frequency = -1 Hz", "allowed range"]),
    (["harmonic", "--frequency", "abc"], ["--frequency", "abc"]),
    (["harmonic", "--frequency", "1", "--cs", "-5"], ["--cs = -5 N·s/m"]),
    (["harmonic", "--frequency", "1", "--amplitude", "0"], ["amplitude = 0 m"]),
    (["harmonic", "--frequency", "1", "--set", "ms=3"],
     ["unknown parameter 'ms'", "did you mean 'm_s'", "valid: m_s"]),
    (["harmonic", "--frequency", "1", "--set", "k_t=soft"], ["k_t", "not a number"]),
    (["harmonic", "--frequency", "0.2", "--policy", "error"], ["outside the tire law"]),
    (["harmonic", "--fre", "1"], ["required: --frequency"]),
    (["harmonic", "--frequency", "1", "--params", "missing.toml"], ["does not exist"]),
    (["nosuch"], ["invalid choice"]),
])
def test_bad_input_one_line_exit_2(run_cli, args, fragments):
    assert_bad_input(*run_cli(*args), *fragments)


def test_sweep_csv_and_npz(tmp_path, run_cli):
    out = tmp_path / "grid.csv"
    status, _, err = run_cli("sweep", "--frequency", "0.5:15:30", "--cs", "200,400,1000",
                             "--vary", "k_s=10000:20000:3", "--out", out)
    assert status == 0, err
    lines = out.read_text().splitlines()
    header = lines[0].split(",")
    assert header[:3] == ["frequency [Hz]", "c_s [N·s/m]", "k_s [N/m]"]
    assert "eta [1]" in header and "tire_load_rms [N]" in header
    assert len(lines) == 1 + 30 * 3 * 3
    meta = json.loads((tmp_path / "grid.csv.json").read_text())
    assert meta["units"]["eta [1]"] == "1" and meta["preset"] == "paper"
    assert meta["axes"] == ["frequency", "c_s", "k_s"]
    row = dict(zip(header, lines[2].split(",")))
    p = regensus.preset().replace(c_s=float(row["c_s [N·s/m]"]), k_s=float(row["k_s [N/m]"]))
    ref = regensus.harmonic(p, float(row["frequency [Hz]"]))
    assert float(row["eta [1]"]) == ref.eta
    npz = tmp_path / "grid.npz"
    assert run_cli("sweep", "--frequency", "1,2", "--cs", "100:200:4", "--out", npz)[0] == 0
    data = np.load(npz)
    assert data["eta"].shape == (2, 4)


@pytest.mark.parametrize("args, fragments", [
    (["--frequency", "1:2"], ["start:stop:count"]),
    (["--frequency", "1:2:0"], ["count 0 is outside the allowed range 1.."]),
    (["--frequency", "0:2:3"], ["--frequency = 0 Hz"]),
    (["--frequency", "1", "--vary", "nope=1,2"], ["unknown parameter 'nope'"]),
    (["--frequency", "1", "--vary", "m_s=-1,2"], ["m_s = -1 [kg]"]),
])
def test_sweep_bad_input_writes_nothing(tmp_path, run_cli, args, fragments):
    out = tmp_path / "grid.csv"
    assert_bad_input(*run_cli("sweep", *args, "--out", out), *fragments)
    assert list(tmp_path.iterdir()) == []


def test_sweep_bad_extension(tmp_path, run_cli):
    assert_bad_input(*run_cli("sweep", "--frequency", "1", "--out", tmp_path / "x.txt"),
                     "a file name ending in .csv, .npz, .nc, .parquet")


def test_model_show_save_round_trip(tmp_path, run_cli):
    path = tmp_path / "mine.toml"
    assert run_cli("model", "save", "quarter", path, "--set", "c_s=400")[0] == 0
    status, out, _ = run_cli("model", "show", "--params", path, "--json")
    d = json.loads(out)
    assert status == 0 and d["parameters"]["c_s"]["value"] == 400.0 and d["vehicle"] == "mine"
    # a product and a quotient of three numbers: rounding of ~3 eps (7e-16); 1e-12 leaves >= 1e3x
    assert d["motors"]["motor"]["c_eq"] == pytest.approx(62.6 * 77.9 / 10.16, rel=1e-12)
    status, out, _ = run_cli("model", "show", "--params", path)
    assert "c_eq = k_e k_f / (R_m + R_L) = 479.974" in out and "Table 1" in out
    assert "* c_s" in out and "differs from the preset 'paper'" in out
    bad = tmp_path / "bad.toml"
    bad.write_text(path.read_text() + "R_m = 0.0\n")
    assert_bad_input(*run_cli("model", "show", "--params", bad), "R_m = 0 [Ω]")


def test_output_folder_keeps_other_files(run_cli, tmp_path):
    out = tmp_path / "o"
    out.mkdir()
    (out / "notes.txt").write_text("mine")
    status, _, err = run_cli("sensitivity", "--method", "local", "--frequency", "1,2", "--out", out)
    assert status == 0, err
    assert (out / "notes.txt").read_text() == "mine"
    assert (out / "sensitivity_local.csv").exists()
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]  # no staging left


def test_tire_fit_cli(run_cli, tmp_path):
    f = np.array([0.5, 1, 2, 5, 10, 15.0])
    data = tmp_path / "tire.csv"
    data.write_text("# measured\nfrequency_hz,c_t\n" + "\n".join(
        f"{a},{2283 * a ** -0.9667}" for a in f))
    status, out, err = run_cli("tire-fit", data, "--json")
    assert status == 0, err
    d = json.loads(out)
    # a least-squares fit in log space of points on the law itself: rounding ~1e-14 (condition of
    # the 6-point fit ~1e2); 1e-9 leaves >= 1e4x
    assert d["alpha"] == pytest.approx(2283, rel=1e-9) and d["beta"] == pytest.approx(-0.9667)
    data.write_text("frequency_hz,c_t\n1,2283\n2,abc\n")
    assert_bad_input(*run_cli("tire-fit", data), ":3: expected numbers")
    data.write_text("f,c\n1,2\n")
    assert_bad_input(*run_cli("tire-fit", data), "must name the columns frequency_hz, c_t")
    # a damping no tire has, and points that do not follow the law: refused, not fitted
    data.write_text("frequency_hz,c_t\n0.5,4508\n1,1e300\n2,1200\n")
    assert_bad_input(*run_cli("tire-fit", data), "c_t = 1e+300 N·s/m is outside")
    data.write_text("frequency_hz,c_t\n1,4508\n2,2339\n3,1e6\n")
    assert_bad_input(*run_cli("tire-fit", data), "the fitted beta = 4.286 is outside")


def test_model_diff(run_cli, tmp_path):
    one, other = tmp_path / "a.toml", tmp_path / "o.toml"
    assert run_cli("model", "save", "quarter", one)[0] == 0
    assert run_cli("model", "save", "quarter", other, "--set", "c_s=400")[0] == 0
    status, out, _ = run_cli("model", "diff", one, other, "--json")
    assert status == 0
    doc = json.loads(out)
    assert doc.pop("units") == {"c_s": "N·s/m"}
    assert doc == {"c_s": {"this": 1000.0, "other": 400.0, "unit": "N·s/m"}}


def test_every_help_example_parses():
    """Each example that ``--help`` shows is a command the parser takes (a renamed option
    fails here); a shell comment or redirection ends the command."""
    import shlex

    from regensus.cli import EXAMPLES, build_parser

    parser = build_parser()
    for examples in EXAMPLES.values():
        for example in examples:
            words = shlex.split(example, comments=True)[1:]
            words = words[:words.index(">")] if ">" in words else words
            parser.parse_args(words)  # SystemExit (a failure) on an unknown option


def test_every_subcommand_help_teaches(capsys):
    """Each subcommand's --help shows its examples and its options' defaults (once)."""
    import pytest

    from regensus.cli import EXAMPLES, build_parser

    sub = next(a for a in build_parser()._actions if a.dest == "command")
    assert set(EXAMPLES) == set(sub.choices)
    for name in sub.choices:
        with pytest.raises(SystemExit):
            main([name, "--help"])
        text = capsys.readouterr().out
        assert "examples:" in text and EXAMPLES[name][0] in text, name
        assert "(default: (default" not in text
    with pytest.raises(SystemExit):
        main(["random-road", "--help"])
    text = " ".join(capsys.readouterr().out.split())  # argparse wraps lines
    assert "(default: isotropic)" in text  # added by the formatter: the help text had none
