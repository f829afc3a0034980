"""Runs through the harness's FMPy master: run (one controller) and compare (several side by side), with
their set-up (:mod:`.setup`), one co-simulation and its outputs (:mod:`.cosim`) and the commands
(:mod:`.commands`, also params and ssp)."""
