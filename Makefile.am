# zmptui - one non-recursive Makefile (layout and tests: doc/architecture.md).
ACLOCAL_AMFLAGS = -I m4

AM_CPPFLAGS = -D_GNU_SOURCE -I$(top_srcdir)/src \
	-DZMP_PKGDATADIR='"$(pkgdatadir)"' -DZMP_SRCDIR='"$(abs_top_srcdir)"' -DZMP_BUILDDIR='"$(abs_top_builddir)"'
AM_CFLAGS = -std=c11 $(WARN_CFLAGS) $(SAN_CFLAGS) $(GSL_CFLAGS)
AM_LDFLAGS = $(SAN_CFLAGS)

# ---- core library: no terminal code in here --------------------------------
noinst_LIBRARIES = src/core/libzmp.a
src_core_libzmp_a_SOURCES = \
	src/core/base/err.c src/core/base/err.h \
	src/core/model/params.h src/core/model/params.c \
	src/core/base/units.c src/core/base/units.h \
	src/core/config/config.c src/core/config/config.h src/core/config/config_int.h src/core/config/config_layer.c \
	src/core/config/config_value.c \
	src/core/config/config_parse.c src/core/config/config_disk.c src/core/config/config_keys.c \
	src/core/base/suggest.h src/core/base/suggest.c src/core/base/vertex.h \
	src/core/config/config_edit.c src/core/config/config_save.c \
	src/core/model/vehicle.c src/core/model/vehicle.h \
	src/core/model/tir.c src/core/model/tir.h src/core/config/config_tyre.c src/core/model/tyrecurve.c src/core/model/tyrecurve.h \
	src/core/model/model.h src/core/model/model.c src/core/model/yawroll.c src/core/model/yawroll_mf.c \
	src/core/analysis/analysis.h src/core/analysis/analysis.c \
	src/core/model/zmp.c src/core/model/zmp.h \
	src/core/analysis/standards.c src/core/analysis/standards.h src/core/analysis/manoeuvre_std.c \
	src/core/response/fra.c src/core/response/fra.h src/core/response/fra_int.h src/core/response/fra_exact.c \
	src/core/response/exact.c src/core/response/exact.h \
	src/core/analysis/sweep.c src/core/analysis/sweep.h src/core/analysis/sweep_setup.c src/core/analysis/sweep_int.h src/core/analysis/sweep_probe.c src/core/analysis/sweep_refine.c \
	src/core/analysis/results.c src/core/analysis/results.h \
	src/core/base/datadir.c src/core/base/datadir.h \
	src/core/base/atomicfile.c src/core/base/atomicfile.h src/core/base/infile.c src/core/base/infile.h \
	src/core/study/study.c src/core/study/study.h src/core/study/study_int.h src/core/study/study_cases.c \
	src/core/analysis/manoeuvre.c src/core/analysis/manoeuvre.h src/core/analysis/manoeuvre_int.h src/core/analysis/manoeuvre_sim.c \
	src/core/analysis/manoeuvre_profile.c \
	src/core/measured/csvlog.c src/core/measured/csvlog.h src/core/response/welch.c src/core/response/welch.h \
	src/core/response/chirp.c src/core/response/chirp.h src/core/analysis/chirp_run.c \
	src/core/measured/measured.c src/core/measured/measured.h \
	src/core/analysis/design.c src/core/analysis/design.h src/core/analysis/sensitivity.c src/core/analysis/optimise.c \
	src/core/analysis/fit.c
CORE_LIBS = src/core/libzmp.a $(GSL_LIBS) $(LIBS)

# ---- report library: what is written for people and programs ---------------
# above the core (may include it), below batch, export and tui
noinst_LIBRARIES += src/report/libreport.a
src_report_libreport_a_SOURCES = \
	src/report/number.c src/report/number.h \
	src/report/tyre_out.c src/report/tyre_out.h \
	src/report/version.c src/report/version.h \
	src/report/json.c src/report/json.h \
	src/report/table.c src/report/table.h \
	src/report/columns.c src/report/columns.h \
	src/report/results_out.c src/report/results_out.h \
	src/report/manoeuvre_out.c src/report/manoeuvre_out.h \
	src/report/standards_out.c src/report/standards_out.h \
	src/report/chirp_out.c src/report/chirp_out.h \
	src/report/measured_out.c src/report/measured_out.h \
	src/report/chirp_out.c src/report/chirp_out.h \
	src/report/design_out.c src/report/design_out.h \
	src/report/study_shard.c src/report/study_shard.h \
	src/report/study_merge.c src/report/study_merge.h
