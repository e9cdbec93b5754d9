"""Attacks on the runner, run through `mcrt plan` / `mcrt run` with the real renderer
(issue 11, docs/robustness.md): scenes whose URIs reach outside their folder, configs and
queries that crash or hang, results lost on disk, a runner killed mid-render."""

import base64
import json
import math
import shutil
import signal
import sqlite3
import struct
import subprocess
import time
from pathlib import Path

import psutil
import pytest
from conftest import SCENES, Mcrt, tiny_study
from mcrt.memory_estimate import FILM_BYTES_PER_PIXEL
from mcrt.scene_bundle import SceneBundle
from mcrt.store import MIGRATIONS, Store
from mcrt.worker import RenderTask, run_render_task

ENDLESS_QUERY = "WITH RECURSIVE c(x) AS (SELECT 1 UNION ALL SELECT x + 1 FROM c) "


def cornell_with_external_buffer(folder: Path, uri: str, buffer_at: Path | None = None) -> dict:
    """The Cornell box's glTF with its embedded buffer moved to the file `buffer_at` (inside
    `folder` by default) and named by `uri`."""
    document = json.loads((SCENES / "cornell-box.gltf").read_text())
    data = document["buffers"][0]["uri"].split(",", 1)[1]
    target = buffer_at or folder / uri
    target.parent.mkdir(parents=True, exist_ok=True)
    target.write_bytes(base64.b64decode(data))
    document["buffers"][0]["uri"] = uri
    return document


def glb(document: dict) -> bytes:
    """A binary glTF container with only a JSON chunk (glTF 2.0 spec 4.4)."""
    chunk = json.dumps(document).encode()
    chunk += b" " * (-len(chunk) % 4)
    return struct.pack("<4sII", b"glTF", 2, 20 + len(chunk)) + struct.pack(
        "<II", len(chunk), 0x4E4F534A) + chunk


def one_job_study(scene: Path, **overrides) -> dict:
    return tiny_study(base_job={"scene": str(scene), "resolution": [8, 8]},
                      axes={"spp": [1]}, seeds=[0], reference={"spp": 4, "chunks": 2},
                      **overrides)


def plan(mcrt: Mcrt, config: dict, env: dict | None = None) -> subprocess.CompletedProcess:
    return subprocess.run(mcrt.command("plan", mcrt.write_config(config)), capture_output=True,
                          text=True, env=dict(mcrt.environment(), **(env or {})), timeout=120,
                          check=False)


def assert_refused(completed, *names: str) -> None:
    assert completed.returncode == 2, completed.stderr
    assert "Traceback" not in completed.stderr
    for name in names:
        assert name in completed.stderr, completed.stderr


# ---- 1, 2: a scene's URIs stay inside its folder ----------------------------------------------

def test_a_buffer_uri_cannot_make_plan_write_outside_the_job_folder(mcrt, tmp_path):
    # From the scene's folder s/u/v, ../../u/v/payload.bin is the scene's own folder; from the
    # job's temp folder TMPDIR/mcrt-job-*/scene it is TMPDIR/u/v/payload.bin.
    scene_folder, temp = tmp_path / "s" / "u" / "v", tmp_path / "t"
    uri = "../../u/v/payload.bin"
    document = cornell_with_external_buffer(scene_folder, uri, scene_folder / "payload.bin")
    (scene_folder / "scene.gltf").write_text(json.dumps(document))
    victim = temp / "u" / "v" / "payload.bin"
    victim.parent.mkdir(parents=True)
    victim.write_text("precious")
    completed = plan(mcrt, one_job_study(scene_folder / "scene.gltf"), {"TMPDIR": str(temp)})
    assert_refused(completed, "scene.gltf", uri)
    assert victim.read_text() == "precious"
    assert not mcrt.db.exists()   # nothing written


@pytest.mark.parametrize("uri", ["../../../../../../../../etc/passwd", "/etc/passwd",
                                 "file:///etc/passwd", "data:/../../../../etc/shadow",
                                 "data:application/octet-stream;base64,@@not-base64@@"])
