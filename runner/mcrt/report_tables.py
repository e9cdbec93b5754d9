"""The names `mcrt report --table` gives the report's tables (report.output_tables builds
them), in reading order; here, apart from report.py, so the command line knows them without
importing the report's numpy and scipy."""

TABLE_NAMES = ["cells", "suite", "slopes", "cost", "equal-time", "bias", "intervals",
               "expectations"]
