# vdtest — build, test, bench, demo.
#   make            build/vdtest
#   make check      unit + physics validation + CLI tests, on every core (about 3 minutes)
#   make ci         the full matrix CI runs (.ci/run): format-check, check, then
#                   ci-matrix: repro (-O0/-O2), asan, clang, valgrind
#   make asan       the same under AddressSanitizer + UBSan (build/asan/)
#   make bench      real-time factor of the full model (see README)
#   make accuracy   every scenario's KPIs and traces at 5, 2.5, 2, 1, 0.5, 0.25 ms against
#                   a 0.05 ms reference (docs/performance.md, "Accuracy per step")
#   make demo       run the embedded default scenario
#   make install    bin/vdtest, the man page, plots, examples, docs under PREFIX
#   make doctest    every shell block of README.md and docs/*.md, as written
#                   (/usr/local; DESTDIR for a staged install); make uninstall
#   CC=clang make   any C17 compiler; OPT=-O0 for a debug build

CC      ?= cc
OPT     ?= -O3
BUILD   ?= build
SAN     ?=
CSTD     = -std=c17
WARN     = -Wall -Wextra -pedantic -Wmissing-prototypes -Wstrict-prototypes -Werror
# -ffp-contract=off: no fused multiply-add, so gcc and clang, -O0 and -O2
# give the same floating-point results (reproducible golden traces).
FPFLAGS  = -ffp-contract=off -fno-math-errno
CFLAGS  ?=
# Link-time optimisation with gcc (inlines the tire, road and powertrain
# calls into the step: ~5 % faster, the same traces byte for byte); clang's
# LTO needs a linker plugin Debian does not install by default.
LTO     ?= $(if $(shell $(CC) --version 2>/dev/null | grep -i clang),,-flto=auto)
ALLCFLAGS = $(CSTD) $(OPT) $(WARN) $(FPFLAGS) $(SAN) $(LTO) -g $(CFLAGS)
# libxml2 (Debian's libxml2-dev) reads OpenDRIVE roads and OpenSCENARIO
# parameter distributions: both are XML with schemas too large to parse by
# hand, and libxml2 gives the line of every element for FILE:LINE:COL errors.
XML_CFLAGS := $(shell pkg-config --cflags libxml-2.0 2>/dev/null || echo -I/usr/include/libxml2)
XML_LIBS   := $(shell pkg-config --libs libxml-2.0 2>/dev/null || echo -lxml2)
CPPFLAGS = -Iinclude -I$(BUILD)/gen -D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE $(XML_CFLAGS)
# dlopen and timer_create (the controller plug-ins, src/control/plugin.c)
# are in glibc's libc since 2.34 (Debian 12: 2.36): no -ldl, no -lrt.
LDLIBS   = -lyaml -lz -lm $(XML_LIBS)
GIT_HASH := $(shell git rev-parse --short=12 HEAD 2>/dev/null || echo unknown)$(shell git diff --quiet HEAD 2>/dev/null || echo -dirty)

SRC      := $(sort $(wildcard src/*.c src/*/*.c))
SRC      := $(filter-out src/main.c src/tools/%,$(SRC))
OBJ      := $(SRC:%.c=$(BUILD)/obj/%.o) $(BUILD)/obj/gen/embedded.o
TEST_SRC := tests/test_main.c $(sort $(wildcard tests/unit/*.c tests/validation/*.c))
TEST_OBJ := $(TEST_SRC:%.c=$(BUILD)/obj/%.o)
EMBED    := $(sort $(wildcard scenarios/*.yaml vehicles/*.yaml tires/*.tir roads/*.xodr))
DEMO     := scenarios/braking-100-0-abs.yaml

# bats --jobs runs tests through GNU parallel (not moreutils' parallel).
BATS_PARALLEL = $(shell parallel --version 2>/dev/null | grep -q 'GNU parallel' && echo 1)

.PHONY: all plugins example check check-all ci-matrix unit cli badinput regress golden repro fuzz fuzz-build asan valgrind clang bench demo plots clean deps docs format format-check ci install uninstall doctest FORCE

all: $(BUILD)/vdtest

$(BUILD)/vdtest: $(OBJ) $(BUILD)/obj/src/main.o
	$(CC) $(ALLCFLAGS) -o $@ $^ $(LDLIBS)

$(BUILD)/vdtest-tests: $(OBJ) $(TEST_OBJ)
	$(CC) $(ALLCFLAGS) -o $@ $^ $(LDLIBS)

$(BUILD)/obj/%.o: %.c $(wildcard include/vdtest/*.h src/*/*.h tests/*.h tests/*/*.h) Makefile
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS) $(ALLCFLAGS) -c -o $@ $<

