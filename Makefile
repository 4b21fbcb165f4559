# cleansweep: one target per task. CI runs `make test`, the same command a person runs.
#
#   make demo     build everything into .venv and run the paper's room (seed 0)
#   make test     build, then every Rust and Python test
#   make bench    the engine benchmark (agent-steps/s, time per run, peak memory) and criterion
#   make bench-worlds   worlds: generation, import, stepping in big and walled worlds, houses (part of bench)
#   make bench-scale    thousands of robots: agents x threads, room size, trace formats, memory (about 5 minutes)
#   make fuzz     a million generated and mutated inputs through the behavior language (no panics, no hangs),
#                 and 100,000 mutated world files read, built, run and recorded (no panics)
#   make lint     clippy, rustfmt --check, ruff (check and format --check) and mypy (CI runs it too)
#   make wheel    build the wheel into dist/ (what `pip install .` builds)
#   make fmt      format the Rust and Python code
#   make reproduce    re-run the paper's experiments over 30 seeds and rewrite docs/reproduction.md
#   make bench-learn  the learning environments' env-steps/s (single and vector; part of bench)
#   make activation   @activation beside the FSA, 30 seeds (docs/data/activation.md)
#   make learn-example   the CEM example on the `select` action (about a minute)
#   make preset-search / preset-doc   regenerate the paper preset's search and its docs page

PYTHON ?= python3
VENV   ?= .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.cleansweep-deps
BUILT  := $(VENV)/.cleansweep-built
SOURCES := $(shell find crates -name '*.rs' -o -name Cargo.toml) Cargo.toml pyproject.toml

.PHONY: bench-learn activation learn-example demo test test-rust test-python chromium develop wheel bench bench-worlds bench-scale fuzz lint fmt reproduce preset-search preset-doc clean

# the dependencies come from pyproject.toml's extras (every one: maturin develop does not follow an extra that names
# other extras); Ray is pinned to the tested release
$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet "maturin>=1.7,<2" "ray==2.61.0"
	touch $@

# the Rust extension, built in release mode into the virtual environment, with the extras' dependencies
$(BUILT): $(STAMP) $(SOURCES)
	VIRTUAL_ENV=$(abspath $(VENV)) $(VENV)/bin/maturin develop --release --quiet --extras report,viewer,ray,test,lint
	touch $@

develop: $(BUILT)

wheel: $(STAMP)
	$(VENV)/bin/maturin build --release --out dist
	@ls dist/*.whl

demo: $(BUILT)
	$(VENV)/bin/cleansweep run --seed 0 --out runs/demo --force
	@echo
	@echo "The paper's room, seed 0: the figure is runs/demo/figure.png"

test: test-rust test-python

test-rust:
	cargo test --workspace --exclude cleansweep-py

test-python: $(BUILT) chromium
	$(PY) -m pytest -q

# the viewer's end-to-end tests drive Debian's chromium (never a browser download)
chromium:
	@command -v chromium >/dev/null 2>&1 || (apt-get update -qq && apt-get install -y -qq chromium)

bench: $(BUILT) chromium
	cargo run --release -q -p cleansweep-bench -- --seeds 30
	cargo run --release -q -p cleansweep-bench -- --seeds 30 --trace
	cargo run --release -q -p cleansweep-bench -- --seeds 30 --agents 3
	cargo run --release -q -p cleansweep-bench -- --seeds 30 --agents 8
	cargo bench -p cleansweep-bench
	$(PY) benches/python/viewer_fps.py
	$(MAKE) bench-worlds
	$(MAKE) bench-scale
	$(MAKE) bench-learn

bench-learn: $(BUILT)
	$(PY) benches/python/learn_env.py --out docs/data/learn.md

activation: $(BUILT)
	$(VENV)/bin/cleansweep compare vacuum activation_vacuum --seeds 30 --out target/activation --force --quiet \
		--report docs/data/activation.md --img-dir docs/img

learn-example: $(BUILT)
	$(PY) examples/learn_select.py

# worlds: the 1024 x 1024 paper room, 10,000 boxes, the imported 100 m office, houses (docs/worlds.md, Speed)
# issue 14's figures: agent-steps/s against agents (1 to 10,000) and threads (1, 2), room size (64 to 1024), the
# trace off / CSV / Parquet, peak memory; the 10,000-agent, 5,000-step run (about 5 minutes in all); first, what two
# threads give on this machine apart from the simulation (`cores`, 5 seconds)
bench-scale: $(BUILT)
	cargo run --release -q -p cleansweep-bench --bin cores
	$(PY) benches/python/scale.py --out docs/data/scale.md --plot docs/img/scale.png

bench-worlds: $(BUILT)
	$(PY) benches/python/import_office.py --run 3 --write target/office.toml
	cargo run --release -q -p cleansweep-bench --bin worlds -- --world python/cleansweep/worlds/paper_room.toml --steps 100000 --seeds 3
	cargo run --release -q -p cleansweep-bench --bin worlds -- --world python/cleansweep/worlds/paper_room.toml --behavior behaviors/vacuum_planned.sweep --steps 100000 --seeds 3
	cargo run --release -q -p cleansweep-bench --bin worlds -- --world python/cleansweep/worlds/paper_room.toml --behavior behaviors/random_wander.sweep --steps 100000 --seeds 3
	cargo run --release -q -p cleansweep-bench --bin worlds -- --world python/cleansweep/worlds/paper_room_1024.toml --steps 100000 --seeds 3
	cargo run --release -q -p cleansweep-bench --bin worlds -- --boxes 10000 --steps 100000 --seeds 3
	cargo run --release -q -p cleansweep-bench --bin worlds -- --boxes 10000 --behavior behaviors/vacuum_planned.sweep --steps 100000 --seeds 3
	cargo run --release -q -p cleansweep-bench --bin worlds -- --boxes 10000 --behavior behaviors/random_wander.sweep --steps 100000 --seeds 3
	cargo run --release -q -p cleansweep-bench --bin worlds -- --world target/office.toml --steps 100000 --seeds 3
	cargo run --release -q -p cleansweep-bench --bin worlds -- --world target/office.toml --behavior behaviors/vacuum_planned.sweep --steps 100000 --seeds 3
	cargo run --release -q -p cleansweep-bench --bin worlds -- --world python/cleansweep/worlds/flat.toml --behavior behaviors/vacuum_planned.sweep --steps 100000 --seeds 3
	$(PY) benches/python/household_plans.py --seeds 30
	$(PY) benches/python/household_cost.py --seeds 30

fuzz:
	cargo run --release -q -p cleansweep-lang --bin sweep-fuzz -- --iterations 1000000
	cargo run --release -q -p cleansweep-sim --bin world-fuzz -- --iterations 100000

lint: $(BUILT)
	cargo clippy --workspace --all-targets -- -D warnings
	cargo fmt --all -- --check
	$(VENV)/bin/ruff check python tests tools benches
	$(VENV)/bin/ruff format --check python tests tools benches
	$(VENV)/bin/mypy

fmt: $(BUILT)
	cargo fmt --all
	$(VENV)/bin/ruff format python tests tools benches

preset-search: $(BUILT)
	$(PY) tools/search_paper_preset.py --trials 250 --out docs/data/paper-search.csv

reproduce: $(BUILT)
	$(VENV)/bin/cleansweep reproduce --seeds 30 --out docs/reproduction.md --force

preset-doc: $(BUILT)
	$(PY) tools/paper_preset_doc.py > docs/paper-preset.md

clean:
	rm -rf target $(VENV) runs
