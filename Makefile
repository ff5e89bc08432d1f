# wrsim top-level Makefile: a thin wrapper over CMake/CTest.
#   make run    install missing Debian packages, build, run the main job (the paper's study)
#   make test   install missing Debian packages, build, run every test (CTest + cmocka)
#   make test-sanitize   the same tests under AddressSanitizer + UndefinedBehaviorSanitizer
#   make bench  build and run the benchmarks
#   make figures  regenerate the documentation's figures (docs/figures: engineering, docs/noise:
#               noise) with their data and gnuplot scripts (minutes)
#   make fuzz   build the libFuzzer targets (clang, ASan+UBSan) and run each FUZZ_SECONDS
#               (default 60); make fuzz-short runs each 5 s (CI). See fuzz/README.md.
#   make install PREFIX=/usr/local   build with that prefix and install (cmake --install)
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
BUILD ?= build
RESULTS ?= results
PREFIX ?= /usr/local

.PHONY: all deps build run test test-sanitize bench clean install fuzz fuzz-short fuzz-build figures

all: build

deps:
	@bash scripts/install-deps.sh

build: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release >/dev/null
	@cmake --build $(BUILD) -j $(JOBS)

run: build
	./$(BUILD)/wrsim reproduce --out $(RESULTS)

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

test-sanitize: deps
	@cmake -S . -B $(BUILD)-san -DCMAKE_BUILD_TYPE=Debug -DWRSIM_SANITIZE=ON >/dev/null
	@cmake --build $(BUILD)-san -j $(JOBS)
	cd $(BUILD)-san && ASAN_OPTIONS=detect_leaks=1:exitcode=86 UBSAN_OPTIONS=print_stacktrace=1:exitcode=87 ctest --output-on-failure -j $(JOBS)

figures: build
	bash scripts/engineering_figures.sh docs/figures $(BUILD)/wrsim
	python3 scripts/noise_figures.py --wrsim $(BUILD)/wrsim --out docs/noise

bench: build
	@cmake --build $(BUILD) -j $(JOBS) >/dev/null
	@for b in $(BUILD)/bench/bench_*; do echo "== $$b"; "$$b" || exit 1; done

FUZZ_SECONDS ?= 60
fuzz-build: deps
	@bash scripts/install-fuzz-deps.sh
	@cmake -S fuzz -B $(BUILD)-fuzz -DCMAKE_C_COMPILER=clang -DCMAKE_BUILD_TYPE=Debug >/dev/null
	@cmake --build $(BUILD)-fuzz -j $(JOBS)

fuzz: fuzz-build
	FUZZ_SECONDS=$(FUZZ_SECONDS) bash fuzz/run.sh $(BUILD)-fuzz

fuzz-short:
	@$(MAKE) --no-print-directory fuzz FUZZ_SECONDS=5

# The prefix is compiled in (the installed data directory), hence the reconfigure.
install: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DCMAKE_INSTALL_PREFIX=$(PREFIX) >/dev/null
	@cmake --build $(BUILD) -j $(JOBS)
	cmake --install $(BUILD)

clean:
	rm -rf $(BUILD) $(BUILD)-san $(BUILD)-fuzz
