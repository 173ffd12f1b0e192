import numpy as np
import pytest

import regensus
from regensus.io.errors import RegensusInputError
from regensus.model.params import NAMES, Params, from_mapping, load


def test_paper_preset_is_table_1(paper):
    assert (paper.m_s, paper.m_t, paper.k_s, paper.k_t) == (250, 45, 16000, 160000)
    assert (paper.k_e, paper.k_f, paper.R_m, paper.R_L) == (62.6, 77.9, 10.16, 0.0)
    assert (paper.alpha, paper.beta, paper.f_min, paper.f_max) == (2283, -0.9667, 0.5, 15)
    assert paper.c_s == 1000
    assert "Table 1" in paper.source
    # docs/model.md: Table 1 gives c_eq = 479.97 N·s/m (printed to 2 decimals)
    assert paper.c_eq == pytest.approx(479.97, abs=0.005)


def test_c_eq_with_load_is_derived(paper):
    p = paper.replace(R_L=10.16)
    # a sum of two equal resistances halves c_eq exactly in binary floating point: 0 or 1 eps;
    # 1e-15 leaves 4x of one eps, an equality in practice
    assert p.c_eq == pytest.approx(paper.c_eq / 2, rel=1e-15)
    assert p.load_share == pytest.approx(0.5)
    with pytest.raises(TypeError):
        Params(**{k: 1.0 for k in NAMES if k not in ("f_min", "f_max")}, c_eq=3.0)


def test_replace_accepts_arrays_and_validates(paper):
    p = paper.replace(c_s=np.array([100.0, 200.0]))
    assert isinstance(p.c_s, np.ndarray)
    with pytest.raises(RegensusInputError, match=r"c_s = -1 \[N·s/m\].*>= 0"):
        paper.replace(c_s=np.array([100.0, -1.0]))
    with pytest.raises(RegensusInputError, match="unknown parameter 'cs'; did you mean 'c_s'"):
        paper.replace(cs=3)


@pytest.mark.parametrize("key, value, fragment", [
    ("m_s", 0.0, "m_s = 0 [kg]"),
    ("k_t", -1.0, "k_t = -1 [N/m]"),
    ("R_m", 0.0, "R_m = 0 [Ω]"),
    ("alpha", -5.0, "alpha = -5"),
    ("c_s", float("nan"), "c_s = nan"),
    ("k_s", float("inf"), "k_s = inf"),
    ("beta", "x", "not a number"),
])
def test_bad_values_are_named_with_unit(paper, key, value, fragment):
    with pytest.raises(RegensusInputError) as exc:
        paper.replace(**{key: value})
    assert fragment in str(exc.value)
    assert "\n" not in str(exc.value)


def test_band_must_be_ordered(paper):
    with pytest.raises(RegensusInputError, match="f_min = 20 Hz must be below f_max = 15 Hz"):
        paper.replace(f_min=20.0)


def test_toml_round_trip(tmp_path, paper):
    path = paper.replace(c_s=400.0, R_L=5.0).save(tmp_path / "set.toml")
    back = load(path)
    assert back.diff(paper) == {"c_s": (400.0, 1000.0), "R_L": (5.0, 0.0)}
    assert back.name == "paper"


def test_toml_errors(tmp_path, paper):
    path = tmp_path / "p.toml"
    path.write_text(paper.to_toml().replace("m_s =", "ms ="))
    with pytest.raises(RegensusInputError, match="unknown parameter 'ms'; did you mean 'm_s'"):
        load(path)
    path.write_text("m_s = 250.0\n")
    with pytest.raises(RegensusInputError, match="missing 'm_t' \\[kg\\]; a set needs all"):
        load(path)
    path.write_text('preset = "paper"\nm_s = "heavy"\n')
    with pytest.raises(RegensusInputError, match="m_s = 'heavy' \\[kg\\] is not a number"):
        load(path)
    path.write_text("m_s = = 3")
    with pytest.raises(RegensusInputError, match="not valid TOML"):
        load(path)
    with pytest.raises(RegensusInputError, match="does not exist"):
        load(tmp_path / "nope.toml")


def test_preset_key_fills_the_rest(tmp_path):
    path = tmp_path / "mine.toml"
    path.write_text('preset = "paper"\nc_s = 400.0\n')
    p = load(path)
    assert p.c_s == 400.0 and p.m_s == 250.0 and p.name == "mine"
    path.write_text('model = "quarter"\npreset = "paper"\nname = "rig"\n[parameters]\nc_s = 300\n')
    p = load(path)
    assert p.c_s == 300.0 and p.name == "rig"
    path.write_text('model = "half"\n')
    with pytest.raises(RegensusInputError, match="a Params set is the quarter car's"):
        load(path)
    with pytest.raises(RegensusInputError, match="unknown preset 'nope'.*paper"):
        regensus.preset("nope")
    assert from_mapping(paper_values(), name="x").name == "x"


def paper_values():
    return regensus.preset().values()


def test_a_preset_is_read_once_per_version_of_its_file(tmp_path, monkeypatch):
    """``load_preset`` keeps a preset's parsed file by its time and size: a changed file is
    read again, and a caller that changes the dict it got does not change the next one's."""
    from regensus.model import presets

    folder = tmp_path / "presets"
    folder.mkdir()
    text = (presets.PRESET_DIR / "paper.toml").read_text(encoding="utf-8")
    (folder / "mine.toml").write_text(text, encoding="utf-8")
    monkeypatch.setattr(presets, "PRESET_DIR", folder)
    first = presets.load_preset("mine")
    assert first["values"]["c_s"] == 1000.0
    first["values"]["c_s"] = -1.0
    first["sources"]["c_s"] = "changed by the caller"
    again = presets.load_preset("mine")
    assert again["values"]["c_s"] == 1000.0 and "c_s" not in again["sources"]
    (folder / "mine.toml").write_text(text.replace("c_s = 1000.0", "c_s = 1234.5"),
                                      encoding="utf-8")
    assert presets.load_preset("mine")["values"]["c_s"] == 1234.5
    assert regensus.model("quarter", preset="mine").values["c_s"] == 1234.5


def test_models_by_name_are_each_the_callers_own():
    """``model(name)`` builds a preset's model once per version of its file; each caller gets
    its own tables, so a change to one model's values leaves the next one alone."""
    a = regensus.model("quarter")
    a.values["c_s"] = -1.0
    a.sources["c_s"] = "changed by the caller"
    b = regensus.model("quarter")
    assert b.values["c_s"] == 1000.0 and b is not a and b.values is not a.values
    assert "c_s" not in b.sources or b.sources["c_s"] != "changed by the caller"
    full = regensus.model("full", c_s=1234.0)
    assert full.values["c_s_fl"] == 1234.0
    assert regensus.model("full").values["c_s_fl"] != 1234.0