REPORT_LIBS = src/report/libreport.a $(CORE_LIBS)

# ---- the designer's logic: no curses, no readline (tests/designer_lib.sh) ---
# session (edits, undo/redo, rebase, recovery), the plot canvas and the ':'
# command line's parsing; the unit tests link it without a terminal.
noinst_LIBRARIES += src/tui/libdesigner.a
src_tui_libdesigner_a_SOURCES = \
	src/tui/session.c src/tui/session.h src/tui/session_int.h src/tui/recovery.c \
	src/tui/plot.c src/tui/plot.h \
	src/tui/cmdparse.c src/tui/cmdparse.h \
	src/tui/job.c src/tui/job.h
DESIGNER_LIBS = src/tui/libdesigner.a $(CORE_LIBS)

# ---- the programs -----------------------------------------------------------
# zmptui (batch, exports, --check, --trace) links no terminal library; without
# --batch it hands over to zmptui-designer, a helper in $(pkglibexecdir)
# (src/tui/launch.c), so a scripted run loads only what it uses.  Both are
# built from the same main.c; the front ends' code is in two libraries.
noinst_LIBRARIES += src/batch/libbatch.a src/export/libexport.a
src_batch_libbatch_a_SOURCES = \
	src/batch/batch.c src/batch/batch.h src/batch/tyre_run.c \
	src/batch/traceout.c src/batch/traceout.h \
	src/batch/study_run.c src/batch/study_run.h src/batch/study_collect.c \
	src/batch/measured_run.c src/batch/measured_run.h \
	src/batch/manoeuvre_run.c \
	src/batch/design_run.c src/batch/design_run.h
src_export_libexport_a_SOURCES = \
	src/export/study_export.c src/export/study_export.h \
	src/export/export.c src/export/export.h src/export/export_int.h \
	src/export/folder.c src/export/datafiles.c src/export/scripts.c \
	src/export/summary.c src/export/params.c src/export/render.c \
	src/export/measured_files.c \
	src/export/gnuplot.c src/export/gnuplot.h \
	src/export/ampplots.c src/export/tyre_export.c \
	src/export/manoeuvre_export.c \
	src/export/design_export.c
FRONT_LIBS = src/batch/libbatch.a src/export/libexport.a $(REPORT_LIBS)

bin_PROGRAMS = zmptui
zmptui_SOURCES = src/main.c src/tui/launch.c src/tui/tui.h
zmptui_CPPFLAGS = $(AM_CPPFLAGS) -DZMP_PKGLIBEXECDIR='"$(pkglibexecdir)"'
zmptui_LDADD = $(FRONT_LIBS)

pkglibexec_PROGRAMS = zmptui-designer
zmptui_designer_SOURCES = src/main.c \
	src/tui/tui.c src/tui/tui.h src/tui/tui_int.h \
	src/tui/draw.c src/tui/draw_int.h src/tui/draw_editor.c src/tui/draw_plots.c \
	src/tui/draw_status.c src/tui/cmdline.c src/tui/commands.c src/tui/jobs.c \
	src/tui/manjob.c src/tui/draw_manoeuvre.c src/tui/draw_tyre.c src/tui/draw_fmvss.c \
	src/tui/keys.c src/tui/views.c src/tui/term.c src/tui/studyjob.c src/tui/studyjob.h \
	src/tui/draw_study.c \
	src/tui/ampjob.c src/tui/ampjob.h src/tui/draw_family.c \
	src/tui/measured_view.c src/tui/measured_view.h \
	src/tui/designjob.c src/tui/designjob.h src/tui/draw_design.c
zmptui_designer_CFLAGS = $(AM_CFLAGS) $(NCURSESW_CFLAGS) $(READLINE_CFLAGS)
zmptui_designer_LDADD = src/tui/libdesigner.a $(FRONT_LIBS) $(NCURSESW_LIBS) \
	$(READLINE_LIBS)

# ---- data -------------------------------------------------------------------
examplesdir = $(pkgdatadir)/examples
dist_examples_DATA = \
	share/zmptui/examples/gmc2500-unladen.cfg \
	share/zmptui/examples/gmc2500-loaded.cfg \
	share/zmptui/examples/gmc2500-loaded-mf.cfg \
	share/zmptui/examples/gmc2500.study \
	share/zmptui/examples/gmc2500-tir.cfg share/zmptui/examples/lt245-75r16.tir

