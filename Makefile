# The README's two commands. PYTHON may point at a virtual environment's python.
PYTHON ?= python3

.PHONY: demo test run5

demo:  ## set up, then run method 2 at the paper's sizes on the planar robot, with a video (under 3 minutes)
	$(PYTHON) -m pip install -q -e .
	$(PYTHON) scripts/coevolve.py --method 2 --preset demo

test:  ## set up (the ray, explain and rl extras; torch 2.13.0 where none is installed: README), then run the whole test suite
	$(PYTHON) -c "import torch" 2>/dev/null || $(PYTHON) -m pip install -q torch==2.13.0
	$(PYTHON) -m pip install -q -e ".[test,ray,explain,rl]"
	$(PYTHON) -m ruff check .
	MUJOCO_GL=$${MUJOCO_GL:-egl} $(PYTHON) -m pytest -q

run5:  ## the paper's method 5 at the paper's sizes (generations 0-1 project to 36 min on the planar robot, over twice that on wheels)
	$(PYTHON) scripts/coevolve.py --method 5
