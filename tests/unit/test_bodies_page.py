"""docs/bodies.md is what `python -m verification --page bodies --render` writes from its
stored facts, every section of both pages is declared and has facts whose groups name the
commit they were measured at, and `python -m verification --stale` lists a section whose
code changed after its facts' commit and not one whose code did not."""

import json
import subprocess

import pytest

from tests.helpers import ROOT
from verification import bodies, page, pagekit, stale

PAGES = list(page.PAGES.values())
BODIES = page.PAGES["bodies"]
SECTIONS = [(p, s) for p in PAGES for s in p.sections()]


def stored(p, s):
    return json.loads((p.facts / f"{s.name}.json").read_text())


def test_the_bodies_page_is_the_render_of_its_stored_facts(tmp_path):
    out = tmp_path / "bodies.md"
    page.main(["--page", "bodies", "--render", "--out", str(out)])
    assert out.read_text() == (ROOT / "docs" / "bodies.md").read_text()


def test_every_module_of_the_bodies_package_is_a_declared_section():
    declared = {s.name: s for s in BODIES.sections()}
    assert sorted(declared) == bodies.modules()
    for name, section in declared.items():
        assert section.measure.__module__ == section.render.__module__ == \
            f"verification.bodies.{name}"
        assert section.groups and set(section.records) <= set(section.groups)
    assert len({s.order for s in declared.values()}) == len(declared)


@pytest.mark.parametrize("p", PAGES, ids=[p.name for p in PAGES])
def test_every_section_of_each_page_has_facts_and_every_fact_file_a_section(p):
    assert sorted(f.stem for f in p.facts.glob("*.json")) == sorted(s.name for s in p.sections())


@pytest.mark.parametrize("p, s", SECTIONS, ids=[f"{p.name}/{s.name}" for p, s in SECTIONS])
def test_every_group_of_facts_names_its_commit(p, s):
    facts = stored(p, s)
    groups = facts["groups"] if s.groups else {"": facts}
    assert groups
    for name, group in groups.items():
        assert not s.groups or name in s.groups
        m = group["machine"]
        assert m.get("reference") or m["commit"]
        if "transcribed" in m:  # kept from the runs the page named; the cheap ones measured again
            assert m["remeasure"] == (s.cost_s is not None and s.cost_s <= page.LONG_S) \
                or (not m["remeasure"] and name in s.records)


@pytest.mark.parametrize("s", BODIES.sections(), ids=lambda s: s.name)
def test_each_bodies_section_names_the_commits_and_costs_of_its_facts(s):
    text = page.render(s, stored(BODIES, s))
    for group in stored(BODIES, s)["groups"].values():
        m = group["machine"]
        if m.get("commit") not in (None, "unknown"):
            assert f"commit {m['commit']}" in text
        if m.get("seconds") is not None and "transcribed" in m:
            assert f"{m['seconds']:,} s" in text


def test_a_new_measurement_keeps_the_records_and_drops_the_rest():
    section = pagekit.Section("x", "X", 0, lambda quick: {"a": {"v": 2}}, str,
                              groups={"a": "", "b": "", "c": ""}, records=("b",))
    before = {"groups": {name: {"machine": {"commit": "old"}, "facts": {"v": 1}}
                         for name in "abc"}}
    after = pagekit.measured(section, True, before)["groups"]
    assert list(after) == ["a", "b"]
    assert after["a"]["facts"] == {"v": 2} and after["b"] == before["groups"]["b"]
    assert after["a"]["machine"]["quick"] is True


def test_a_measurement_of_some_groups_keeps_every_other_group_as_stored():
    calls = []

    def measure(quick, groups=None):
        calls.append(groups)
        return {name: {"v": 2} for name in groups}

    section = pagekit.Section("x", "X", 0, measure, str, groups={"a": "", "b": "", "c": ""},
                              records=("b",))
    before = {"groups": {name: {"machine": {"commit": "old"}, "facts": {"v": 1}}
                         for name in "abc"}}
    after = pagekit.measured(section, True, before, groups=["c"])["groups"]
    assert calls == [["c"]]
    assert after["c"]["facts"] == {"v": 2} and after["c"]["machine"]["commit"] != "old"
    assert after["a"] == before["groups"]["a"] and after["b"] == before["groups"]["b"]
    with pytest.raises(ValueError, match="unknown group"):
        pagekit.measured(section, True, before, groups=["d"])
    whole = pagekit.Section("y", "Y", 0, lambda quick: {}, str, groups={"a": ""})
    with pytest.raises(ValueError, match="takes no groups"):
        pagekit.measured(whole, True, before, groups=["a"])


