/* manoeuvre_std.c - placeholder */
#include "core/standards.h"
