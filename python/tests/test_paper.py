"""flexrobot.paper writes the files of `flexrobot paper --out DIR` with the same numbers (reference: the
command line's CSV files, the same library code), and its report."""

import flexrobot
from conftest import assert_close, cli_csv, run_cli

T_END = "0.5"


def test_paper_matches_the_command_line(tmp_path):
    run_cli("paper", "--out", str(tmp_path / "cli"), "--t-end", T_END)
    result = flexrobot.paper(tmp_path / "py", t_end=float(T_END))
    names = sorted(p.rsplit("/", 1)[-1] for p in result["files"])
    assert names == sorted(p.name for p in (tmp_path / "cli").iterdir())
    for exp in ["exp1.csv", "exp2.csv"]:
        ref, got = cli_csv(tmp_path / "cli" / exp), cli_csv(tmp_path / "py" / exp)
        assert list(got) == list(ref)
        for name in ref:
            assert_close(got[name], ref[name], what=f"{exp} {name}")
    assert "Experiment" in result["report"]
    assert result["regulator_gain"].shape[0] == 1