# The built-in yaw-limiter is the example plug-in's source, included.
$(BUILD)/obj/src/control/builtin_yawlimit.o: examples/controllers/yaw-limiter/yawlimit.c

# version.c records the compiler flags and commit in every summary; the
# stamp changes (and version.o is rebuilt) whenever the commit or flags do.
$(BUILD)/gen/buildinfo.stamp: FORCE
	@mkdir -p $(dir $@)
	@echo '$(GIT_HASH) $(CC) $(ALLCFLAGS)' | cmp -s - $@ || echo '$(GIT_HASH) $(CC) $(ALLCFLAGS)' > $@

$(BUILD)/obj/src/version.o: src/version.c include/vdtest/version.h $(BUILD)/gen/buildinfo.stamp
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS) $(ALLCFLAGS) -DVD_BUILD_FLAGS='"$(ALLCFLAGS)"' \
	    -DVD_GIT_HASH='"$(GIT_HASH)"' -c -o $@ $<

FORCE:

$(BUILD)/embed: src/tools/embed.c
	@mkdir -p $(dir $@)
	$(CC) -std=c17 -O1 -o $@ $<

$(BUILD)/gen/embedded.c: $(BUILD)/embed $(EMBED) Makefile
	@mkdir -p $(dir $@)
	$(BUILD)/embed $@ $(DEMO) $(EMBED)

$(BUILD)/obj/gen/embedded.o: $(BUILD)/gen/embedded.c
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS) $(ALLCFLAGS) -c -o $@ $<

