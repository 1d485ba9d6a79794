"""`linkforge sweep`: a family of limbs built, trained and scored, one trial per design, on Ray.

grid (the swept values and the designs they make) -> config (the sweep's TOML and flags, checked up front) ->
trial (one design: build, train to the walking criterion, evaluate; no Ray in it) -> engine (Ray tasks: retries,
resume, progress) -> results (results.csv / results.json), plots and report. The pipeline sits above rl and bench
and calls their functions; nothing below it imports it.
"""
