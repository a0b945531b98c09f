"""pushgn's Python module against the C++ library: same bytes, shapes, errors, plans, the GIL."""
import json
import os
import subprocess
import threading
import time

import numpy as np
import pytest

import pushgn

WEIGHTS = "weights/pushgn-general-v3.pgnw"
SCENE = "examples/two_boxes.json"
# The tests that compare with the command-line tool, which a build without the tools lacks.
needs_cli = pytest.mark.skipif("PUSHGN_CLI" not in os.environ, reason="pushgn CLI not built (PUSHGN_CLI unset)")


@pytest.fixture(scope="module")
def model():
    return pushgn.Model.load(WEIGHTS)


def scene_arrays(scene):
    return scene.positions, scene.rotations, scene.sizes


def test_model_properties(model):
    assert model.parameter_count == 255954
    assert model.architecture["steps"] == 10
    assert model.architecture["box_frames"] == "canonical"
    assert model.architecture["pusher_inputs"] is True
    assert model.architecture["aggregation"] == "sum"
    assert json.loads(model.metadata)["backend"] == "native-fp32"


def test_pusher_option(model):
    # The shipped model reads the pusher: the default is 0.08 x 0.03 m, another pusher moves the
    # boxes differently; a model without pusher inputs gives the same bytes for any pusher; a bad
    # one is an error naming it.
    scene = pushgn.load_scene(SCENE)
    args = (*scene_arrays(scene), [[1, 0.2, 0]], [[0.47, 0.01, 0.065]])
    a = pushgn.Predictor(model, threads=1).predict(*args)
    assert np.array_equal(a[0], pushgn.Predictor(model, threads=1, pusher=(0.08, 0.03)).predict(*args)[0])
    b = pushgn.Predictor(model, threads=1, pusher=(0.06, 0.045)).predict(*args)
    assert not np.array_equal(a[0], b[0])
    blind = pushgn.Model.load("weights/pushgn-general-v2.pgnw")
    assert blind.architecture["pusher_inputs"] is False
    c = pushgn.Predictor(blind, threads=1).predict(*args)
    assert np.array_equal(c[0], pushgn.Predictor(blind, threads=1, pusher=(0.06, 0.045)).predict(*args)[0])
    with pytest.raises(ValueError, match="pusher width"):
        pushgn.Predictor(model, pusher=(float("nan"), 0.03))


@needs_cli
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


@needs_cli
def test_mirror_average_matches_the_cli_bytes(model):
    # The same option through the CLI and Python; and it changes the prediction.
    push = "1,0.2,0;0.47,0.01,0.065"
    cli = subprocess.run([os.environ["PUSHGN_CLI"], "predict", "--weights", WEIGHTS, "--scene", SCENE, "--push", push,
                          "--json", "--mirror-average"], check=True, capture_output=True, text=True).stdout
    want = json.loads(cli)["objects_after"]
    scene = pushgn.load_scene(SCENE)
    args = (*scene_arrays(scene), [[1, 0.2, 0]], [[0.47, 0.01, 0.065]])
    pos, rot = pushgn.Predictor(model, threads=1, mirror_average=True).predict(*args)
    plain, _ = pushgn.Predictor(model, threads=1).predict(*args)
    for i, o in enumerate(want):
        assert pos[0, i].tolist() == o["position"]
        assert rot[0, i].reshape(9).tolist() == o["rotation"]
    assert not np.array_equal(pos, plain)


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


def test_bf16_and_int8_are_close_to_fp32(model):
    scene = pushgn.load_scene("examples/five_boxes.json")
    d, e = [[1, 0.2, 0]], [[0.47, 0.01, 0.065]]
    want, _ = pushgn.Predictor(model, precision="fp32").predict(*scene_arrays(scene), d, e)
    for precision in ("bf16", "int8"):
        got, _ = pushgn.Predictor(model, precision=precision).predict(*scene_arrays(scene), d, e)
        assert np.abs(got - want).max() < 0.01, precision  # metres: within a centimetre here
        assert not np.array_equal(got, want), precision     # and really another path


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


def eleven_boxes():
    n = 11
    return pushgn.Scene(np.c_[np.arange(n) * 0.2, np.zeros(n), np.full(n, 0.05)], np.tile(np.eye(3), (n, 1, 1)),
                        np.full((n, 3), 0.1), [f"box{i}" for i in range(n)])


