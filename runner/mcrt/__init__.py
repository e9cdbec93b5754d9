"""mcrt: the study runner (docs/architecture-runner.md).

A config becomes jobs (config, jobs, references), planned into the store; the executor runs each
job on a worker, one mcrt-render process, and the results go back into the store (study_run,
executors, worker, store). Reports, plots, the study page and the write-up read the store alone
(report, measurements, verdict, plot, html_report, study_report)."""

# Released with the renderer: CMakeLists.txt's project() VERSION is the same number.
__version__ = "0.5.0"
