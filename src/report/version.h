/* version.h - the version string every output names ("zmptui 0.1.0").
 *
 * Owns: nothing; the string is static.  The one place that falls back to
 * "unknown" when the build did not define PACKAGE_VERSION.
 */
#ifndef ZMP_REPORT_VERSION_H
#define ZMP_REPORT_VERSION_H

const char *report_version(void);

#endif