@needs_cli
def test_untrained_object_counts_are_refused_unless_allowed(model, tmp_path):
    # The shipped model was trained on 1-10 boxes (its metadata says so): 11 are refused, naming
    # the count, the range and the keyword; allow_untrained_object_counts=True predicts them as the
    # CLI's --allow-untrained-object-counts does, and lets a planner plan.
    assert model.trained_objects == (1, 10) and model.trained_objects_source == "metadata"
    scene = eleven_boxes()
    d, e = [[1, 0, 0]], [[0.02, 0, 0.065]]
    with pytest.raises(ValueError, match=r"has 11 objects, outside the object counts the model was trained on \(1-10\)"):
        pushgn.Predictor(model).predict(*scene_arrays(scene), d, e)
    with pytest.raises(ValueError, match=r"allow_untrained_object_counts=True"):
        pushgn.Predictor(model).predict_scenes([scene], d, e)
    pos, _ = pushgn.Predictor(model, threads=1, allow_untrained_object_counts=True).predict(*scene_arrays(scene), d, e)
    path = tmp_path / "eleven.json"
    path.write_text(scene.to_json())
    cli = subprocess.run([os.environ["PUSHGN_CLI"], "predict", "--weights", WEIGHTS, "--scene", str(path), "--push",
                          "1,0,0;0.02,0,0.065", "--json", "--allow-untrained-object-counts"], check=True,
                         capture_output=True, text=True).stdout
    for i, o in enumerate(json.loads(cli)["objects_after"]):
        assert pos[0, i].tolist() == o["position"]
    ten = pushgn.Scene(scene.positions[:10], scene.rotations[:10], scene.sizes[:10], scene.names[:10])
    assert len(pushgn.Predictor(model).predict_scenes([ten], d, e)) == 1
    with pytest.raises(ValueError, match="plan: the scene has 11 objects"):
        pushgn.Planner(model).plan(scene, "right_of(box0, box1)", max_pushes=1, candidates=20)
    plan = pushgn.Planner(model, allow_untrained_object_counts=True).plan(scene, "right_of(box0, box1)", max_pushes=1,
                                                                         candidates=20)
    assert json.loads(plan.to_json())["filtered"]["predicted"] > 0
    # In range, the keyword changes nothing.
    assert pushgn.eval(model, DATA, split="test", allow_untrained_object_counts=True) == pushgn.eval(model, DATA,
                                                                                                    split="test")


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


def test_plan_under_pose_noise(model):
    # A pose noise makes every candidate predicted from noisy copies too: twice the model batches
    # with the default 4 copies (one more batch per expansion); the same call, the same plan.
    scene = pushgn.load_scene("examples/five_boxes.json")
    planner = pushgn.Planner(model)
    goal = "right_of(brown_box, orange_box)"
    plain = planner.plan(scene, goal, max_pushes=1, seed=1)
    noisy = planner.plan(scene, goal, max_pushes=1, seed=1, pose_noise_m=0.005, pose_noise_deg=2)
    assert noisy.expansions == 2 * plain.expansions
    again = planner.plan(scene, goal, max_pushes=1, seed=1, pose_noise_m=0.005, pose_noise_deg=2)
    assert json.loads(noisy.to_json())["pushes"] == json.loads(again.to_json())["pushes"]
    quiet = planner.plan(scene, goal, max_pushes=1, seed=1, pose_noise_m=0.005, pose_noise_deg=2, noise_samples=0)
    assert quiet.expansions == plain.expansions
    with pytest.raises(ValueError, match="pose_noise"):
        planner.plan(scene, goal, pose_noise_m=-1.0)
    with pytest.raises(ValueError, match="noise_samples"):
        planner.plan(scene, goal, pose_noise_m=0.005, noise_samples=65)