@pytest.mark.parametrize("form", ["gltf", "glb", "json named glb"])
def test_a_scene_cannot_name_a_file_outside_its_folder(mcrt, tmp_path, uri, form):
    folder = tmp_path / "scene"
    document = cornell_with_external_buffer(folder, "unused.bin")
    document["buffers"][0]["uri"] = uri
    scene = folder / ("scene.gltf" if form == "gltf" else "scene.glb")
    scene.write_bytes(glb(document) if form == "glb" else json.dumps(document).encode())
    completed = plan(mcrt, one_job_study(scene))
    assert_refused(completed, str(scene), "buffers[0].uri", uri[:40])


def test_a_dask_worker_writes_a_bundle_only_inside_its_job_folder(renderer, tmp_path):
    """The runner refuses such a scene at planning; a worker refuses it again on its own."""
    distributed = pytest.importorskip("distributed")
    victim = tmp_path / "victim.bin"
    escape = "../" * 32 + str(victim).lstrip("/")   # the victim, from any job folder
    bundle = SceneBundle("s.gltf", {"s.gltf": b"{}", escape: b"x"})
    task = RenderTask(0, {"spp": 1}, bundle, None, str(renderer), 60)
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                                  host="127.0.0.1", dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        with pytest.raises(ValueError, match="would be written outside"):
            client.submit(run_render_task, task, pure=False).result(timeout=60)
    assert not victim.exists()


@pytest.mark.parametrize("linked", ["buffers[0].uri", "images[0].uri"])
def test_a_symbolic_link_out_of_the_scene_folder_is_refused(mcrt, tmp_path, linked):
    folder = tmp_path / "scene"
    if linked == "buffers[0].uri":
        document = cornell_with_external_buffer(folder, "geometry.bin", tmp_path / "out.bin")
        folder.mkdir()
        (folder / "geometry.bin").symlink_to(tmp_path / "out.bin")
    else:
        document = cornell_with_external_buffer(folder, "geometry.bin")
        (folder / "images").mkdir()
        (folder / "images" / "t.png").symlink_to("/etc/passwd")
        document["images"] = [{"uri": "images/t.png"}]
    (folder / "scene.gltf").write_text(json.dumps(document))
    assert_refused(plan(mcrt, one_job_study(folder / "scene.gltf")), linked, "symbolic link")


def test_a_deep_gltf_extras_is_refused_before_parsing(mcrt, tmp_path):
    document = json.loads((SCENES / "cornell-box.gltf").read_text())
    scene = tmp_path / "deep.gltf"
    text = json.dumps(document)
    scene.write_text(text[:-1] + ', "extras": ' + "[" * 50_000 + "]" * 50_000 + "}")
    assert_refused(plan(mcrt, one_job_study(scene)), str(scene), "nested deeper")


# ---- 3: identity by content --------------------------------------------------------------------

def test_a_glb_external_buffer_is_in_the_digest_and_renaming_reruns_nothing(mcrt, tmp_path):
    folder = tmp_path / "scene"
    document = cornell_with_external_buffer(folder, "geometry.bin")
    (folder / "a.glb").write_bytes(glb(document))
    config = mcrt.write_config(one_job_study(folder / "a.glb"))
    mcrt.run("run", config, "--no-plots", "--no-html", "--quiet")
    (folder / "a.glb").rename(folder / "b.glb")
    renamed = mcrt.run("plan", mcrt.write_config(one_job_study(folder / "b.glb")))
    assert "1 jobs, 1 done, 0 failed, 0 to run" in renamed.stdout
    # The first vertex moves a little: same JSON, other buffer bytes, so the job is new.
    buffer = bytearray((folder / "geometry.bin").read_bytes())
    buffer[0:4] = struct.pack("<f", struct.unpack("<f", buffer[0:4])[0] + 1e-3)
    (folder / "geometry.bin").write_bytes(bytes(buffer))
    changed = mcrt.run("plan", mcrt.write_config(one_job_study(folder / "b.glb")))
    assert "1 jobs, 0 done, 0 failed, 1 to run" in changed.stdout


