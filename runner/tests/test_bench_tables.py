"""docs/performance.md's current tables and README.md's speed lines are what mcrt.bench.tables
makes of results/bench/records.jsonl (so the docs cannot drift from the data), and the
generator picks the current record per machine and scene, an unloaded one first, and says so
where an ISA has none."""

from mcrt.bench import records, tables
from mcrt.cli import main
from study_configs import REPO_ROOT


def speed_record(date, ratio, isa="AVX2", cpu="AMD EPYC", loaded=False, scene="cornell-box"):
    return {"record": 1, "kind": "paths_per_second", "date": date,
            "machine": {"cpu": cpu, "vcpus": 2, "isa": isa},
            "versions": {"mcrt-render": "0.4.0"}, "command": f"bench {date}",
            "source": "measured", "loaded": loaded, "settings": {},
            "rows": [{"scene": scene, "threads": 1, "ratio": ratio + 0.05},
                     {"scene": scene, "threads": 2, "ratio": ratio}]}


def test_the_docs_tables_and_readme_speed_lines_are_the_generators():
    found = records.read(REPO_ROOT / records.DEFAULT_PATH)
    document = (REPO_ROOT / "docs" / "performance.md").read_text()
    assert tables.with_tables(document, found) == document, (
        "docs/performance.md's tables differ from results/bench/records.jsonl: run "
        "`mcrt bench tables`")
    readme = (REPO_ROOT / "README.md").read_text()
    assert tables.with_readme_speed_lines(readme, found) == readme, (
        "README.md's speed lines differ from results/bench/records.jsonl: run "
        "`mcrt bench tables`")
    assert len(readme.encode()) <= 6 * 1024, "the README is a front page"


def test_current_is_the_latest_unloaded_record_per_machine_and_scene():
    found = [speed_record("2026-12-21T10:00Z", 1.0), speed_record("2026-12-22T10:00Z", 1.2),
             speed_record("2026-12-23T10:00Z", 0.5, loaded=True),
             speed_record("2026-12-20T10:00Z", 2.0, scene="heavy-1m"),
             {**speed_record("2026-12-24T10:00Z", 3.0), "settings": {"means_agree": False}}]
    chosen = tables.current(found, "paths_per_second")
    assert [(record["date"], scene) for record, scene in chosen] == [
        ("2026-12-22T10:00Z", "cornell-box"), ("2026-12-20T10:00Z", "heavy-1m")]
    text = "\n".join(tables.speed_table(found))
    assert "| AVX2 | Cornell box, 2-vCPU AMD EPYC | 2026-12-22 10:00 | 0.4.0 | 1.25× | 1.20× |" \
        in text
    assert "`bench 2026-12-22T10:00Z`" in text, "each row says how to reproduce it"
    assert "| AVX-512 | not measured yet |" in text, "an ISA without a record says so"
    assert "loaded" not in text


def test_a_loaded_record_is_current_only_without_an_unloaded_one():
    chosen = tables.current([speed_record("2026-12-25", 0.9, loaded=True)], "paths_per_second")
    assert len(chosen) == 1 and "loaded" in tables.date_text(chosen[0][0])


def test_readme_has_one_speed_line_per_isa_from_its_newest_machine():
    found = [speed_record("2026-12-14", 0.6, isa="AVX-512", cpu="Intel Xeon"),
             speed_record("2026-12-25", 0.76, isa="AVX-512"),
             speed_record("2026-12-22T09:02Z", 1.1)]
    assert tables.readme_speed_lines(found) == [
        "- **AVX2** (2-vCPU AMD EPYC, 2026-12-22): Cornell box 1.10×.",
        "- **AVX-512** (2-vCPU AMD EPYC, 2026-12-25): Cornell box 0.76×."]
    assert tables.readme_speed_lines([]) == ["- **AVX2**: not measured yet.",
                                             "- **AVX-512**: not measured yet."]


def test_mcrt_bench_tables_rewrites_only_the_generated_parts(tmp_path, capsys):
    path = tmp_path / "records.jsonl"
    records.append(speed_record("2026-12-22T10:00Z", 1.2), path)
    doc, readme = tmp_path / "performance.md", tmp_path / "README.md"
    doc.write_text(f"# Performance\n\nbefore\n\n{tables.BEGIN}\nstale\n{tables.END}\n\nafter\n")
    readme.write_text(f"# mcrt\n\n{tables.README_BEGIN}\n- old\n{tables.README_END}\n\nmore\n")
    arguments = ["bench", "tables", "--records", str(path), "--doc", str(doc), "--readme",
                 str(readme)]
    assert main([*arguments, "--check"]) == 1
    assert "stale" in doc.read_text() and "- old" in readme.read_text(), "--check writes nothing"
    assert main(arguments) == 0
    text = doc.read_text()
    assert text.startswith("# Performance\n\nbefore\n\n") and text.endswith("\n\nafter\n")
    assert "stale" not in text and "| 1.25× | 1.20× |" in text
    assert readme.read_text() == (
        f"# mcrt\n\n{tables.README_BEGIN}\n- **AVX2** (2-vCPU AMD EPYC, 2026-12-22): Cornell box "
        f"1.20×.\n- **AVX-512**: not measured yet.\n{tables.README_END}\n\nmore\n")
    assert main([*arguments, "--check"]) == 0
    readme.write_text("# mcrt without marks\n")
    assert main(arguments) == 2
    assert "no single generated part" in capsys.readouterr().err
