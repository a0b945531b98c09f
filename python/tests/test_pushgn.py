"""pushgn's Python module against the C++ library: same bytes, shapes, errors, plans, the GIL."""
import json
import os
import subprocess
import threading
import time

import numpy as np
import pytest

import pushgn

WEIGHTS = "weights/pushgn-general-v2.pgnw"
SCENE = "examples/two_boxes.json"


@pytest.fixture(scope="module")
def model():
    return pushgn.Model.load(WEIGHTS)


def scene_arrays(scene):
    return scene.positions, scene.rotations, scene.sizes


def test_model_properties(model):
    assert model.parameter_count == 255826
    assert model.architecture["steps"] == 10
    assert model.architecture["box_frames"] == "canonical"
    assert json.loads(model.metadata)["backend"] == "native-fp32"


def test_predict_matches_the_cli_bytes(model):
    # The CLI prints doubles with round-trip precision: equal floats are equal bytes.
    push = "1,0.2,0;0.47,0.01,0.065"
    cli = subprocess.run([os.environ["PUSHGN_CLI"], "predict", "--weights", WEIGHTS, "--scene", SCENE, "--push", push,
                          "--json"], check=True, capture_output=True, text=True).stdout
    want = json.loads(cli)["objects_after"]
    scene = pushgn.load_scene(SCENE)
    pos, rot = pushgn.Predictor(model, threads=1).predict(*scene_arrays(scene), [[1, 0.2, 0]], [[0.47, 0.01, 0.065]])
    assert pos.shape == (1, len(scene), 3) and rot.shape == (1, len(scene), 3, 3)
    assert pos.dtype == np.float64
    for i, o in enumerate(want):
        assert pos[0, i].tolist() == o["position"]
        assert rot[0, i].reshape(9).tolist() == o["rotation"]


def test_batch_equals_one_at_a_time_and_mixed_scenes(model):
    rng = np.random.default_rng(3)
    scene = pushgn.load_scene("examples/five_boxes.json")
    b = 7
    directions = np.c_[np.cos(rng.uniform(0, 6.28, b)), np.sin(rng.uniform(0, 6.28, b)), np.zeros(b)]
    endpoints = scene.positions[rng.integers(0, len(scene), b)] * [1, 1, 0] + [0, 0, 0.065]
    predictor = pushgn.Predictor(model)
    pos, rot = predictor.predict(*scene_arrays(scene), directions, endpoints)
    for i in range(b):
        p1, r1 = predictor.predict(*scene_arrays(scene), directions[i:i + 1], endpoints[i:i + 1])
        assert np.array_equal(p1[0], pos[i]) and np.array_equal(r1[0], rot[i])
    two = pushgn.load_scene(SCENE)
    after = predictor.predict_scenes([scene, two], directions[:2], endpoints[:2])
    assert [len(s) for s in after] == [5, 2]
    assert np.array_equal(after[0].positions, pos[0])
    assert after[0].names == scene.names


def test_bad_input_raises_value_error(model):
    predictor = pushgn.Predictor(model)
    scene = pushgn.load_scene(SCENE)
    p, r, s = scene_arrays(scene)
    d, e = [[1, 0, 0]], [[0.47, 0, 0.065]]
    with pytest.raises(ValueError, match=r"positions: expected shape \(n, 3\), got \(2, 2\)"):
        predictor.predict(p[:, :2], r, s, d, e)
    with pytest.raises(ValueError, match="rotations"):
        predictor.predict(p, r[:1], s, d, e)
    with pytest.raises(ValueError, match="endpoints"):
        predictor.predict(p, r, s, d, [[0.47, 0, 0.065], [0, 0, 0]])
    nan = p.copy()
    nan[0, 0] = np.nan
    with pytest.raises(ValueError):
        predictor.predict(nan, r, s, d, e)
    skew = r.copy()
    skew[0] = [[1, 0.2, 0], [0, 1, 0], [0, 0, 1]]
    with pytest.raises(ValueError, match="rotation"):
        predictor.predict(p, skew, s, d, e)
    with pytest.raises(ValueError):
        predictor.predict(p, r, s, [[0, 0, 0]], e)  # no horizontal direction
    with pytest.raises((ValueError, TypeError)):
        predictor.predict("not an array", r, s, d, e)
    crowd = 65
    with pytest.raises(ValueError, match="limit of 64"):
        predictor.predict(np.c_[np.arange(crowd) * 0.3, np.zeros(crowd), np.full(crowd, 0.05)],
                          np.tile(np.eye(3), (crowd, 1, 1)), np.full((crowd, 3), 0.1), d, e)
    with pytest.raises(ValueError, match="precision"):
        pushgn.Predictor(model, precision="fp8")
    with pytest.raises(ValueError):
        pushgn.Model.load("weights/no-such-file.pgnw")
    with pytest.raises(ValueError):
        pushgn.load_scene("examples/wall.obj")


