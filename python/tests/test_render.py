"""stochspec.render: the very float32 image `stochspec render` writes to its EXR for the same scene and settings,
for each of the paper's scenes (defocus, soft shadows, motion blur) at a small resolution, and the CLI's
validation with its messages."""

import json
import re
from pathlib import Path

import numpy as np
import pytest

import stochspec
from test_errors import cli_message

SCENES = Path(__file__).resolve().parents[2] / "experiments" / "scenes"


def small_scene(tmp_path, name, width=24, height=16):
    """experiments/scenes/NAME.toml at width x height pixels (seconds to render on lavapipe)."""
    text = (SCENES / f"{name}.toml").read_text()
    text, count = re.subn(r"^resolution = \[\d+, \d+\]$", f"resolution = [{width}, {height}]", text, flags=re.M)
    assert count == 1
    path = tmp_path / f"{name}.toml"
    path.write_text(text)
    return path


# Strategies of several kinds, a per-domain strategy and a forced effect, each as the CLI's flags and as
# render()'s arguments.
CASES = [
    ("fig7-defocus", "jitter", 4, 3, [], {}, {}),
    ("fig8-soft-shadow", "sobol.owen", 4, 1, ["--domain", "light=random"], {"light": "random"}, {}),
    ("fig9-motion-blur", "random", 2, 5, ["--effect", "antialiasing=off"], {}, {"antialiasing": False}),
]


@pytest.mark.parametrize("name,key,spp,seed,flags,domains,effects", CASES)
def test_image_equals_the_cli_exr(cli, tmp_path, name, key, spp, seed, flags, domains, effects):
    scene = small_scene(tmp_path, name)
    out = tmp_path / "out"
    cli("render", scene, "-s", key, "--spp", spp, "--seed", seed, "--no-reference", *flags, "--out", out)
    stem = f"{out}/{name}-{key}-{spp}spp"
    image = stochspec.render(scene, key, spp, seed=seed, domains=domains, effects=effects)
    assert image.shape == (16, 24, 3) and image.dtype == np.float32
    written = stochspec.load(stem + ".exr")
    np.testing.assert_array_equal(image, written, strict=True)
    assert json.loads(Path(stem + ".json").read_text())["check"]["passed"]
    assert np.all(np.isfinite(image)) and image.max() > 0


def test_seed_and_strategy_change_the_image(tmp_path):
    scene = small_scene(tmp_path, "fig8-soft-shadow", 12, 8)
    a = stochspec.render(scene, "random", 4, seed=1)
    assert np.array_equal(a, stochspec.render(scene, "random", 4, seed=1))
    assert not np.array_equal(a, stochspec.render(scene, "random", 4, seed=2))


def test_bad_values_raise_with_the_cli_message(cli, tmp_path):
    scene = small_scene(tmp_path, "fig7-defocus", 8, 8)
    out = tmp_path / "never"
    for args, kwargs in [(["-s", "jitter", "--spp", 8], {"key": "jitter", "spp": 8}),
                         (["-s", "nosuchsampler"], {"key": "nosuchsampler"}),
                         (["--effect", "bloom=on"], {"effects": {"bloom": True}}),
                         (["--domain", "shutter=random"], {"domains": {"shutter": "random"}})]:
        with pytest.raises(ValueError) as e:
            stochspec.render(scene, **kwargs)
        assert str(e.value) == cli_message(cli, "render", scene, *args, "--out", out), args
    with pytest.raises(ValueError, match="spp must be in"):
        stochspec.render(scene, spp=0)
    with pytest.raises(ValueError, match="render sheet"):
        stochspec.render(SCENES.parent / "fig7.toml")
    with pytest.raises(TypeError):
        stochspec.render(scene, effects={"defocus": "on"})
    with pytest.raises(FileNotFoundError):
        stochspec.render(tmp_path / "missing.toml")
    assert not out.exists()
