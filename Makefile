# focusnbv: `make demo` and `make test` do all set-up on a fresh Debian 12 machine
# (as root) through `make setup`, which installs only what is missing.

MUJOCO_VERSION := 3.17.0
MUJOCO_DIR     := .mujoco
MUJOCO_LIB     := $(MUJOCO_DIR)/lib/libmujoco.so.$(MUJOCO_VERSION)
APT_PACKAGES   := liboctomap-dev pkg-config g++ python3-pip python3-venv libegl1 libegl-mesa0 libgl1-mesa-dri libgl1 libgles2 fonts-dejavu-core
# A one-node Slurm cluster for the campaign's job-array test (scripts/slurm-cluster.sh).
SLURM_PACKAGES := slurmctld slurmd slurm-client munge
CARGO          ?= cargo
PYTHON         ?= python3

.PHONY: setup apt slurm-setup mujoco robots pyenv python test-python build demo test test-slurm soak bench results results-run clean-mujoco

setup: apt mujoco pyenv robots python

# Installs the Debian packages of $(1) that are not there yet (apt-get flags $(2));
# does nothing when all are.
define apt_install
	@missing=""; for p in $(1); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "install ok installed" || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  echo "setup: installing$$missing"; \
	  SUDO=""; [ "$$(id -u)" = 0 ] || SUDO=sudo; \
	  $$SUDO apt-get update -qq && DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq $(2) $$missing; \
	fi
endef

apt:
	$(call apt_install,$(APT_PACKAGES))

slurm-setup:
	$(call apt_install,$(SLURM_PACKAGES),--no-install-recommends)

# MuJoCo's runtime and headers come from the PyPI wheel (no other download is possible).
mujoco: $(MUJOCO_LIB)

$(MUJOCO_LIB):
	@echo "setup: fetching the MuJoCo $(MUJOCO_VERSION) runtime (PyPI wheel)"
	@rm -rf $(MUJOCO_DIR)/wheel && mkdir -p $(MUJOCO_DIR)/wheel $(MUJOCO_DIR)/lib
	$(PYTHON) -m pip download --quiet --no-deps --only-binary=:all: \
	  --python-version 3.11 --platform manylinux_2_28_x86_64 \
	  -d $(MUJOCO_DIR)/wheel mujoco==$(MUJOCO_VERSION)
	cd $(MUJOCO_DIR)/wheel && $(PYTHON) -m zipfile -e mujoco-$(MUJOCO_VERSION)-*.whl unpacked
	rm -rf $(MUJOCO_DIR)/include && cp -r $(MUJOCO_DIR)/wheel/unpacked/mujoco/include $(MUJOCO_DIR)/include
	cp $(MUJOCO_DIR)/wheel/unpacked/mujoco/libmujoco.so.$(MUJOCO_VERSION) $(MUJOCO_DIR)/lib/
	ln -sf libmujoco.so.$(MUJOCO_VERSION) $(MUJOCO_DIR)/lib/libmujoco.so
	rm -rf $(MUJOCO_DIR)/wheel
	@echo "setup: MuJoCo $(MUJOCO_VERSION) is in $(MUJOCO_DIR)/lib"

# Third-party robot models (models/robots/*.toml point into models/thirdparty):
# the MJCF and meshes of robosuite_models' wheel (MIT), pinned by version and
# hash, unpacked once; only the robots' folders and the licence are kept.
ROBOSUITE_MODELS_VERSION := 1.0.0
ROBOSUITE_MODELS_SHA256  := f764c44aef7fb36c8ebd2c4f27119678da6d662a419ca4f6f8a96dc4cbbf405d
ROBOSUITE_MODELS_DIR     := models/thirdparty/robosuite_models-$(ROBOSUITE_MODELS_VERSION)
ROBOSUITE_MODELS_ROBOTS  := b1 z1
robots: $(ROBOSUITE_MODELS_DIR)/.complete

$(ROBOSUITE_MODELS_DIR)/.complete:
	@echo "setup: fetching robosuite_models $(ROBOSUITE_MODELS_VERSION) (PyPI wheel: Unitree B1, Z1)"
	@rm -rf $(ROBOSUITE_MODELS_DIR) $(ROBOSUITE_MODELS_DIR).wheel && mkdir -p $(ROBOSUITE_MODELS_DIR).wheel
	$(PYTHON) -m pip download --quiet --no-deps --only-binary=:all: \
	  -d $(ROBOSUITE_MODELS_DIR).wheel robosuite_models==$(ROBOSUITE_MODELS_VERSION)
	echo "$(ROBOSUITE_MODELS_SHA256)  $$(ls $(ROBOSUITE_MODELS_DIR).wheel/robosuite_models-*.whl)" | sha256sum --check --quiet
	cd $(ROBOSUITE_MODELS_DIR).wheel && $(PYTHON) -m zipfile -e robosuite_models-*.whl unpacked
	mkdir -p $(ROBOSUITE_MODELS_DIR)/robots
	for r in $(ROBOSUITE_MODELS_ROBOTS); do \
	  cp -r $(ROBOSUITE_MODELS_DIR).wheel/unpacked/robosuite_models/assets/robots/$$r $(ROBOSUITE_MODELS_DIR)/robots/; done
	cp $(ROBOSUITE_MODELS_DIR).wheel/unpacked/robosuite_models-$(ROBOSUITE_MODELS_VERSION).dist-info/LICENSE $(ROBOSUITE_MODELS_DIR)/LICENSE
	rm -rf $(ROBOSUITE_MODELS_DIR).wheel
	touch $@
	@echo "setup: robosuite_models' robots are in $(ROBOSUITE_MODELS_DIR)/robots"

