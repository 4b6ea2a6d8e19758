"""The README's Python example prints what the README says it prints."""

import contextlib
import io
import re

import aerostab

from conftest import ROOT


def blocks(text, language):
    return re.findall(rf"```{language}\n(.*?)```", text, flags=re.S)


def test_the_first_screen_example_prints_its_output():
    readme = (ROOT / "README.md").read_text()
    first = readme[readme.index("From Python") :]
    code = blocks(first, "python")[0]
    expected = blocks(first, "text")[0]
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(code, "README.md", "exec"), {})
    assert out.getvalue() == expected


def test_the_error_example_is_the_message():
    readme = (ROOT / "README.md").read_text()
    (session,) = [b for b in blocks(readme, "pycon") if "ConfigError" in b]
    call, shown = session.strip().splitlines()
    try:
        eval(call.removeprefix(">>> "), {"aerostab": aerostab})
    except aerostab.ConfigError as e:
        assert f"aerostab.ConfigError: {e}" == shown
    else:
        raise AssertionError("no error")
