# Thin wrapper around cmake: `make run` runs the main job, `make test` runs the tests.
BUILD ?= build
JOBS ?= $(shell nproc)
# ccache when it is on PATH (CCACHE_DISABLE=1 turns it off): rebuilds of an unchanged source
# cost nothing; on a machine without it the compilers run directly.
LAUNCHER := $(if $(shell command -v ccache 2>/dev/null),-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)

.PHONY: run test build configure deps bench clean stability-model san-configure test-asan fuzz tsan-configure test-tsan

# The main job: the closed loop of the paper's Fig. 2 on its five objects against the
# conventional pipeline (Table 4, Fig. 18). The first run builds the experience database
# into $(BUILD)/pipeline/ (under a minute; later runs reuse it) and recomputes every trial
# (--fresh: the results never mix settings); the report is $(BUILD)/pipeline/REPORT.md.
run: build
	$(BUILD)/bin/tactigrasp run problems/paper/pipeline.yaml --out $(BUILD)/pipeline --fresh

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

build: configure
	cmake --build $(BUILD) -j $(JOBS)

configure: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(LAUNCHER)

deps:
	bash cmake/install-deps.sh

# The sanitizer builds, each in its own dir: clang at -O1 (the usual level for sanitizer
# builds), without the Python package (an instrumented extension module needs the runtime
# preloaded into python3) and the benchmarks.
SAN_CMAKE = -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O1 -DNDEBUG" \
    -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DTG_BUILD_BENCH=OFF -DTG_BUILD_PYTHON=OFF $(LAUNCHER)

# AddressSanitizer + UndefinedBehaviorSanitizer (any report aborts) and libFuzzer's coverage
# instrumentation: one build serves both targets below.
SAN_BUILD ?= build-asan
san-configure: deps
	cmake -S . -B $(SAN_BUILD) $(SAN_CMAKE) -DTG_BUILD_FUZZ=ON

# The whole test suite in the sanitizer build, except the `install` test (it builds an
# example against the installed package with the normal compiler flags).
test-asan: san-configure
	cmake --build $(SAN_BUILD) -j $(JOBS)
	cd $(SAN_BUILD) && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
	    ctest --output-on-failure -j $(JOBS) -LE install

# ThreadSanitizer on the tests of the threaded paths: dataset generate, experience build,
# the closed-loop run, lift-batch, the experiments and the planners at 2 threads. OpenMP is
# clang's libomp, whose synchronisation TSan learns through the Archer tool (OMPT).
TSAN_BUILD ?= build-tsan
TSAN_TESTS = ^(Dataset|ExperienceBuild|AdjustExperiment|ClosedLoop|PatchesExperiment|LiftVsQuality|PlannerBenchmark|LiftBatch|Planner|PlannerRegistry|Explore)\.
tsan-configure: deps
	cmake -S . -B $(TSAN_BUILD) $(SAN_CMAKE) -DTG_SANITIZE=thread
test-tsan: tsan-configure
	cmake --build $(TSAN_BUILD) -j $(JOBS) --target test_experiments test_planning
	cd $(TSAN_BUILD) && OMP_TOOL_LIBRARIES=$$(clang -print-resource-dir)/../../libarcher.so \
	    TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1" ctest --output-on-failure -j $(JOBS) -R '$(TSAN_TESTS)'

# The libFuzzer targets (fuzz/), each run for FUZZ_SECONDS from its committed seeds
# (fuzz/corpus/<target>/); new inputs go to $(SAN_BUILD)/corpus/<target>/, failing
# inputs and logs to $(SAN_BUILD)/findings/.
FUZZ_SECONDS ?= 60
fuzz: san-configure
	cmake --build $(SAN_BUILD) -j $(JOBS) --target fuzz_all
	bash fuzz/run.sh $(SAN_BUILD) $(FUZZ_SECONDS)

# Rebuilds the shipped classifier in models/stability: the dataset (about 21 min on 2
# cores; an interrupted run resumes), training (about 8 min) and its evaluation chart.
STABILITY_DATA ?= $(BUILD)/data/stability.sqlite
stability-model: build
	$(BUILD)/bin/tactigrasp dataset generate --spec problems/stability/dataset.yaml --out $(STABILITY_DATA)
	$(BUILD)/bin/tactigrasp stability train --data $(STABILITY_DATA) --out models/stability \
	    --feature bag_of_words_hand --grid-samples 4000 --train-samples 4000 > /dev/null
	$(BUILD)/bin/tactigrasp stability eval --model models/stability --data $(STABILITY_DATA) \
	    --plot bench/figures/stability_by_family.png --json > models/stability/eval.json

clean:
	rm -rf $(BUILD)
