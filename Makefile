# Thin wrapper around cmake: `make run` runs the main job, `make test` runs the tests.
BUILD ?= build
JOBS ?= $(shell nproc)

.PHONY: run test build configure deps bench clean stability-model san-configure test-asan fuzz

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
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release

deps:
	bash cmake/install-deps.sh

# The sanitizer build (its own dir): clang with AddressSanitizer + UndefinedBehaviorSanitizer
# (any report aborts) and libFuzzer's coverage instrumentation, at -O1, the usual level for
# sanitizer builds. One build serves both targets below. Left out of it: the Python package
# (an ASan extension module needs the runtime preloaded into python3) and the benchmarks.
SAN_BUILD ?= build-asan
san-configure: deps
	cmake -S . -B $(SAN_BUILD) -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O1 -DNDEBUG" \
	    -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DTG_BUILD_FUZZ=ON \
	    -DTG_BUILD_BENCH=OFF -DTG_BUILD_PYTHON=OFF

# The whole test suite in the sanitizer build, except the `install` test (it builds an
# example against the installed package with the normal compiler flags).
test-asan: san-configure
	cmake --build $(SAN_BUILD) -j $(JOBS)
	cd $(SAN_BUILD) && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
	    ctest --output-on-failure -j $(JOBS) -LE install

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
