"""Tests of the Python module drogue. Inputs are built from a known answer (the simulator's
smoke scenario, whose ground truth is exact; calibration files written from a known rig) and
the answers are checked within named tolerances."""
import csv
import json
import os
import subprocess

import numpy as np
import pytest

import drogue

# Half the paper's image size keeps the renders fast; the rig is the paper's, scaled.
IMAGE_SIZE = (968, 728)
# stereo-model's bound on a noisy render at 2 m with stage 1 finding the box (as
# tests/locate_cli_test.cc's kCenterTolerancePx).
CENTER_TOLERANCE_PX = 0.2
# Depth of the located center against the truth at 2 m (as locate_cli_test.cc), mm.
DEPTH_TOLERANCE_MM = 2.0
# The bindings run the command's code on the same pixels; JSON numbers read back exactly.
SAME_TOLERANCE = 1e-9
# Calibration files store doubles with at least 15 significant digits.
CALIBRATION_TOLERANCE = 1e-9

TESTDATA = os.path.join(os.path.dirname(__file__), "..", "..", "src", "drogue", "camera", "testdata")


@pytest.fixture(scope="module")
def smoke(tmp_path_factory):
    """The smoke scenario (2 frames) rendered on the small rig: its directory, rig, images
    and ground truth {frame: (u, v, Z)}."""
    out = tmp_path_factory.mktemp("smoke") / "data"
    rig = drogue.paper_rig(IMAGE_SIZE)
    summary = drogue.render("smoke", str(out), rig=rig)
    assert summary["frames"] == 2 and summary["image_size"] == IMAGE_SIZE
    images = [
        (drogue.read_image(str(out / "left" / f"{i:06d}.png")),
         drogue.read_image(str(out / "right" / f"{i:06d}.png")))
        for i in range(summary["frames"])
    ]
    with open(out / "groundtruth.csv") as f:
        truth = {int(r["frame"]): (float(r["u"]), float(r["v"]), float(r["Z"])) for r in csv.DictReader(f)}
    return out, rig, images, truth


def assert_at_truth(result, truth):
    assert result["status"] == "ok", result
    u, v, z = truth[result["frame"]]
    assert abs(result["center_px"][0] - u) <= CENTER_TOLERANCE_PX
    assert abs(result["center_px"][1] - v) <= CENTER_TOLERANCE_PX
    assert abs(result["center_mm"][2] - z) <= DEPTH_TOLERANCE_MM


def assert_same_rig(a, b):
    assert a.image_size == b.image_size
    for name in ("K1", "D1", "K2", "D2", "R", "T"):
        np.testing.assert_allclose(getattr(a, name), getattr(b, name), rtol=0, atol=CALIBRATION_TOLERANCE)


def opencv_matrix(name, m):
    m = np.atleast_2d(m)
    data = ", ".join(repr(float(x)) for x in m.ravel())
    return f"{name}: !!opencv-matrix\n   rows: {m.shape[0]}\n   cols: {m.shape[1]}\n   dt: d\n   data: [ {data} ]\n"


def test_load_calibration_reads_back_the_rendered_rig(smoke):
    out, rig, _, _ = smoke
    loaded = drogue.load_calibration(str(out / "calib.yaml"))
    assert_same_rig(loaded, rig)
    assert loaded.K1.shape == (3, 3) and loaded.T.shape == (3,)
    assert loaded.baseline_mm == pytest.approx(np.linalg.norm(rig.T), abs=CALIBRATION_TOLERANCE)


def test_a_rig_built_from_its_matrices_round_trips_through_the_canonical_file(tmp_path):
    rig = drogue.paper_rig()
    built = drogue.StereoRig(rig.image_size, rig.K1, rig.D1, rig.K2, rig.D2, rig.R, rig.T)
    built.save(str(tmp_path / "calib.yaml"))
    assert_same_rig(drogue.load_calibration(str(tmp_path / "calib.yaml")), rig)


def test_load_calibration_reads_opencv_stereo_calib_files(tmp_path):
    rig = drogue.paper_rig()
    (tmp_path / "intrinsics.yml").write_text(
        "%YAML:1.0\n---\n" + opencv_matrix("M1", rig.K1) + opencv_matrix("D1", rig.D1)
        + opencv_matrix("M2", rig.K2) + opencv_matrix("D2", rig.D2))
    (tmp_path / "extrinsics.yml").write_text(
        "%YAML:1.0\n---\n" + opencv_matrix("R", rig.R) + opencv_matrix("T", rig.T.reshape(3, 1)))
    with pytest.raises(ValueError, match="image size"):
        drogue.load_calibration(str(tmp_path / "intrinsics.yml"), extrinsics=str(tmp_path / "extrinsics.yml"))
    loaded = drogue.load_calibration(str(tmp_path / "intrinsics.yml"),
                                     extrinsics=str(tmp_path / "extrinsics.yml"), image_size=rig.image_size)
    assert_same_rig(loaded, rig)


def test_load_calibration_reads_the_papers_bouguet_file():
    # The fixture holds the paper's printed fc, om and T (camera/testdata/README.md), as paper_rig.
    loaded = drogue.load_calibration(os.path.join(TESTDATA, "paper_Calib_Results_stereo.m"))
    rig = drogue.paper_rig()
    for name in ("R", "T"):
        np.testing.assert_allclose(getattr(loaded, name), getattr(rig, name), rtol=0, atol=CALIBRATION_TOLERANCE)
    for k in ("K1", "K2"):
        np.testing.assert_allclose(np.diag(getattr(loaded, k)), np.diag(getattr(rig, k)), rtol=0,
                                   atol=CALIBRATION_TOLERANCE)


