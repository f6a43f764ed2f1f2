"""Fixtures shared by the test files."""

import os

import pytest

from urdfkin.viz.browser import find_chromium

REQUIRE_ENV = "URDFKIN_REQUIRE_BROWSER"
"""Set to 1 (as .ci/run does) to make a missing Chromium fail the browser tests instead of skipping them."""


@pytest.fixture(scope="module")
def chromium():
    exe = find_chromium()
    if exe is None:
        if os.environ.get(REQUIRE_ENV) == "1":
            pytest.fail(f"{REQUIRE_ENV}=1 but no Chromium is installed (apt-get install chromium)")
        pytest.skip(f"no Chromium installed (apt-get install chromium; {REQUIRE_ENV}=1 makes this a failure)")
    return exe
