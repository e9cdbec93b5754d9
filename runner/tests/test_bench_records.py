"""The benchmark record writer (mcrt.bench.records): what a record holds, that appending keeps
every earlier record, that a bad line is reported by its number, and the ISA detection."""

import json

import pytest
from mcrt.bench import records


def a_record(**overrides):
    rows = [{"scene": "cornell-box", "threads": 2, "ratio": 1.1}]
    record = records.make_record("paths_per_second", rows, versions={"mcrt-render": "0.4.0"},
                                 settings={"spp": 64}, command="bench --only speed")
    record.update(overrides)
    return record


def test_a_record_names_machine_isa_versions_command_date_and_numbers():
    record = a_record()
    assert record["kind"] == "paths_per_second" and record["source"] == "measured"
    assert set(record["machine"]) == {"cpu", "vcpus", "isa"}
    assert record["machine"]["vcpus"] >= 1
    assert record["versions"] == {"mcrt-render": "0.4.0"}
    assert record["command"] == "bench --only speed"
    assert record["date"].endswith("Z") and len(record["date"]) == len("2026-12-25T13:00Z")
    assert record["rows"] == [{"scene": "cornell-box", "threads": 2, "ratio": 1.1}]


def test_append_adds_one_line_per_record_and_keeps_the_earlier(tmp_path):
    path = tmp_path / "bench" / "records.jsonl"
    first, second = a_record(), a_record(command="second")
    records.append(first, path)
    records.append(second, path)
    assert path.read_text().count("\n") == 2
    assert records.read(path) == [first, second]
    assert all(json.loads(line) for line in path.read_text().splitlines())


@pytest.mark.parametrize("change, message", [
    ({"kind": "fastness"}, "unknown kind 'fastness'"),
    ({"date": "yesterday"}, "date 'yesterday'"),
    ({"machine": {"cpu": "x", "vcpus": 2}}, "machine has no 'isa'"),
    ({"rows": [{"scene": "cornell-box", "threads": 2}]}, "rows[0] has no ratio"),
])
def test_a_bad_record_is_refused_with_what_it_lacks(tmp_path, change, message):
    with pytest.raises(ValueError, match=message.replace("[", r"\[")):
        records.append({**a_record(), **change}, tmp_path / "records.jsonl")
    path = tmp_path / "written.jsonl"
    path.write_text(json.dumps(a_record()) + "\n" + json.dumps({**a_record(), **change}) + "\n")
    with pytest.raises(ValueError, match=f"{path}:2: "):
        records.read(path)


@pytest.mark.parametrize("flags, isa", [
    ("fpu sse4_2 avx avx2 avx512f avx512bw", "AVX-512"),
    ("fpu sse4_2 avx avx2 fma", "AVX2"),
    ("fpu sse4_2", "SSE4.2"),
])
def test_isa_is_the_widest_vector_extension_of_the_cpu_flags(tmp_path, flags, isa):
    cpuinfo = tmp_path / "cpuinfo"
    cpuinfo.write_text(f"processor\t: 0\nmodel name\t: AMD EPYC\nflags\t\t: {flags}\n\n"
                       f"processor\t: 1\nmodel name\t: AMD EPYC\nflags\t\t: {flags}\n")
    machine = records.machine(cpuinfo)
    assert machine["cpu"] == "AMD EPYC" and machine["isa"] == isa


def test_the_committed_records_are_valid():
    from study_configs import REPO_ROOT

    found = records.read(REPO_ROOT / records.DEFAULT_PATH)
    assert {record["machine"]["isa"] for record in found} >= {"AVX2", "AVX-512"}
    for record in found:
        assert record["source"] != "measured" or record["command"]


@pytest.mark.parametrize("cache, kind", [
    ("CMAKE_BUILD_TYPE:STRING=Release\nMCRT_PROFILE_USE:PATH=/x/build-pgo/profile-1\n",
     "profile-guided"),
    ("CMAKE_BUILD_TYPE:STRING=Release\nMCRT_PROFILE_USE:PATH=\n", "Release"),
    (None, None),
])
def test_the_build_is_read_from_the_renderers_cmake_cache(tmp_path, cache, kind):
    renderer = tmp_path / "build" / "bin" / "mcrt-render"
    renderer.parent.mkdir(parents=True)
    renderer.write_text("")
    if cache is not None:
        (tmp_path / "build" / "CMakeCache.txt").write_text(cache)
    assert records.build_kind(renderer) == kind