def git(root, *args):
    return subprocess.run(["git", "-c", "user.name=t", "-c", "user.email=t@t", *args],
                          cwd=root, check=True, capture_output=True, text=True).stdout.strip()


@pytest.fixture
def repo(tmp_path):
    """A repository of two modules, a section that imports one of them, and a case file the
    section names; then a commit that changes the imported module only."""
    files = {"vortexblob/__init__.py": "", "vortexblob/used.py": "X = 1\n",
             "vortexblob/other.py": "Y = 1\n", "verification/__init__.py": "",
             "verification/kit.py": "from vortexblob import used\n",
             "verification/sec.py": ("from . import kit\n\n\ndef measure(quick):\n"
                                     "    return run_case('steady')\n"),
             "verification/calm.py": ("from vortexblob.other import Y\n"
                                      "from vortexblob import VERSION\n"),
             "cases/steady.toml": "", "cases/unused.toml": ""}
    for name, text in files.items():
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / name).write_text(text)
    git(tmp_path, "init", "-q")
    git(tmp_path, "add", ".")
    git(tmp_path, "commit", "-qm", "first")
    first = git(tmp_path, "rev-parse", "--short", "HEAD")
    (tmp_path / "vortexblob/used.py").write_text("X = 2\n")
    git(tmp_path, "commit", "-qam", "second")
    return tmp_path, first, git(tmp_path, "rev-parse", "--short", "HEAD")


def facts_at(commit):
    return {"machine": {"commit": commit}, "facts": {}}


def test_a_sections_code_is_read_from_its_imports(repo):
    """A module named by `from . import kit` or `from vortexblob import used` is that
    module; a name that is no module stands for its package's __init__.py; the cases the
    code names come with it."""
    root, _, _ = repo
    assert [str(p) for p in stale.code("verification.sec", root)] == [
        "cases/steady.toml", "verification/kit.py", "verification/sec.py",
        "vortexblob/used.py"]
    assert [str(p) for p in stale.code("verification.calm", root)] == [
        "verification/calm.py", "vortexblob/__init__.py", "vortexblob/other.py"]


def test_stale_lists_a_section_whose_code_changed_after_its_facts_commit(repo):
    root, first, second = repo
    why = stale.report("verification.sec", facts_at(first), root)
    assert why["commits"] == [first] and why["changed"] == ["vortexblob/used.py"]
    assert stale.report("verification.sec", facts_at(second), root) is None
    assert stale.report("verification.calm", facts_at(first), root) is None


def test_stale_says_where_facts_have_no_clean_commit(repo):
    root, first, second = repo
    assert stale.report("verification.calm", facts_at("unknown"), root)["commits"] == \
        ["an unknown commit"]
    assert stale.report("verification.calm", facts_at(second + "+"), root)["commits"] == \
        [f"{second}+ (an uncommitted tree on {second})"]
    groups = {"groups": {"a": facts_at(second), "b": {"machine": {"reference": "a paper"}}}}
    assert stale.report("verification.calm", groups, root) is None
    (root / "vortexblob/other.py").write_text("Y = 2\n")  # an uncommitted change counts
    assert stale.report("verification.calm", facts_at(second), root)["changed"] == \
        ["vortexblob/other.py"]


def test_the_stale_command_prints_a_line_a_stale_section_and_a_count(capsys):
    assert page.main(["--stale", "--page", "bodies"]) == 0
    lines = capsys.readouterr().out.splitlines()
    count = int(lines[-1].removeprefix("stale sections: bodies ").split(" of ")[0])
    assert len(lines) == count + 1
    assert all(line.startswith("bodies/") and " facts at " in line for line in lines[:-1])
