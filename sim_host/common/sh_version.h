/* sh_version: the build's `git describe` ("unknown" without one), for
 * --version, run logs and summaries. */
#ifndef SH_VERSION_H
#define SH_VERSION_H

const char *sh_version(void);

#endif
