"""The paper's experiments on this checkout: `python -m cpg_walker.experiments` (cli.py);
the steady gaits' check, `python -m cpg_walker.experiments.three_gaits`."""
