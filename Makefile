# rameno — the two commands of the README's quick start, and the rest.
#   make demo    install what is missing (Debian packages), build the CLI, solve the bundled sample trial
#   make test    the same set-up, then the whole test suite
#   make bench   the same set-up, then the Google Benchmark suite (Release build)
#   make bench-compare  rameno against Simbody's Assembler on the same chain and frames (docs/PERFORMANCE.md; BENCH_JSON=FILE)
#   make bench-python  the Python module's overhead over the C++ solve (Release build, docs/PYTHON.md)
#   make validate  rameno validate on the real trials of ../shared/data; the tables of docs/VALIDATION.md
#   make sanitize the same set-up, then the math, model, anatomy, mocap, sim, ik and io tests under ASan and UBSan (build-sanitize/)
#   make fuzz    the same set-up, then every reader's libFuzzer target for FUZZ_SECONDS each (clang, build-fuzz/)
#   make fuzz-coverage  line coverage of each reader by its fuzz corpus (build-fuzz-cov/)
#   make trials  regenerate the bundled synthetic trials data/trials/synthetic (docs/SIMULATOR.md)
BUILD   ?= build
JOBS    ?= 2
# Ninja when it is there, looked for when the recipe runs (bootstrap may just have installed it).
GEN      = $$(command -v ninja >/dev/null 2>&1 && echo "-G Ninja")

.PHONY: all bootstrap bootstrap-demo bootstrap-compare configure build demo test sanitize fuzz fuzz-coverage bench bench-compare bench-python validate trials clean

all: build

# The test and benchmark tools come with `make test`; `make demo` installs only what it needs.
bootstrap:
	@bash scripts/bootstrap.sh
bootstrap-demo:
	@bash scripts/bootstrap.sh demo
bootstrap-compare:
	@bash scripts/bootstrap.sh compare

# The first run configures (generator and build type then live in the cache); later runs configure
# again, which takes a second and finds what bootstrap installed since (GoogleTest after make demo).
CONFIGURE = if [ -f $(BUILD)/CMakeCache.txt ]; then cmake -S . -B $(BUILD) > /dev/null; \
            else cmake -S . -B $(BUILD) $(GEN) -DCMAKE_BUILD_TYPE=RelWithDebInfo; fi

configure: bootstrap
	@$(CONFIGURE)

build: configure
	cmake --build $(BUILD) -j$(JOBS)

# The demo needs only the command-line tool (and the viewer page it links); the test suite is
# built by `make test`.
demo: bootstrap-demo
	@$(CONFIGURE)
	cmake --build $(BUILD) -j$(JOBS) --target rameno_cli
	@bash scripts/demo.sh $(BUILD)

test: build
	ctest --test-dir $(BUILD) -j$(JOBS) --output-on-failure

# AddressSanitizer and UndefinedBehaviorSanitizer (-DRAMENO_SANITIZE=ON) on the library, the CLI and
# the test executables of SANITIZE_TESTS; any finding fails the run (halt_on_error). LeakSanitizer
# is on (detect_leaks=1); it needs ptrace, so where it cannot run (some containers) set
# SANITIZE_LEAKS=0. docs/RELIABILITY.md gives the measured time.
SANITIZE_TESTS ?= math model anatomy mocap sim ik io
SANITIZE_LEAKS ?= 1
SPACE := $(subst ,, )
sanitize: bootstrap
	@if [ ! -f $(BUILD)-sanitize/CMakeCache.txt ]; then cmake -S . -B $(BUILD)-sanitize $(GEN) \
	  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DRAMENO_SANITIZE=ON -DRAMENO_BUILD_BENCH=OFF > /dev/null; \
	  else cmake -S . -B $(BUILD)-sanitize > /dev/null; fi
	cmake --build $(BUILD)-sanitize -j$(JOBS) --target rameno_cli $(foreach t,$(SANITIZE_TESTS),rameno_$(t)_tests)
	ASAN_OPTIONS=halt_on_error=1:abort_on_error=0:detect_leaks=$(SANITIZE_LEAKS):strict_string_checks=1:detect_stack_use_after_return=1 \
	UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
	ctest --test-dir $(BUILD)-sanitize -j$(JOBS) --output-on-failure \
	  -L '^($(subst $(SPACE),|,$(strip $(SANITIZE_TESTS))))$$' --no-tests=error