# ---- 4: outputs are the runner's -------------------------------------------------------------

@pytest.mark.parametrize("where, change", [
    ("base_job.output", lambda c: c["base_job"].update(output={"exr": "r.exr"})),
    ("base_job.reference", lambda c: c["base_job"].update(reference="/dev/full")),
    ("axes.output.exr", lambda c: c["axes"].update({"output.exr": ["a.exr", "b.exr"]})),
    ("variants[0].output", lambda c: c.update(variants=[{"name": "v",
                                                         "output": {"png": "/dev/full"}}]))])
def test_a_config_cannot_choose_an_output_path(mcrt, where, change):
    """Every image path is the runner's (one per job identity below the results folder), so
    no config can make two jobs share one, nor write over a reference, a scene or a device."""
    config = tiny_study()
    change(config)
    assert_refused(mcrt.run("plan", mcrt.write_config(config), check=False), where)


def test_every_job_writes_its_own_image(mcrt):
    mcrt.run("run", mcrt.write_config(tiny_study(axes={"spp": [1, 2]}, seeds=[0, 1])),
             "--no-plots", "--no-html", "--quiet")
    images = [path for (path,) in mcrt.rows("SELECT image_path FROM results")]
    references = [path for (path,) in mcrt.rows("SELECT path FROM reference_images")]
    assert len(images) == 4 + 2 and len(set(images + references)) == len(images + references)


# ---- 5: lost or damaged renders are rendered again; the results folder can move --------------

def _run_quiet(mcrt: Mcrt, config: Path) -> subprocess.CompletedProcess:
    return mcrt.run("run", config, "--no-plots", "--no-html", "--quiet")


@pytest.mark.parametrize("damage", ["delete", "corrupt"])
def test_a_lost_render_is_rendered_again(mcrt, damage):
    config = mcrt.write_config(tiny_study(axes={"spp": [1]}, seeds=[0]))
    _run_quiet(mcrt, config)
    [(stored, checksum)] = mcrt.rows("SELECT r.image_path, r.image_checksum FROM results r "
                                     "JOIN jobs j ON j.id = r.job_id WHERE j.kind = 'study'")
    image = mcrt.db.parent / stored
    if damage == "delete":
        image.unlink()
    else:
        image.write_bytes(b"not an image")
    again = _run_quiet(mcrt, config)
    assert "missing or fails its checksum; rendering it again" in again.stderr
    assert image.is_file()
    assert mcrt.scalar("SELECT image_checksum FROM results WHERE image_path = ?", (stored,)) \
        == checksum   # deterministic: the same bytes as the first time


def test_a_moved_results_folder_renders_nothing_again(mcrt, tmp_path):
    config = mcrt.write_config(tiny_study(axes={"spp": [1]}, seeds=[0]))
    _run_quiet(mcrt, config)
    attempts = mcrt.scalar("SELECT SUM(attempts) FROM jobs")
    moved = Mcrt(tmp_path, mcrt.renderer)
    moved.db = tmp_path / "moved" / "mcrt.sqlite"
    shutil.move(mcrt.db.parent, moved.db.parent)
    again = _run_quiet(moved, config)
    assert "rendering it again" not in again.stderr
    assert moved.scalar("SELECT SUM(attempts) FROM jobs") == attempts
    assert not moved.scalar("SELECT COUNT(*) FROM results WHERE image_path LIKE '/%'")


