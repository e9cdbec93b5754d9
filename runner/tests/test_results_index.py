"""results/README.md: `write_index` rewrites the table from the write-ups and keeps the sections
written by hand below it."""

import json

from mcrt.study_report import write_index


def _write_summary(results, study, verdict):
    folder = results / study
    folder.mkdir(parents=True)
    (folder / "summary.json").write_text(json.dumps(
        {"study": study, "verdict": verdict, "key_numbers": "1/1 hold", "plot": None}))


def test_index_table_follows_the_summaries_and_hand_written_sections_stay(tmp_path):
    _write_summary(tmp_path, "alpha", "holds")
    first = write_index(tmp_path).read_text()
    assert "| alpha | holds | 1/1 hold | [report](alpha/report.md) |  |" in first
    assert "## " not in first
    hand_written = "## What the numbers say\n\n- alpha holds, by a margin.\n"
    (tmp_path / "README.md").write_text(first + "\n" + hand_written)
    _write_summary(tmp_path, "beta", "does not hold here")
    second = write_index(tmp_path).read_text()
    assert "| beta | does not hold here |" in second
    assert second.endswith("\n" + hand_written)
    assert second.count("## What the numbers say") == 1
    assert write_index(tmp_path).read_text() == second, "rewriting changes nothing"
