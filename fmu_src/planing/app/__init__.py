"""The application: scenario parsing, studies, analysis, verification, ditching studies, plots,
headlines, animation, the command line and the benchmark.  It imports planing.core and
planing.fmi."""