# the Slurm job-array script of doc/studies.md §5
dist_pkgdata_DATA = share/zmptui/study.sbatch

# bash completion (configure: --with-bash-completion-dir)
dist_bashcompletion_DATA = share/bash-completion/zmptui

EXTRA_DIST = README.md LICENSE .ci/run tools/setup-debian.sh tools/readme-images.sh tests/lib.sh tests/bench.sh
dist_noinst_DATA =
dist_man_MANS = man/zmptui.1 man/zmptui.cfg.5

# ---- tests (automake's parallel harness; exit 77 = skipped) -----------------
TESTS_ENVIRONMENT = ZMPTUI='$(abs_top_builddir)/zmptui' \
	top_srcdir='$(abs_top_srcdir)' top_builddir='$(abs_top_builddir)'
check_PROGRAMS = \
	tests/test_units tests/test_config tests/test_vehicle \
	tests/test_zmp tests/test_model tests/test_fra tests/test_sweep \
	tests/test_plot tests/test_report tests/test_exact tests/test_session \
	tests/test_cmdparse tests/test_tyre tests/test_study tests/test_shard \
	tests/test_manoeuvre tests/test_csvlog tests/test_welch \
	tests/test_chirp tests/test_undo tests/test_job tests/test_tir tests/test_config_tyre \
	tests/test_critical tests/test_fra_extend
TEST_CORE = tests/check.h tests/example_vehicle.h tests/testrng.h
tests_test_units_SOURCES = tests/test_units.c $(TEST_CORE)
tests_test_units_LDADD = $(CORE_LIBS)
tests_test_config_SOURCES = tests/test_config.c $(TEST_CORE)
tests_test_config_LDADD = $(CORE_LIBS)
tests_test_vehicle_SOURCES = tests/test_vehicle.c $(TEST_CORE)
tests_test_vehicle_LDADD = $(CORE_LIBS)
tests_test_zmp_SOURCES = tests/test_zmp.c $(TEST_CORE)
tests_test_zmp_LDADD = $(CORE_LIBS)
tests_test_tyre_SOURCES = tests/test_tyre.c $(TEST_CORE)
tests_test_tyre_LDADD = $(CORE_LIBS)
tests_test_model_SOURCES = tests/test_model.c $(TEST_CORE)
tests_test_model_LDADD = $(CORE_LIBS)
tests_test_fra_SOURCES = tests/test_fra.c $(TEST_CORE)
tests_test_fra_LDADD = $(CORE_LIBS)
tests_test_fra_extend_SOURCES = tests/test_fra_extend.c tests/check.h
tests_test_fra_extend_LDADD = $(CORE_LIBS)
tests_test_critical_SOURCES = tests/test_critical.c $(TEST_CORE)
tests_test_critical_LDADD = $(CORE_LIBS)
tests_test_chirp_SOURCES = tests/test_chirp.c $(TEST_CORE)
tests_test_chirp_LDADD = $(CORE_LIBS)
tests_test_tir_SOURCES = tests/test_tir.c $(TEST_CORE)
tests_test_tir_LDADD = $(CORE_LIBS)
tests_test_config_tyre_SOURCES = tests/test_config_tyre.c $(TEST_CORE)
tests_test_config_tyre_LDADD = $(CORE_LIBS)
tests_test_sweep_SOURCES = tests/test_sweep.c $(TEST_CORE)
tests_test_sweep_LDADD = $(CORE_LIBS)
tests_test_exact_SOURCES = tests/test_exact.c $(TEST_CORE)
tests_test_exact_LDADD = $(CORE_LIBS)
tests_test_manoeuvre_SOURCES = tests/test_manoeuvre.c $(TEST_CORE)
tests_test_manoeuvre_LDADD = $(CORE_LIBS)
tests_test_study_SOURCES = tests/test_study.c tests/check.h
tests_test_study_LDADD = $(CORE_LIBS)
tests_test_shard_SOURCES = tests/test_shard.c tests/check.h
tests_test_shard_LDADD = $(REPORT_LIBS)
tests_test_report_SOURCES = tests/test_report.c tests/check.h
tests_test_report_LDADD = $(REPORT_LIBS)
# the designer's logic is curses-free: its tests link no terminal library
tests_test_plot_SOURCES = tests/test_plot.c tests/check.h
tests_test_plot_LDADD = $(DESIGNER_LIBS)
tests_test_session_SOURCES = tests/test_session.c $(TEST_CORE)
tests_test_session_LDADD = $(DESIGNER_LIBS)
tests_test_job_SOURCES = tests/test_job.c tests/check.h
tests_test_job_LDADD = $(DESIGNER_LIBS)
tests_test_undo_SOURCES = tests/test_undo.c tests/check.h
tests_test_undo_LDADD = $(DESIGNER_LIBS)
tests_test_cmdparse_SOURCES = tests/test_cmdparse.c tests/check.h
tests_test_cmdparse_LDADD = $(DESIGNER_LIBS)
tests_test_csvlog_SOURCES = tests/test_csvlog.c tests/check.h
tests_test_csvlog_LDADD = $(CORE_LIBS)
tests_test_welch_SOURCES = tests/test_welch.c tests/check.h tests/testrng.h
tests_test_welch_LDADD = $(CORE_LIBS)
# the measured-log tests' stand-in vehicle: a log made by simulating the
# model; built by make check before the tests, but not one (TESTS runs every
# check_PROGRAM)
EXTRA_PROGRAMS = tests/mklog
check_SCRIPTS = tests/mklog$(EXEEXT)
tests_mklog_SOURCES = tests/mklog.c tests/testrng.h
tests_mklog_LDADD = $(CORE_LIBS)
check_PROGRAMS += tests/test_design
check_PROGRAMS += tests/test_standards
tests_test_standards_SOURCES = tests/test_standards.c $(TEST_CORE)
tests_test_standards_LDADD = $(CORE_LIBS)
tests_test_design_SOURCES = tests/test_design.c $(TEST_CORE)
tests_test_design_LDADD = $(CORE_LIBS)
check_PROGRAMS += tests/test_config_store
tests_test_config_store_SOURCES = tests/test_config_store.c tests/check.h
tests_test_config_store_LDADD = $(CORE_LIBS)

