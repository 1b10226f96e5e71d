# zmptui - one non-recursive Makefile (DESIGN: build, layout and tests).
ACLOCAL_AMFLAGS = -I m4

AM_CPPFLAGS = -D_GNU_SOURCE -I$(top_srcdir)/src -I$(top_srcdir)/src/core \
	-DZMP_PKGDATADIR='"$(pkgdatadir)"' -DZMP_SRCDIR='"$(abs_top_srcdir)"' -DZMP_BUILDDIR='"$(abs_top_builddir)"'
AM_CFLAGS = -std=c11 $(WARN_CFLAGS) $(SAN_CFLAGS) $(GSL_CFLAGS)
AM_LDFLAGS = $(SAN_CFLAGS)

# ---- core library: no terminal code in here --------------------------------
noinst_LIBRARIES = src/core/libzmp.a
src_core_libzmp_a_SOURCES = \
	src/core/err.c src/core/err.h \
	src/core/params.h src/core/params.c \
	src/core/units.c src/core/units.h \
	src/core/config.c src/core/config.h \
	src/core/config_save.c src/core/config_int.h \
	src/core/vehicle.c src/core/vehicle.h \
	src/core/model.h src/core/model.c src/core/yawroll.c \
	src/core/zmp.c src/core/zmp.h \
	src/core/fra.c src/core/fra.h \
	src/core/sweep.c src/core/sweep.h \
	src/core/results.c src/core/results.h \
	src/core/datadir.c src/core/datadir.h \
	src/core/atomicfile.c src/core/atomicfile.h
CORE_LIBS = src/core/libzmp.a $(GSL_LIBS) $(LIBS)

# ---- the program ------------------------------------------------------------
bin_PROGRAMS = zmptui
zmptui_SOURCES = src/main.c \
	src/batch/batch.c src/batch/batch.h \
	src/batch/output.c src/batch/output.h \
	src/batch/traceout.c src/batch/traceout.h \
	src/export/export.c src/export/export.h \
	src/export/gnuplot.c src/export/gnuplot.h \
	src/tui/tui.c src/tui/tui.h src/tui/tui_int.h \
	src/tui/draw.c src/tui/cmdline.c src/tui/commands.c \
	src/tui/session.c src/tui/session.h \
	src/tui/plot.c src/tui/plot.h
zmptui_CFLAGS = $(AM_CFLAGS) $(NCURSESW_CFLAGS) $(READLINE_CFLAGS)
zmptui_LDADD = $(CORE_LIBS) $(NCURSESW_LIBS) $(READLINE_LIBS)

# ---- data -------------------------------------------------------------------
examplesdir = $(pkgdatadir)/examples
dist_examples_DATA = \
	share/zmptui/examples/gmc2500-unladen.cfg \
	share/zmptui/examples/gmc2500-loaded.cfg

EXTRA_DIST = README.md LICENSE .ci/run tests/lib.sh tests/bench.sh
dist_noinst_DATA =
dist_man_MANS = man/zmptui.1 man/zmptui.cfg.5

# ---- tests (automake's parallel harness; exit 77 = skipped) -----------------
TESTS_ENVIRONMENT = ZMPTUI='$(abs_top_builddir)/zmptui' \
	top_srcdir='$(abs_top_srcdir)' top_builddir='$(abs_top_builddir)'
check_PROGRAMS = \
	tests/test_units tests/test_config tests/test_vehicle \
	tests/test_zmp tests/test_model tests/test_fra tests/test_sweep \
	tests/test_plot
TEST_CORE = tests/check.h tests/example_vehicle.h
tests_test_units_SOURCES = tests/test_units.c $(TEST_CORE)
tests_test_units_LDADD = $(CORE_LIBS)
tests_test_config_SOURCES = tests/test_config.c $(TEST_CORE)
tests_test_config_LDADD = $(CORE_LIBS)
tests_test_vehicle_SOURCES = tests/test_vehicle.c $(TEST_CORE)
tests_test_vehicle_LDADD = $(CORE_LIBS)
tests_test_zmp_SOURCES = tests/test_zmp.c $(TEST_CORE)
tests_test_zmp_LDADD = $(CORE_LIBS)
tests_test_model_SOURCES = tests/test_model.c $(TEST_CORE)
tests_test_model_LDADD = $(CORE_LIBS)
tests_test_fra_SOURCES = tests/test_fra.c $(TEST_CORE)
tests_test_fra_LDADD = $(CORE_LIBS)
tests_test_sweep_SOURCES = tests/test_sweep.c $(TEST_CORE)
tests_test_sweep_LDADD = $(CORE_LIBS)
# the plot canvas is curses-free: the test links nothing else
tests_test_plot_SOURCES = tests/test_plot.c src/tui/plot.c src/tui/plot.h tests/check.h
tests_test_plot_LDADD = $(LIBS)

SH_TESTS = tests/batch.sh tests/config_errors.sh tests/tui.sh tests/export.sh \
	tests/man.sh
TESTS = $(check_PROGRAMS) $(SH_TESTS)
EXTRA_DIST += $(SH_TESTS) tests/data

bench: all
	$(SHELL) $(top_srcdir)/tests/bench.sh '$(abs_top_builddir)/zmptui'
.PHONY: bench
