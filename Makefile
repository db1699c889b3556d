PYTHON ?= python3.11
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed
# numba's cache does not see changes in the kernels a cached function inlines: key the cache
# directory on the source of the package so that a change of any kernel recompiles everything.
SRC_HASH := $(shell cat $$(find src -name '*.py' | sort) | md5sum | cut -c1-12)
export NUMBA_CACHE_DIR ?= $(CURDIR)/.numba_cache/$(SRC_HASH)

.PHONY: venv demo test validate bench clean

$(STAMP): pyproject.toml
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[plots,test]'
	touch $(STAMP)

venv: $(STAMP)

demo: $(STAMP)
	$(VENV)/bin/wavebody demo -o demo_results

test: $(STAMP)
	$(PY) -m pytest -n 2 --dist loadfile -q

validate: $(STAMP)
	$(PY) -m pytest -n 2 --dist loadfile -q -m slow

bench: $(STAMP)
	$(PY) -m pip install --quiet -e '.[bench]'
	$(PY) benchmarks/bench_solver.py

clean:
	rm -rf $(VENV) .numba_cache demo_results
