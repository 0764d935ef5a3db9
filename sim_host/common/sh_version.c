/* sh_version: the build's version string, passed in by the Makefile. */
#include "common/sh_version.h"

/* The Makefile passes the build's `git describe`; a build without it (the
 * fuzzers') has no version to tell. */
#ifndef SH_VERSION
#define SH_VERSION "unknown"
#endif

const char *sh_version(void)
{
    return SH_VERSION;
}
