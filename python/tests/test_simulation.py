"""The Python module against the command line: same frames, same errors, pieces equal the whole."""
import os
import signal
import threading

import numpy as np
import pytest

import silt
from conftest import REPO, SMALL, cli

SCENE = REPO / "scenes" / "first_run.json"
FRAME_FILES = ["particles_000000.ply", "particles_000001.ply", "particles_000002.ply", "particles_000003.ply"]


def small_simulation():
    return silt.Simulation(silt.load_scene(SCENE, overrides=SMALL), threads=2)


def test_run_writes_the_cli_frames_byte_for_byte(cli_run, tmp_path):
    sim = small_simulation()
    summary = sim.run(str(tmp_path), preview=False)
    assert summary["finished"] and summary["last_frame"] == 3
    for name in FRAME_FILES + [n.replace(".ply", ".vtu") for n in FRAME_FILES]:
        assert (tmp_path / name).read_bytes() == (cli_run / name).read_bytes(), name


def test_write_frame_after_advance_matches_the_cli_frame(cli_run, tmp_path):
    sim = small_simulation()
    sim.advance_to(2 / 30)
    sim.write_frame(str(tmp_path))
    assert (tmp_path / "particles_000002.ply").read_bytes() == (cli_run / "particles_000002.ply").read_bytes()
    # The columns a script reads are the frame's columns.
    frame = silt.read_frame(str(cli_run / "particles_000002.ply"))
    p = sim.particles
    assert frame["index"] == 2 and p["index"] == 2
    assert p["position"].shape == (sim.particle_count, 3) and p["position"].dtype == np.float32
    for name in ("position", "velocity", "id", "material", "saturation", "storedWater", "pressure"):
        np.testing.assert_array_equal(p[name], frame[name], err_msg=name)
    # Both materials are there: water (0) and sand (1), in stable-id order.
    assert set(np.unique(p["material"])) == {0, 1}
    assert np.all(np.diff(p["id"]) > 0)


def test_advancing_in_pieces_equals_advancing_at_once():
    whole = small_simulation()
    whole.advance_to(0.1)
    pieces = small_simulation()
    for t in (1 / 30, 2 / 30, 0.1):
        pieces.advance_to(t)
    assert pieces.time == whole.time == 0.1
    assert pieces.steps == whole.steps
    a, b = whole.particles, pieces.particles
    for name in a:
        if isinstance(a[name], np.ndarray):
            np.testing.assert_array_equal(a[name], b[name], err_msg=name)


def test_a_dict_scene_equals_its_file(tmp_path):
    import json
    document = json.loads(SCENE.read_text())
    from_dict = silt.Simulation(silt.load_scene(document, overrides=SMALL), threads=1)
    from_file = silt.Simulation(silt.load_scene(str(SCENE), overrides=SMALL), threads=1)
    from_dict.advance_to(1 / 30)
    from_file.advance_to(1 / 30)
    np.testing.assert_array_equal(from_dict.particles["position"], from_file.particles["position"])


@pytest.mark.parametrize("name", ["negative_density.json", "bad_emitter_type.json", "inverted_domain.json",
                                  "malformed.json", "missing_mesh.json", "broken_mesh.json"])
def test_a_bad_scene_raises_scene_error_with_the_cli_message(name):
    path = REPO / "tests" / "bad_scenes" / name
    code, stderr = cli("run", str(path), "-o", os.devnull + "/never", "-q")
    assert code == 2
    with pytest.raises(silt.SceneError) as error:
        silt.Simulation(silt.load_scene(str(path)))
    assert stderr.strip() == "silt: error: " + str(error.value)