def test_schema_2_absolute_image_paths_become_relative(tmp_path):
    # A database as the runner wrote it before image paths were relative (schema version 2),
    # built from the first two migrations, then opened by today's store.
    path, root = tmp_path / "mcrt.sqlite", "/old/results"
    with sqlite3.connect(path) as db:
        db.execute("CREATE TABLE schema_version (version INTEGER NOT NULL)")
        db.execute("INSERT INTO schema_version VALUES (2)")
        for script in MIGRATIONS[:2]:
            db.executescript(script)
        for table, values in (("jobs", {"kind": "study", "identity": "j"}),
                              ("results", {"job_id": 1, "image_path": f"{root}/renders/ab/j.exr"}),
                              ("reference_images", {"path": f"{root}/refs/r.exr"})):
            columns = {c[1]: c for c in db.execute(f"PRAGMA table_info({table})")}
            row = {name: values.get(name, "x" if column[2] == "TEXT" else 1)
                   for name, column in columns.items()
                   if column[3] and column[4] is None and not column[5]}
            row.update(values)
            db.execute(f"INSERT INTO {table} ({', '.join(row)}) VALUES "
                       f"({', '.join('?' * len(row))})", list(row.values()))
    store = Store(path)
    assert [r["image_path"] for r in store.query("SELECT image_path FROM results")] \
        == ["renders/ab/j.exr"]
    assert [r["path"] for r in store.query("SELECT path FROM reference_images")] == ["refs/r.exr"]


# ---- 7: a deep config ------------------------------------------------------------------------

def test_a_deeply_nested_config_is_refused_before_parsing(mcrt, tmp_path):
    config = tmp_path / "deep.json"
    config.write_text('{"name": "deep", "base_job": ' + "[" * 100_000 + "]" * 100_000 + "}")
    completed = mcrt.run("plan", config, check=False)
    assert_refused(completed, str(config), "nested deeper")


# ---- 9: no Dask worker; an endless query -----------------------------------------------------

def test_dask_without_workers_waits_then_stops(mcrt):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=0, host="127.0.0.1", dashboard_address=None) as c:
        started = time.monotonic()
        completed = mcrt.run("run", mcrt.write_config(tiny_study()), "--executor", "dask",
                             "--scheduler", c.scheduler_address, "--worker-wait", "2",
                             check=False, timeout=60)
        elapsed = time.monotonic() - started
    assert completed.returncode != 0
    assert f"waiting for a Dask worker at {c.scheduler_address}" in completed.stderr
    assert "no Dask worker connected" in completed.stderr and "Traceback" not in completed.stderr
    assert elapsed < 40


@pytest.fixture
def database(mcrt) -> Mcrt:
    Store(mcrt.db).close()
    return mcrt


def test_an_endless_query_stops_at_its_time_limit(database):
    started = time.monotonic()
    completed = database.run("query", ENDLESS_QUERY + "SELECT COUNT(*) FROM c", "--timeout", "1",
                             check=False, timeout=30)
    assert completed.returncode == 1 and time.monotonic() - started < 15
    assert completed.stderr.strip().splitlines() == [
        "mcrt query: stopped after the 1 s limit; no rows shown"]


def test_ctrl_c_stops_an_endless_query(database):
    process = database.start("query", ENDLESS_QUERY + "SELECT COUNT(*) FROM c")
    # Inside the query once the database is open: a signal during Python's start-up, on a
    # loaded machine seconds long, would test the interpreter, not the runner.
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and not any(
            Path(f.path).name == "mcrt.sqlite" for f in psutil.Process(process.pid).open_files()):
        time.sleep(0.05)
    time.sleep(0.5)   # past opening, into the query (the default limit is 10 s)
    process.send_signal(signal.SIGINT)
    stopped = time.monotonic()
    _, stderr = process.communicate(timeout=10)
    assert process.returncode == 130 and time.monotonic() - stopped < 2.0
    assert stderr.strip().splitlines() == ["mcrt query: interrupted; no rows shown"]


def test_an_endless_result_is_cut_at_max_rows(database):
    completed = database.run("query", ENDLESS_QUERY + "SELECT x FROM c", "--max-rows", "5")
    assert completed.stdout.split() == ["x", "1", "2", "3", "4", "5"]
    assert "truncated to the first 5 rows" in completed.stderr


