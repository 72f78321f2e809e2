"""`herbertc experiment`: the report's experiments as a registry of seeded trials.

One module per job: `registry` (what an experiment is, and the entries), `seeding` (a
trial's seed from (S, NAME, i)), `trial` (one trial, worker side), `store` (SQLite
results), `runner` (local process pool or Dask), `stats` (Wilson intervals, Fisher's
test), `summary` (the `--json` summary), `report` (HTML and markdown), `ablate`
(kill-each / disable-each-level), `sweep` (`-P` ranges and TOML grids), `cli`.
"""
