"""tools/column_collapse.py: its deposit measures on grains whose answer is known, and one short run end to end."""
import importlib.util

import numpy as np
import pytest

from conftest import REPO

spec = importlib.util.spec_from_file_location("column_collapse", REPO / "tools" / "column_collapse.py")
collapse = importlib.util.module_from_spec(spec)
spec.loader.exec_module(collapse)

DX = 0.005


def layer(x_end, rows=6):
    """One monolayer of grains on the lattice, from the back wall to x_end (grain centres dx/2 inside), six rows
    across."""
    xs = np.arange(DX / 2, x_end, DX)
    zs = (np.arange(rows) + 0.5) * DX
    x, z = np.meshgrid(xs, zs, indexing="ij")
    return np.stack([x.ravel(), np.full(x.size, DX / 2), z.ravel()], axis=1)


def test_a_monolayer_ends_where_its_last_grain_does():
    grains = layer(0.1)  # 20 columns of 6 grains: the deposit ends at 0.1 m
    binned, edge, mean_edge = collapse.deposit_fronts(grains, DX, 3.0, 0.0)
    assert binned == pytest.approx(0.1)
    assert edge == pytest.approx(0.1)
    assert mean_edge == pytest.approx(0.1)


def test_a_stray_grain_beyond_a_gap_is_not_the_front():
    grains = np.vstack([layer(0.1), [[0.2, DX / 2, DX / 2]]])
    binned, edge, mean_edge = collapse.deposit_fronts(grains, DX, 3.0, 0.0)
    assert binned == pytest.approx(0.1)
    assert edge == pytest.approx(0.1)
    assert mean_edge == pytest.approx(0.1)


def test_the_edge_moves_with_the_front_grains_and_the_mean_over_the_rows():
    # Two of the six rows reach 1.5 mm further; the rows' furthest grains average 0.5 mm further.
    grains = layer(0.1)
    front = grains[:, 0] > 0.1 - DX
    ahead = front & (grains[:, 2] < 2 * DX)
    grains[ahead, 0] += 0.0015
    binned, edge, mean_edge = collapse.deposit_fronts(grains, DX, 3.0, 0.0)
    assert binned == pytest.approx(0.1)  # the bins do not see it
    assert edge == pytest.approx(0.1015)
    assert mean_edge == pytest.approx(0.1005)


def test_a_thin_bin_ends_the_deposit():
    # The last column holds 2 of 6 grains, under half a monolayer: the deposit ends a column earlier.
    grains = layer(0.1)
    keep = ~((grains[:, 0] > 0.1 - DX) & (grains[:, 2] > 2 * DX))
    binned, edge, mean_edge = collapse.deposit_fronts(grains[keep], DX, 3.0, 0.0)
    assert binned == pytest.approx(0.095)
    assert edge == pytest.approx(0.095)
    assert mean_edge == pytest.approx(0.095)


def test_a_short_run_prints_every_frame_and_the_last(capsys, tmp_path):
    out_json = tmp_path / "collapse.json"
    rc = collapse.main(["--set", "simulation.endTime=0.1", "--threads", "2", "--json", str(out_json)])
    out = capsys.readouterr().out
    assert rc == 0
    assert out.count("\n") == 1 + 4 + 1  # header, frames 0, 1/30, 2/30, 3/30 s, summary
    result = __import__("json").loads(out_json.read_text())
    assert result["time"] == pytest.approx(0.1)
    # At 0.1 s the column has only begun to fall: the front is near L0 and the top near H0.
    assert -0.1 < result["runoutMeanEdge"] <= result["runoutEdge"] + 1e-12
    assert 0.8 < result["top"] <= 1.01


def test_an_override_the_scene_refuses_exits_2_naming_the_key(capsys):
    rc = collapse.main(["--set", "simulation.particleSpacing=-1"])
    assert rc == 2
    assert "particleSpacing" in capsys.readouterr().err