def test_replanning_compares_stay_put_with_the_origin(model):
    # After earlier pushes a plan judges stay-put against the scene the task began from: a box 5 cm
    # from where it began breaks the goal that holds as seen, unless an earlier push was aimed at it.
    scene = pushgn.load_scene("examples/five_boxes.json")
    planner = pushgn.Planner(model)
    goal = "left_of(green_box, orange_box)"
    assert planner.plan(scene, goal).satisfied and planner.plan(scene, goal).pushes == []
    positions = scene.positions
    positions[3, 0] += 0.05  # blue_box
    now = pushgn.Scene(positions, scene.rotations, scene.sizes, scene.names)
    assert planner.plan(now, goal).pushes == []  # no origin: the scene as given is the start
    assert not pushgn.evaluate_goal(scene, now, goal)["satisfied"]
    replan = planner.plan(now, goal, origin=scene)
    assert replan.pushes != [] or not replan.satisfied
    for pushed in (["blue_box"], [3]):
        again = planner.plan(now, goal, origin=scene, pushed=pushed)
        assert again.satisfied and again.pushes == []
    with pytest.raises(ValueError, match="no object named 'purple_box'"):
        planner.plan(now, goal, origin=scene, pushed=["purple_box"])
    with pytest.raises(ValueError, match="pushed: object 5"):
        planner.plan(now, goal, origin=scene, pushed=[5])


def test_observation_filter_averages_agreeing_observations():
    scene = pushgn.load_scene("examples/five_boxes.json")
    f = pushgn.ObservationFilter(0.005, 2.0)
    f.observe(scene)
    positions = scene.positions
    positions[:, 0] += 0.002  # every box seen 2 mm further right: within the noise
    f.observe(pushgn.Scene(positions, scene.rotations, scene.sizes, scene.names))
    assert np.allclose(f.scene.positions, scene.positions + [0.001, 0, 0], atol=1e-12)
    assert np.array_equal(f.origin.positions, f.scene.positions)
    predicted = f.scene.positions
    predicted[1, 1] += 0.03  # a push is predicted to move orange_box 3 cm
    f.expect(pushgn.Scene(predicted, scene.rotations, scene.sizes, scene.names))
    f.observe(scene)
    assert np.array_equal(f.scene.positions[1], scene.positions[1])  # started over
    assert np.allclose(f.origin.positions[1], scene.positions[1] + [0.001, 0, 0], atol=1e-12)  # kept
    with pytest.raises(ValueError, match="the first had 5"):
        f.observe(pushgn.load_scene("examples/two_boxes.json"))
    with pytest.raises(ValueError, match="pose_noise_m"):
        pushgn.ObservationFilter(-1.0, 2.0)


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


DATA = "tests/data/regression-general-v2.pgnd"


@needs_cli
def test_eval_equals_the_cli_and_an_independent_computation(model):
    cli = json.loads(subprocess.run([os.environ["PUSHGN_CLI"], "eval", "--json", "--weights", WEIGHTS, "--data", DATA,
                                     "--split", "test"], check=True, capture_output=True, text=True).stdout)
    assert pushgn.eval(WEIGHTS, DATA, split="test") == cli
    by_model = pushgn.eval(model, DATA, split="test", threads=1)
    assert "weights" not in by_model and by_model == {k: v for k, v in cli.items() if k != "weights"}
    mirrored = json.loads(subprocess.run([os.environ["PUSHGN_CLI"], "eval", "--json", "--weights", WEIGHTS, "--data",
                                          DATA, "--split", "test", "--mirror-average"], check=True, capture_output=True,
                                         text=True).stdout)
    assert mirrored["mirror_average"] is True and cli["mirror_average"] is False
    assert pushgn.eval(WEIGHTS, DATA, split="test", mirror_average=True) == mirrored

    # The position error recomputed here from read_dataset and predict_scenes, each push told the
    # pusher its scene was simulated with (the data randomises it per scene).
    predictor = pushgn.Predictor(model)
    errors, pushes, default_pusher = [], 0, []
    for batch in pushgn.read_dataset(DATA, split="test", batch=64):
        pushes += len(batch["before"])
        assert batch["directions"].shape == (len(batch["before"]), 3)
        assert batch["pushers"].shape == (len(batch["before"]), 2)
        assert ((batch["pushers"][:, 0] >= 0.06) & (batch["pushers"][:, 0] <= 0.10)).all()
        predicted = predictor.predict_scenes(batch["before"], batch["directions"], batch["endpoints"],
                                             pushers=batch["pushers"])
        untold = predictor.predict_scenes(batch["before"], batch["directions"], batch["endpoints"])
        for p, t in zip(untold, batch["after"]):
            default_pusher.extend(np.linalg.norm(p.positions - t.positions, axis=1) * 100)
        for p, t in zip(predicted, batch["after"]):
            errors.extend(np.linalg.norm(p.positions - t.positions, axis=1) * 100)
    assert pushes == cli["pushes"] and len(errors) == cli["objects"]
    assert np.mean(errors) == pytest.approx(cli["position_error_cm"]["mean"], rel=1e-9)
    assert np.mean(default_pusher) > 1.2 * np.mean(errors)  # the wrong pusher costs accuracy
    with pytest.raises(ValueError, match="pushers"):
        predictor.predict_scenes(batch["before"], batch["directions"], batch["endpoints"],
                                 pushers=np.zeros((len(batch["before"]) + 1, 2)))

    first = next(iter(pushgn.read_dataset(DATA, split="test")))
    n = len(first["before"])
    assert first["positions"].shape == (n, 3) and first["rotations"].shape == (n, 3, 3)
    assert first["positions_after"].shape == (n, 3) and first["direction"].shape == (3,)
    assert np.array_equal(first["positions"], first["before"].positions)
    assert len(first["pusher"]) == 2 and 0.02 <= first["pusher"][1] <= 0.05  # (width, depth) of its scene
    pos, _ = predictor.predict(first["positions"], first["rotations"], first["sizes"], [first["direction"]],
                               [first["endpoint"]])
    assert np.array_equal(pos[0], predicted_first(predictor, first))

    with pytest.raises(ValueError, match="split"):
        pushgn.read_dataset(DATA, split="tset")
    with pytest.raises(ValueError, match="batch"):
        pushgn.read_dataset(DATA, batch=-1)
    with pytest.raises(ValueError, match="boxes"):
        pushgn.eval(model, DATA, boxes="upside-down")
    with pytest.raises(ValueError):
        pushgn.read_dataset("tests/data/no-such-file.pgnd")
    with pytest.raises(ValueError, match="no pushes"):
        pushgn.eval(model, "tests/data/regression-test.pgnd", boxes="off-base")


