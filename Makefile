# Thin wrapper around cmake: `make run` runs the main job, `make test` runs the tests.
BUILD ?= build
JOBS ?= $(shell nproc)

.PHONY: run test build configure deps bench clean stability-model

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
