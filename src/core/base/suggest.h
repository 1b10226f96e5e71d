/* suggest.h - "did you mean ...?" for a word that names nothing: the
 * nearest of the words it could have been, by edit distance.
 *
 * Pure functions over the caller's strings; nothing is allocated.  Used by
 * the config layer (unknown keys in files, --set, :set) and the design
 * analyses' key arguments (doc/config.md §4). */
#ifndef ZMP_SUGGEST_H
#define ZMP_SUGGEST_H

#include <stddef.h>

/* The optimal string alignment distance between A and B (insertions,
 * deletions, substitutions and swaps of two neighbours, each 1), or CAP + 1
 * when it exceeds CAP (the work stops there).  Words longer than
 * ZMP_SUGGEST_MAX compare as CAP + 1. */
#define ZMP_SUGGEST_MAX 128
int zmp_edit_distance(const char *a, const char *b, int cap);

/* The candidate nearest WORD, if near enough to be a slip of the keyboard:
 * at most 1 edit for words of up to 4 characters, 2 up to 8, else 3 (the
 * first of equals wins); NULL when none is, or when WORD is a candidate. */
const char *zmp_suggest(const char *word, const char *const *cands, int n);

#endif
