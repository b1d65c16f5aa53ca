"""tools/tank_at_rest.py: its measures on fields whose answer is known, and one short run end to end."""
import importlib.util

import numpy as np
import pytest

from conftest import REPO

spec = importlib.util.spec_from_file_location("tank_at_rest", REPO / "tools" / "tank_at_rest.py")
tank = importlib.util.module_from_spec(spec)
spec.loader.exec_module(tank)


def lattice(spacing=0.005, size=(0.1, 0.2, 0.1)):
    axes = [np.arange(spacing / 2, s, spacing) for s in size]
    return np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)


def test_a_hydrostatic_field_has_the_gradient_rho_g():
    x = lattice()
    depth = 0.2 - x[:, 1]
    assert tank.interior_gradient_over_rho_g(x, 1000 * 9.81 * depth, [0, 0, 0], [0.1, 0.3, 0.1], 0.02, 1000,
                                             9.81) == pytest.approx(1.0, abs=1e-9)
    # 5 % too steep reads 1.05; a constant offset does not enter.
    assert tank.interior_gradient_over_rho_g(x, 1.05 * 1000 * 9.81 * depth + 300, [0, 0, 0], [0.1, 0.3, 0.1], 0.02,
                                             1000, 9.81) == pytest.approx(1.05, abs=1e-9)


def test_rms_speed_of_known_velocities():
    v = np.zeros((4, 3))
    v[:, 0] = [0.003, -0.003, 0.003, -0.003]
    assert tank.rms_speed(v) == pytest.approx(0.003)
    v[0] = [0, 0.006, 0]  # one of four at 6 mm/s, three at 3: sqrt((36 + 27) / 4) mm/s
    assert tank.rms_speed(v) == pytest.approx(np.sqrt(63 / 4) * 1e-3)


def test_a_tank_too_small_for_the_margin_is_refused():
    x = lattice(size=(0.03, 0.03, 0.03))
    with pytest.raises(ValueError, match="too few"):
        tank.interior_gradient_over_rho_g(x, np.zeros(len(x)), [0, 0, 0], [0.03, 0.3, 0.03], 0.02, 1000, 9.81)


def test_a_short_coarse_run_prints_every_frame_and_fails_the_gate(capsys):
    # Settled for 0.1 s only, at 1 cm: still ringing, so the gate must fail (exit 1), frame by frame.
    rc = tank.main(["--set", "simulation.particleSpacing=0.01", "--set", "simulation.settleTime=0.1",
                    "--set", "simulation.endTime=0.2", "--from-time", "0.1", "--threads", "2"])
    out = capsys.readouterr().out
    assert rc == 1
    assert out.count("\n") == 1 + 3 + 1  # header, frames 0.10, 0.15, 0.20, summary
    assert "FAILS" in out and "3 frames from t = 0.1 s" in out


def test_an_override_the_scene_refuses_exits_2_naming_the_key(capsys):
    rc = tank.main(["--set", "simulation.particleSpacing=-1"])
    assert rc == 2
    assert "particleSpacing" in capsys.readouterr().err