def test_bad_overrides_and_dicts_name_the_path_found_and_allowed():
    with pytest.raises(silt.SceneError, match=r"simulation\.particleSpacing: found -1; expected a number in"):
        silt.load_scene(SCENE, overrides={"simulation.particleSpacing": -1})
    import json
    document = json.loads(SCENE.read_text())
    document["materials"]["water"]["type"] = "lava"
    with pytest.raises(silt.SceneError, match=r"^<dict>: materials\.water\.type: found \"lava\"; expected"):
        silt.load_scene(document)
    with pytest.raises(silt.SceneError, match=r"^<dict>: domain: found nothing"):
        silt.load_scene({"materials": {"water": {"type": "fluid"}}})
    with pytest.raises(silt.SceneError, match="no_such_scene.json"):
        silt.load_scene(REPO / "no_such_scene.json")
    with pytest.raises(TypeError):
        silt.load_scene(SCENE, overrides=["simulation.endTime=1"])
    sim = small_simulation()
    with pytest.raises(ValueError, match=r"t = -1 s is before the simulation's time, 0 s"):
        sim.advance_to(-1.0)


def test_times_that_differ_by_rounding_take_no_step():
    # 0.1 + 0.1 + 0.1 is 0.30000000000000004, a few ulps past 0.3, the frame time at 30 fps:
    # asking for 0.3 afterwards is where the simulation already is.
    sim = small_simulation()
    t = 0.0
    for _ in range(3):
        t += 0.1
        sim.advance_to(t)
    steps = sim.steps
    sim.advance_to(0.3)  # a few ulps before now: already there
    assert sim.steps == steps
    assert sim.time == t
    with pytest.raises(ValueError, match="before the simulation's time"):
        sim.advance_to(0.29)


def test_ctrl_c_stops_between_steps_and_the_simulation_goes_on():
    sim = small_simulation()
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        sim.advance_to(100.0)  # far past the scene's end: only the signal stops it
    timer.join()
    stopped = sim.time
    assert 0 < stopped < 100.0
    sim.advance_to(stopped + 0.01)
    assert sim.time == pytest.approx(stopped + 0.01, abs=1e-12)
    assert np.all(np.isfinite(sim.particles["position"]))


def test_a_checkpoint_resumes_to_the_cli_frames(cli_run, tmp_path):
    # A run folder written by the module, its checkpoint replaced by one taken at frame 1.
    run_dir = tmp_path / "run"
    small_simulation().run(str(run_dir), preview=False)
    sim = small_simulation()
    sim.advance_to(1 / 30)
    sim.write_checkpoint(str(run_dir / "checkpoint.silt"))
    for name in FRAME_FILES[2:]:
        (run_dir / name).unlink()
    resumed = silt.Simulation.resume(str(run_dir), threads=2)
    assert resumed.next_frame == 2 and resumed.time == pytest.approx(1 / 30, abs=1e-15)
    assert resumed.run(str(run_dir), preview=False)["finished"]
    for name in FRAME_FILES[2:]:
        assert (run_dir / name).read_bytes() == (cli_run / name).read_bytes(), name
    with pytest.raises(silt.SceneError, match="run.json"):
        silt.Simulation.resume(str(tmp_path / "no_run_here"))


def test_run_after_advancing_by_hand_writes_only_the_frames_ahead(cli_run, tmp_path):
    sim = small_simulation()
    sim.advance_to(2 / 30)
    summary = sim.run(str(tmp_path), preview=False)
    assert summary["finished"] and summary["last_frame"] == 3
    assert not (tmp_path / "particles_000001.ply").exists()
    for name in FRAME_FILES[2:]:
        assert (tmp_path / name).read_bytes() == (cli_run / name).read_bytes(), name


def test_the_stage_list_follows_the_scene():
    # Sand and water: the porous and granular stages are there; a settling
    # start leaves the simulation at t = 0 at rest.
    sim = small_simulation()
    assert sim.stages[0] == "neighbours" and sim.stages[-1] == "emit and remove"
    assert {"darcy flow", "absorption", "granular stress", "rigid clusters"} <= set(sim.stages)
    water = silt.Simulation(silt.load_scene(str(REPO / "scenes/dam_break.json"),
                                            overrides={"simulation.particleSpacing": 0.02}), threads=1)
    assert "darcy flow" not in water.stages and "granular stress" not in water.stages
    tank = str(REPO / "scenes/hydrostatic.json")
    settled = silt.Simulation(silt.load_scene(tank, overrides={"simulation.settleTime": 0.05}), threads=1)
    lattice = silt.Simulation(silt.load_scene(tank), threads=1)
    assert settled.time == 0 and settled.steps == 0
    assert np.all(settled.particles["velocity"] == 0)
    # The settling moved the particles off the lattice start.
    moved = np.abs(settled.particles["position"] - lattice.particles["position"]).max()
    assert moved > 1e-6


