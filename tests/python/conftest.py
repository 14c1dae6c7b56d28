"""Fixtures shared by the Python suites."""

import pytest
from click.testing import CliRunner


@pytest.fixture()
def runner():
    """A click test runner for predstop.cli.main."""
    return CliRunner()
