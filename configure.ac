AC_PREREQ([2.69])
AC_INIT([zmptui], [0.1.0], [], [zmptui])
AC_CONFIG_SRCDIR([src/main.c])
AC_CONFIG_AUX_DIR([build-aux])
AM_INIT_AUTOMAKE([foreign subdir-objects -Wall -Werror parallel-tests color-tests])
AM_SILENT_RULES([yes])

AC_PROG_CC
AS_IF([test "x$ac_cv_prog_cc_c11" = "xno"], [AC_MSG_ERROR([a C11 compiler is required])])
AM_PROG_AR
AC_PROG_RANLIB
PKG_PROG_PKG_CONFIG

AC_SEARCH_LIBS([pthread_create], [pthread], [],
  [AC_MSG_ERROR([POSIX threads are required])])
AC_SEARCH_LIBS([sqrt], [m])

PKG_CHECK_MODULES([GSL], [gsl >= 2.0], [],
  [AC_MSG_ERROR([GSL (GNU Scientific Library) >= 2.0 not found.
On Debian/Ubuntu: apt-get install libgsl-dev])])

PKG_CHECK_MODULES([NCURSESW], [ncursesw >= 6.0], [],
  [AC_MSG_ERROR([ncursesw (wide-character ncurses) not found.
On Debian/Ubuntu: apt-get install libncurses-dev])])

dnl readline often ships no .pc file: fall back to a link test.
PKG_CHECK_MODULES([READLINE], [readline >= 7.0], [],
  [AC_CHECK_HEADER([readline/readline.h], [],
     [AC_MSG_ERROR([GNU Readline headers not found.
On Debian/Ubuntu: apt-get install libreadline-dev])])
   save_LIBS=$LIBS
   AC_SEARCH_LIBS([rl_callback_handler_install], [readline], [],
     [AC_MSG_ERROR([GNU Readline library not found.
On Debian/Ubuntu: apt-get install libreadline-dev])])
   READLINE_LIBS=$ac_cv_search_rl_callback_handler_install
   AS_IF([test "x$READLINE_LIBS" = "xnone required"], [READLINE_LIBS=])
   LIBS=$save_LIBS
   AC_SUBST([READLINE_CFLAGS], [])
   AC_SUBST([READLINE_LIBS])])

AC_ARG_ENABLE([sanitizers],
  [AS_HELP_STRING([--enable-sanitizers], [build with AddressSanitizer and UBSan])],
  [], [enable_sanitizers=no])
dnl -fno-sanitize-recover: a UBSan finding aborts, so it fails the test that
dnl met it instead of scrolling past in a log.  Checked by linking, since a
dnl compiler without the runtime (libasan, libubsan) accepts the flags but
dnl cannot link.  float-cast-overflow is named: gcc's "undefined" leaves it
dnl out, and a double too large for an int is the undefined behaviour a
dnl config's numbers can reach.
AS_IF([test "x$enable_sanitizers" = "xyes"],
  [SAN_CFLAGS="-fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all -fno-omit-frame-pointer"
   AC_MSG_CHECKING([whether $CC links with $SAN_CFLAGS])
   save_CFLAGS=$CFLAGS
   save_LDFLAGS=$LDFLAGS
   CFLAGS="$CFLAGS $SAN_CFLAGS"
   LDFLAGS="$LDFLAGS $SAN_CFLAGS"
   AC_LINK_IFELSE([AC_LANG_PROGRAM([[#include <stdlib.h>]], [[return abs(1) - 1;]])],
     [AC_MSG_RESULT([yes])],
     [AC_MSG_RESULT([no])
      AC_MSG_ERROR([--enable-sanitizers: $CC cannot link with $SAN_CFLAGS.
On Debian/Ubuntu with gcc: apt-get install libasan8 libubsan1 (or the gcc package that ships them)])])
   CFLAGS=$save_CFLAGS
   LDFLAGS=$save_LDFLAGS
   ZMP_SANITIZED=yes],
  [SAN_CFLAGS=
   ZMP_SANITIZED=no])
AC_SUBST([SAN_CFLAGS])
AC_SUBST([ZMP_SANITIZED])

dnl Where "make install" puts the bash completion (share/bash-completion/zmptui):
dnl bash-completion's completionsdir from pkg-config, taken under our own
dnl prefix so that a --prefix without root and make distcheck work (bash-completion
dnl also reads /usr/local/share/bash-completion/completions); without the .pc
dnl file, DATADIR/bash-completion/completions.
AC_ARG_WITH([bash-completion-dir],
  [AS_HELP_STRING([--with-bash-completion-dir=DIR],
    [install the bash completion in DIR (default: bash-completion's completionsdir under PREFIX, else DATADIR/bash-completion/completions)])],
  [bashcompletiondir=$withval],
  [bashcompletiondir=
   AS_IF([test -n "$PKG_CONFIG"],
     [bashcompletiondir=`$PKG_CONFIG --define-variable=prefix='${prefix}' --variable=completionsdir bash-completion 2>/dev/null`])
   AS_IF([test -z "$bashcompletiondir"],
     [bashcompletiondir='${datadir}/bash-completion/completions'])])
AC_SUBST([bashcompletiondir])

WARN_CFLAGS="-Wall -Wextra -Wshadow -Wstrict-prototypes -Wmissing-prototypes"
AC_SUBST([WARN_CFLAGS])

AC_CONFIG_FILES([Makefile])
AC_OUTPUT
