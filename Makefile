# The two commands of the README:
#   make run    set up .venv, install the project, run the default scenario (Fridsma B RAO)
#   make test   set up .venv, install the project with its test tools, run the tests
#   make hosts  an FMU built here run by hosts on CPython 3.12 and 3.13 (tools/other_pythons.py)
PYTHON ?= python3
VENV   ?= .venv
BIN     = $(VENV)/bin

.PHONY: run test hosts bench clean

$(BIN)/.installed: pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip
	$(BIN)/python -m pip install -q -e ".[test]"
	# ecospy's wheel installs its command-line binaries without the execute bit
	d=$$($(BIN)/python -c "import importlib.util as u, os; print(os.path.dirname(u.find_spec('ecospy').origin))")/binaries && chmod +x $$d/ecos $$d/proxyfmu
	touch $@

run: $(BIN)/.installed
	$(BIN)/planing run scenarios/fridsma_b_rao.toml -o out/fridsma_b_rao

test: $(BIN)/.installed
	$(BIN)/python -m pytest

hosts: $(BIN)/.installed
	$(BIN)/python tools/other_pythons.py

bench: $(BIN)/.installed
	$(BIN)/python tools/bench.py

clean:
	rm -rf $(VENV) out build
