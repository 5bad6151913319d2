# The README's two commands. PYTHON may point at a virtual environment's python.
PYTHON ?= python3

.PHONY: demo test run5

demo:  ## set up, then run method 5 on the quick preset (about a minute on 2 cores)
	$(PYTHON) -m pip install -q -e .
	$(PYTHON) scripts/coevolve.py --method 5 --preset quick

test:  ## set up, then run the whole test suite
	$(PYTHON) -m pip install -q -e ".[test,ray]"
	$(PYTHON) -m ruff check .
	MUJOCO_GL=$${MUJOCO_GL:-egl} $(PYTHON) -m pytest -q

run5:  ## the paper's method 5 at the paper's sizes (about 42 minutes on 2 cores)
	$(PYTHON) scripts/coevolve.py --method 5