@needs_cli
def test_eval_and_read_dataset_take_a_pusher_for_records_without_one(tmp_path):
    # JSON Lines converted from the one-pusher regression set, its pushers taken out: unknown to a
    # model with pusher inputs unless pusher= says it (then as the CLI's --pusher, and the
    # dataset's own figures); a record's own pusher comes first; bad values and a pusher that
    # differs from a dataset's generator settings are ValueErrors naming them.
    cli = os.environ["PUSHGN_CLI"]
    converted, stripped = tmp_path / "v2.jsonl", tmp_path / "stripped.jsonl"
    subprocess.run([cli, "convert", "tests/data/regression-v2.pgnd", str(converted)], check=True, capture_output=True)
    with open(converted) as f, open(stripped, "w") as out:
        for line in f:
            record = json.loads(line)
            assert record.pop("pusher") == {"width": 0.08, "depth": 0.03}
            out.write(json.dumps(record) + "\n")
    with pytest.raises(ValueError, match=r"stripped.jsonl:1: the pusher of this push is unknown: .* no pusher was given"):
        pushgn.eval(WEIGHTS, str(stripped))
    told = pushgn.eval(WEIGHTS, str(stripped), split="test", pusher=(0.08, 0.03))
    by_cli = json.loads(subprocess.run([cli, "eval", "--json", "--weights", WEIGHTS, "--data", str(stripped), "--split",
                                        "test", "--pusher", "0.08,0.03"], check=True, capture_output=True,
                                       text=True).stdout)
    assert told == by_cli and told["pusher"] == {"width": 0.08, "depth": 0.03}
    dataset = pushgn.eval(WEIGHTS, "tests/data/regression-v2.pgnd", split="test")
    assert dataset["pusher"] is None and told["pushes"] == dataset["pushes"] > 100
    assert told["position_error_cm"]["mean"] == pytest.approx(dataset["position_error_cm"]["mean"], rel=1e-9)
    wrong = pushgn.eval(WEIGHTS, str(stripped), split="test", pusher=(0.06, 0.045))
    assert wrong["position_error_cm"]["mean"] != pytest.approx(told["position_error_cm"]["mean"], rel=1e-2)
    assert pushgn.eval(WEIGHTS, str(converted), split="test", pusher=(0.06, 0.045)) == {
        **told, "data": str(converted), "pusher": {"width": 0.06, "depth": 0.045}}  # the records' own first

    first = next(iter(pushgn.read_dataset(str(stripped))))
    assert "pusher" not in first
    assert next(iter(pushgn.read_dataset(str(stripped), pusher=(0.07, 0.04))))["pusher"] == (0.07, 0.04)
    assert next(iter(pushgn.read_dataset(str(converted), pusher=(0.07, 0.04))))["pusher"] == (0.08, 0.03)
    assert "pushers" not in next(iter(pushgn.read_dataset(str(stripped), batch=8)))
    batch = next(iter(pushgn.read_dataset(str(stripped), batch=8, pusher=(0.07, 0.04))))
    assert batch["pushers"].tolist() == [[0.07, 0.04]] * 8

    with pytest.raises(ValueError, match=r"regression-v2.pgnd: pusher 0.09 x 0.03 m differs from the generator "
                                         r"settings' 0.08 x 0.03 m"):
        pushgn.eval(WEIGHTS, "tests/data/regression-v2.pgnd", pusher=(0.09, 0.03))
    with pytest.raises(ValueError, match="differs from the generator settings"):
        pushgn.read_dataset("tests/data/regression-v2.pgnd", pusher=(0.09, 0.03))
    with pytest.raises(ValueError, match=r"pusher width must be in \[0.001, 1\] m, got -0.08"):
        pushgn.eval(WEIGHTS, str(stripped), pusher=(-0.08, 0.03))
    with pytest.raises(ValueError, match=r"pusher depth must be in \[0.001, 1\] m, got nan"):
        pushgn.eval(WEIGHTS, str(stripped), pusher=(0.08, float("nan")))
    with pytest.raises(ValueError, match="pusher width must be in"):
        pushgn.read_dataset(str(stripped), pusher=(0, 0.03))
    with pytest.raises(TypeError):
        pushgn.eval(WEIGHTS, str(stripped), pusher="0.08,0.03")
    with pytest.raises(TypeError):
        pushgn.eval(WEIGHTS, str(stripped), pusher=(0.08,))


