# Thin wrapper around cmake: `make run` runs the main job, `make test` runs the tests.
BUILD ?= build
JOBS ?= $(shell nproc)

.PHONY: run test build configure deps bench clean

run: build
	$(BUILD)/bin/tactigrasp demo

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

build: configure
	cmake --build $(BUILD) -j $(JOBS)

configure: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release

deps:
	bash cmake/install-deps.sh

clean:
	rm -rf $(BUILD)