SH_TESTS = tests/batch.sh tests/config_errors.sh tests/tui.sh tests/tui_more.sh tests/tui_study.sh \
	tests/tui_study_folder.sh \
	tests/export.sh tests/full_disk.sh tests/reliability.sh \
	tests/man.sh tests/layers.sh tests/designer_lib.sh tests/launch.sh \
	tests/options.sh tests/completion.sh tests/study.sh \
	tests/study_parallel.sh tests/study_slurm.sh tests/study_shards.sh tests/study_full_disk.sh \
	tests/tui_amp.sh tests/tui_critical.sh tests/option_modes.sh tests/names.sh tests/tui_names.sh
TESTS = $(check_PROGRAMS) $(SH_TESTS)
EXTRA_DIST += $(SH_TESTS) tests/data tests/tui_lib.sh tests/tir_fy0.py

# ---- hardening: faults, fuzzing, sanitizers, valgrind -----------------------
# Sanitizer builds (./configure --enable-sanitizers) run the same make check;
# LeakSanitizer may ignore only what ncurses and readline keep by design.
AM_TESTS_ENVIRONMENT = \
	ZMP_SANITIZED='$(ZMP_SANITIZED)'; export ZMP_SANITIZED; \
	LSAN_OPTIONS='suppressions=$(abs_top_srcdir)/tests/lsan.supp:print_suppressions=0'; \
	export LSAN_OPTIONS; \
	ASAN_OPTIONS='detect_leaks=1:check_initialization_order=1'; export ASAN_OPTIONS; \
	UBSAN_OPTIONS='print_stacktrace=1:halt_on_error=1'; export UBSAN_OPTIONS;
