"""docs/verification.md is what scripts/verification_page.py writes from the stored facts:
a hand edit of the page, or a section whose prose no longer follows from its numbers,
fails here."""

import importlib
import json
import sys

import pytest

from tests.helpers import ROOT

sys.path.insert(0, str(ROOT / "scripts"))
page = importlib.import_module("verification_page")


def test_the_page_is_the_render_of_its_stored_facts(tmp_path):
    out = tmp_path / "verification.md"
    page.main(["--render", "--out", str(out)])
    assert out.read_text() == (ROOT / "docs" / "verification.md").read_text()


@pytest.mark.parametrize("name", [name for name, _ in page.SECTIONS])
def test_every_section_has_facts_from_a_full_measurement(name):
    stored = json.loads((page.FACTS / f"{name}.json").read_text())
    assert stored["machine"]["quick"] is False
    assert stored["machine"]["seconds"] > 0


def test_an_unknown_section_is_refused(capsys):
    with pytest.raises(SystemExit) as exit_info:
        page.main(["--only", "no_such_section", "--out", "/dev/null"])
    assert exit_info.value.code == 2
    assert "no_such_section" in capsys.readouterr().err