@needs_cli
def test_scene_names_must_differ_as_in_scene_files(tmp_path):
    # The library's check behind both: the same message as the CLI's scene reader.
    scene = pushgn.load_scene(SCENE)
    p, r, s = scene_arrays(scene)
    with pytest.raises(ValueError, match=r'^names\[1\]: "box" is also the name of object 0$'):
        pushgn.Scene(p, r, s, names=["box", "box"])
    assert pushgn.Scene(p, r, s, names=["", ""]).names == ["", ""]  # unnamed objects may be many
    assert pushgn.Scene(p, r, s, names=["a", "b"]).names == ["a", "b"]
    twins = tmp_path / "twins.json"
    doc = json.loads(scene.to_json())
    doc["objects"][0]["name"] = doc["objects"][1]["name"] = "box"
    twins.write_text(json.dumps(doc, indent=1))
    with pytest.raises(ValueError, match=r'twins.json:\d+: objects\[1\].name: "box" is also the name of object 0'):
        pushgn.load_scene(str(twins))
    run = subprocess.run([os.environ["PUSHGN_CLI"], "predict", "--weights", WEIGHTS, "--scene", str(twins), "--push",
                          "1,0,0;0.47,0,0.065"], capture_output=True, text=True)
    assert run.returncode == 1 and 'objects[1].name: "box" is also the name of object 0' in run.stderr


def test_model_load_of_a_directory_says_so(tmp_path):
    with pytest.raises(ValueError, match=r"is a directory, not a regular file \(weight file expected\)") as e:
        pushgn.Model.load(str(tmp_path))
    assert "GiB" not in str(e.value)


def predicted_first(predictor, push):
    return predictor.predict_scenes([push["before"]], [push["direction"]], [push["endpoint"]])[0].positions


def untimed(plan_json):
    doc = json.loads(plan_json)
    del doc["time_ms"], doc["time_breakdown_ms"]
    return doc


