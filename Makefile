# icgrid: build, test, install, bench.  `make help` lists the targets.
PREFIX   ?= /usr/local
BUILD    ?= build
CC       ?= cc
OPT      ?= -O2 -g
SAN      ?=
CFLAGS_BASE = -std=c11 -D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE -Wall -Wextra -Werror \
              -Wshadow -Wstrict-prototypes -Wmissing-prototypes -pthread
PKGS     = cglm libpng
# stb (libstb-dev) is compiled from its headers in src/image/stb.c, so only
# its include path is taken, not Debian's prebuilt -lstb.
HEADER_PKGS = stb
DEP_CFLAGS := $(shell pkg-config --cflags $(PKGS) $(HEADER_PKGS) 2>/dev/null) -I/usr/include/OpenEXR -I/usr/include/Imath
# assimp and FLANN are opened when first needed, not linked (src/base/dynlib.h),
# by the sonames of the libraries installed here (the unversioned name, which
# their -dev packages install, if none is found)
soname = $(or $(shell objdump -p "$$($(CC) -print-file-name=lib$(1).so)" 2>/dev/null | awk '/SONAME/ {print $$2}'),lib$(1).so)
DEP_CFLAGS += -DICG_ASSIMP_SONAME='"$(call soname,assimp)"' -DICG_FLANN_SONAME='"$(call soname,flann)"'
DEP_LIBS   := $(shell pkg-config --libs $(PKGS) 2>/dev/null) -lembree3 -lOpenEXRCore-3_1 -lImath-3_1 -lz -lm -ldl
CFLAGS   = $(CFLAGS_BASE) $(OPT) $(SAN) $(DEP_CFLAGS) -Isrc -MMD -MP
LDFLAGS  = $(SAN) -pthread
VERSION  = 0.1.0

MODULES  = base cal gen pattern radfile scene image icache render eval merge
LIB_SRC  = $(foreach m,$(MODULES),$(wildcard src/$(m)/*.c))
CLI_SRC  = $(wildcard src/cli/*.c)
LIB_OBJ  = $(LIB_SRC:%.c=$(BUILD)/%.o)
CLI_OBJ  = $(CLI_SRC:%.c=$(BUILD)/%.o)
LIB      = $(BUILD)/libicgrid.a
BIN      = bin/icgrid
TEST_SRC = $(wildcard tests/unit/test_*.c)
TEST_BIN = $(TEST_SRC:tests/unit/%.c=$(BUILD)/tests/%)
TOOL_SRC = $(wildcard tests/tools/*.c)
TOOL_BIN = $(TOOL_SRC:tests/tools/%.c=$(BUILD)/tools/%)
SCENEGEN_SRC = $(wildcard scenes/gen/*.c)
SCENEGEN = $(BUILD)/scenegen
BENCH_SRC = $(wildcard bench/*.c)
BENCH_BIN = $(BENCH_SRC:bench/%.c=$(BUILD)/bench/%)

.PHONY: all deps test unit integration asan tsan bench install clean help demo cornell scenes radiance-suite \
        stress fuzz fuzz-build fuzz-regress

all: deps $(BIN)

help:
	@echo "make            build bin/icgrid"
	@echo "make test       unit and integration tests"
	@echo "make asan       build with AddressSanitizer+UBSan and run the tests"
	@echo "make tsan       the concurrent cache test under ThreadSanitizer"
	@echo "make fuzz       build the libFuzzer harnesses (clang) and run each for FUZZ_SECONDS (60) on its corpus"
	@echo "make fuzz-regress  replay fuzz/regressions/ and fuzz/corpus/ through the harnesses (part of make test)"
	@echo "make bench      benchmarks (prints figures)"
	@echo "make stress     1000 frames through the pipeline while pass-2 jobs are killed at random"
	@echo "make cornell    render scenes/cornell to out/cornell.exr and out/cornell.png"
	@echo "make demo       two-pass pipeline on the corridor walk-through (240 frames) into out/demo/"
	@echo "make radiance-suite  Radiance's own render tests, icgrid against rpict, into out/radiance-suite.md"
	@echo "make scenes     generate the procedural scenes' geometry (scenes/*/generated/)"
	@echo "make install    install to PREFIX (default /usr/local)"
	@echo "make clean      remove build products"

deps:
	@scripts/deps.sh

$(BIN): $(CLI_OBJ) $(LIB)
	@mkdir -p $(dir $@)
	$(CC) $(LDFLAGS) -o $@ $(CLI_OBJ) $(LIB) $(DEP_LIBS)

$(LIB): $(LIB_OBJ)
	@mkdir -p $(dir $@)
	rm -f $@ && ar rcs $@ $^

$(BUILD)/%.o: %.c
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) -c -o $@ $<

$(BUILD)/tests/%: tests/unit/%.c $(LIB)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) -o $@ $< $(LIB) $(DEP_LIBS) -lcmocka $(LDFLAGS)

$(BUILD)/tools/%: tests/tools/%.c $(LIB)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) -o $@ $< $(LIB) $(DEP_LIBS) $(LDFLAGS)

$(BUILD)/bench/%: bench/%.c $(LIB)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) -o $@ $< $(LIB) $(DEP_LIBS) $(LDFLAGS)

# The procedural scenes' geometry (scenes/*/generated/, not in git) comes from
# scenes/gen; scenes/gen/generate.sh rebuilds only what is missing or stale.
$(SCENEGEN): $(SCENEGEN_SRC)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_BASE) $(OPT) $(SAN) -Iscenes/gen -o $@ $(SCENEGEN_SRC) -lm $(LDFLAGS)

scenes: $(SCENEGEN)
	@scenes/gen/generate.sh $(abspath $(SCENEGEN))

