"""`aeolus render`'s labels are a COCO dataset that pycocotools, the reference reader,
loads: its images, its boxes and its masks (whose pixels are the annotations' areas)."""

import json
import os
import pathlib
import subprocess

import numpy as np
import pytest

REPO = pathlib.Path(__file__).resolve().parents[3]


@pytest.fixture(scope="module")
def frames(tmp_path_factory):
    binary = pathlib.Path(os.environ.get("AEOLUS_BIN", REPO / "target" / "release" / "aeolus"))
    if not binary.exists():
        pytest.skip(f"no aeolus binary at {binary} (build it with cargo build --release)")
    out = tmp_path_factory.mktemp("frames")
    run = subprocess.run(
        [str(binary), "render", str(REPO / "assets" / "scenarios" / "head_on.toml"),
         "--frames", "4", "--every", "250", "--width", "320", "--height", "240",
         "--fov", "50", "--out", str(out), "--quiet"],
        capture_output=True, text=True, timeout=300,
    )
    if "no wgpu adapter" in run.stderr:
        pytest.skip(run.stderr.strip())
    assert run.returncode == 0, run.stderr
    return out, json.loads(run.stdout)


def test_the_annotations_load_in_pycocotools_with_masks_matching_their_areas(frames):
    from pycocotools.coco import COCO

    out, summary = frames
    coco = COCO(str(out / "annotations.json"))
    assert len(coco.getImgIds()) == summary["frames"] == 4
    assert coco.loadCats(coco.getCatIds())[0]["name"] == "boat"
    annotations = coco.loadAnns(coco.getAnnIds())
    assert annotations, "the head-on target is in view"
    for a in annotations:
        image = coco.loadImgs(a["image_id"])[0]
        assert (out / image["file_name"]).exists()
        mask = coco.annToMask(a)
        assert mask.shape == (image["height"], image["width"])
        assert mask.sum() == a["area"]
        # The box bounds the mask's pixels (it is the projected hull's, which the mask's
        # visible part lies within).
        rows, cols = np.nonzero(mask)
        x, y, w, h = a["bbox"]
        assert x - 1 <= cols.min() and cols.max() <= x + w + 1
        assert y - 1 <= rows.min() and rows.max() <= y + h + 1