@needs_cli
def test_plan_with_obstacles_and_region_equals_the_cli(model):
    path = "examples/blocked_box.json"
    goal = "right_of(brown_box, orange_box)"
    cli = subprocess.run([os.environ["PUSHGN_CLI"], "plan", "--weights", WEIGHTS, "--scene", path, "--goal", goal,
                          "--json", "-"], check=True, capture_output=True, text=True).stdout
    ps = pushgn.load_planning_scene(path)
    assert len(ps.scene) == 3 and len(ps.obstacles.boxes) == 1 and len(ps.obstacles.meshes) == 1
    assert ps.reachable == (-0.8, -0.6, 0.8, 0.8)
    mesh = ps.obstacles.meshes[0]
    assert mesh.vertices.shape[1] == 3 and mesh.triangles.shape[1] == 3
    planner = pushgn.Planner(model)
    plan = planner.plan(ps, goal)
    assert untimed(plan.to_json()) == untimed(cli)
    assert planner.reachable == ps.reachable and len(planner.obstacles.boxes) == 1
    assert plan.filtered["obstacle_in_path"] + plan.filtered["start_collision"] > 0
    for push in plan.pushes:
        t = push["trajectory"]
        assert t["waypoints"].shape[1] == 3 and t["arm"] in ("left", "right", None)

    # The same setup given piece by piece (obstacles built from arrays) plans the same pushes.
    rebuilt = pushgn.Obstacles(boxes=ps.obstacles.boxes,
                               meshes=[pushgn.TriangleMesh(mesh.vertices, mesh.triangles)])
    again = pushgn.Planner(model, obstacles=rebuilt, reachable=ps.reachable).plan(ps.scene, goal)
    assert untimed(again.to_json()) == untimed(plan.to_json())

    # A region the pusher cannot start in: every sampled candidate is filtered, nothing planned.
    cornered = pushgn.Planner(model, reachable=(0.7, 0.7, 0.8, 0.8)).plan(ps.scene, goal, max_pushes=1)
    assert not cornered.satisfied and cornered.filtered["outside_reach"] == cornered.filtered["sampled"] > 0
    with pytest.raises(ValueError, match="pusher: unknown key"):
        pushgn.Planner(model, pusher={"radius": 0.02})
    with pytest.raises(ValueError, match="triangles"):
        pushgn.TriangleMesh([[0, 0, 0]], [[0, 1]])
    with pytest.raises(ValueError):
        pushgn.Planner(model, obstacles=pushgn.Obstacles(meshes=[pushgn.TriangleMesh([[0, 0, 0]], [[0, 1, 5]])]))


