/* Shared by the unit tests that check against LAPACK's SVD (and dgels): dgesvd loaded
 * as the program loads it (dlopen of liblapacke.so.3), so that the tests
 * need no link-time LAPACK; gesvd stays NULL when it cannot be loaded, and
 * the tests that need it skip. */
#ifndef FTANALYZE_TESTLAPACK_H
#define FTANALYZE_TESTLAPACK_H

#include <dlfcn.h>
#include <lapacke.h>

static __typeof__(LAPACKE_dgesvd) *gesvd;
static __typeof__(LAPACKE_dgels) *gels;

/* A cmocka group setup: load dgesvd and dgels. */
static int setup(void **state)
{
	void *h = dlopen("liblapacke.so.3", RTLD_NOW | RTLD_LOCAL);

	(void)state;
	if (h) {
		*(void **)&gesvd = dlsym(h, "LAPACKE_dgesvd");
		*(void **)&gels = dlsym(h, "LAPACKE_dgels");
	}
	return 0;
}

#endif
