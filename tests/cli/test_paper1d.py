"""`vortexblob paper1d --out DIR` as a user runs it: every table, figure and REPORT.md."""

import csv
import re

import pytest

from tests.helpers import vortexblob

FIGURES = [f"fig{n:02d}.png" for n in range(2, 21)]
pytestmark = pytest.mark.slow

TABLES = ["section5_errors", "tables4_5_errors", "table4", "table5", "agreement",
          "threshold_scan", "section7_errors", "section6_3_errors", "reference_convergence",
          "poisson_alternative"]


@pytest.fixture(scope="module")
def paper1d(tmp_path_factory):
    out = tmp_path_factory.mktemp("paper1d")
    result = vortexblob("paper1d", "--out", out)
    return out, result


def test_paper1d_writes_the_figures_tables_and_report(paper1d):
    out, result = paper1d
    assert result.returncode == 0, result.stderr
    for name in FIGURES:
        assert (out / "figures" / name).stat().st_size > 10_000, name
    for name in TABLES:
        assert (out / "tables" / f"{name}.csv").exists() and (out / "tables" / f"{name}.md").exists()
    report = (out / "REPORT.md").read_text()
    for heading in ("Table 4", "Table 5", "Section 5", "Section 7", "Section 6.3",
                    "Choices the paper leaves open"):
        assert heading in report
    assert not list(out.rglob(".*"))  # no temporary files left behind


def test_paper1d_agreement_counts_are_consistent(paper1d):
    out, result = paper1d
    with open(out / "tables" / "agreement.csv") as fh:
        rows = list(csv.DictReader(fh))
    default = rows[0]
    assert int(default["of"]) == 40
    assert int(default["total"]) == int(default["table4"]) + int(default["table5"])
    said = re.search(r"(\d+) of 40 of the paper's ratings", result.stdout)
    assert said and int(said.group(1)) == int(default["total"])
    with open(out / "tables" / "table4.csv") as fh:
        cells = [c for row in csv.DictReader(fh) for k, c in row.items() if k != "method"]
    assert len(cells) == 20
    assert sum("differs" not in c for c in cells) == int(default["table4"])


def test_paper1d_ivp_table_has_every_problem_and_method(paper1d):
    out, _ = paper1d
    with open(out / "tables" / "section6_3_errors.csv") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 6 * 5
    finished = [r for r in rows if not r["failure"]]
    assert all(float(r["t_reached"]) == float(r["t_end"]) for r in finished)
    lagrangian = [r for r in rows if r["method"] != "FDM"]
    # sum rho_i dx_i of the particles' own density: measured, within 2 % of the carried
    # masses (0.07 % to 1.4 %), where the fixed grid gains 17 % on the rectangle
    change = [abs(float(r["mass_change"])) for r in lagrangian]
    assert all(0.0 < c < 0.02 for c in change)
    fdm = {r["problem"]: float(r["mass_change"]) for r in rows if r["method"] == "FDM"}
    assert fdm["gravity_rectangle"] > 0.1