# libFuzzer targets of every reader (tests/fuzz) built with clang, -fsanitize=fuzzer-no-link,address,
# undefined on the library; each runs FUZZ_SECONDS under nice with its seed corpus and dictionary,
# new inputs going to build-fuzz/fuzz-work/ (scripts/fuzz.sh). Fails when any target finds a crash,
# leak, timeout (10 s an input) or memory use over 2 GiB. FUZZ_TARGETS picks some of them.
FUZZ_SECONDS ?= 60
FUZZ_TARGETS ?=
fuzz: bootstrap
	@if [ ! -f $(BUILD)-fuzz/CMakeCache.txt ]; then cmake -S . -B $(BUILD)-fuzz $(GEN) \
	  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ -DRAMENO_FUZZ=ON \
	  -DRAMENO_BUILD_TESTS=OFF -DRAMENO_BUILD_APPS=OFF -DRAMENO_BUILD_BENCH=OFF > /dev/null; \
	  else cmake -S . -B $(BUILD)-fuzz > /dev/null; fi
	cmake --build $(BUILD)-fuzz -j$(JOBS) --target rameno_fuzzers
	ASAN_OPTIONS=detect_leaks=1:strict_string_checks=1 UBSAN_OPTIONS=print_stacktrace=1 \
	bash scripts/fuzz.sh $(BUILD)-fuzz $(FUZZ_SECONDS) $(FUZZ_TARGETS)

# Line coverage of each reader by its fuzz corpus (clang source-based coverage, build-fuzz-cov/),
# the figures of docs/RELIABILITY.md; the scratch corpora of build-fuzz/fuzz-work are included.
fuzz-coverage: bootstrap
	@if [ ! -f $(BUILD)-fuzz-cov/CMakeCache.txt ]; then cmake -S . -B $(BUILD)-fuzz-cov $(GEN) \
	  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ -DRAMENO_FUZZ=ON -DRAMENO_FUZZ_COVERAGE=ON \
	  -DRAMENO_BUILD_TESTS=OFF -DRAMENO_BUILD_APPS=OFF -DRAMENO_BUILD_BENCH=OFF > /dev/null; \
	  else cmake -S . -B $(BUILD)-fuzz-cov > /dev/null; fi
	cmake --build $(BUILD)-fuzz-cov -j$(JOBS) --target rameno_fuzzers
	bash scripts/fuzz_coverage.sh $(BUILD)-fuzz-cov $(BUILD)-fuzz/fuzz-work

bench: bootstrap
	cmake -S . -B $(BUILD)-bench $(GEN) -DCMAKE_BUILD_TYPE=Release -DRAMENO_BUILD_TESTS=OFF
	cmake --build $(BUILD)-bench -j$(JOBS) --target rameno_bench
	$(BUILD)-bench/bin/rameno_bench $(BENCH_ARGS)

# rameno's fixed-size chain solver and its DLS against Simbody's Assembler (Debian's libsimbody-dev,
# installed by bootstrap's compare group only), the same 9-DOF SC–AC–GH chain, markers and frames,
# warm and cold, the upper body's joint least squares and the full-body simulated trial's (the CMU BVH
# of ../shared/data on the humanoid, Plug-in Gait's 39 markers); BENCH_JSON=FILE writes the figures
# (docs/PERFORMANCE.md). Pin it to one core for steady figures: taskset -c 1 make bench-compare.
BENCH_JSON ?=
bench-compare: bootstrap-compare
	cmake -S . -B $(BUILD)-bench $(GEN) -DCMAKE_BUILD_TYPE=Release -DRAMENO_BUILD_TESTS=OFF -DRAMENO_BUILD_BENCH_COMPARE=ON
	cmake --build $(BUILD)-bench -j$(JOBS) --target rameno_bench_compare
	$(BUILD)-bench/bin/rameno_bench_compare $(if $(BENCH_JSON),--json $(BENCH_JSON)) $(BENCH_ARGS)

# The Python module against the C++ pipeline on the same job (bench/python_overhead.py), with
# Debian's python3 (the one whose packages provide numpy).
PYTHON ?= $$(test -x /usr/bin/python3 && echo /usr/bin/python3 || echo python3)
bench-python: bootstrap
	cmake -S . -B $(BUILD)-bench $(GEN) -DCMAKE_BUILD_TYPE=Release -DRAMENO_BUILD_TESTS=OFF
	cmake --build $(BUILD)-bench -j$(JOBS) --target rameno_bench rameno_python
	PYTHONPATH=$(BUILD)-bench/python $(PYTHON) bench/python_overhead.py --bench $(BUILD)-bench/bin/rameno_bench $(BENCH_ARGS)

# rameno validate on the real trials of ../shared/data; rewrites docs/VALIDATION.md's tables.
validate: bootstrap-demo
	@$(CONFIGURE)
	cmake --build $(BUILD) -j$(JOBS) --target rameno_cli
	@bash scripts/validate.sh $(BUILD)

# The thesis's four motions (§9.1) with the simulator's defaults; a test checks that ABD regenerates
# byte for byte, so rerun this (and commit the data) whenever the simulator changes.
TRIALS := ABD FLX EX IN
trials: bootstrap-demo
	@$(CONFIGURE)
	cmake --build $(BUILD) -j$(JOBS) --target rameno_cli
	@mkdir -p data/trials/synthetic
	@for m in $(TRIALS); do $(BUILD)/bin/rameno simulate $$m -o data/trials/synthetic/$$m.tsv || exit 1; done

clean:
	rm -rf $(BUILD) $(BUILD)-bench $(BUILD)-sanitize $(BUILD)-fuzz $(BUILD)-fuzz-cov
