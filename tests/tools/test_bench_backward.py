"""pixelreach-bench backward writes its figures: every variant timed, every ratio paired."""

import json

from pixelreach.tools.bench import main


def test_the_backward_benchmark_writes_both_paths_of_both_agents(tmp_path, capsys):
    out, table = tmp_path / "backward.json", tmp_path / "data" / "backward.json"
    argv = ["backward", "--repeats", "1", "--updates", "2", "--out", str(out)]
    assert main([*argv, "--table", str(table)]) == 0
    report = json.loads(out.read_text())
    assert json.loads(table.read_text()) == report  # the table's renderer reads the whole report
    assert set(report["manual_speedup"]) == {
        f"{kind} {size}" for kind in ("sac", "td3") for size in ("reach_sac", "papers")
    }
    assert all(ms > 0 for ms in report["ms_per_update"].values())
    assert len(report["ms_per_update"]) == 8 and "autograd / manual" in capsys.readouterr().out