def test_locator_finds_the_ground_truth_center_with_and_without_a_box(smoke):
    _, rig, images, truth = smoke
    locator = drogue.Locator(rig)
    left, right = images[0]
    found = locator.locate(left, right)
    assert_at_truth(found, truth)
    assert found["method"] == "stereo-model" and set(found["timing_ms"]) >= {"detect", "total"}
    boxed = locator.locate(left, right, box=tuple(found["box"]), frame=0)
    assert_at_truth(boxed, truth)


def test_locator_gives_the_same_result_as_drogue_locate(smoke):
    out, rig, images, _ = smoke
    command = subprocess.run(
        [os.environ["DROGUE_EXE"], "locate", "--calib", str(out / "calib.yaml"),
         "--left", str(out / "left" / "000001.png"), "--right", str(out / "right" / "000001.png"),
         "--frame", "1"], capture_output=True, text=True, check=True)
    expected = json.loads(command.stdout)
    result = drogue.Locator(rig).locate(*images[1], frame=1)
    assert result["status"] == expected["status"] == "ok"
    np.testing.assert_allclose(result["center_px"], expected["center_px"], rtol=0, atol=SAME_TOLERANCE)
    np.testing.assert_allclose(result["center_mm"], expected["center_mm"], rtol=0, atol=SAME_TOLERANCE)
    assert result.keys() == expected.keys()


def test_locator_reads_a_view_into_a_larger_array_without_a_copy(smoke):
    # Each image placed inside a wider array: the view's rows are strided.
    _, rig, images, truth = smoke
    left, right = images[0]
    canvas = np.zeros((2, left.shape[0], left.shape[1] + 40), np.uint8)
    canvas[0, :, 20:-20] = left
    canvas[1, :, 20:-20] = right
    view_left, view_right = canvas[0, :, 20:-20], canvas[1, :, 20:-20]
    assert not view_left.flags["C_CONTIGUOUS"]
    result = drogue.Locator(rig).locate(view_left, view_right)
    expected = drogue.Locator(rig).locate(left, right)
    assert_at_truth(result, truth)
    np.testing.assert_allclose(result["center_px"], expected["center_px"], rtol=0, atol=SAME_TOLERANCE)


def test_pipeline_tracks_the_sequence_and_evaluate_scores_it(smoke, tmp_path):
    out, rig, images, truth = smoke
    pipeline = drogue.Pipeline(rig, method="stereo-model")
    results = [pipeline.process(left, right) for left, right in images]
    assert [r["frame"] for r in results] == [0, 1]
    for r in results:
        assert_at_truth(r, truth)
    summary = pipeline.summary()
    # The first frame needs the detector; the smoke frames are far apart, so may the second.
    assert summary["frames"] == 2 and summary["lost"] == 0 and summary["detections"] >= 1
    path = tmp_path / "results.jsonl"
    path.write_text("".join(json.dumps(r) + "\n" for r in results))
    report = drogue.evaluate(str(out), str(path))
    (metrics,) = report["methods"]
    assert metrics["method"] == "stereo-model" and metrics["frames"] == 2 and metrics["lost"] == 0
    expected_rms_u = np.sqrt(np.mean([(r["center_px"][0] - truth[r["frame"]][0]) ** 2 for r in results]))
    assert metrics["rms_u_px"] == pytest.approx(expected_rms_u, abs=SAME_TOLERANCE)
    assert metrics["rms_u_px"] <= CENTER_TOLERANCE_PX and metrics["rms_v_px"] <= CENTER_TOLERANCE_PX


def test_pipeline_with_the_kalman_filter_names_its_method(smoke):
    _, rig, images, truth = smoke
    result = drogue.Pipeline(rig, filter="kalman").process(*images[0])
    assert result["method"] == "stereo-model+kalman"
    assert_at_truth(result, truth)


def test_bad_input_raises_value_error_with_the_librarys_message(smoke, tmp_path):
    _, rig, images, _ = smoke
    left, right = images[0]
    missing = str(tmp_path / "missing.yaml")
    with pytest.raises(ValueError, match="missing.yaml"):
        drogue.load_calibration(missing)
    with pytest.raises(ValueError, match="nope"):
        drogue.Locator(rig, method="nope")
    with pytest.raises(ValueError, match="num_features"):
        drogue.Locator(rig, features=0)
    with pytest.raises(ValueError, match="threshold 'bright'"):
        drogue.Locator(rig, threshold="bright")
    with pytest.raises(TypeError, match="unknown option 'featurs'"):
        drogue.Locator(rig, featurs=100)
    with pytest.raises(ValueError, match="filter 'median'"):
        drogue.Pipeline(rig, filter="median")
    locator = drogue.Locator(rig)
    with pytest.raises(ValueError, match="8-bit"):
        locator.locate(left.astype(np.float32), right)
    with pytest.raises(ValueError, match="2-D gray"):
        locator.locate(np.dstack([left] * 3), right)
    with pytest.raises(ValueError, match="right"):
        locator.locate(left, right[:-1])
    with pytest.raises(ValueError, match="outside"):
        locator.locate(left, right, box=(IMAGE_SIZE[0] - 10, 0, 100, 100))
    with pytest.raises(ValueError, match="unknown"):
        drogue.render("no-such-scenario", str(tmp_path / "out"))
    with pytest.raises(ValueError, match="results.jsonl"):
        drogue.evaluate(str(smoke[0]), str(tmp_path / "results.jsonl"))
    assert issubclass(drogue.InputError, ValueError)
