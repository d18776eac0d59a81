"""`python -m cpg_walker.experiments`: the experiments command line (cli.py)."""

from cpg_walker.experiments.cli import main

raise SystemExit(main())