check_PROGRAMS += tests/test_faults tests/test_fuzz_regress
tests_test_faults_SOURCES = tests/test_faults.c $(TEST_CORE)
tests_test_faults_LDADD = $(CORE_LIBS)
# the fuzz harness itself, over tests/fuzz/regress and the seed corpus
tests_test_fuzz_regress_SOURCES = tests/test_fuzz_regress.c tests/fuzz/fuzz_config.c
tests_test_fuzz_regress_LDADD = $(CORE_LIBS)
# the CSV log reader's harness, the same replay over its own corpus
check_PROGRAMS += tests/test_fuzz_csvlog
tests_test_fuzz_csvlog_SOURCES = tests/test_fuzz_regress.c tests/fuzz/fuzz_csvlog.c
tests_test_fuzz_csvlog_CPPFLAGS = $(AM_CPPFLAGS) -DZMP_FUZZ_CSVLOG
tests_test_fuzz_csvlog_LDADD = $(CORE_LIBS)
# the .tir reader's harness, the same replay over its own corpus
check_PROGRAMS += tests/test_fuzz_tir
tests_test_fuzz_tir_SOURCES = tests/test_fuzz_regress.c tests/fuzz/fuzz_tir.c
tests_test_fuzz_tir_CPPFLAGS = $(AM_CPPFLAGS) -DZMP_FUZZ_TIR
tests_test_fuzz_tir_LDADD = $(CORE_LIBS)
# study files, steer profiles and the designer's command line, likewise
check_PROGRAMS += tests/test_fuzz_study tests/test_fuzz_profile tests/test_fuzz_cmdparse
tests_test_fuzz_study_SOURCES = tests/test_fuzz_regress.c tests/fuzz/fuzz_study.c
tests_test_fuzz_study_CPPFLAGS = $(AM_CPPFLAGS) -DZMP_FUZZ_STUDY
tests_test_fuzz_study_LDADD = $(CORE_LIBS)
tests_test_fuzz_profile_SOURCES = tests/test_fuzz_regress.c tests/fuzz/fuzz_profile.c
tests_test_fuzz_profile_CPPFLAGS = $(AM_CPPFLAGS) -DZMP_FUZZ_PROFILE
tests_test_fuzz_profile_LDADD = $(CORE_LIBS)
tests_test_fuzz_cmdparse_SOURCES = tests/test_fuzz_regress.c tests/fuzz/fuzz_cmdparse.c
tests_test_fuzz_cmdparse_CPPFLAGS = $(AM_CPPFLAGS) -DZMP_FUZZ_CMDPARSE
tests_test_fuzz_cmdparse_LDADD = $(DESIGNER_LIBS)
EXTRA_DIST += tests/fuzz/fuzz_common.h tests/fuzz/study.dict tests/fuzz/regress-study tests/fuzz/seeds-study \
	tests/fuzz/profile.dict tests/fuzz/regress-profile tests/fuzz/seeds-profile \
	tests/fuzz/cmdparse.dict tests/fuzz/regress-cmdparse tests/fuzz/seeds-cmdparse
SH_TESTS += tests/hardening.sh tests/valgrind.sh
SH_TESTS += tests/docs.sh tests/tyre.sh tests/tir.sh tests/tui_tyre.sh tests/critical.sh
SH_TESTS += tests/no_outside_refs.sh tests/readme.sh
SH_TESTS += tests/manoeuvre.sh tests/tui_manoeuvre.sh
SH_TESTS += tests/profile_bounds.sh tests/standards.sh tests/tui_standards.sh
SH_TESTS += tests/tui_chirp.sh tests/chirp.sh
SH_TESTS += tests/measured.sh tests/tui_measured.sh
SH_TESTS += tests/design.sh tests/tui_design.sh
SH_TESTS += tests/tui_views.sh
# the peak and notch between grid points (doc/physics.md §4.10)
check_PROGRAMS += tests/test_refined
tests_test_refined_SOURCES = tests/test_refined.c $(TEST_CORE)
tests_test_refined_LDADD = $(CORE_LIBS)
SH_TESTS += tests/refined.sh tests/tui_refined.sh
SH_TESTS += tests/tui_defects.sh
EXTRA_DIST += tests/lsan.supp tests/fuzz/config.dict tests/fuzz/regress tests/fuzz/seeds
EXTRA_DIST += tests/fuzz/csvlog.dict tests/fuzz/regress-csvlog tests/fuzz/seeds-csvlog
EXTRA_DIST += tests/fuzz/tir.dict tests/fuzz/regress-tir