# ---- 10: a SIGKILLed runner leaves no renderer and no temp folder ----------------------------

def test_renderers_die_with_a_killed_runner_and_its_temp_folder_is_cleaned(mcrt, tmp_path):
    temp = tmp_path / "tmp"
    temp.mkdir()
    config = mcrt.write_config(tiny_study(base_job={"scene": str(SCENES / "cornell-box.gltf"),
                                                    "resolution": [64, 64]},
                                          reference={"spp": 1 << 20, "chunks": 2}))
    environment = dict(mcrt.environment(), TMPDIR=str(temp))
    runner = subprocess.Popen(mcrt.command("run", config, "--jobs", "2", "--quiet"),
                              env=environment, stdout=subprocess.DEVNULL,
                              stderr=subprocess.DEVNULL)
    try:
        renderers = _reference_chunk_renderers(runner.pid, count=2, timeout_s=60)
    finally:   # a failed wait must not leave the runner rendering a 2^20-spp reference
        runner.kill()
        runner.wait()
    assert len(renderers) == 2
    time.sleep(1.0)
    alive = [r for r in renderers if r.is_running() and r.status() != psutil.STATUS_ZOMBIE]
    assert not alive
    left = list(temp.glob(f"mcrt-job-{runner.pid}-*"))
    assert left   # what a SIGKILL leaves behind, until the next run
    subprocess.run(mcrt.command("plan", config), env=environment, capture_output=True,
                   check=True, timeout=120)
    assert not list(temp.glob(f"mcrt-job-{runner.pid}-*"))


def _reference_chunk_renderers(pid: int, count: int, timeout_s: float) -> list[psutil.Process]:
    """The runner's `mcrt-render render` children once `count` run (the chunks, not the 1x1
    checks, which may end, or be zombies, while they are looked at)."""
    def chunk(child: psutil.Process) -> bool:
        try:
            return child.name() == "mcrt-render" and child.cmdline()[1:2] == ["render"]
        except psutil.Error:
            return False
    renderers: list[psutil.Process] = []
    deadline = time.monotonic() + timeout_s
    while len(renderers) < count and time.monotonic() < deadline:
        renderers = [child for child in psutil.Process(pid).children(recursive=True)
                     if chunk(child)]
        time.sleep(0.1)
    return renderers


# ---- 11, 12: absurd memory; long inputs quoted short -----------------------------------------

def test_plan_warns_of_a_film_larger_than_the_memory(mcrt):
    film = 16384 * 16384 * FILM_BYTES_PER_PIXEL
    jobs = math.ceil(psutil.virtual_memory().total / film) + 1
    config = tiny_study(base_job={"scene": str(SCENES / "cornell-box.gltf"),
                                  "resolution": [16384, 16384]}, axes={"spp": [1]},
                        seeds=list(range(jobs)))
    completed = mcrt.run("plan", mcrt.write_config(config), "--jobs", str(jobs))
    assert "a 16384x16384 film needs 15.0 GB per job" in completed.stderr
    small = mcrt.run("plan", mcrt.write_config(tiny_study(name="small"), "small.json"))
    assert "warning" not in small.stderr


def test_a_huge_data_uri_is_quoted_short(mcrt, tmp_path):
    document = json.loads((SCENES / "cornell-box.gltf").read_text())
    header, data = document["buffers"][0]["uri"].split(",", 1)
    filler = base64.b64encode(b"\0" * 6_000_000).decode()
    document["buffers"][0]["uri"] = f"{header},{filler}"   # byteLength no longer matches
    scene = tmp_path / "huge.gltf"
    scene.write_text(json.dumps(document))
    completed = plan(mcrt, one_job_study(scene))
    assert completed.returncode == 2
    assert max(map(len, completed.stderr.splitlines())) < 2000, completed.stderr[:3000]