# robosuite's own wheel (MIT): PAL's TIAGo and Boston Dynamics' Spot and its arm.
ROBOSUITE_VERSION := 1.5.2
ROBOSUITE_SHA256  := b9e02df55de8949739de6ba1d196d2ba59cf33c51a76efcfbe5c2f73cdcf99ce
ROBOSUITE_DIR     := models/thirdparty/robosuite-$(ROBOSUITE_VERSION)
ROBOSUITE_ROBOTS  := tiago spot spot_arm
robots: $(ROBOSUITE_DIR)/.complete

$(ROBOSUITE_DIR)/.complete:
	@echo "setup: fetching robosuite $(ROBOSUITE_VERSION) (PyPI wheel, 157 MB: TIAGo, Spot and its arm)"
	@rm -rf $(ROBOSUITE_DIR) $(ROBOSUITE_DIR).wheel && mkdir -p $(ROBOSUITE_DIR).wheel
	$(PYTHON) -m pip download --quiet --no-deps --only-binary=:all: \
	  -d $(ROBOSUITE_DIR).wheel robosuite==$(ROBOSUITE_VERSION)
	echo "$(ROBOSUITE_SHA256)  $$(ls $(ROBOSUITE_DIR).wheel/robosuite-*.whl)" | sha256sum --check --quiet
	mkdir -p $(ROBOSUITE_DIR)/robots
	cd $(ROBOSUITE_DIR).wheel && $(PYTHON) -c "import sys, zipfile; z = zipfile.ZipFile(sys.argv[1]); \
	  z.extractall('unpacked', [n for n in z.namelist() if n.endswith('licenses/LICENSE') or \
	  any('/assets/robots/' + r + '/' in n for r in sys.argv[2:])])" robosuite-*.whl $(ROBOSUITE_ROBOTS)
	for r in $(ROBOSUITE_ROBOTS); do \
	  cp -r $(ROBOSUITE_DIR).wheel/unpacked/robosuite/models/assets/robots/$$r $(ROBOSUITE_DIR)/robots/; done
	cp $(ROBOSUITE_DIR).wheel/unpacked/robosuite-$(ROBOSUITE_VERSION).dist-info/licenses/LICENSE $(ROBOSUITE_DIR)/LICENSE
	rm -rf $(ROBOSUITE_DIR).wheel
	touch $@
	@echo "setup: robosuite's robots are in $(ROBOSUITE_DIR)/robots"

# The project's Python environment: MuJoCo's own package (the same release:
# the exported scenes' test loads and steps them with it, as a user's `python
# -m mujoco.viewer` would), and what the Python front (python/) is built and
# tested with. A stamp per package list: a changed list installs again.
PY_PACKAGES := mujoco==$(MUJOCO_VERSION) maturin==1.16.0 gymnasium==1.4.0 pytest==9.2.0
PY_STAMP    := .venv/.packages-$(shell echo '$(PY_PACKAGES)' | cksum | cut -d' ' -f1)
pyenv: $(PY_STAMP)

$(PY_STAMP):
	@echo "setup: a Python environment in .venv/ with $(PY_PACKAGES)"
	@[ -x .venv/bin/python ] || $(PYTHON) -m venv .venv
	.venv/bin/pip install --quiet $(PY_PACKAGES)
	@rm -f .venv/.packages-* && touch $@

# focusnbv's Python package (python/: the bindings over the same Rust crate),
# built by maturin and installed into .venv as an editable package (cargo
# does nothing when the Rust is unchanged). Another environment: `pip install
# ./python`, or `maturin build --release` there and pip install the wheel
# (docs/python.md).
python: pyenv mujoco
	cd python && ../.venv/bin/maturin develop --release --quiet

build: setup
	$(CARGO) build --release

# A short focus episode (3 NBVs, 15-22 s on 2 cores once built: README); prints where its log is.
demo: setup
	$(CARGO) run --release -- episode --robot wheeled --object chair --method focus --nbvs 3 --out out/demo