# make fuzz: the libFuzzer harness, built by clang straight from the core's
# sources (the normal build does not need clang).  make fuzz-run FUZZ_TIME=S
# runs it for S seconds from the seed corpus; a crash lands in fuzz-artifacts/
# and belongs in tests/fuzz/regress/ (test_fuzz_regress replays it).
FUZZ_CC = clang
FUZZ_CFLAGS = -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all
FUZZ_TIME = 60
FUZZ_FLAGS = -timeout=10 -rss_limit_mb=2048 -max_len=8192
# every .c of src_core_libzmp_a_SOURCES (results.c frees what the others
# make): tests/layers.sh fails when the two lists differ
FUZZ_CORE = \
	$(top_srcdir)/src/core/base/err.c $(top_srcdir)/src/core/model/params.c \
	$(top_srcdir)/src/core/base/units.c $(top_srcdir)/src/core/config/config.c \
	$(top_srcdir)/src/core/model/tir.c $(top_srcdir)/src/core/config/config_tyre.c \
	$(top_srcdir)/src/core/model/tyrecurve.c \
	$(top_srcdir)/src/core/config/config_layer.c $(top_srcdir)/src/core/config/config_value.c \
	$(top_srcdir)/src/core/config/config_parse.c $(top_srcdir)/src/core/config/config_disk.c \
	$(top_srcdir)/src/core/base/suggest.c \
	$(top_srcdir)/src/core/config/config_keys.c $(top_srcdir)/src/core/config/config_edit.c \
	$(top_srcdir)/src/core/config/config_save.c $(top_srcdir)/src/core/model/vehicle.c \
	$(top_srcdir)/src/core/model/model.c $(top_srcdir)/src/core/model/yawroll.c \
	$(top_srcdir)/src/core/model/yawroll_mf.c $(top_srcdir)/src/core/analysis/analysis.c \
	$(top_srcdir)/src/core/model/zmp.c $(top_srcdir)/src/core/response/fra.c \
	$(top_srcdir)/src/core/response/fra_exact.c $(top_srcdir)/src/core/response/exact.c \
	$(top_srcdir)/src/core/analysis/sweep.c $(top_srcdir)/src/core/analysis/sweep_setup.c $(top_srcdir)/src/core/analysis/sweep_probe.c $(top_srcdir)/src/core/analysis/sweep_refine.c $(top_srcdir)/src/core/analysis/results.c \
	$(top_srcdir)/src/core/base/datadir.c $(top_srcdir)/src/core/base/atomicfile.c $(top_srcdir)/src/core/base/infile.c \
	$(top_srcdir)/src/core/study/study.c $(top_srcdir)/src/core/study/study_cases.c \
	$(top_srcdir)/src/core/measured/csvlog.c $(top_srcdir)/src/core/response/welch.c \
	$(top_srcdir)/src/core/response/chirp.c $(top_srcdir)/src/core/analysis/chirp_run.c \
	$(top_srcdir)/src/core/measured/measured.c $(top_srcdir)/src/core/analysis/manoeuvre.c \
	$(top_srcdir)/src/core/analysis/manoeuvre_sim.c $(top_srcdir)/src/core/analysis/manoeuvre_profile.c \
	$(top_srcdir)/src/core/analysis/standards.c $(top_srcdir)/src/core/analysis/manoeuvre_std.c \
	$(top_srcdir)/src/core/analysis/design.c $(top_srcdir)/src/core/analysis/sensitivity.c \
	$(top_srcdir)/src/core/analysis/optimise.c $(top_srcdir)/src/core/analysis/fit.c
tests/fuzz/fuzz-config: $(top_srcdir)/tests/fuzz/fuzz_config.c $(FUZZ_CORE)
	@$(MKDIR_P) tests/fuzz
	$(AM_V_CC)$(FUZZ_CC) $(FUZZ_CFLAGS) -std=c11 $(DEFS) $(AM_CPPFLAGS) $(GSL_CFLAGS) \
		$(top_srcdir)/tests/fuzz/fuzz_config.c $(FUZZ_CORE) $(GSL_LIBS) $(LIBS) -o $@
tests/fuzz/fuzz-csvlog: $(top_srcdir)/tests/fuzz/fuzz_csvlog.c $(FUZZ_CORE)
	@$(MKDIR_P) tests/fuzz
	$(AM_V_CC)$(FUZZ_CC) $(FUZZ_CFLAGS) -std=c11 $(DEFS) $(AM_CPPFLAGS) $(GSL_CFLAGS) \
		$(top_srcdir)/tests/fuzz/fuzz_csvlog.c $(FUZZ_CORE) $(GSL_LIBS) $(LIBS) -o $@
