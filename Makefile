# regmorph: everything a fresh machine needs, from the virtual environment up.
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed

.PHONY: install demo test fuzz bench samples clean

install: $(STAMP)

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet -e '.[test,raster]'
	touch $(STAMP)

demo: install
	mkdir -p out
	$(VENV)/bin/regmorph morph samples/bootstrap-star-fill.svg samples/bootstrap-pentagon-fill.svg -o out/demo.svg
	@echo "wrote out/demo.svg (open it in a browser)"

test: install
	$(PY) -m pytest -q

fuzz: install
	HYPOTHESIS_PROFILE=fuzz $(PY) -m pytest -q tests -k "fuzz or property" --hypothesis-show-statistics

bench: install
	$(PY) bench/bench.py

# README images: the demo's filmstrip (SVG, and PNG through the raster extra).
samples: install
	mkdir -p out
	$(VENV)/bin/regmorph morph samples/bootstrap-star-fill.svg samples/bootstrap-pentagon-fill.svg -q -o out/demo.svg --filmstrip samples/demo-filmstrip.svg
	$(VENV)/bin/regmorph morph samples/bootstrap-star-fill.svg samples/bootstrap-pentagon-fill.svg -q -o out/demo.gif --filmstrip samples/demo-filmstrip.png

clean:
	rm -rf $(VENV) out .pytest_cache .hypothesis