def test_stats_are_the_stats_jsonl_line_of_the_state_now(cli_run):
    # After advancing to a frame time, the dict holds what `silt run` wrote
    # for that frame (all but the wall time); water is conserved through it.
    import json
    sim = small_simulation()
    sim.advance_to(2 / 30)
    stats = sim.stats
    line = json.loads((cli_run / "stats.jsonl").read_text().splitlines()[2])
    assert stats["frame"] == 2 and stats["wall"] > 0
    for key in line:
        if key != "wall":
            assert stats[key] == line[key], key
    water = stats["water"]
    assert water["total"] == pytest.approx(water["free"] + water["stored"], rel=1e-12)
    assert water["drained"] == 0


def test_bed_shear_from_a_script_carries_the_bed():
    # interphaseDrag "bedShear" through the module's overrides: water released
    # at 0.8 m/s over a flat bed entrains its top grains (stats), whose layer
    # then moves along the flow; without it the bed stays.
    channel = REPO / "tests" / "data" / "bed_channel.json"
    moved = {}
    for law in ("bedShear", "none"):
        sim = silt.Simulation(silt.load_scene(channel, overrides={"simulation.interphaseDrag": law}), threads=2)
        sim.advance_to(0.15)
        p = sim.particles
        top = (p["material"] == 1) & (p["position"][:, 1] > 0.01)  # the bed's top layer
        moved[law] = float(p["velocity"][top, 0].mean())
        entrained = sim.stats["bedShear"]["entrained"]
        assert (entrained > 0) == (law == "bedShear"), (law, entrained)
    assert moved["bedShear"] > 10 * abs(moved["none"]), moved


def test_parse_overrides_reads_set_assignments_and_names_a_bad_one():
    assert silt.parse_overrides(["simulation.endTime=0.5", 'simulation.pressureSolver="dfsph"',
                                 "bodies.0.box.max=[0.05,0.2,0.03]"]) == {
        "simulation.endTime": 0.5, "simulation.pressureSolver": "dfsph", "bodies.0.box.max": [0.05, 0.2, 0.03]}
    with pytest.raises(ValueError, match="expected PATH=VALUE"):
        silt.parse_overrides(["simulation.endTime"])
    with pytest.raises(ValueError, match="simulation.pressureSolver=dfsph: the value is not JSON"):
        silt.parse_overrides(["simulation.pressureSolver=dfsph"])


def test_drucker_prager_sand_carries_its_stress_in_particles_and_frames(tmp_path):
    scene = silt.load_scene(REPO / "scenes" / "sand_column.json",
                            overrides={"materials.sand.granularModel": "druckerPrager"})
    sim = silt.Simulation(scene, threads=1)
    sim.advance_to(1 / 30)
    stress = sim.particles["granularStress"]  # xx yy zz xy yz zx, Pa, tension positive
    assert stress.shape == (sim.particle_count, 6) and stress.dtype == np.float32
    # A deviator, and the sand at rest at the column's foot carries some.
    np.testing.assert_allclose(stress[:, :3].sum(axis=1), 0, atol=1e-5 * np.abs(stress).max())
    assert np.abs(stress).max() > 0
    sim.write_frame(str(tmp_path))
    frame = silt.read_frame(str(tmp_path / "particles_000001.ply"))
    np.testing.assert_array_equal(frame["granularStress"], stress)
    # ld09 sand carries no such stress, and its frames have no such columns.
    plain = silt.Simulation(silt.load_scene(REPO / "scenes" / "sand_column.json"), threads=1)
    assert "granularStress" not in plain.particles