tests/fuzz/fuzz-tir: $(top_srcdir)/tests/fuzz/fuzz_tir.c $(FUZZ_CORE)
	@$(MKDIR_P) tests/fuzz
	$(AM_V_CC)$(FUZZ_CC) $(FUZZ_CFLAGS) -std=c11 $(DEFS) $(AM_CPPFLAGS) $(GSL_CFLAGS) \
		$(top_srcdir)/tests/fuzz/fuzz_tir.c $(FUZZ_CORE) $(GSL_LIBS) $(LIBS) -o $@
tests/fuzz/fuzz-study: $(top_srcdir)/tests/fuzz/fuzz_study.c $(FUZZ_CORE)
	@$(MKDIR_P) tests/fuzz
	$(AM_V_CC)$(FUZZ_CC) $(FUZZ_CFLAGS) -std=c11 $(DEFS) $(AM_CPPFLAGS) $(GSL_CFLAGS) \
		$(top_srcdir)/tests/fuzz/fuzz_study.c $(FUZZ_CORE) $(GSL_LIBS) $(LIBS) -o $@
tests/fuzz/fuzz-profile: $(top_srcdir)/tests/fuzz/fuzz_profile.c $(FUZZ_CORE)
	@$(MKDIR_P) tests/fuzz
	$(AM_V_CC)$(FUZZ_CC) $(FUZZ_CFLAGS) -std=c11 $(DEFS) $(AM_CPPFLAGS) $(GSL_CFLAGS) \
		$(top_srcdir)/tests/fuzz/fuzz_profile.c $(FUZZ_CORE) $(GSL_LIBS) $(LIBS) -o $@
tests/fuzz/fuzz-cmdparse: $(top_srcdir)/tests/fuzz/fuzz_cmdparse.c \
		$(top_srcdir)/src/tui/cmdparse.c $(FUZZ_CORE)
	@$(MKDIR_P) tests/fuzz
	$(AM_V_CC)$(FUZZ_CC) $(FUZZ_CFLAGS) -std=c11 $(DEFS) $(AM_CPPFLAGS) $(GSL_CFLAGS) \
		$(top_srcdir)/tests/fuzz/fuzz_cmdparse.c $(top_srcdir)/src/tui/cmdparse.c \
		$(FUZZ_CORE) $(GSL_LIBS) $(LIBS) -o $@
fuzz: tests/fuzz/fuzz-config tests/fuzz/fuzz-csvlog tests/fuzz/fuzz-study \
	tests/fuzz/fuzz-profile tests/fuzz/fuzz-cmdparse tests/fuzz/fuzz-tir
fuzz-run: fuzz
	@$(MKDIR_P) fuzz-corpus fuzz-artifacts
	./tests/fuzz/fuzz-config -max_total_time=$(FUZZ_TIME) $(FUZZ_FLAGS) \
		-dict=$(top_srcdir)/tests/fuzz/config.dict -artifact_prefix=fuzz-artifacts/ \
		fuzz-corpus $(top_srcdir)/tests/fuzz/seeds $(top_srcdir)/tests/fuzz/regress \
		$(top_srcdir)/tests/data/bad $(top_srcdir)/share/zmptui/examples
# the CSV reader for FUZZ_CSV_TIME seconds (a third of the config's by default)
FUZZ_CSV_TIME = 20
fuzz-run-csvlog: tests/fuzz/fuzz-csvlog
	@$(MKDIR_P) fuzz-corpus-csvlog fuzz-artifacts
	./tests/fuzz/fuzz-csvlog -max_total_time=$(FUZZ_CSV_TIME) $(FUZZ_FLAGS) \
		-dict=$(top_srcdir)/tests/fuzz/csvlog.dict -artifact_prefix=fuzz-artifacts/ \
		fuzz-corpus-csvlog $(top_srcdir)/tests/fuzz/seeds-csvlog \
		$(top_srcdir)/tests/fuzz/regress-csvlog $(top_srcdir)/tests/data/bad/log
# the .tir reader for FUZZ_TIR_TIME seconds
FUZZ_TIR_TIME = 20
fuzz-run-tir: tests/fuzz/fuzz-tir
	@$(MKDIR_P) fuzz-corpus-tir fuzz-artifacts
	./tests/fuzz/fuzz-tir -max_total_time=$(FUZZ_TIR_TIME) $(FUZZ_FLAGS) \
		-dict=$(top_srcdir)/tests/fuzz/tir.dict -artifact_prefix=fuzz-artifacts/ \
		fuzz-corpus-tir $(top_srcdir)/tests/fuzz/regress-tir $(top_srcdir)/tests/data/tir \
		$(top_srcdir)/tests/data/bad/tir