def test_two_predictors_run_in_parallel(model):
    # Thread B finishes whole predictions while thread A is inside one long predict: both were in
    # the library at once. With the GIL held during predict, B could finish none in that time.
    scene = pushgn.load_scene("examples/five_boxes.json")
    arrays = scene_arrays(scene)
    endpoint = scene.positions[0] * [1, 1, 0] + [0, 0, 0.065]
    long_d, long_e = np.tile([1.0, 0, 0], (6000, 1)), np.tile(endpoint, (6000, 1))
    a_inside, a_done = threading.Event(), threading.Event()
    finished_by_b = []

    def thread_a():
        predictor = pushgn.Predictor(model, threads=1)
        a_inside.set()
        predictor.predict(*arrays, long_d, long_e)
        a_done.set()

    def thread_b():
        predictor = pushgn.Predictor(model, threads=1)
        a_inside.wait()
        count = 0
        while not a_done.is_set():
            predictor.predict(*arrays, long_d[:20], long_e[:20])
            count += 1
        finished_by_b.append(count)

    threads = [threading.Thread(target=thread_a), threading.Thread(target=thread_b)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert finished_by_b[0] >= 3, f"thread B finished {finished_by_b[0]} predictions during A's"


def test_the_module_needs_no_simulator():
    """Prediction, planning and evaluation of recorded data load no MuJoCo (nor LibTorch): the
    module links the runtime, the planner and the MuJoCo-free evaluation library only."""
    with open("/proc/self/maps") as maps:
        loaded = maps.read()
    assert "libmujoco" not in loaded
    assert "libtorch" not in loaded


@needs_cli
def test_cylinders_and_material_through_scene_json_and_a_shape_model(tmp_path):
    # A can and a lying bottle beside a box, material partly told (docs/model.md, "Shape inputs",
    # "Material inputs"); NaN is unknown.
    lying = [[0, 0, 1], [0, 1, 0], [-1, 0, 0]]
    scene = pushgn.Scene([[0.5, 0, 0.05], [0.7, 0.12, 0.06], [0.55, -0.25, 0.04]],
                         [np.eye(3), np.eye(3), lying], [[0.1, 0.1, 0.1], [0.066, 0.066, 0.12], [0.08, 0.08, 0.22]],
                         names=["box", "can", "bottle"], shapes=["box", "cylinder", "cylinder"],
                         friction=[np.nan, 0.3, np.nan], mass=[0.6, 0.35, np.nan])
    assert scene.shapes == ["box", "cylinder", "cylinder"]
    assert np.isnan(scene.friction[0]) and scene.friction[1] == 0.3
    doc = json.loads(scene.to_json())
    assert doc["objects"][1]["shape"] == "cylinder" and doc["objects"][1]["radius"] == 0.033
    assert "size" not in doc["objects"][1] and "friction" not in doc["objects"][0]
    path = tmp_path / "mixed.json"
    path.write_text(scene.to_json())
    again = pushgn.load_scene(str(path))
    assert again.shapes == scene.shapes and np.array_equal(again.sizes, scene.sizes)
    with pytest.raises(ValueError, match=r"shapes\[1\]: expected 'box' or 'cylinder', got 'cone'"):
        pushgn.Scene(scene.positions, scene.rotations, scene.sizes, shapes=["box", "cone", "box"])
    with pytest.raises(ValueError, match=r"object 1 friction: must be in \(0, 5\]"):
        pushgn.Scene(scene.positions, scene.rotations, scene.sizes, friction=[np.nan, -1, np.nan])
    # A box-only model refuses the cylinders by name; one with shape and material inputs predicts them.
    boxes = tmp_path / "boxes.pgnw"
    shapes = tmp_path / "shapes.pgnw"
    for out, extra in ((boxes, []), (shapes, ["--shape-inputs", "--material-inputs"])):
        subprocess.run([os.environ["PUSHGN_CLI"], "random-weights", "--out", str(out), "--width", "16"] + extra,
                       check=True, capture_output=True)
    push = (np.array([[1.0, 0, 0]]), np.array([[0.5, 0, 0.065]]))
    with pytest.raises(ValueError, match=r'object 1 \("can"\) is a cylinder, and the model reads boxes only'):
        pushgn.Predictor(pushgn.Model.load(str(boxes))).predict_scenes([scene], *push)
    model = pushgn.Model.load(str(shapes))
    assert model.architecture["shape_inputs"] and model.architecture["material_inputs"]
    [after] = pushgn.Predictor(model).predict_scenes([scene], *push)
    assert after.shapes == scene.shapes and np.array_equal(after.sizes, scene.sizes)
    assert after.friction[1] == 0.3 and np.all(np.isfinite(after.rotations))


def _untimed(doc):
    """evalplan's document without its timings (plan_ms_*, per-task ms) and the weights' path."""
    if isinstance(doc, dict):
        return {k: _untimed(v) for k, v in doc.items() if k != "weights" and k != "ms" and not k.startswith("plan_ms")}
    if isinstance(doc, list):
        return [_untimed(v) for v in doc]
    return doc


@needs_cli
def test_evalplan_equals_the_cli(tmp_path):
    """pushgn.evalplan runs the closed-loop evaluation of `pushgn evalplan` (a module of its own, loaded on
    first use): the same document, timings aside; bad settings are ValueErrors."""
    try:
        import pushgn._evalplan  # noqa: F401
    except ImportError:
        pytest.skip("pushgn built without its tools (no MuJoCo)")
    out = tmp_path / "evalplan.json"
    subprocess.run([os.environ["PUSHGN_CLI"], "evalplan", "--weights", WEIGHTS, "--tasks", "2", "--seed", "3",
                    "--candidates", "40", "--heuristic", "--quiet", "--json", str(out)], check=True,
                   capture_output=True)
    cli = json.loads(out.read_text())
    got = pushgn.evalplan(WEIGHTS, tasks=2, seed=3, candidates=40, heuristic=True)
    assert got["weights"] == WEIGHTS
    assert len(got["rows"]) == 2 and got["family"] == "basic"
    assert _untimed(got) == _untimed(cli)
    with pytest.raises(ValueError, match="unknown task family"):
        pushgn.evalplan(WEIGHTS, tasks=1, seed=0, family="chaos")
    with pytest.raises(ValueError, match="shapes family"):
        pushgn.evalplan(WEIGHTS, tasks=1, seed=0, family="shapes")  # general-v3 reads boxes only
