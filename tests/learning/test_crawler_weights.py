"""Crawler policies are read as weights plus JSON: a file carrying a pickle
payload is refused and its payload never runs; the weights give back the
policy's actions."""

import io
import json
import pathlib
import zipfile

import numpy as np
import pytest
import torch

from drakeloop.cli import main
from drakeloop.errors import InputError
from drakeloop.learning.crawler import weights as dut
from drakeloop.learning.crawler.policy import Policy


class _Payload:
    """Unpickling this touches `marker`: a stand-in for any code a file runs."""

    def __init__(self, marker):
        self.marker = str(marker)

    def __reduce__(self):
        return (pathlib.Path.touch, (pathlib.Path(self.marker),))


def _Folder(tmp_path, residual=False):
    folder = tmp_path / "policy"
    folder.mkdir()
    (folder / "policy.json").write_text(json.dumps(dict(residual=residual,
                                                        variant="ideal", net_arch=[8])))
    return folder


def test_a_pickled_weights_file_is_refused_and_its_payload_never_runs(tmp_path):
    folder, marker = _Folder(tmp_path), tmp_path / "ran"
    torch.save({"policy": _Payload(marker)}, folder / "policy.pt")
    with pytest.raises(InputError, match="not a weights file"):
        Policy(folder)
    assert not marker.exists()


def test_an_sb3_zip_is_never_read(tmp_path, capsys):
    folder, marker = _Folder(tmp_path), tmp_path / "ran"
    payload = io.BytesIO()
    torch.save(_Payload(marker), payload)  # a pickle, as SB3's zips hold them
    with zipfile.ZipFile(folder / "policy.zip", "w") as archive:
        archive.writestr("data", payload.getvalue())
    with pytest.raises(InputError, match="SB3's zips are never read"):
        Policy(folder)
    assert main(["crawler", "eval", "--policy", str(folder), "--grid", "1",
                 "--out", str(tmp_path / "eval")]) == 2
    assert "policy.pt does not exist" in capsys.readouterr().err
    assert not marker.exists() and not (tmp_path / "eval").exists()


@pytest.mark.parametrize("residual", [False, True])
def test_weights_give_back_the_policys_actions(tmp_path, residual):
    folder = _Folder(tmp_path, residual)
    policy = dut.MakePolicy(residual, [8])
    generator = torch.Generator().manual_seed(3)
    with torch.no_grad():
        for parameter in policy.parameters():
            parameter.copy_(0.5 * torch.randn(parameter.shape, generator=generator))
    torch.save(policy.state_dict(), folder / "policy.pt")
    loaded, meta = dut.LoadPolicy(folder, folder / "policy.pt")
    assert meta["residual"] is residual
    observations = np.random.default_rng(0).uniform(
        -0.2, 0.2, (5, 6 if residual else 4)).astype(np.float32)
    expected = policy.predict(observations, deterministic=True)[0]
    np.testing.assert_array_equal(loaded.predict(observations, deterministic=True)[0],
                                  expected)


def test_weights_of_another_architecture_are_named(tmp_path):
    folder = _Folder(tmp_path)
    torch.save(dut.MakePolicy(False, [4]).state_dict(), folder / "policy.pt")
    with pytest.raises(InputError, match="not this architecture's weights"):
        dut.LoadPolicy(folder, folder / "policy.pt")
