"""``pi2kcca-cli fit-demo``: the DMP fitted to the built-in demonstration, as CSV and plot."""
import numpy as np

from pi2kcca.cli import main


def test_fit_demo_writes_a_close_fit(tmp_path, capsys):
    assert main(["fit-demo", "--out", str(tmp_path)]) == 0
    assert (tmp_path / "dmp_fit.png").stat().st_size > 0
    table = np.genfromtxt(tmp_path / "dmp_fit.csv", delimiter=",", names=True)
    assert table.dtype.names[:2] == ("t", "demo_q1")
    demo = np.column_stack([table[f"demo_q{j}"] for j in range(1, 5)])
    fitted = np.column_stack([table[f"dmp_q{j}"] for j in range(1, 5)])
    # the demonstration ends at the paper's SCARA goal joints, and the DMP follows it
    np.testing.assert_allclose(demo[-1], [0.7068, 1.1796, 0.0, 0.0], atol=1e-9)
    assert np.sqrt(np.mean((fitted - demo) ** 2)) < 0.015 * 1.1796
    assert "RMSE" in capsys.readouterr().out
