"""The replication study: runs, sweeps, the verdicts against the paper, figures and the report.

``experiment`` one run from settings to numbers; ``sweep`` many runs with a
cache that resumes; ``warmup`` compiles the kernels once per process;
``summaries`` summaries of sweep tables; ``verdicts`` what counts as
reproduced, beside the paper's numbers (:mod:`cmaplib.paper`);
``gap_anatomy`` why our numbers differ; ``plotting`` every figure;
``outputs`` result tables and figures on disk; ``report`` and ``reproduce``
``make reproduce``. The notebooks call this package.
"""
