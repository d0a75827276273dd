# regmorph: everything a fresh machine needs, from the virtual environment up.
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed

.PHONY: install demo test lint fuzz bench samples clean

install: $(STAMP)

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet -e '.[test,raster,lint]'
	touch $(STAMP)

demo: install
	mkdir -p out
	$(VENV)/bin/regmorph morph samples/bootstrap-star-fill.svg samples/bootstrap-pentagon-fill.svg -o out/demo.svg --filmstrip out/demo-filmstrip.svg
	@echo "wrote out/demo.svg (open it in a browser) and its filmstrip out/demo-filmstrip.svg"

test: install
	$(PY) -m pytest -q

lint: install
	$(VENV)/bin/ruff check .

fuzz: install
	HYPOTHESIS_PROFILE=fuzz $(PY) -m pytest -q tests -k "fuzz or property" --hypothesis-show-statistics

bench: install
	$(PY) bench/bench.py

# Every output the README shows, made from the inputs in samples/.
R := $(VENV)/bin/regmorph
samples: install
	mkdir -p out
	$(R) morph samples/bootstrap-star-fill.svg samples/bootstrap-pentagon-fill.svg -q -o samples/demo-star-pentagon.svg --filmstrip samples/demo-filmstrip.svg
	$(R) morph samples/bootstrap-star-fill.svg samples/bootstrap-pentagon-fill.svg -q -o out/demo.gif --filmstrip samples/demo-filmstrip.png
	$(R) morph samples/dejavusans-S.svg samples/dejavuserif-S.svg -q -o samples/demo-S.svg
	$(R) morph tests/data/icons/mdi/emoticon-sad.svg tests/data/icons/mdi/cog.svg -q -o out/sad-cog.svg --filmstrip samples/compound-sad-cog.png
	$(R) compare samples/fig8-quad-a.svg samples/fig8-quad-b.svg --correspondence nodes -o samples/compare-fig8.png
	$(R) blend samples/glyph-dejavusans-a.svg samples/glyph-dejavuserif-a.svg samples/glyph-dejavusans-bold-a.svg samples/glyph-dejavusansmono-a.svg --grid 4x4 -q -o samples/blend-grid-a.svg
	$(R) morph samples/snake-a.svg samples/snake-b.svg --correspondence anchors -q -o samples/snake-plain.svg --filmstrip samples/snake-plain-filmstrip.svg --filmstrip-frames 5
	$(R) morph samples/snake-a.svg samples/snake-b.svg --diagonal belly:back --show-diagonals -q -o samples/snake-diagonals.svg --filmstrip samples/snake-diagonals-filmstrip.svg --filmstrip-frames 5
	$(R) morph samples/bspline-plus.svg samples/bspline-trefoil.svg --bspline 3 -q -o samples/bspline-plus-trefoil.svg --filmstrip samples/bspline-plus-trefoil-filmstrip.svg --filmstrip-frames 5

clean:
	rm -rf $(VENV) out .pytest_cache .hypothesis