# the study, profile and command-line harnesses for FUZZ_SMALL_TIME seconds
# each (make fuzz-run-NAME)
FUZZ_SMALL_TIME = 15
fuzz-run-study fuzz-run-profile fuzz-run-cmdparse: fuzz-run-%: tests/fuzz/fuzz-%
	@$(MKDIR_P) fuzz-corpus-$* fuzz-artifacts
	./tests/fuzz/fuzz-$* -max_total_time=$(FUZZ_SMALL_TIME) $(FUZZ_FLAGS) \
		-dict=$(top_srcdir)/tests/fuzz/$*.dict -artifact_prefix=fuzz-artifacts/ \
		fuzz-corpus-$* $(top_srcdir)/tests/fuzz/seeds-$* $(top_srcdir)/tests/fuzz/regress-$*
clean-local: clean-fuzz
clean-fuzz:
	rm -rf tests/fuzz/fuzz-config tests/fuzz/fuzz-csvlog tests/fuzz/fuzz-study \
		tests/fuzz/fuzz-profile tests/fuzz/fuzz-cmdparse tests/fuzz/fuzz-tir fuzz-corpus \
		fuzz-corpus-csvlog fuzz-corpus-study fuzz-corpus-profile fuzz-corpus-cmdparse \
		fuzz-corpus-tir fuzz-artifacts
.PHONY: fuzz fuzz-run fuzz-run-csvlog fuzz-run-study fuzz-run-profile fuzz-run-cmdparse \
	fuzz-run-tir clean-fuzz

EXTRA_DIST += doc
# what each of the core's sub-folders owns (doc/architecture.md §2.1)
EXTRA_DIST += src/core/base/README src/core/model/README src/core/response/README \
	src/core/config/README src/core/measured/README src/core/analysis/README \
	src/core/study/README

# make bench: figures, not tests (tests/bench.sh).  The yardstick is a bare
# C + GSL rk8pd sweep of the example that shares no code with zmptui.
EXTRA_PROGRAMS += tests/bench/yardstick tests/bench/sweep_bench tests/bench/runner \
	tests/bench/empty tests/bench/empty_gsl tests/bench/pagefault
tests_bench_pagefault_SOURCES = tests/bench/pagefault.c
tests_bench_empty_SOURCES = tests/bench/empty.c
tests_bench_empty_gsl_SOURCES = tests/bench/empty.c
tests_bench_empty_gsl_LDFLAGS = -Wl,--no-as-needed
tests_bench_empty_gsl_LDADD = $(GSL_LIBS) $(LIBS)
tests_bench_runner_SOURCES = tests/bench/runner.c tests/bench/benchtime.h
tests_bench_yardstick_SOURCES = tests/bench/yardstick.c
tests_bench_yardstick_LDADD = $(GSL_LIBS) $(LIBS)
tests_bench_sweep_bench_SOURCES = tests/bench/sweep_bench.c
tests_bench_sweep_bench_LDADD = $(CORE_LIBS)
EXTRA_PROGRAMS += tests/bench/measured_bench
tests_bench_measured_bench_SOURCES = tests/bench/measured_bench.c
tests_bench_measured_bench_LDADD = $(CORE_LIBS)
EXTRA_PROGRAMS += tests/bench/design_bench
tests_bench_design_bench_SOURCES = tests/bench/design_bench.c
tests_bench_design_bench_LDADD = $(CORE_LIBS)
EXTRA_PROGRAMS += tests/bench/refine_bench
tests_bench_refine_bench_SOURCES = tests/bench/refine_bench.c
tests_bench_refine_bench_LDADD = $(CORE_LIBS)
CLEANFILES = $(EXTRA_PROGRAMS)
bench: all $(EXTRA_PROGRAMS)
	$(SHELL) $(top_srcdir)/tests/bench.sh '$(abs_top_builddir)/zmptui'
.PHONY: bench
# studies at scale (doc/studies.md §7): minutes, and a few hundred MB in TMPDIR
bench-study: all
	$(SHELL) $(top_srcdir)/tests/bench/study_bench.sh '$(abs_top_builddir)/zmptui'
.PHONY: bench-study
EXTRA_DIST += tests/bench/study_bench.sh
