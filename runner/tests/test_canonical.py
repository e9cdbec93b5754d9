"""canonical.py by value: the JSON form and digests every identity is built on, and the dotted-path
helpers the planner composes jobs with."""

import hashlib

from mcrt.canonical import (
    canonical_json,
    deep_merge,
    digest,
    file_checksum,
    flatten,
    get_path,
    set_path,
)


def test_canonical_json_sorts_keys_without_whitespace_and_keeps_unicode():
    assert canonical_json({"b": [1, 2.5], "a": {"d": None, "c": "µ"}}) == \
        '{"a":{"c":"µ","d":null},"b":[1,2.5]}'


def test_digest_is_the_sha256_prefix_of_the_canonical_json():
    value = {"spp": 4, "scene": "x"}
    assert digest(value) == hashlib.sha256(b'{"scene":"x","spp":4}').hexdigest()[:32]
    assert digest(value) == digest({"scene": "x", "spp": 4})
    assert digest(value) != digest({"scene": "x", "spp": 5})


def test_file_checksum_is_the_full_sha256_of_the_bytes(tmp_path):
    data = bytes(range(256)) * 5000  # more than one 1 MiB block
    path = tmp_path / "image.exr"
    path.write_bytes(data)
    assert file_checksum(path) == hashlib.sha256(data).hexdigest()


def test_get_path_walks_objects_and_falls_back_to_the_default():
    tree = {"a": {"b": {"c": 3}}, "x": 1}
    assert get_path(tree, "a.b.c") == 3
    assert get_path(tree, "a.b") == {"c": 3}
    assert get_path(tree, "a.missing") is None
    assert get_path(tree, "a.missing", "default") == "default"
    assert get_path(tree, "x.y", 7) == 7  # through a non-object


def test_set_path_creates_the_objects_on_the_way():
    tree = {"a": {"keep": 1}}
    set_path(tree, "a.b.c", 2)
    set_path(tree, "top", 3)
    assert tree == {"a": {"keep": 1, "b": {"c": 2}}, "top": 3}


def test_flatten_gives_dotted_leaves_and_keeps_empty_objects_as_leaves():
    assert flatten({"a": {"b": 1, "c": {"d": [1]}}, "e": {}, "f": "g"}) == \
        {"a.b": 1, "a.c.d": [1], "e": {}, "f": "g"}


def test_deep_merge_merges_objects_replaces_values_and_copies():
    base = {"integrator": {"nee": True, "max_depth": 5}, "sampler": {"type": "sobol"}}
    overlay = {"integrator": {"max_depth": 2}, "sampler": "independent", "spp": [1, 2]}
    merged = deep_merge(base, overlay)
    assert merged == {"integrator": {"nee": True, "max_depth": 2}, "sampler": "independent",
                      "spp": [1, 2]}
    merged["integrator"]["nee"] = False
    merged["spp"].append(3)
    assert base["integrator"]["nee"] is True and overlay["spp"] == [1, 2]