def test_plan_round_trips_through_json(model):
    scene = pushgn.load_scene("examples/five_boxes.json")
    planner = pushgn.Planner(model)
    plan = planner.plan(scene, "right_of(brown_box, orange_box)", max_pushes=1, seed=1)
    assert plan.satisfied
    doc = json.loads(plan.to_json())
    assert len(doc["pushes"]) == len(plan.pushes) == 1
    push = plan.pushes[0]
    assert scene.names[push["target"]] == "brown_box"
    assert np.allclose(doc["pushes"][0]["direction"], push["direction"])
    assert np.allclose(doc["pushes"][0]["endpoint"], push["endpoint"])
    final = push["predicted"]
    check = pushgn.evaluate_goal(scene, final, "right_of(brown_box, orange_box)")
    assert check["relations"][0]["holds"] and check["relations"][0]["margin"] > 0
    again = pushgn.Planner(WEIGHTS).plan(scene, "right_of(brown_box, orange_box)", max_pushes=1, seed=1)
    assert np.array_equal(again.pushes[0]["endpoint"], push["endpoint"])  # same seed: same plan
    svg = plan.to_svg()
    assert svg.startswith("<svg") and "brown_box" in svg
    with pytest.raises(ValueError, match="no_such_box"):
        planner.plan(scene, "right_of(no_such_box, orange_box)")


def test_predict_releases_the_gil(model):
    # A Python thread keeps running while another is inside predict (one library thread, so a
    # core stays free for it). With the GIL held it could not run at all during the call.
    scene = pushgn.load_scene("examples/five_boxes.json")
    n = 5000
    directions = np.tile([1.0, 0.0, 0.0], (n, 1))
    endpoints = np.tile(scene.positions[0] * [1, 1, 0] + [0, 0, 0.065], (n, 1))
    predictor = pushgn.Predictor(model, threads=1)
    inside = threading.Event()
    done = threading.Event()
    span = []

    def work():
        inside.set()
        t = time.perf_counter()
        predictor.predict(*scene_arrays(scene), directions, endpoints)
        span.append(time.perf_counter() - t)
        done.set()

    worker = threading.Thread(target=work)
    worker.start()
    inside.wait()
    ticks = 0
    while not done.is_set():
        ticks += 1
    worker.join()
    start = time.perf_counter()
    alone = 0
    while time.perf_counter() - start < 0.05:
        alone += 1
    assert span[0] > 0.1, "the call was too short to tell"
    assert ticks > alone, f"{ticks} loop turns during a {span[0]:.2f} s predict (50 ms alone: {alone})"


def test_the_example_script_runs(tmp_path):
    out = tmp_path / "plan.svg"
    run = subprocess.run(["python3" if not os.path.exists("/usr/bin/python3") else "/usr/bin/python3",
                          "examples/plan_push.py", str(out)], capture_output=True, text=True,
                         env=dict(os.environ))
    assert run.returncode == 0, run.stderr
    assert "push 1: brown_box" in run.stdout
    assert out.read_text().startswith("<svg")
