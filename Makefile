# Thin wrapper over CMake presets. `make run` runs the main job, `make test` the suite.
JOBS ?= $(shell nproc)
.PHONY: all build run test test-asan bench clean bootstrap
all: build
bootstrap:
	@scripts/bootstrap
build: bootstrap
	@cmake --preset release >/dev/null
	@cmake --build --preset release -j $(JOBS)
run: build
	@start=$$(date +%s); \
	build/bin/breccia run --literal --force && build/bin/breccia run --force && \
	build/bin/breccia table3 --literal results/paper-literal --calibrated results/paper && \
	build/bin/breccia plot results/paper-literal && build/bin/breccia plot results/paper; \
	echo "make run: $$(( $$(date +%s) - start )) s wall time"
test: build
	ctest --preset release -j $(JOBS)
test-asan: bootstrap
	@cmake --preset asan-ubsan >/dev/null
	@cmake --build --preset asan-ubsan -j $(JOBS)
	ctest --preset asan-ubsan -j $(JOBS)
bench: build
	@for b in build/bin/bench_*; do echo "== $$b"; $$b --benchmark_min_time=0.2; done
clean:
	rm -rf build build-debug build-asan build-clang
