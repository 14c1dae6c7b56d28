"""Shared check of the CLI's usage errors (test_cli_hostile.py, test_cli_honest.py)."""


def one_line_error(result, *named):
    """Exit code 2, exactly one non-empty line of output (short, no traceback), naming each of
    `named`."""
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output
    lines = [line for line in result.output.splitlines() if line.strip()]
    assert len(lines) == 1, result.output
    for text in named:
        assert text in lines[0], lines[0]
    assert len(lines[0]) < 400, lines[0]
    return lines[0]
