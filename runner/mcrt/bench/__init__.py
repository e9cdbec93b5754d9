"""The benchmarks' side of the runner (docs/performance.md): `mcrt bench`.

- records: the machine-readable record every benchmark run appends to results/bench/, with the
  machine, its vector ISA, the versions, the command, the date and the numbers;
- tables: docs/performance.md's current tables, generated from those records;
- errors: a benchmark's reference and its images' errors through the runner's own model: the
  reference rendered in chunks and merged as a study's is (references.py), each image's errors
  from `mcrt-render compare` (the emitter mask of renderer/image/metrics.cpp), the reference's
  noise taken off by references.noise_corrected_mse.

records and tables use the standard library only, so the scripts that run in Mitsuba's own venv
(scripts/bench_*.py) import them with runner/ on sys.path; errors runs in the project's venv and
those scripts call it as `mcrt bench reference` and `mcrt bench errors`."""
