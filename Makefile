# Front door for eaae. Every target installs missing Debian packages first, so any of them works
# first on a fresh Debian 12 machine.
BUILD_DIR ?= build
SAN_DIR ?= build-asan
FUZZ_SECONDS ?= 60
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=
PREFIX ?= /usr/local

.PHONY: deps configure build install package test test-release test-sanitizers demo bench perf-report reproduce battery-study beyond-paper soak mismatch-soak wind-study fuzz format check-format clean

deps:
	@bash scripts/install-deps.sh

configure: deps
	@cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS) > /dev/null

build: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS)

# Headers, libraries, CLI, Python module, docs, CMake package and eaae.pc into PREFIX.
install: build
	@cmake --install $(BUILD_DIR) --prefix $(PREFIX)

# The same files as a Debian package: $(BUILD_DIR)/eaae_<version>_amd64.deb.
package: build
	@cd $(BUILD_DIR) && cpack -G DEB

test-release: build
	@cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

# One clang build for the sanitizers and the fuzzers (ASan, UBSan, libFuzzer's coverage): the
# unit tests and the fuzz targets link the same library, built once. At -O1 with line tables
# only: half the compile time of -O2 -g, and the sanitizers' reports still name file and line.
SAN_CONFIGURE = cmake -S . -B $(SAN_DIR) -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DEAAE_FUZZ=ON -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" -DEAAE_BUILD_BENCHMARKS=OFF \
  -DEAAE_BUILD_PYTHON=OFF > /dev/null

# The unit tests alone in that build.
test-sanitizers: deps
	@$(SAN_CONFIGURE)
	@cmake --build $(SAN_DIR) -j $(JOBS) --target eaae_unit_tests
	@cd $(SAN_DIR) && ctest --output-on-failure -j $(JOBS) -L unit

test: test-release test-sanitizers

demo: build
	@bash scripts/demo.sh $(BUILD_DIR)/bin/eaae

# The paper's evaluation (30 missions) and the table beyond it (75 missions, scripts/beyond_paper.sh),
# then docs/results.md, the tables' raw data in docs/data/ and the report's figures in docs/figures/.
# With the binary of dde7f23 on the 2-core machine, shared, JOBS=2: about 10 + 30 minutes.
reproduce: build
	@bash scripts/reproduce.sh $(BUILD_DIR)/bin/eaae

# Beyond the paper: tour and eaae-tour beside eaae in five worlds, RUNS seeds (75 missions at 5);
# docs/results_beyond*, docs/data/beyond_paper/.
beyond-paper: build
	@bash scripts/beyond_paper.sh $(BUILD_DIR)/bin/eaae

# The battery study: the hall with the battery on, four policies, RUNS seeds; docs/battery*.
battery-study: build
	@bash scripts/battery_study.sh $(BUILD_DIR)/bin/eaae

# The mismatch soak (docs/mismatch_soak.md): RUNS (30) battery missions on the hall, each in a
# random plant, with estimation on and off; the table goes to docs/mismatch_soak_tables.md.
mismatch-soak: build
	@bash scripts/mismatch_soak.sh $(BUILD_DIR)/bin/eaae

# The wind study (docs/wind.md): forest, a warehouse with a windy doorway and the hall with
# sorties, wind 0-6 m/s, payload 0 and +25 %, four policy arms, 3 seeds (WORLDS, WINDS, ...).
wind-study: build
	@bash scripts/wind_study.sh $(BUILD_DIR)/bin/eaae

# The full soak (90 missions, faults on); its figures go to out/soak/soak.md.
soak: build
	@bash scripts/soak.sh $(BUILD_DIR)/bin/eaae

# libFuzzer on every parser, FUZZ_SECONDS each, in the sanitizer build (after `make test` only the
# fuzz targets' own mains are left to build).
fuzz: deps
	@$(SAN_CONFIGURE)
	@cmake --build $(SAN_DIR) -j $(JOBS) --target fuzz_targets
	@bash scripts/fuzz.sh $(SAN_DIR) $(FUZZ_SECONDS) $(JOBS)

bench: build
	@$(BUILD_DIR)/bin/eaae_bench --benchmark_min_time=0.2

# docs/performance.md's tables from fresh runs (RUNS: "world:max_time_s ..."), one at a time.
perf-report: build
	@bash scripts/perf_report.sh $(BUILD_DIR)/bin/eaae $(BUILD_DIR)/bin/eaae_bench

format: deps
	@clang-format -i $$(git ls-files --cached --others --exclude-standard '*.cpp' '*.hpp')

check-format: deps
	@bash scripts/check-format.sh

clean:
	@rm -rf $(BUILD_DIR) $(SAN_DIR)