# The test plug-ins (tests/plugins/*.c): small controllers that misbehave
# (NaN, a crash, no entry symbol, another ABI, an overrun, a broken
# parameter declaration), built as a user builds a plug-in: only against
# include/vdtest/controller.h, position-independent, shared. Without the
# sanitizers of an asan build (a user's library has none either).
PLUGIN_SRC := $(sort $(wildcard tests/plugins/*.c))
PLUGINS    := $(PLUGIN_SRC:tests/plugins/%.c=$(BUILD)/plugins/lib%.so)
PLUGIN_CFLAGS = $(CSTD) -O2 $(WARN) $(FPFLAGS) -g -fPIC -shared -Iinclude

$(BUILD)/plugins/lib%.so: tests/plugins/%.c tests/plugins/common.h include/vdtest/controller.h Makefile
	@mkdir -p $(dir $@)
	$(CC) $(PLUGIN_CFLAGS) -o $@ $<

plugins: $(PLUGINS)

# The example plug-in, built by its own Makefile as a user builds it (cc and
# include/vdtest/controller.h; the tree's CC and CFLAGS pass down), then its
# scenario run by this build's vdtest: a plug-in that no longer builds or
# loads against the header fails make check. tests/cli/plugins.bats compares
# its traces with the built-in twin's.
EXAMPLE_DIR = examples/controllers/yaw-limiter
EXAMPLE_LIB = $(EXAMPLE_DIR)/libyawlimit.so
$(EXAMPLE_LIB): $(EXAMPLE_DIR)/yawlimit.c $(EXAMPLE_DIR)/Makefile include/vdtest/controller.h
	$(MAKE) -C $(EXAMPLE_DIR) libyawlimit.so

example: $(BUILD)/vdtest $(EXAMPLE_LIB)
	$(MAKE) -C $(EXAMPLE_DIR) run VDTEST=$(CURDIR)/$(BUILD)/vdtest

# Every test: unit + physics validation (C), the CLI (bats), the regression
# suite against golden/ and, in the main build, the docs' shell blocks
# (make doctest; the same commands in every build, so only once). The same
# suite at -O0 and -O2 (make repro: the goldens hold for any optimisation
# level) is part of make ci, with the sanitizers, clang and valgrind.
#
# make check uses every core by itself: it runs these targets JOBS at a
# time (default: the number of CPUs; a make -jN of one's own is kept), each
# one's output together when it ends (-Otarget), and bats runs the CLI
# tests JOBS at a time too (bats --jobs needs GNU parallel; without it they
# run one by one).
JOBS ?= $(shell nproc 2>/dev/null || echo 1)
check:
	@$(MAKE) --no-print-directory $(if $(findstring jobserver,$(MAKEFLAGS)),,-j$(JOBS)) -Otarget check-all

check-all: unit cli badinput regress example $(if $(filter build,$(BUILD)),doctest) layering funclen

unit: $(BUILD)/vdtest-tests $(PLUGINS) $(EXAMPLE_LIB)
	VDTEST_SRCDIR=$(CURDIR) VDTEST_PLUGINS=$(CURDIR)/$(BUILD)/plugins $(BUILD)/vdtest-tests $(T)

cli: $(BUILD)/vdtest $(PLUGINS) $(EXAMPLE_LIB)
	VDTEST=$(CURDIR)/$(BUILD)/vdtest VDTEST_PLUGINS=$(CURDIR)/$(BUILD)/plugins bats $(if $(BATS_PARALLEL),--jobs $(JOBS)) tests/cli

# The generated bad-input suite: every key of vehicles/, scenarios/ and
# scenarios/sweeps/ mutated (wrong type, non-physical, NaN/Inf, removed,
# duplicated, misspelt, unknown keys added) plus hostile whole files, each
# through the real CLI: exit 2 with FILE:LINE:COL and no output, or a run
# with finite outputs. VDTEST_WRAP='valgrind -q --error-exitcode=99' runs
# every invocation under a wrapper (see tests/badinput/badinput.c).
# The generator is a test tool, not code under test: built without the
# sanitizers of an asan build (the binary it drives has them).
$(BUILD)/badinput: tests/badinput/badinput.c src/util/util.c include/vdtest/util.h Makefile
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS) $(CSTD) -O2 $(WARN) -g -o $@ tests/badinput/badinput.c src/util/util.c -lyaml -lz -lm

badinput: $(BUILD)/vdtest $(BUILD)/badinput
	VDTEST=$(CURDIR)/$(BUILD)/vdtest $(BUILD)/badinput $(CURDIR)

# The regression suite: every scenario against its golden (vdtest check).
regress: $(BUILD)/vdtest
	$(BUILD)/vdtest check -q --junit $(BUILD)/check-junit.xml scenarios/*.yaml
	$(BUILD)/vdtest check -q --golden golden/mf --junit $(BUILD)/check-mf-junit.xml scenarios/mf/*.yaml

# The include graph against the layers (the table: tests/tools/layers.py;
# layers-test.sh tests the checker itself), and no function longer than 120
# lines (tests/tools/funclen.py; the exempt tables and parsers, each with
# its reason: tests/tools/funclen-allow.txt).
.PHONY: layering funclen
layering:
	sh tests/tools/layers-test.sh
	python3 tests/tools/layers.py

funclen:
	python3 tests/tools/funclen.py --allow tests/tools/funclen-allow.txt src tests

# The docs that run: every sh/bash/console block of README.md and docs/*.md
# as written (tests/tools/doctest.py; the conventions are in CONTRIBUTING.md),
# each page in a fresh copy of the tree under $(BUILD)/doctest, with this
# build installed into $(BUILD)/doctest/prefix first and on PATH.
DOCS = README.md $(sort $(wildcard docs/*.md))
doctest: $(BUILD)/vdtest
	rm -rf $(BUILD)/doctest
	$(MAKE) -s --no-print-directory install DESTDIR= PREFIX=$(CURDIR)/$(BUILD)/doctest/prefix
	python3 tests/tools/doctest.py --build $(BUILD) --prefix $(BUILD)/doctest/prefix \
	    --work $(BUILD)/doctest $(DOCS)

# Regenerate golden/ -- the only thing that writes there.
golden: $(BUILD)/vdtest
	$(BUILD)/vdtest golden scenarios/*.yaml
	$(BUILD)/vdtest golden --golden golden/mf scenarios/mf/*.yaml

repro:
	$(MAKE) BUILD=build/O0 OPT=-O0 LTO= build/O0/vdtest
	build/O0/vdtest check -q scenarios/*.yaml
	build/O0/vdtest check -q --golden golden/mf scenarios/mf/*.yaml
	$(MAKE) BUILD=build/O2 OPT=-O2 build/O2/vdtest
	build/O2/vdtest check -q scenarios/*.yaml
	build/O2/vdtest check -q --golden golden/mf scenarios/mf/*.yaml

# Fuzzing the YAML loaders with libFuzzer (clang): FUZZ_TIME seconds
# (default 60) from the seed corpus of the real files; findings land in
# build/fuzz/ as crash-*/leak-*/timeout-* files (keep them in
# tests/fuzz/regressions/ once fixed: tests/cli/fuzz.bats replays them).
FUZZ_TIME ?= 60
FUZZ_SAN   = -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
fuzz-build:
	$(MAKE) BUILD=build/fuzz CC=clang OPT=-O1 LTO= SAN='$(FUZZ_SAN) -fsanitize=fuzzer-no-link' build/fuzz/fuzz_config

$(BUILD)/fuzz_config: $(OBJ) tests/fuzz/fuzz_config.c
	$(CC) $(CPPFLAGS) $(ALLCFLAGS) -fsanitize=fuzzer -o $@ tests/fuzz/fuzz_config.c $(OBJ) $(LDLIBS)

fuzz: fuzz-build
	sh tests/fuzz/seeds.sh build/fuzz/seeds
	mkdir -p build/fuzz/corpus
	cd build/fuzz && VDTEST_SRCDIR=$(CURDIR) ./fuzz_config -max_total_time=$(FUZZ_TIME) \
	    -max_len=65536 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 corpus seeds

# The full matrix CI runs (.ci/run): the style, every test, the regression
# suite with -O0 and -O2 builds, then all the tests again under
# AddressSanitizer + UBSan, built with clang, and under valgrind.
ci: format-check check ci-matrix

# The matrix beyond make check (.ci/run runs it after make check).
ci-matrix: repro asan clang valgrind

asan:
	$(MAKE) BUILD=build/asan OPT=-O1 LTO= \
	    SAN='-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer' check

# The whole suite under valgrind memcheck: the C tests, the CLI suite and the
# regression suite, every vdtest process (forked workers and re-exec'd check
# jobs included) with its own log; any error or leak (definite, indirect,
# possible) fails. Uses the main build (optimised, with -g), as shipped.
VALGRIND = valgrind -q --error-exitcode=99 --leak-check=full \
	--show-leak-kinds=definite,indirect,possible --errors-for-leak-kinds=definite,indirect,possible
valgrind: $(BUILD)/vdtest $(BUILD)/vdtest-tests $(BUILD)/badinput $(PLUGINS) $(EXAMPLE_LIB)
	rm -rf $(BUILD)/valgrind && mkdir -p $(BUILD)/valgrind
	VDTEST_SRCDIR=$(CURDIR) VDTEST_PLUGINS=$(CURDIR)/$(BUILD)/plugins VDTEST_VALGRIND=1 $(VALGRIND) \
	    --log-file=$(BUILD)/valgrind/unit.%p.log $(BUILD)/vdtest-tests
	VDTEST=$(CURDIR)/tests/valgrind/vdtest-vg VDTEST_REAL=$(CURDIR)/$(BUILD)/vdtest \
	    VDTEST_PLUGINS=$(CURDIR)/$(BUILD)/plugins \
	    VG_LOGDIR=$(CURDIR)/$(BUILD)/valgrind VDTEST_VALGRIND=1 bats --jobs 2 tests/cli
	VDTEST=$(CURDIR)/tests/valgrind/vdtest-vg VDTEST_REAL=$(CURDIR)/$(BUILD)/vdtest \
	    VG_LOGDIR=$(CURDIR)/$(BUILD)/valgrind BADINPUT_TIMEOUT=120 BADINPUT_SAMPLE=16 BADINPUT_VALIDATE_ONLY=1 \
	    $(BUILD)/badinput $(CURDIR)
	VDTEST_REAL=$(CURDIR)/$(BUILD)/vdtest VG_LOGDIR=$(CURDIR)/$(BUILD)/valgrind \
	    tests/valgrind/vdtest-vg check -q $(filter-out scenarios/endurance-1h.yaml,$(wildcard scenarios/*.yaml))
	sh tests/valgrind/check-logs.sh $(BUILD)/valgrind

# The same tree built and tested with clang (warnings are errors there too).
clang:
	$(MAKE) BUILD=build/clang CC=clang check

# Real-time factors (medians), then where a step's instructions go, by
# module, from callgrind on the same binary (tests/bench/profile.py).
bench: $(BUILD)/vdtest
	$(BUILD)/vdtest bench
	python3 tests/bench/profile.py $(BUILD)/vdtest scenarios/iso-slalom-55.yaml \
	    scenarios/iso3888-1-dlc-80.yaml scenarios/braking-100-0-abs.yaml
	sh tests/bench/memory.sh $(BUILD)/vdtest

# The default model (the K&C sedan with TCS, ESC and ABS, the VEDYNA driver,
# a 100 Hz gzip trace) on the ISO slalom and the DLC, this build against
# another binary, alternated, medians of 9 pairs (tests/bench/pairs.py):
#   make bench-pairs BASE=/path/to/an/older/vdtest
# PAIRS_VEHICLE= (empty) runs the scenarios' own cars instead, and
# NEW_ARGS= options for this build's runs only, as "--dt 5ms" for the speed
# at the step that keeps the older binary's 1 ms accuracy (make accuracy):
#   make bench-pairs BASE=... PAIRS_VEHICLE= NEW_ARGS="--dt 5ms"
PAIRS_VEHICLE ?= $(CURDIR)/vehicles/sedan-1600-esc.yaml
.PHONY: bench-pairs
bench-pairs: $(BUILD)/vdtest
	@test -n "$(BASE)" || { echo "make bench-pairs BASE=/path/to/old/vdtest" >&2; exit 2; }
	for s in iso-slalom-55 iso3888-1-dlc-80; do \
	    python3 tests/bench/pairs.py $(if $(NEW_ARGS),--new-args "$(NEW_ARGS)") \
	        $(BASE) $(BUILD)/vdtest scenarios/$$s.yaml \
	        $(if $(PAIRS_VEHICLE),--set vehicle=$(PAIRS_VEHICLE)) || exit 1; \
	done

# The accuracy study (issue 15): every shipped scenario, and the default model
# (the ISO slalom and DLC with vehicles/sedan-1600-esc.yaml), at 5, 2.5, 2, 1, 0.5 and
# 0.25 ms against a 0.05 ms reference, two runs at a time; the tables go into
# docs/performance.md ("Accuracy per step"), every number into build/accuracy/.
# ACCURACY_ARGS: more options, e.g. ACCURACY_ARGS='--skip "*endurance*"'.
.PHONY: accuracy
accuracy: $(BUILD)/vdtest
	python3 tests/bench/accuracy.py --vdtest $(BUILD)/vdtest --jobs 2 \
	    --work $(BUILD)/accuracy --out docs/performance.md $(ACCURACY_ARGS)

# sweep throughput: the per-point overhead, the 1000-point CG-height slalom
# side by side with BASE (another vdtest binary), the master's RSS against
# the grid size (tests/bench/sweep.sh; docs/performance.md, "Sweeps")
.PHONY: bench-sweep
bench-sweep: $(BUILD)/vdtest
	sh tests/bench/sweep.sh $(BUILD)/vdtest $(BASE)

# the 60 s real-time validation run (tests/bench/realtime.sh; docs/udp.md)
.PHONY: bench-realtime
bench-realtime: $(BUILD)/vdtest
	sh tests/bench/realtime.sh $(BUILD)/vdtest

demo: $(BUILD)/vdtest
	$(BUILD)/vdtest run

# The README's pictures, docs/img/*.png (committed): the ISO slalom at CG
# 0.67 m and 0.90 m drawn together (course from above, time histories), the
# CG-height sweep (verdict and max roll against the CG height) and the
# pass/fail map of CG height x entry speed.
plots: $(BUILD)/vdtest
	rm -rf $(BUILD)/plots && mkdir -p $(BUILD)/plots docs/img
	$(BUILD)/vdtest run scenarios/iso-slalom-55.yaml -o $(BUILD)/plots/cg-0.67m
	$(BUILD)/vdtest run scenarios/iso-slalom-55.yaml --set vehicle.cg_height=0.90 \
	    -o $(BUILD)/plots/cg-0.90m || [ $$? -eq 1 ]
	$(BUILD)/vdtest plot $(BUILD)/plots/cg-0.67m $(BUILD)/plots/cg-0.90m --no-golden \
	    --label 'CG 0.67 m' --label 'CG 0.90 m' --format png -o $(BUILD)/plots/slalom
	cp $(BUILD)/plots/slalom/course.png docs/img/slalom-course.png
	cp $(BUILD)/plots/slalom/trace.png docs/img/slalom-trace.png
	$(BUILD)/vdtest sweep scenarios/sweeps/cg-height-slalom.yaml -o $(BUILD)/plots/cg-height-slalom
	$(BUILD)/vdtest plot $(BUILD)/plots/cg-height-slalom --kpis max_roll_deg --format png
	cp $(BUILD)/plots/cg-height-slalom/sweep.png docs/img/cg-height-sweep.png
	$(BUILD)/vdtest sweep scenarios/sweeps/cg-speed-slalom.yaml -o $(BUILD)/plots/cg-speed-slalom
	$(BUILD)/vdtest plot $(BUILD)/plots/cg-speed-slalom --kpis max_roll_deg --format png
	cp $(BUILD)/plots/cg-speed-slalom/map.png docs/img/cg-speed-map.png
	for s in braking-100-0-valve-abs braking-split-mu-valve-abs accel-split-mu-tcs; do \
	    $(BUILD)/vdtest run scenarios/$$s.yaml --set simulation.signals=all --rate 1000 \
	        -o $(BUILD)/plots/$$s || exit 1; done
	gnuplot -e "trace='$(BUILD)/plots/braking-100-0-valve-abs/trace.csv.gz'; t0=0.9; t1=4; \
	    title='braking-100-0-valve-abs: sedan, dry, valve ABS'; out='docs/img/abs-valve-dry.png'" \
	    plots/control.gp
	gnuplot -e "trace='$(BUILD)/plots/braking-split-mu-valve-abs/trace.csv.gz'; t0=0.9; t1=5.5; \
	    title='braking-split-mu-valve-abs: sedan, left 1.0 / right 0.3'; \
	    out='docs/img/abs-valve-split-mu.png'" plots/control.gp
	gnuplot -e "trace='$(BUILD)/plots/accel-split-mu-tcs/trace.csv.gz'; t0=0; t1=6; \
	    title='accel-split-mu-tcs: sedan, left 1.0 / right 0.3, TCS'; \
	    out='docs/img/tcs-split-mu.png'" plots/control.gp
	ls -l docs/img

# docs/keys.md: the key reference, printed from the key tables (a test in
# tests/cli/maneuvers.bats fails when it is stale).
docs: $(BUILD)/vdtest
	$(BUILD)/vdtest help keys > docs/keys.md.tmp && mv docs/keys.md.tmp docs/keys.md

deps:
	sh .ci/deps

# The code's style (.clang-format, clang-format 14 as in Debian 12): make
# format rewrites every tracked C file, make format-check (in CI) fails
# listing the files that are not formatted.
format:
	git ls-files '*.c' '*.h' | xargs clang-format -i

format-check:
	sh tests/tools/format-check.sh

# ---- install -----------------------------------------------------------------
# make install [PREFIX=/usr/local] [DESTDIR=STAGE]: the program, its manual,
# the gnuplot scripts (vdtest plot finds them as ../share/vdtest/plots from
# the binary), the example vehicles, scenarios and sweeps (their relative
# `vehicle: ../vehicles/...` and `scenario: ../NAME.yaml` paths resolve
# there as in the source tree) and the docs. Every file and every directory
# it creates (PREFIX itself and its parents too, when they were missing) is
# recorded in PREFIX/share/vdtest/installed.txt, relative to PREFIX ("f
# bin/vdtest", "d share/vdtest", "u 0" for PREFIX, "u 1" for its parent ...);
# make uninstall with the same PREFIX and DESTDIR removes exactly those (a
# directory only when it is empty), then the record. INSTALL_BIN is the
# binary installed as bin/vdtest (tests/cli/install.bats installs the one
# under test).
PREFIX      ?= /usr/local
DESTDIR     ?=
INSTALL_BIN ?= $(BUILD)/vdtest
INST_ROOT    = $(DESTDIR)$(PREFIX)
INST_RECORD  = share/vdtest/installed.txt
# The example controller plug-in's sources (its scenario's relative
# vehicle: path holds under share/vdtest/examples/controllers/yaw-limiter/);
# include/vdtest/controller.h, which it and a user's plug-in build against.
EXAMPLE_FILES = $(addprefix examples/controllers/yaw-limiter/,yawlimit.c Makefile README.md \
	sine-with-dwell-yawlimit.yaml)
# SOURCE:DIRECTORY:MODE per file, DIRECTORY relative to PREFIX
INST_FILES   = $(INSTALL_BIN):bin:755 docs/vdtest.1:share/man/man1:644 \
	$(patsubst %,%:share/vdtest/plots:644,$(wildcard plots/*.gp)) \
	$(patsubst %,%:share/vdtest/vehicles:644,$(wildcard vehicles/*.yaml)) \
	$(patsubst %,%:share/vdtest/tires:644,$(wildcard tires/*.tir)) \
	$(patsubst %,%:share/vdtest/roads:644,$(wildcard roads/*.xodr)) \
	$(patsubst %,%:share/vdtest/scenarios:644,$(wildcard scenarios/*.yaml)) \
	$(patsubst %,%:share/vdtest/scenarios/sweeps:644,$(wildcard scenarios/sweeps/*.yaml scenarios/sweeps/*.xosc)) \
	include/vdtest/controller.h:include/vdtest:644 \
	$(patsubst %,%:share/vdtest/examples/controllers/yaw-limiter:644,$(EXAMPLE_FILES)) \
	examples/udp/vdtest_udp.py:share/vdtest/examples/udp:755 \
	examples/udp/README.md:share/vdtest/examples/udp:644 \
	README.md:share/doc/vdtest:644 \
	$(patsubst %,%:share/doc/vdtest/docs:644,$(wildcard docs/*.md)) \
	$(patsubst %,%:share/doc/vdtest/docs/img:644,$(wildcard docs/img/*.png))

install: $(INSTALL_BIN)
	@set -e; root='$(INST_ROOT)'; rec="$$root/$(INST_RECORD)"; \
	case "$$root" in /*) ;; *) echo "make install: PREFIX must be an absolute path (got '$(PREFIX)')" >&2; exit 2;; esac; \
	new=$$(mktemp); trap 'rm -f "$$new"' EXIT; \
	n=0; p="$$root"; while [ ! -d "$$p" ]; do n=$$((n + 1)); p=$$(dirname "$$p"); done; \
	i=0; while [ $$i -lt $$n ]; do echo "u $$i" >>"$$new"; i=$$((i + 1)); done; \
	mkdir -p "$$root"; \
	if [ -f "$$rec" ]; then cat "$$rec" >>"$$new"; fi; \
	for e in $(INST_FILES); do \
	    src=$${e%%:*}; rest=$${e#*:}; dir=$${rest%%:*}; mode=$${rest#*:}; name=$${src##*/}; \
	    if [ "$$dir" = bin ]; then name=vdtest; fi; \
	    sub=""; for c in $$(echo "$$dir" | tr / ' '); do sub=$${sub:+$$sub/}$$c; \
	        if [ ! -d "$$root/$$sub" ]; then mkdir "$$root/$$sub"; echo "d $$sub" >>"$$new"; fi; done; \
	    cp "$$src" "$$root/$$dir/.$$name.tmp"; chmod "$$mode" "$$root/$$dir/.$$name.tmp"; \
	    mv -f "$$root/$$dir/.$$name.tmp" "$$root/$$dir/$$name"; \
	    echo "f $$dir/$$name" >>"$$new"; \
	done; \
	awk '!seen[$$0]++' "$$new" >"$$rec.tmp"; mv -f "$$rec.tmp" "$$rec"; \
	echo "make install: $$(grep -c '^f ' "$$rec") files under $$root (the list: $$rec)"

# Files first, then the directories install made, deepest first, each only
# when empty (something of the user's may be in it); then PREFIX and the
# parents it made.
uninstall:
	@set -e; root='$(INST_ROOT)'; rec="$$root/$(INST_RECORD)"; \
	if [ ! -f "$$rec" ]; then \
	    echo "make uninstall: $$rec: no such file (nothing was installed under $$root by make install)" >&2; exit 2; fi; \
	sed -n 's/^f //p' "$$rec" | while IFS= read -r f; do rm -f "$$root/$$f"; done; \
	dirs=$$(sed -n 's/^d //p' "$$rec" | sort -r); ups=$$(sed -n 's/^u //p' "$$rec" | sort -n); \
	rm -f "$$rec"; \
	for d in $$dirs; do rmdir "$$root/$$d" 2>/dev/null || true; done; \
	for u in $$ups; do p="$$root"; i=0; while [ $$i -lt $$u ]; do p=$$(dirname "$$p"); i=$$((i + 1)); done; \
	    rmdir "$$p" 2>/dev/null || true; done; \
	left=$$(for d in $$dirs; do [ ! -d "$$root/$$d" ] || echo " $$root/$$d"; done); \
	echo "make uninstall: removed what make install put under $$root$${left:+; kept, not empty:$$left}"

clean:
	rm -rf build out
	$(MAKE) -C $(EXAMPLE_DIR) clean
