"""Outputs that must not carry code (issue 28, items 4, 5 and 9): a `why`, a claim or a label
starting with a formula character reaches no csv cell as a formula; `|`, newlines and raw HTML
split no markdown table and run in no report.md; `mcrt query` calls only allow-listed SQL
functions; `mcrt report --format csv` is one table per output."""

import csv
import io
import json

import pytest
from conftest import Mcrt, tiny_study
from mcrt.output_escaping import csv_cell, markdown_cell, markdown_text
from mcrt.report_tables import TABLE_NAMES

FORMULA = '=HYPERLINK("http://attacker.example/?leak="&A1,"click")'
HOSTILE_WHY = f"{FORMULA} | split\nrow <img src=x onerror=alert(1)>"
HOSTILE_CLAIM = "@SUM(1+1) <img src=x onerror=alert(1)> | claim\nsecond line"


def test_csv_cells_starting_with_a_formula_character_are_quoted_as_text():
    for text in ("=1+1", "+cmd|' /C calc'!A0", "-2+3", "@SUM(A1)", "\t=1", "\r=1"):
        assert csv_cell(text) == "'" + text
    # Numbers, and text that is a plain number, stay numbers.
    for value in (-0.5, 3, "-0.498", "+1e3", "plain", ""):
        assert csv_cell(value) == value


def test_markdown_cells_cannot_add_columns_rows_or_html():
    cell = markdown_cell("a | b\nc\r\nd <img onerror=x> & e")
    assert "\n" not in cell and "\r" not in cell
    assert cell == "a \\| b c d &lt;img onerror=x&gt; &amp; e"
    assert markdown_text("<script>") == "&lt;script&gt;"


@pytest.fixture(scope="module")
def hostile_study(tmp_path_factory, renderer) -> Mcrt:
    """A tiny study run once, whose claim and expectation `why` carry a formula, `|`, a newline
    and an <img onerror>."""
    mcrt = Mcrt(tmp_path_factory.mktemp("hostile"), renderer)
    config = tiny_study(claim=HOSTILE_CLAIM, expectations=[
        {"type": "slope", "algorithm": "sampler=independent", "within": [-0.8, -0.2],
         "why": HOSTILE_WHY}])
    mcrt.run("run", mcrt.write_config(config), "--jobs", "2", "--no-plots", "--no-html",
             "--quiet")
    return mcrt


def test_report_csv_is_one_table_per_output_and_escapes_formulas(hostile_study):
    mcrt = hostile_study
    cells = mcrt.run("report", "tiny", "--format", "csv")
    assert "\n\n" not in cells.stdout   # one table: no blank line between tables
    rows = list(csv.reader(io.StringIO(cells.stdout)))
    assert len({len(row) for row in rows}) == 1   # every row as wide as the header
    assert "--table" in cells.stderr
    expectations = mcrt.run("report", "tiny", "--format", "csv", "--table", "expectations")
    flat = [cell for row in csv.reader(io.StringIO(expectations.stdout)) for cell in row]
    assert "'" + HOSTILE_WHY in flat, flat   # the formula is text: OWASP's leading quote
    assert not any(cell.startswith(("=", "+", "@")) for cell in flat), flat
    slopes = list(csv.DictReader(io.StringIO(
        mcrt.run("report", "tiny", "--format", "csv", "--table", "slopes").stdout)))
    assert slopes and "rmse_slope" in slopes[0]
    # -o: one file per table; json likewise.
    out = mcrt.folder / "tables"
    written = mcrt.run("report", "tiny", "--format", "csv", "-o", out).stdout.split()
    assert {p.rsplit("/", 1)[1] for p in written} >= {"cells.csv", "slopes.csv",
                                                      "expectations.csv"}
    for path in written:
        assert path.rsplit("/", 1)[1].removesuffix(".csv") in TABLE_NAMES
    records = json.loads(mcrt.run("report", "tiny", "--format", "json", "--table",
                                  "slopes").stdout)
    assert isinstance(records, list) and records
    missing = mcrt.run("report", "tiny", "--format", "csv", "--table", "suite", check=False)
    assert missing.returncode == 2 and "no suite table" in missing.stderr
    assert missing.stderr.count("\n") <= 2 and "Traceback" not in missing.stderr