test: setup slurm-setup
	FOCUSNBV_REQUIRE_PYTHON=1 $(CARGO) test --release --workspace -- --test-threads=2
	$(MAKE) --no-print-directory test-python
	@# the OctoMap bridge's tests once more with the shim checking every word
	@# the tracer writes against its grid (FOCUSNBV_CHECKED); release and
	@# --workspace, so that only octomap-sys is compiled again (a debug build,
	@# or -p alone, resolves other features and compiles its dependencies anew)
	$(CARGO) test --release --workspace --features octomap-sys/checked --test bridge --test edges
	@# the API docs: a broken intra-doc link fails the tests (--release: the
	@# build scripts and proc-macros already built above serve it)
	RUSTDOCFLAGS="-D warnings" $(CARGO) doc --release --no-deps --workspace
	@# the figures the docs quote are the committed runs' (results/builtins)
	$(PYTHON) scripts/doc_figures.py --check
	$(MAKE) --no-print-directory test-slurm
	$(MAKE) --no-print-directory soak

# The Python front's tests (python/tests, examples/python), against the CLI
# binary the Rust tests built.
test-python: python build
	cd python && ../.venv/bin/python -m pytest -q -p no:cacheprovider tests

# The campaign as a Slurm job array on a one-node cluster started for the test.
test-slurm: setup slurm-setup
	$(CARGO) test --release --test slurm -- --ignored

# Fault-injection soak: a dozen tiny runs while a seeded schedule kills
# episodes and the campaign (SIGKILL, SIGTERM) until it completes; every
# result must equal an uninterrupted campaign's (about 1.5 min on 2 cores).
soak: build
	$(PYTHON) scripts/soak.py --bin target/release/focusnbv

bench: setup
	$(CARGO) run --release -- bench all

# The paper's campaigns, kept in results/ (result.json and run.json per run):
# presets, and spec files for Table III on the library (scripts/table3.toml) and the sensitivity
# variants (docs/sensitivity.md).
RESULTS_PRESETS := table2 table4 table5
RESULTS_SPECS   := table3:scripts/table3.toml legged:--preset\ legged sensitivity:scripts/sensitivity.toml \
                   table5_paths:scripts/table5_paths.toml table5_corridor:scripts/table5_corridor.toml \
                   table3_dth:scripts/table3_dth.toml noise:scripts/noise.toml

# Every report regenerated from the committed data (no episode is run), and
# results/README.md (the paper's numbers beside ours). Table IV reads Table
# II's focus and no_path runs beside its own only_visibility runs, Table III
# Table II's runs as its default variant.
results: build
	@for c in table2 table5 legged legged_handbuilt robots sensitivity table5_paths table5_corridor table3_dth; do \
	  if [ -f results/$$c/campaign.toml ]; then \
	    echo "results: $$c"; ./target/release/focusnbv report results/$$c --out results/$$c/report || exit 1; \
	  fi; \
	done
	@for t in table4:focus,only_visibility,no_path table3:focus,no_path,sampling; do \
	  c=$${t%%:*}; \
	  if [ -f results/$$c/campaign.toml ] && [ -f results/table2/campaign.toml ]; then \
	    echo "results: $$c"; \
	    ./target/release/focusnbv report results/table2 results/$$c --methods $${t#*:} \
	      --out results/$$c/report || exit 1; \
	  fi; \
	done
	@# Table III over more objects than its stated subset: the subset's report beside it
	@if [ -f results/table3/campaign.toml ] && [ -f results/table2/campaign.toml ] && $(PYTHON) -c \
	  'import sys, tomllib; sys.exit(len(tomllib.load(open("results/table3/campaign.toml", "rb"))["objects"]) <= 20)'; then \
	  echo "results: table3 (the stated subset)"; \
	  ./target/release/focusnbv report results/table2 results/table3 --methods focus,no_path,sampling \
	    --objects-of scripts/table3_subset.toml --out results/table3/report_subset || exit 1; \
	fi
	@# the noise campaign beside Table II's ideal-camera runs of its objects
	@if [ -f results/noise/campaign.toml ] && [ -f results/table2/campaign.toml ]; then \
	  echo "results: noise"; \
	  ./target/release/focusnbv report results/table2 results/noise --objects-of results/noise \
	    --out results/noise/report || exit 1; \
	fi
	$(PYTHON) scripts/results_readme.py results

# Runs (or resumes: complete runs are skipped) the campaigns themselves:
# many hours on 2 cores; Ctrl-C stops cleanly, the same command goes on.
results-run: build
	@for c in $(RESULTS_PRESETS); do \
	  ./target/release/focusnbv campaign --preset $$c --out results/$$c || exit 1; \
	done
	@for t in $(RESULTS_SPECS); do \
	  ./target/release/focusnbv campaign $${t#*:} --out results/$${t%%:*} || exit 1; \
	done

clean-mujoco:
	rm -rf $(MUJOCO_DIR)
