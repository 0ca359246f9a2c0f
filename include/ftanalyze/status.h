/* status: the one outcome every core function that can fail returns, and
 * its message.  The command layer turns a status into the user's message,
 * adding where (file, line, configuration) and what to do. */
#ifndef FTANALYZE_STATUS_H
#define FTANALYZE_STATUS_H

typedef enum {
	FT_OK = 0,
	FT_ENOMEM,      /* allocation failed */
	FT_EINVAL,      /* arguments out of the documented range */
	FT_EDOM,        /* a point outside the domain: a radius the arm cannot reach */
	FT_ELIMIT,      /* more than a documented limit (points, subsets, steps) */
	FT_EMAXITER,    /* an iteration did not converge in its allowed steps */
	FT_ESINGULAR,   /* a singular configuration where a regular one is needed */
	FT_EINERTIA,    /* M (or a reduced FM) is singular to working precision: a
	                 * Cholesky pivot L_jj^2 <= 1e-12 M_jj, or not positive definite */
	FT_ELAPACK,     /* dgesvd did not converge */
	FT_ERANGE,      /* a measure, finite and non-zero, is beyond DBL_MAX or
	                 * below the smallest subnormal in the robot's units */
	FT_ESTOPPED,    /* a caller's callback asked to stop */
	FT_EIO,         /* a read or write failed (the stream's error, errno) */
} ft_status;

/* A lowercase phrase for st, without a full stop ("out of memory"). */
const char *ft_strerror(ft_status st);

#endif
