"""`mcrt studies` lists each study with its state and verdict; `mcrt studies remove` forgets a
study but keeps the results other studies and reruns share; a name taken by another config is
refused unless --replace."""

from conftest import tiny_study

SLOPE = {"type": "slope", "algorithm": "sampler=independent", "within": [-1.0, 0.0],
         "why": "MC converges"}


def test_studies_lists_state_and_verdict_and_remove_keeps_shared_results(mcrt):
    judged = mcrt.write_config(tiny_study(expectations=[SLOPE]), "tiny.json")
    mcrt.run("run", judged, "--no-plots", "--no-html")
    other = mcrt.write_config(tiny_study(name="other", axes={"spp": [1]}), "other.json")
    mcrt.run("run", other, "--no-plots", "--no-html")
    lines = mcrt.run("studies").stdout.splitlines()
    assert lines[0].split() == ["study", "kind", "done", "failed", "verdict"]
    assert lines[1].split() == ["other", "render", "2/2", "0", "—"]
    assert lines[2].split() == ["tiny", "render", "12/12", "0", "holds"]

    results, attempts = (mcrt.scalar("SELECT COUNT(*) FROM results"),
                         mcrt.scalar("SELECT SUM(attempts) FROM jobs"))
    removed = mcrt.run("studies", "remove", "tiny")
    assert "removed study tiny (12 job links)" in removed.stdout
    assert [line.split()[0] for line in mcrt.run("studies").stdout.splitlines()[1:]] == ["other"]
    assert mcrt.scalar("SELECT COUNT(*) FROM results") == results
    mcrt.run("run", judged, "--no-plots", "--no-html")   # back, from the kept results
    assert mcrt.scalar("SELECT SUM(attempts) FROM jobs") == attempts
    missing = mcrt.run("studies", "remove", "nope", check=False)
    assert missing.returncode == 2 and "no study named 'nope'" in missing.stderr


def test_a_name_taken_by_another_config_needs_replace(mcrt):
    mcrt.run("run", mcrt.write_config(tiny_study(axes={"spp": [1]})), "--no-plots", "--no-html")
    changed = mcrt.write_config(tiny_study(axes={"spp": [1, 4]}), "changed.json")
    assert "`mcrt run` needs --replace" in mcrt.run("plan", changed).stderr
    refused = mcrt.run("run", changed, "--no-plots", "--no-html", check=False)
    assert refused.returncode == 2
    assert "name: a study named 'tiny' with a different config is in the database; pass " \
           "--replace" in refused.stderr
    assert mcrt.scalar("SELECT COUNT(*) FROM study_jobs") == 2   # nothing was changed
    mcrt.run("run", changed, "--no-plots", "--no-html", "--replace")
    assert mcrt.scalar("SELECT COUNT(*) FROM study_jobs") == 4
