"""`mcrt --version` and `mcrt-render --version` agree with each other, with CMakeLists.txt and
with the version every result records; every command's help ends with an example; `plot`
writes beside the database by default, as `report --html` does."""

import re
import subprocess
import sys

from conftest import REPO_ROOT, tiny_study

COMMANDS = ["plan", "run", "report", "plot", "write-up", "studies", "recommend", "query", "bench"]


def test_versions_agree_with_what_the_results_record(mcrt, renderer):
    built = subprocess.run([str(renderer), "--version"], capture_output=True, text=True,
                           check=True).stdout.strip()
    cmake = re.search(r"project\(mcrt VERSION ([0-9.]+)", (REPO_ROOT / "CMakeLists.txt")
                      .read_text()).group(1)
    assert built == cmake
    line = mcrt.run("--version").stdout.strip()
    assert line == f"mcrt {built}; mcrt-render {built} at {renderer.resolve()}"
    mcrt.run("run", mcrt.write_config(tiny_study(axes={"spp": [1]}, seeds=[0])), "--no-plots",
             "--no-html")
    assert mcrt.rows("SELECT DISTINCT renderer_version FROM jobs") == [(built,)]
    assert mcrt.rows("SELECT DISTINCT json_extract(result_json, '$.renderer_version') FROM "
                     "results") == [(built,)]


def test_every_command_help_ends_with_an_example():
    for command in COMMANDS:
        text = subprocess.run([sys.executable, "-m", "mcrt.cli", command, "--help"],
                              capture_output=True, text=True, check=True).stdout
        example = text.split("example:\n", 1)[1].strip()
        assert example.startswith(f"mcrt {command}"), (command, text)


def test_plot_and_the_page_default_beside_the_database(mcrt):
    mcrt.run("run", mcrt.write_config(tiny_study(axes={"spp": [1, 4]}, seeds=[0])), "--no-plots",
             "--no-html")
    plots = mcrt.run("plot", "tiny").stdout.split()
    assert plots and all(path.startswith(str(mcrt.db.parent / "plots" / "tiny")) for path in plots)
    page = mcrt.run("report", "tiny", "--html").stdout.strip()
    assert page == str(mcrt.db.parent / "html" / "tiny" / "index.html")
