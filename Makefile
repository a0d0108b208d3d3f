# comand: a thin wrapper around CMake and ctest (style.md §13, architecture.md §2).
#   make run    install what is missing, build, run configs/default.yaml
#   make test   install what is missing, build, format check, all tests
JOBS ?= 2
BUILD ?= build
CONFIG ?= configs/default.yaml
CMAKE_FLAGS ?=
PYTHON := /usr/bin/python3

export CCACHE_SLOPPINESS := pch_defines,time_macros,include_file_mtime,include_file_ctime
export CCACHE_DIR ?= $(HOME)/.cache/ccache
# Paths under the checkout are hashed relative to it, so a second checkout
# (a CI clone, a worktree) reuses the compiles of the first.
export CCACHE_BASEDIR ?= $(CURDIR)

SOURCES = $(shell git ls-files '*.cc' '*.h' 2>/dev/null)

.PHONY: all build deps vectors run test bench format format-check tidy clean test-asan fuzz

all: build

deps:
	@bash scripts/install-deps.sh

$(BUILD)/CMakeCache.txt:
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)

build: $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j$(JOBS)

vectors: build
	@bash scripts/fetch-word-vectors.sh $(BUILD)/tools/comand_convert_word_vectors

run: deps build vectors
	$(BUILD)/comand run $(CONFIG)

# Passive OpenMP waiting: ctest runs JOBS tests at once, each with its own
# thread team, and spinning teams on an oversubscribed machine starve each
# other (a 6 ms training step was seen taking 0.5 s).
test: deps build vectors format-check
	cd $(BUILD) && OMP_WAIT_POLICY=PASSIVE ctest --output-on-failure -j$(JOBS) --timeout 900

bench: deps build
	@bash scripts/bench.sh $(BUILD)

format:
	clang-format -i $(SOURCES)

format-check:
	@clang-format --dry-run --Werror $(SOURCES) && echo "format-check: $(words $(SOURCES)) files clean"

# clang-tidy cannot read gcc's precompiled headers: it uses a configure-only
# tree without them (build-tidy/compile_commands.json).
tidy:
	cmake -S . -B build-tidy -DCMAKE_BUILD_TYPE=Release -DCMAKE_DISABLE_PRECOMPILE_HEADERS=ON $(CMAKE_FLAGS) > /dev/null
	clang-tidy -p build-tidy --quiet \
	  --checks='-*,bugprone-*,performance-*,-bugprone-easily-swappable-parameters,-bugprone-narrowing-conversions' \
	  $(filter-out cmake/%,$(filter %.cc,$(SOURCES)))

# ASan+UBSan (COMAND_SANITIZE): any report fails its test. The suppression
# files name third-party libraries only (tests/asan/*.supp).
SANITIZER_ENV = OMP_WAIT_POLICY=PASSIVE \
  ASAN_OPTIONS=detect_leaks=1:strict_string_checks=1 \
  LSAN_OPTIONS=suppressions=$(CURDIR)/tests/asan/lsan.supp:print_suppressions=0 \
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1:suppressions=$(CURDIR)/tests/asan/ubsan.supp

# Without libtorch the torch tests are not built (label torch); the pipeline
# tests below run the torch plugin (libcomand_torch.so) without a torch label,
# and the startup timing test cannot hold its 50 ms under ASan.
ASAN_EXCLUDE = ^(Command\.TorchInfo|KillResume\.EveryKillPoint|Manifold\.|Quiet\.|Clusters\.SmokeReport|SmokeGates\.|Startup\.)

test-asan:
	cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCOMAND_SANITIZE=ON -DCOMAND_WITH_TORCH=OFF -DCOMAND_BUILD_BENCH=OFF
	cmake --build build-asan -j$(JOBS)
	cd build-asan && $(SANITIZER_ENV) ctest --output-on-failure -j$(JOBS) -LE torch -E '$(ASAN_EXCLUDE)'

# libFuzzer targets of tests/fuzz (clang-14, COMAND_FUZZ): FUZZ_SECONDS per
# target; FUZZ_TARGETS="npy bvh" runs only those (scripts/fuzz.sh).
FUZZ_SECONDS ?= 60
FUZZ_TARGETS ?=
fuzz:
	cmake -S . -B build-fuzz -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCOMAND_FUZZ=ON -DCOMAND_WITH_TORCH=OFF -DCOMAND_BUILD_BENCH=OFF
	cmake --build build-fuzz -j$(JOBS) --target comand_fuzzers
	FUZZ_SECONDS=$(FUZZ_SECONDS) bash scripts/fuzz.sh build-fuzz $(FUZZ_TARGETS)

clean:
	rm -rf $(BUILD) build-asan build-fuzz build-tidy
