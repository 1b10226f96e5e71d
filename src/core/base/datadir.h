/* datadir.h - where the bundled example configs live.
 *
 * Owns: nothing; fills caller buffers.  Order: $ZMPTUI_DATADIR; the source
 * tree's share/zmptui when the program runs from its build tree; the
 * installed package data folder.
 */
#ifndef ZMP_DATADIR_H
#define ZMP_DATADIR_H

#include <stddef.h>


/* Path of the bundled example NAME ("gmc2500-unladen.cfg"); 0 or -1. */
int zmp_example_path(const char *name, char *buf, size_t len);

#endif
