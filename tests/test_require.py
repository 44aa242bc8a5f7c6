"""`conftest.require`: a missing dependency skips a test module only in an env-only checkout (the
plugin not installed) outside CI; otherwise it fails."""

from __future__ import annotations

import importlib.metadata
import json

import conftest
import pytest
from conftest import require

MISSING = "no_such_module_for_require"


#: (CI variable, plugin installed, skips)
CASES = [(None, False, True), ("0", False, True), ("1", False, False), ("true", False, False),
         (None, True, False)]


@pytest.mark.parametrize("ci, installed, skips", CASES)
def test_a_missing_module_skips_only_in_an_env_only_checkout_outside_ci(monkeypatch, ci, installed, skips):
    if ci is None:
        monkeypatch.delenv("CI", raising=False)
    else:
        monkeypatch.setenv("CI", ci)

    def distribution(name: str):
        if installed and name == conftest.PLUGIN:
            return object()
        raise importlib.metadata.PackageNotFoundError(name)

    monkeypatch.setattr(importlib.metadata, "distribution", distribution)
    assert conftest.may_skip_missing() is skips
    with pytest.raises(pytest.skip.Exception if skips else pytest.fail.Exception, match=MISSING):
        require(MISSING)


def test_an_importable_module_is_returned():
    assert require("json") is json