def test_markdown_report_keeps_hostile_text_in_its_cell_and_escapes_html(hostile_study):
    report = hostile_study.run("report", "tiny").stdout
    assert "<img" not in report and "&lt;img src=x onerror=alert(1)&gt;" in report
    lines = report.splitlines()
    start = lines.index("## Expectations")
    expectations = []
    for line in lines[start + 1:]:
        if expectations and not line.startswith("|"):
            break
        if line.startswith("|"):
            expectations.append(line)
    # The header, the rule and the one expectation: each with the header's unescaped `|`s.
    assert len(expectations) == 3, expectations
    assert len({line.replace("\\|", "").count("|") for line in expectations}) == 1
    assert not any(line.startswith("row ") for line in report.splitlines())


def test_write_up_escapes_the_claim_and_why(hostile_study, tmp_path):
    mcrt = hostile_study
    mcrt.run("write-up", "tiny", "--results", tmp_path)
    text = (tmp_path / "tiny" / "report.md").read_text()
    # Outside fenced code (the config is quoted in one, where markdown shows HTML as text).
    prose = "".join(part for index, part in enumerate(text.split("```")) if index % 2 == 0)
    assert "<img" not in prose
    assert "&lt;img src=x onerror=alert(1)&gt;" in text


def test_query_csv_escapes_formulas_in_values_and_names(hostile_study):
    out = hostile_study.run("query", "SELECT '=1+1' AS \"@name\", -0.5 AS n", "--format",
                            "csv").stdout
    assert list(csv.reader(io.StringIO(out))) == [["'@name", "n"], ["'=1+1", "-0.5"]]


@pytest.mark.parametrize("sql", [
    "SELECT hex(fts3_tokenizer('simple'))",
    "SELECT load_extension('/tmp/x.so')",
    "SELECT zeroblob(2000000000)",
    "SELECT sqlite_compileoption_get(0)",
])
def test_query_refuses_functions_outside_the_allow_list(hostile_study, sql):
    completed = hostile_study.run("query", sql, check=False)
    assert completed.returncode == 2, completed.stderr
    assert "refused" in completed.stderr and "Traceback" not in completed.stderr


def test_query_allows_the_functions_a_read_only_question_needs(hostile_study):
    sql = ("SELECT COUNT(*), ROUND(AVG(rmse), 3) IS NOT NULL, MAX(spp), COALESCE(NULL, 1), "
           "json_extract('{\"a\": 2}', '$.a'), printf('%d', 3), sqrt(4) FROM study_results")
    row = hostile_study.run("query", sql, "--format", "json").stdout
    assert list(json.loads(row).values())[1:] == [1, 16, 1, 2, "3", 2.0]


def test_query_denies_writable_schema_and_other_pragmas(hostile_study):
    for sql in ("PRAGMA writable_schema=ON", "PRAGMA journal_mode=OFF",
                "PRAGMA trusted_schema=ON"):
        completed = hostile_study.run("query", sql, check=False)
        assert completed.returncode == 2 and "refused" in completed.stderr, sql


def test_query_that_builds_a_huge_string_stops_in_one_line(hostile_study):
    # Doubling a string past the 100 MB limit (SQLite's own default is 1 GB).
    sql = ("WITH RECURSIVE r(s) AS (SELECT 'x' UNION ALL SELECT s || s FROM r "
           "WHERE length(s) < 200000000) SELECT max(length(s)) FROM r")
    completed = hostile_study.run("query", sql, check=False)
    assert completed.returncode == 2, completed.stderr
    assert "Traceback" not in completed.stderr and "too big" in completed.stderr