unit: deps $(TEST_BIN)
	@tests/run-unit.sh $(TEST_BIN)

integration: deps scenes $(BIN) $(TOOL_BIN)
	@ICGRID=$(abspath $(BIN)) TOOLS=$(abspath $(BUILD)/tools) SANITIZED=$(if $(SAN),1,0) tests/run-integration.sh

test: unit integration fuzz-regress

# Sanitizer build in its own tree so it never mixes with the normal objects.
asan: deps
	$(MAKE) --no-print-directory BUILD=build-asan BIN=build-asan/icgrid \
	    OPT="-O1 -g -fno-omit-frame-pointer" \
	    SAN="-fsanitize=address,undefined -fno-sanitize-recover=all" test

# The concurrent cache test under ThreadSanitizer (its own tree again).
tsan: deps
	$(MAKE) --no-print-directory BUILD=build-tsan OPT="-O1 -g" SAN="-fsanitize=thread" \
	    build-tsan/tests/test_icache_threads build-tsan/tests/test_merge
	TSAN_OPTIONS=halt_on_error=1 build-tsan/tests/test_icache_threads
	TSAN_OPTIONS=halt_on_error=1 build-tsan/tests/test_merge

# libFuzzer harnesses (fuzz/, docs/RELIABILITY.md): the library again with
# clang, coverage and ASan+UBSan in build-fuzz/, each harness linked with
# libFuzzer. `make fuzz` runs each for FUZZ_SECONDS on its corpus (new
# inputs and crashes go to build-fuzz/out/NAME/, never to fuzz/corpus/);
# `make -j2 fuzz` runs two at once. FUZZERS=scene make fuzz runs one.
FUZZ_BUILD   = build-fuzz
FUZZ_OPT     = -O1 -g -fno-omit-frame-pointer
FUZZ_SAN     = -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
FUZZERS     ?= scene view cache exr rgbe
FUZZ_SECONDS ?= 60
FUZZ_BIN     = $(FUZZERS:%=$(FUZZ_BUILD)/fuzz/fuzz_%)

fuzz-build: deps
	@command -v clang >/dev/null 2>&1 || { echo "make fuzz: clang is not installed (scripts/deps.sh --test installs it)" >&2; exit 2; }
	@$(MAKE) --no-print-directory BUILD=$(FUZZ_BUILD) CC=clang OPT="$(FUZZ_OPT)" SAN="$(FUZZ_SAN)" $(FUZZ_BIN)

fuzz: $(FUZZERS:%=fuzz-run-%)

fuzz-run-%: fuzz-build
	@FUZZ_SECONDS=$(FUZZ_SECONDS) fuzz/run.sh run $(FUZZ_BUILD) $*

fuzz-regress: fuzz-build
	@fuzz/run.sh regress $(FUZZ_BUILD) $(FUZZERS)

# a harness: the library's objects are built with the fuzzer's coverage
# (FUZZ_SAN), the harness links libFuzzer's main; fuzz_scene aborts if a
# program would ever run (icg_command_capture wrapped)
$(BUILD)/fuzz/fuzz_scene: FUZZ_LINK = -Wl,--wrap=icg_command_capture
$(BUILD)/fuzz/fuzz_%: fuzz/fuzz_%.c $(LIB)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) -fsanitize=fuzzer -o $@ $< $(LIB) $(DEP_LIBS) $(LDFLAGS) $(FUZZ_LINK)

bench: deps $(BIN) $(BENCH_BIN) $(TOOL_BIN)
	@ICGRID=$(abspath $(BIN)) BUILD=$(BUILD) bench/run.sh

# A 1000-frame two-pass walk through the local backend while pass-2 jobs are
# killed at random; every frame must come out (docs/RELIABILITY.md).
stress: deps $(BIN)
	@ICGRID=$(abspath $(BIN)) tests/stress/kill_pass2.sh 1000 25

cornell: all
	@mkdir -p out
	$(BIN) render -vf scenes/cornell/default.vf -x 512 -y 512 -ab 2 -aa 0.2 -ad 1024 -as 256 \
	    --spp 4 --stats out/cornell.json \
	    -o out/cornell.exr --png out/cornell.png scenes/cornell/cornell.rad
	@echo "wrote out/cornell.exr and out/cornell.png"

# The two-pass pipeline (docs/PIPELINE.md) on the corridor walk-through: 240
# frames at 160x120, -ab 2, 8 keyframes, on this machine's job slots.
demo: all scenes
	@ICGRID=$(abspath $(BIN)) scripts/grid/pipeline --mode twopass --keyframes 8 --out out/demo \
	    -x 160 -y 120 -ab 2 -aa 0.2 -ad 512 -as 128 \
	    scenes/corridor/walk.vf scenes/corridor/corridor.rad
	@echo "demo: frames out/demo/frames/ (previews out/demo/png/), video out/demo/walk.mp4, report out/demo/report.md"

# Radiance's own render tests (../shared/radiance-tests), every rif and view
# through icgrid and rpict: a table (docs/RADIANCE.md)
radiance-suite: deps $(BIN) $(BUILD)/tools/imgcmp
	@ICGRID=$(abspath $(BIN)) TOOLS=$(abspath $(BUILD)/tools) scripts/radiance-suite.sh --out out/radiance-suite.md

install: all
	install -d $(DESTDIR)$(PREFIX)/bin
	install -m 755 $(BIN) $(DESTDIR)$(PREFIX)/bin/icgrid

clean:
	rm -rf build build-asan build-tsan build-fuzz bin

-include $(LIB_OBJ:.o=.d) $(CLI_OBJ:.o=.d) $(wildcard $(BUILD)/fuzz/*.d)
